"""robot_controller: one evolved controller (section 3.3.5) driving a real ROS 2 robot.

    ros2 run gacc_ros robot_controller --ros-args --params-file config/epuck2.yaml \
        -p weights_file:=robot_0.json

Subscribes the 8 IR (sensor_msgs/Range) and 8 light (sensor_msgs/Illuminance) topics, the
odometry (heading and position) and the gripper's carrying state (std_msgs/Bool or UInt8);
every 1/control_rate_hz seconds it maps the latest readings onto the 16 inputs
(gacc_ros.deploy.sensors; each sensor's quadrant follows the odometry heading,
gacc_ros.deploy.frames), steps the network (gacc_ros.control.network, the same kernel the
simulation uses), and executes the chosen action: a move (turned towards the zone while the
carrying topic says a block is held, gacc_ros.deploy.frames) becomes a clamped Twist on cmd_vel,
the gripper and light settings go to their topics (gacc_ros.deploy.commands). Safety rules are
in gacc_ros.deploy.safety. Parameters: gacc_ros.deploy.config (docs/deploy.md).

The trace topic carries, per iteration, TRACE_LEN float64 values laid out as TRACE_SLICES, so a
log or a test can recompute each step with the simulated controller.
"""

from __future__ import annotations

import sys

import numpy as np
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import Illuminance, Range
from std_msgs.msg import Bool, Float64, Float64MultiArray, UInt8

from gacc_ros.control import network
from gacc_ros.deploy import commands, frames, safety, sensors
from gacc_ros.deploy import config as deploy_config
from gacc_ros.interface import parameters
from gacc_ros.io import weights as weights_io
from gacc_ros.nodes.entry import run_node
from gacc_ros.core.actions import Action

# pose: odometry x, y, heading used this iteration; carrying: 1.0 / 0.0; move: the (dx, dy)
# driven in odometry axes after the carry-homing rotation (0, 0 for a non-move action).
TRACE_SLICES = {"inputs": slice(0, 16), "hidden_before": slice(16, 20), "outputs": slice(20, 24),
                "hidden_after": slice(24, 28), "action": 28, "light_setting": 29, "iteration": 30,
                "pose": slice(31, 34), "carrying": 34, "move": slice(35, 37)}
TRACE_LEN = 37
# Transient-local: a logger or test that subscribes late still gets the first iterations.
TRACE_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class RobotController(Node):
    # logged at start with the file section or -p each value came from
    KEY_PARAMETERS = ("weights_file", "robot", "control_rate_hz")

    def __init__(self) -> None:
        super().__init__("robot_controller", automatically_declare_parameters_from_overrides=True)  # parameters.given
        self.cfg = self._declare_all()
        self.weights, self.meta = weights_io.load(self.cfg.weights_file, robot=self.cfg.robot)
        self.weights = self.weights[None]  # (1, 4, 24): network.step is batch-first
        self.hidden = np.zeros((1, 4))  # recurrent inputs start at zero
        self.light_setting = sensors.LIGHT_OFF  # sensors start inactive (3.3.1)
        self.iteration = 0  # network steps taken (stale ticks do not step it)
        network.step(self.weights, np.zeros((1, 16)), self.hidden)  # load the compiled kernel now

        self.ir = [(0.0, None)] * 8  # (proximity, receipt time)
        self.light = [(0.0, None)] * 8  # (scaled light, receipt time)
        self.x, self.y, self.heading, self.odom_time = 0.0, 0.0, 0.0, None
        self.carrying = False  # until the carrying topic says otherwise
        self.last_command = None  # time of the last non-zero Twist

        for i, topic in enumerate(self.cfg.ir_topics):
            self.create_subscription(Range, topic, lambda m, i=i: self._on_ir(i, m), qos_profile_sensor_data)
        for i, topic in enumerate(self.cfg.light_topics):
            self.create_subscription(Illuminance, topic, lambda m, i=i: self._on_light(i, m), qos_profile_sensor_data)
        self.create_subscription(Odometry, self.cfg.odom_topic, self._on_odom, qos_profile_sensor_data)
        carrying_msg = Bool if self.cfg.carrying_type == "bool" else UInt8
        # best effort + volatile: compatible with any publisher's QoS
        self.create_subscription(carrying_msg, self.cfg.carrying_topic, self._on_carrying, qos_profile_sensor_data)
        self.cmd_pub = self.create_publisher(Twist, self.cfg.cmd_vel_topic, 10)
        self.gripper_pub = self.create_publisher(Float64, self.cfg.gripper_topic, 10)
        self.light_pub = self.create_publisher(UInt8, self.cfg.light_setting_topic, 10)
        self.trace_pub = self.create_publisher(Float64MultiArray, self.cfg.trace_topic, TRACE_QOS)
        period = 1.0 / self.cfg.control_rate_hz
        self.stopping = False  # a stop signal came: no callback sends a command any more
        self.control_timers = [self.create_timer(period, self._tick),
                        # faster than the network, so a Twist never outlives command_timeout by much
                        self.create_timer(min(period, self.cfg.command_timeout) / 4.0, self._watchdog)]
        self.get_logger().info(
            f"running {self.cfg.weights_file} (robot {self.cfg.robot}, {self.meta.get('method')} on "
            f"{self.meta.get('env')}, fitness {self.meta.get('fitness')}) at {self.cfg.control_rate_hz} Hz")

    # --- parameters ---
    def _declare_all(self) -> deploy_config.DeployConfig:
        values = parameters.declare(self, deploy_config.SPECS, removed=deploy_config.REMOVED,
                                    choices={"carrying_type": deploy_config.CARRYING_TYPES})
        return deploy_config.check(values)

    # --- sensor callbacks: store the mapped value and its receipt time ---
    def _now(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_ir(self, i: int, msg: Range) -> None:
        lo, hi = self.cfg.ir_min_range, self.cfg.ir_max_range
        if self.cfg.ir_range_from_message and msg.max_range > msg.min_range:
            lo, hi = msg.min_range, msg.max_range
        self.ir[i] = (sensors.ir_proximity(msg.range, lo, hi), self._now())

    def _on_light(self, i: int, msg: Illuminance) -> None:
        scaled = sensors.light_scaled(msg.illuminance, self.cfg.light_lux_ambient, self.cfg.light_lux_full)
        self.light[i] = (scaled, self._now())

    def _on_odom(self, msg: Odometry) -> None:
        q, p = msg.pose.pose.orientation, msg.pose.pose.position
        self.x, self.y = p.x, p.y
        self.heading, self.odom_time = commands.yaw_from_quaternion(q.x, q.y, q.z, q.w), self._now()

    def _on_carrying(self, msg) -> None:
        self.carrying = bool(msg.data)

    # --- control ---
    def _send(self, v: float, omega: float, now: float) -> None:
        v, omega = commands.clamp(v, omega, self.cfg.max_linear_speed, self.cfg.max_angular_speed)
        msg = Twist()
        msg.linear.x, msg.angular.z = float(v), float(omega)
        self.cmd_pub.publish(msg)
        self.last_command = now if (v or omega) else None

    def _tick(self) -> None:
        if self.stopping:
            return
        now = self._now()
        last_seen = {t: s[1] for t, s in zip(self.cfg.ir_topics, self.ir)}
        last_seen.update({t: s[1] for t, s in zip(self.cfg.light_topics, self.light)})
        last_seen[self.cfg.odom_topic] = self.odom_time
        stale = safety.stale_topics(last_seen, now, self.cfg.sensor_timeout)
        if stale:
            self._send(0.0, 0.0, now)
            self.get_logger().warning(f"stopped: no fresh data on {', '.join(stale)}", throttle_duration_sec=2.0)
            return
        light_vals = [sensors.light_input(s[0], self.light_setting, self.cfg.light_a_max, self.cfg.light_b_min)
                      for s in self.light]
        world_frame = bool(self.cfg.sensor_world_frame)
        x, y, heading, carrying = self.x, self.y, self.heading, self.carrying  # one pose for the whole iteration
        inputs = sensors.assemble([s[0] for s in self.ir], light_vals,
                                  frames.sensor_quadrants(self.cfg.ir_bearings, heading, world_frame),
                                  frames.sensor_quadrants(self.cfg.light_bearings, heading, world_frame))
        hidden_before = self.hidden
        outputs, self.hidden = network.step(self.weights, inputs[None], hidden_before)
        decision = commands.decide(outputs[0], self.cfg.d_max, self.cfg.gripper_threshold, self.cfg.light_threshold,
                                   self.cfg.idle_epsilon)
        setting_used = self.light_setting
        move = (0.0, 0.0)
        if decision.action in (Action.MOVE_X, Action.MOVE_Y):
            move = frames.world_move(decision.dx, decision.dy, x, y, heading, carrying, bool(self.cfg.carry_homing),
                                     bool(self.cfg.move_world_frame), self.cfg.zone_x, self.cfg.zone_y)
            v, omega = commands.move_twist(move[0], move[1], heading, self.cfg.d_max,
                                           self.cfg.cruise_speed, self.cfg.heading_gain, self.cfg.align_tolerance)
            self._send(v, omega, now)
        else:
            self._send(0.0, 0.0, now)  # only a move iteration moves the robot (3.3.3)
            if decision.gripper is not None:
                self.gripper_pub.publish(Float64(data=decision.gripper))
            if decision.light is not None:
                self.light_setting = decision.light  # active until the next light action (3.3.1)
                self.light_pub.publish(UInt8(data=decision.light))
        if self.cfg.publish_trace:
            trace = np.concatenate([inputs, hidden_before[0], outputs[0], self.hidden[0],
                                    [float(decision.action), float(setting_used), float(self.iteration),
                                     x, y, heading, float(carrying), move[0], move[1]]])
            self.trace_pub.publish(Float64MultiArray(data=trace.tolist()))
        self.iteration += 1

    def _watchdog(self) -> None:
        now = self._now()
        if not self.stopping and self.last_command is not None and safety.command_expired(self.last_command, now, self.cfg.command_timeout):
            self._send(0.0, 0.0, now)

    def on_stop_signal(self) -> None:
        """SIGINT/SIGTERM (nodes/entry.py, in the handler): from now on no iteration runs, so the
        zero Twist close() sends is the last command and nothing follows it."""
        self.stopping = True
        for timer in self.control_timers:
            timer.cancel()

    def close(self) -> None:
        try:
            self._send(0.0, 0.0, self._now())  # leave the wheels stopped
            # a process that exits right after publishing can lose the message: wait until every
            # matched (reliable) subscriber has it, or a second at most
            self.cmd_pub.wait_for_all_acked(Duration(seconds=1.0))
        except Exception:  # noqa: BLE001 - the context may already be shut down
            pass


def main(argv: list[str] | None = None) -> int:
    """Entry point; a bad weights file or parameter prints one line and exits 2."""
    return run_node("robot_controller", RobotController, argv, file_specs=None)


if __name__ == "__main__":
    sys.exit(main())
