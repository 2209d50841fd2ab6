"""standin_robot: an e-puck2-like robot simulated in pymunk, speaking the e-puck2 driver's topics.

It lets the whole deploy path (robot_controller -> cmd_vel -> wheels -> sensors -> back) run on
a machine with no robot. It publishes ps0..ps7 (sensor_msgs/Range, metres to the nearest wall
or obstacle along each sensor's beam, +inf when none, REP 117), ls0..ls7
(sensor_msgs/Illuminance from the block lamps) and odom (nav_msgs/Odometry, ground truth), and
drives a pymunk body from the cmd_vel Twist with differential-drive kinematics: wheel speeds
v -/+ omega L/2, each limited to max_wheel_speed, and walls stop the body by contact. Like
robot drivers, it stops the wheels when no cmd_vel arrived for cmd_timeout seconds.

The arena is the square [0, arena_size]^2 with walls; `blocks` is a flat list x, y, type
(1 = A, 2 = B) of lamps (section 3.1: type A dim, type B bright). A light sensor reads
ambient + (full - ambient) x intensity x max(0, 1 - d / light_range) of the nearest lamp
within its half-angle, as the simulated light sensors do (3.3.1). Lamps are not obstacles.

Gripper, as the simulated one (3.3.4, Table 4, I-9): each message on `gripper` (std_msgs/Float64,
the width robot_controller sends; below 0.75 half width, type A, else full, type B) sets the
width. Holding a lamp, the same width keeps it and the other drops it where the robot stands;
holding none, it grips the closest free lamp of the width's type within grip_reach of the
robot's centre. With gripper_persistent the width stays set and a matching lamp that comes
within reach is gripped on the next physics step; the width starts as initial_gripper. A held
lamp moves with the robot and lights no sensor (the simulation's sensors see free blocks only).
`carrying` (std_msgs/Bool) says whether a lamp is held, at the sensor rate and on every change.

Frames (REP 105, gacc_ros.interface.tf), by `tf_convention`: global (the default) on the one
/tf and /tf_static, prefixed with the node's namespace (`/epuck1` -> `epuck1/`, none in the root
namespace) so that several robots' trees do not collide; namespaced on the namespace's tf
topics with plain names:
`odom -> base_link` on /tf with every odometry message, `base_link -> ps<k>` and
`base_link -> ls<k>` (each sensor on the body's rim at its bearing, facing out) once on
/tf_static. The Range, Illuminance and Odometry headers name the same frames.
"""

from __future__ import annotations

import math
import sys

import pymunk
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Illuminance, Range
from std_msgs.msg import Bool, Float64, UInt8
from tf2_msgs.msg import TFMessage

from gacc_ros import params as sim_params
from gacc_ros.deploy.config import EPUCK_BEARINGS
from gacc_ros.interface import parameters, tf
from gacc_ros.nodes.entry import run_node
from gacc_ros.params import Spec

_SIM = sim_params.defaults()


def _spec(default, doc: str, low=None, high=None) -> Spec:
    """A parameter of the default's type; a number has its range [low, high]."""
    return Spec(default, type(default), low, high, doc)


PARAMS = {
    "arena_size": _spec(1.0, "[m] side of the square arena [0, size]^2", 0.1, 100.0),
    "start_x": _spec(0.5, "[m] start position", 0.0, 100.0),
    "start_y": _spec(0.5, "[m]", 0.0, 100.0),
    "start_yaw": _spec(0.0, "[rad] start heading, CCW from +x", -2 * math.pi, 2 * math.pi),
    "blocks": _spec([0.0], "flat x, y, type (1 A, 2 B) lamp list; [0.0] for none"),
    "robot_radius": _spec(0.037, "[m] e-puck2 body radius", 0.001, 1.0),
    "wheel_separation": _spec(0.053, "[m] e-puck2 axle length", 0.001, 2.0),
    "max_wheel_speed": _spec(0.154, "[m/s] e-puck2 wheel speed limit", 0.0, 10.0),
    "sensor_bearings": _spec(list(EPUCK_BEARINGS), "[rad] bearing of ps_i / ls_i, CCW from the heading (as robot_controller's ir_bearings)"),
    "ir_min_range": _spec(0.005, "[m] Range.min_range", 0.0, 10.0),
    "ir_max_range": _spec(0.07, "[m] Range.max_range", 0.001, 10.0),
    "ir_field_of_view": _spec(0.5, "[rad] IR beam width (3 rays)", 0.0, math.pi),
    "light_range": _spec(0.5, "[m] distance at which a lamp fades to ambient", 0.001, 100.0),
    "light_half_angle": _spec(math.pi / 6, "[rad] a light sensor sees lamps within this of its bearing", 0.0, math.pi),
    "light_lux_ambient": _spec(0.0, "[lux] reading with no lamp in view", 0.0, 1e6),
    "light_lux_full": _spec(1000.0, "[lux] reading of an intensity-1 lamp at contact", 0.0, 1e6),
    "light_intensity_a": _spec(_SIM["light_intensity_a"], "intensity of type A lamps (3.1)", 0.0, 1.0),
    "light_intensity_b": _spec(_SIM["light_intensity_b"], "intensity of type B lamps (3.1)", 0.0, 1.0),
    "physics_rate_hz": _spec(50.0, "pymunk steps per second", 1.0, 10000.0),
    "sensor_rate_hz": _spec(20.0, "sensor and odometry messages per second", 0.1, 1000.0),
    "cmd_timeout": _spec(0.5, "[s] wheels stop when cmd_vel is older than this", 0.001, 600.0),
    "grip_reach": _spec(_SIM["grip_reach"], "[m] robot centre to lamp distance within which a lamp can be gripped", 0.0, 1.0),
    "gripper_threshold": _spec(_SIM["gripper_threshold"], "gripper width below this grips type A, else type B", 0.0, 1.0),
    "gripper_persistent": _spec(bool(_SIM["gripper_persistent"]), "the gripper keeps its width and grips a matching lamp it meets"),
    "tf_convention": parameters.TF_CONVENTION,
    "initial_gripper": _spec(min(int(_SIM["initial_gripper"]), 2), "gripper width at the start: 0 closed, 1 half (A), 2 full (B)", 0, 2),
}


class StandinRobot(Node):
    def __init__(self) -> None:
        super().__init__("standin_robot", automatically_declare_parameters_from_overrides=True)  # parameters.given
        p = parameters.declare(self, PARAMS, choices={"tf_convention": tf.CONVENTIONS})
        self.p = p
        self.space = pymunk.Space()
        size = p["arena_size"]
        corners = [(0, 0), (size, 0), (size, size), (0, size)]
        for a, b in zip(corners, corners[1:] + corners[:1]):
            wall = pymunk.Segment(self.space.static_body, a, b, 0.005)
            self.space.add(wall)
        radius = p["robot_radius"]
        self.body = pymunk.Body(0.15, pymunk.moment_for_circle(0.15, 0, radius))
        self.body.position = (p["start_x"], p["start_y"])
        self.body.angle = p["start_yaw"]
        shape = pymunk.Circle(self.body, radius)
        shape.filter = pymunk.ShapeFilter(group=1)  # its own sensors do not see it
        self.space.add(self.body, shape)
        flat = list(p["blocks"])
        intensity = {1: p["light_intensity_a"], 2: p["light_intensity_b"]}
        # [x, y, type, intensity] per lamp (mutable: a held lamp moves with the robot)
        self.lamps = [[flat[i], flat[i + 1], int(flat[i + 2]), intensity[int(flat[i + 2])]]
                      for i in range(0, len(flat) - 2, 3) if int(flat[i + 2]) in intensity]
        self.held = None  # index into self.lamps of the lamp the gripper holds

        self.cmd = (0.0, 0.0)
        self.cmd_time = None
        self.velocity = (0.0, 0.0)  # the wheel-limited (v, omega) actually driven
        self.gripper = {1: 0.5, 2: 1.0}.get(p["initial_gripper"])  # the width set last (None: closed)
        self.light_setting = 0
        self.create_subscription(Twist, "cmd_vel", self._on_cmd, 10)
        self.create_subscription(Float64, "gripper", self._on_gripper, 10)
        self.create_subscription(UInt8, "light_setting", lambda m: setattr(self, "light_setting", m.data), 10)
        self.ps = [self.create_publisher(Range, f"ps{i}", qos_profile_sensor_data) for i in range(8)]
        self.ls = [self.create_publisher(Illuminance, f"ls{i}", qos_profile_sensor_data) for i in range(8)]
        self.odom = self.create_publisher(Odometry, "odom", qos_profile_sensor_data)
        self.carrying_pub = self.create_publisher(Bool, "carrying", 10)
        convention = p["tf_convention"]
        self.prefix = tf.default_prefix(convention, self.get_namespace())
        self.tf_pub = self.create_publisher(TFMessage, tf.topic(convention), tf.qos())
        self.tf_static_pub = self.create_publisher(TFMessage, tf.topic(convention, tf.TF_STATIC), tf.static_qos())
        self._publish_sensor_frames()
        self.dt = 1.0 / p["physics_rate_hz"]
        self.create_timer(self.dt, self._physics)
        self.create_timer(1.0 / p["sensor_rate_hz"], self._publish)

    def _now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_cmd(self, msg: Twist) -> None:
        self.cmd, self.cmd_time = (msg.linear.x, msg.angular.z), self._now()

    def _on_gripper(self, msg: Float64) -> None:
        self.gripper = msg.data
        self.grip(msg.data)
        self.carrying_pub.publish(Bool(data=self.held is not None))

    def grip(self, width: float) -> int | None:
        """One gripper action: the same width keeps the held lamp, the other drops it here;
        holding none, grip the closest matching lamp in reach."""
        x, y = self.body.position
        want = 1 if width < self.p["gripper_threshold"] else 2
        if self.held is not None:
            if self.lamps[self.held][2] != want:
                self.lamps[self.held][:2] = [x, y]
                self.held = None
            return self.held
        best, best_d = None, self.p["grip_reach"]
        for k, (lx, ly, kind, _) in enumerate(self.lamps):
            d = math.hypot(lx - x, ly - y)
            if kind == want and d <= best_d:
                best, best_d = k, d
        self.held = best
        return best

    def wheel_limited(self, v: float, omega: float) -> tuple[float, float]:
        """Differential drive: (v, omega) -> wheel speeds, each limited, -> (v, omega)."""
        half, vmax = self.p["wheel_separation"] / 2.0, self.p["max_wheel_speed"]
        left = max(-vmax, min(vmax, v - omega * half))
        right = max(-vmax, min(vmax, v + omega * half))
        return (left + right) / 2.0, (right - left) / (2.0 * half)

    def _physics(self) -> None:
        v, omega = self.cmd
        if self.cmd_time is None or self._now() - self.cmd_time > self.p["cmd_timeout"]:
            v, omega = 0.0, 0.0  # driver-side command timeout
        v, omega = self.wheel_limited(v, omega)
        heading = self.body.angle
        # Wheels do not slip sideways: impose the velocity, let contacts with walls push back.
        self.body.velocity = (v * math.cos(heading), v * math.sin(heading))
        self.body.angular_velocity = omega
        self.space.step(self.dt)
        self.velocity = (v, omega)
        if self.held is not None:
            self.lamps[self.held][:2] = list(self.body.position)
        elif self.p["gripper_persistent"] and self.gripper is not None and self.grip(self.gripper) is not None:
            self.carrying_pub.publish(Bool(data=True))

    def _ir_range(self, bearing: float) -> float:
        x, y = self.body.position
        radius, reach = self.p["robot_radius"], self.p["ir_max_range"]
        best = math.inf
        half = self.p["ir_field_of_view"] / 2.0
        for offset in (-half, 0.0, half):
            a = self.body.angle + bearing + offset
            c, s = math.cos(a), math.sin(a)
            start = (x + radius * c, y + radius * s)
            end = (x + (radius + reach) * c, y + (radius + reach) * s)
            hit = self.space.segment_query_first(start, end, 0.0, pymunk.ShapeFilter(group=1))
            if hit is not None:
                best = min(best, hit.alpha * reach)
        return best

    def _lux(self, bearing: float) -> float:
        x, y = self.body.position
        heading = self.body.angle + bearing
        half = self.p["light_half_angle"]
        best = 0.0
        for k, (lx, ly, _, intensity) in enumerate(self.lamps):
            if k == self.held:
                continue
            d = math.hypot(lx - x, ly - y)
            off = math.atan2(ly - y, lx - x) - heading
            off = math.atan2(math.sin(off), math.cos(off))
            if abs(off) <= half:
                best = max(best, intensity * max(0.0, 1.0 - d / self.p["light_range"]))
        return self.p["light_lux_ambient"] + (self.p["light_lux_full"] - self.p["light_lux_ambient"]) * best

    def frame(self, name: str) -> str:
        return self.prefix + name

    def _publish_sensor_frames(self) -> None:
        """base_link -> ps<k>, ls<k>: fixed, so once, latched (transient-local)."""
        stamp, radius = self.get_clock().now().to_msg(), self.p["robot_radius"]
        base = self.frame("base_link")
        self.tf_static_pub.publish(tf.message(
            tf.transform(stamp, base, self.frame(f"{kind}{i}"), radius * math.cos(b), radius * math.sin(b), b)
            for kind in ("ps", "ls") for i, b in enumerate(self.p["sensor_bearings"])))

    def _publish(self) -> None:
        stamp = self.get_clock().now().to_msg()
        for i, bearing in enumerate(self.p["sensor_bearings"]):
            r = Range(radiation_type=Range.INFRARED, field_of_view=self.p["ir_field_of_view"],
                      min_range=self.p["ir_min_range"], max_range=self.p["ir_max_range"],
                      range=float(self._ir_range(bearing)))
            r.header.stamp, r.header.frame_id = stamp, self.frame(f"ps{i}")
            self.ps[i].publish(r)
            lum = Illuminance(illuminance=float(self._lux(bearing)), variance=0.0)
            lum.header.stamp, lum.header.frame_id = stamp, self.frame(f"ls{i}")
            self.ls[i].publish(lum)
        odom = Odometry()
        odom.header.stamp, odom.header.frame_id = stamp, self.frame("odom")
        odom.child_frame_id = self.frame("base_link")
        (x, y), yaw = self.body.position, self.body.angle
        odom.pose.pose.position.x, odom.pose.pose.position.y = float(x), float(y)
        odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
        v, omega = self.velocity
        odom.twist.twist.linear.x, odom.twist.twist.angular.z = float(v), float(omega)
        self.odom.publish(odom)
        self.tf_pub.publish(tf.message([tf.transform(stamp, odom.header.frame_id, odom.child_frame_id, x, y, yaw)]))
        self.carrying_pub.publish(Bool(data=self.held is not None))


def main(argv: list[str] | None = None) -> int:
    return run_node("standin_robot", StandinRobot, argv, file_specs=None)


if __name__ == "__main__":
    sys.exit(main())
