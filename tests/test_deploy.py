"""Deploying an evolved controller: mapping, robot_controller, standin_robot, safety.

The ROS tests are real: robot_controller and standin_robot run as separate processes, talking
over Fast DDS on loopback (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, a ROS_DOMAIN_ID of this
test session's own, and a namespace per test). The test's own rclpy node publishes sensor
readings where a test needs exact values, and listens to cmd_vel, odom and the network trace.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

pytestmark = [pytest.mark.slow, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", str(40 + os.getpid() % 50))  # conftest has set this session's

import rclpy  # noqa: E402  (after the environment above: rclpy reads it at init)
from geometry_msgs.msg import Twist  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import qos_profile_sensor_data  # noqa: E402
from sensor_msgs.msg import Illuminance, Range  # noqa: E402
from std_msgs.msg import Bool, Float64, Float64MultiArray  # noqa: E402

from gacc_ros.evolution.rundir import BEST_TEAM
from gacc_ros import __version__  # noqa: E402
from gacc_ros.control import network  # noqa: E402
from gacc_ros.deploy import commands, sensors  # noqa: E402
from gacc_ros.deploy.config import EPUCK_BEARINGS  # noqa: E402
from gacc_ros.io import weights as wio  # noqa: E402
from gacc_ros.nodes.robot_controller import TRACE_LEN, TRACE_QOS, TRACE_SLICES  # noqa: E402
from gacc_ros.core.actions import Action  # noqa: E402
from gacc_ros.world.sensors import quadrant as sim_quadrant  # noqa: E402
from tests.test_deploy_frames import sim_move  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "config" / "epuck2.yaml"
META = {"method": "cone", "env": 1, "generation": 10, "seed": 3, "fitness": 1.0}


# ---------------------------------------------------------------- pure mapping (no ROS)

def test_ir_proximity_scaling():
    assert sensors.ir_proximity(0.001, 0.005, 0.07) == 1.0
    assert sensors.ir_proximity(0.07, 0.005, 0.07) == 0.0
    assert sensors.ir_proximity(math.inf, 0.005, 0.07) == 0.0  # REP 117: nothing in range
    assert sensors.ir_proximity(-math.inf, 0.005, 0.07) == 1.0  # REP 117: too close
    assert sensors.ir_proximity(0.0375, 0.005, 0.07) == pytest.approx(0.5)


def test_light_setting_semantics():
    dim, bright = sensors.light_scaled(300.0, 0.0, 1000.0), sensors.light_scaled(900.0, 0.0, 1000.0)
    assert (dim, bright) == (pytest.approx(0.3), pytest.approx(0.9))
    assert sensors.light_input(dim, sensors.LIGHT_OFF, 0.5, 0.5) == 0.0
    assert sensors.light_input(bright, sensors.LIGHT_OFF, 0.5, 0.5) == 0.0
    assert sensors.light_input(dim, sensors.LIGHT_A, 0.5, 0.5) == pytest.approx(0.3)
    assert sensors.light_input(bright, sensors.LIGHT_A, 0.5, 0.5) == 0.0  # a B lamp is not seen with A
    assert sensors.light_input(dim, sensors.LIGHT_B, 0.5, 0.5) == 0.0
    assert sensors.light_input(bright, sensors.LIGHT_B, 0.5, 0.5) == pytest.approx(0.9)


def test_assemble_maps_topics_to_quadrants():
    inputs = sensors.assemble([0.1] * 7 + [0.9], [0.0] * 7 + [0.4], [7, 6, 5, 4, 3, 2, 1, 0], [7, 6, 5, 4, 3, 2, 1, 0])
    assert inputs[0] == 0.9 and inputs[7] == 0.1 and inputs[8] == 0.4 and inputs[15] == 0.0
    assert sensors.assemble([0.2, 0.6] + [0.0] * 6, [0.0] * 8, [3, 3, 0, 0, 0, 0, 0, 0], list(range(8)))[3] == 0.6


def test_move_turns_first_then_drives():
    v, w = commands.move_twist(0.03, 0.0, math.pi / 2, 0.1, 0.12, 4.0, 0.35)  # target east, facing north
    assert v == 0.0 and w == pytest.approx(-2 * math.pi)
    v, w = commands.move_twist(0.0, 0.05, math.pi / 2, 0.1, 0.12, 4.0, 0.35)  # aligned
    assert v == pytest.approx(0.12 * 0.05 / (0.1 / math.sqrt(2))) and w == pytest.approx(0.0)
    assert commands.clamp(0.3, -7.0, 0.12, 3.0) == (0.12, -3.0)


def test_decide_follows_table_4():
    assert commands.decide(np.array([0.9, 0.7, 0.1, 0.1]), 0.1, 0.75, 0.55, 0.005).dx == pytest.approx(0.04)
    assert commands.decide(np.array([0.1, 0.1, 0.7, 0.1]), 0.1, 0.75, 0.55, 0.005).gripper == 0.5
    assert commands.decide(np.array([0.1, 0.1, 0.8, 0.1]), 0.1, 0.75, 0.55, 0.005).gripper == 1.0
    assert commands.decide(np.array([0.1, 0.1, 0.1, 0.5]), 0.1, 0.75, 0.55, 0.005).light == sensors.LIGHT_A
    assert commands.decide(np.array([0.1, 0.1, 0.1, 0.6]), 0.1, 0.75, 0.55, 0.005).light == sensors.LIGHT_B


# ---------------------------------------------------------------- helpers for the ROS tests

def move_weights(mo0=0.9, mo1=0.0):
    """A controller that always moves, by default straight ahead (MO-1 = 0.5: no sideways part in
    the robot's frame, I-8): no input weights, so every hidden neuron reads 0.5. Returns the
    weights and the move's bearing relative to the heading."""
    w = np.zeros((4, 24))
    w[:, 20], w[:, 21], w[:, 22], w[:, 23] = mo0, mo1, -0.9, -0.9
    out = network.step(w[None], np.zeros((1, 16)), np.zeros((1, 4)))[0][0]
    return w, math.atan2(out[1] - 0.5, out[0] - 0.5)


def export_controller(tmp_path, team, robot):
    """save_team into a run directory, then the real `gacc export` command."""
    run = tmp_path / "run"
    wio.save_team(run / BEST_TEAM, team, META)
    out = tmp_path / f"robot_{robot}.json"
    res = gacc("export", str(run), "--robot", str(robot), "--out", str(out))
    assert res.returncode == 0, res.stderr
    return out


def gacc(*args):
    code = "import sys; from gacc_ros.cli import main; sys.exit(main())"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=120)


class Procs:
    """ROS processes of one test, in its own namespace; stopped with SIGINT at the end."""

    def __init__(self, tmp_path, ns):
        self.tmp, self.ns, self.procs = tmp_path, ns, []

    def start(self, module, params, profile=None):
        name = module.rsplit(".", 1)[-1]
        pfile = self.tmp / f"{name}.yaml"
        pfile.write_text(yaml.safe_dump({"/**": {"ros__parameters": params}}))
        files = (["--params-file", str(profile)] if profile else []) + ["--params-file", str(pfile)]
        cmd = [sys.executable, "-m", module, "--ros-args", *files, "-r", f"__ns:={self.ns}"]
        log = open(self.tmp / f"{name}.log", "w")
        self.procs.append((subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT), log))

    def stop(self):
        for proc, log in self.procs:
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        for proc, log in self.procs:
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            log.close()


@pytest.fixture(scope="module")
def ros():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.shutdown(context=ctx)


@pytest.fixture
def world(ros, tmp_path, request):
    ns = "/deploy_" + "".join(c if c.isalnum() else "_" for c in request.node.name)
    procs = Procs(tmp_path, ns)
    node = rclpy.create_node("deploy_test", namespace=ns, context=ros)
    ex = SingleThreadedExecutor(context=ros)
    ex.add_node(node)
    w = World(node, ex, procs)
    yield w
    procs.stop()
    ex.shutdown()
    node.destroy_node()


class World:
    """The test's node: records traces, commands and odometry; can play a robot's sensors."""

    def __init__(self, node, ex, procs):
        self.node, self.ex, self.procs = node, ex, procs
        self.traces, self.cmds, self.odom = [], [], []
        node.create_subscription(Float64MultiArray, "robot_controller/network_trace",
                                 lambda m: self.traces.append((self.now(), np.array(m.data))), TRACE_QOS)
        node.create_subscription(Twist, "cmd_vel", lambda m: self.cmds.append((self.now(), m.linear.x, m.angular.z)), 100)
        node.create_subscription(Odometry, "odom", self._on_odom, qos_profile_sensor_data)
        self.ps = [node.create_publisher(Range, f"ps{i}", 10) for i in range(8)]
        self.ls = [node.create_publisher(Illuminance, f"ls{i}", 10) for i in range(8)]
        self.odom_pub = None
        self.carrying_pub = node.create_publisher(Bool, "carrying", 10)
        self.carrying = []
        node.create_subscription(Bool, "carrying", lambda m: self.carrying.append((self.now(), m.data)), 10)

    def now(self):
        return time.monotonic()

    def _on_odom(self, m):
        q = m.pose.pose.orientation
        self.odom.append((self.now(), m.pose.pose.position.x, m.pose.pose.position.y,
                          commands.yaw_from_quaternion(q.x, q.y, q.z, q.w), m.twist.twist.linear.x))

    def spin(self, seconds, every=None, period=0.05):
        """Spin for `seconds`, calling every() each `period` (to publish sensor readings)."""
        end, nxt = self.now() + seconds, 0.0
        while self.now() < end:
            if every is not None and self.now() >= nxt:
                every()
                nxt = self.now() + period
            self.ex.spin_once(timeout_sec=0.01)

    def wait_for_trace(self, every=None, limit=30.0):
        end = self.now() + limit
        while not self.traces and self.now() < end:
            self.spin(0.1, every)
        assert self.traces, "robot_controller published no trace (see its log in the test's tmp_path)"

    def wait_for_odom(self, limit=10.0):
        """The test's own odometry subscription can lag the controller's by a few messages."""
        end = self.now() + limit
        while not self.odom and self.now() < end:
            self.spin(0.1)
        assert self.odom, "standin_robot published no odometry"
        return self.odom[-1]

    def play(self, ranges, luxes, yaw, skip=(), x=0.0, y=0.0, carrying=None):
        """Publish one reading on every sensor topic (except those in skip), the odometry pose and,
        unless None, the carrying state."""
        for i in range(8):
            if f"ps{i}" not in skip:
                self.ps[i].publish(Range(range=float(ranges[i]), min_range=0.005, max_range=0.07))
            if f"ls{i}" not in skip:
                self.ls[i].publish(Illuminance(illuminance=float(luxes[i])))
        if "odom" not in skip:
            if self.odom_pub is None:
                self.odom_pub = self.node.create_publisher(Odometry, "odom", 10)
            m = Odometry()
            m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            m.pose.pose.position.x, m.pose.pose.position.y = float(x), float(y)
            self.odom_pub.publish(m)
        if carrying is not None:
            self.carrying_pub.publish(Bool(data=bool(carrying)))


def check_traces(traces, weights):
    """Every iteration the node ran equals the simulated controller's step on the same inputs."""
    assert len(traces) >= 5
    prev_after, prev_it = None, None
    for _, t in traces:
        assert t.shape == (TRACE_LEN,)
        inputs, before = t[TRACE_SLICES["inputs"]], t[TRACE_SLICES["hidden_before"]]
        outputs, hidden = network.step(weights[None], inputs[None], before[None])
        assert np.allclose(outputs[0], t[TRACE_SLICES["outputs"]], rtol=0, atol=1e-12)
        assert np.allclose(hidden[0], t[TRACE_SLICES["hidden_after"]], rtol=0, atol=1e-12)
        assert int(t[TRACE_SLICES["action"]]) == int(np.argmax(outputs[0]))
        it = int(t[TRACE_SLICES["iteration"]])
        if it == 0:  # the recurrent state starts at zero
            assert np.all(before == 0.0)
        if prev_it is not None:  # no iteration lost, and the state is carried from one to the next
            assert it == prev_it + 1 and np.array_equal(before, prev_after)
        prev_after, prev_it = t[TRACE_SLICES["hidden_after"]], it
    assert int(traces[0][1][TRACE_SLICES["iteration"]]) == 0


def controller_params(weights_file, **extra):
    return {"weights_file": str(weights_file), **extra}


# ---------------------------------------------------------------- the deploy path

def sim_quadrants(bearings, yaw):
    """The simulation's quadrant (the robot's frame, I-5) of each sensor's world bearing bearing + yaw."""
    return [sim_quadrant(math.cos(b + yaw), math.sin(b + yaw), yaw) for b in bearings]


def expected_inputs(ranges, luxes, yaw, setting):
    """The e-puck2 profile's inputs for these readings at this heading, by the simulation's rule."""
    ir = [sensors.ir_proximity(r, 0.005, 0.07) for r in ranges]
    lt = [sensors.light_input(sensors.light_scaled(x, 0.0, 1000.0), setting, 0.5, 0.5) for x in luxes]
    return sensors.assemble(ir, lt, sim_quadrants(EPUCK_BEARINGS, yaw), sim_quadrants(EPUCK_BEARINGS, yaw))


ZONE = (0.5, 0.5)  # config/epuck2.yaml zone_x, zone_y
SIM_OFFSET = 5.0 - 0.5  # the simulated arena's zone centre (5, 5) minus the profile's


def _search_controller(phases):
    """A seeded random controller that, on these phases in turn, switches its light setting and
    moves while carrying (the last phase)."""
    for seed in range(2000):
        team = np.random.default_rng(seed).uniform(-1, 1, (2, 4, 24))
        actions, carried_moves = set(), 0
        hidden, setting = np.zeros((1, 4)), 0
        for k, ph in enumerate(phases):
            for step in range(20):
                inputs = expected_inputs(ph["ranges"], ph["luxes"], ph["yaw"], setting)
                out, hidden = network.step(team[1][None], inputs[None], hidden)
                d = commands.decide(out[0], 0.1, 0.75, 0.55, 0.005)
                actions.add(d.action)
                setting = d.light if d.light is not None else setting
                if ph["carrying"] and step >= 5 and d.action in (Action.MOVE_X, Action.MOVE_Y):
                    carried_moves += 1
        if Action.LIGHT in actions and carried_moves >= 10:
            return team
    raise AssertionError("no suitable seeded controller")


def test_exported_controller_chooses_the_simulated_actions_for_the_same_readings(world, tmp_path):
    """Readings, heading, position and carrying state played to the node: its inputs are the
    simulation's quadrants of what was published, its actions the network's, and each
    move it drives is the simulation's move for that pose (turned towards the zone while carrying)."""
    phases = [dict(ranges=[0.02, 0.05, math.inf, 0.01, 0.06, math.inf, 0.03, 0.004],
                   luxes=[300.0, 0, 0, 900.0, 0, 0, 100.0, 700.0], yaw=0.3, x=0.2, y=0.3, carrying=False),
              dict(ranges=[math.inf] * 8, luxes=[0.0, 450.0, 0, 0, 800.0, 0, 0, 0], yaw=2.0, x=0.8, y=0.1,
                   carrying=True)]
    team = _search_controller(phases)
    wfile = export_controller(tmp_path, team, robot=1)
    world.procs.start("gacc_ros.nodes.robot_controller", controller_params(wfile), PROFILE)
    phase = [0]
    play = lambda: world.play(**phases[phase[0]])  # noqa: E731
    world.wait_for_trace(play)
    world.spin(2.0, play)
    phase[0] = 1
    world.spin(2.5, play)
    check_traces(world.traces, team[1])

    seen_phases, seen_settings, carried_moves = set(), set(), 0
    for _, t in world.traces:  # the inputs are the e-puck2 profile's mapping of what was published
        setting = int(t[TRACE_SLICES["light_setting"]])
        want = np.stack([expected_inputs(ph["ranges"], ph["luxes"], ph["yaw"], setting) for ph in phases])
        close = np.isclose(t[TRACE_SLICES["inputs"]], want, rtol=0, atol=1e-6)  # Range.range is float32
        # At the switch some topics already carry phase 1: each input is one of the phases' values.
        assert close.any(axis=0).all(), f"inputs {t[:16]} match no published reading"
        seen_phases.update(np.flatnonzero(close.all(axis=1)).tolist())
        seen_settings.add(setting)
        x, y, yaw = t[TRACE_SLICES["pose"]]
        carrying = bool(t[TRACE_SLICES["carrying"]])
        ph = next((ph for ph in phases if (ph["x"], ph["y"], ph["carrying"]) == (pytest.approx(x), pytest.approx(y),
                                                                                 carrying)), None)
        action = int(t[TRACE_SLICES["action"]])
        if ph is None or action not in (Action.MOVE_X, Action.MOVE_Y):
            continue  # at the switch the odometry and the carrying state may come from two phases
        outputs = t[TRACE_SLICES["outputs"]]
        want_move = sim_move(x + SIM_OFFSET, y + SIM_OFFSET, outputs, carrying, heading=yaw)  # same zone-relative pose
        assert t[TRACE_SLICES["move"]] == pytest.approx(want_move, abs=1e-12)
        carried_moves += carrying
    assert seen_phases == {0, 1}
    assert seen_settings & {sensors.LIGHT_A, sensors.LIGHT_B}  # the light action changed the mapping
    assert carried_moves >= 3  # moves while carrying were turned towards the zone, as in the simulation


def test_controller_drives_the_standin_robot_in_the_commanded_direction(world, tmp_path):
    w, direction = move_weights()
    wfile = export_controller(tmp_path, np.stack([w, -w]), robot=0)
    world.procs.start("gacc_ros.nodes.standin_robot", {"start_x": 0.7, "start_y": 0.4, "start_yaw": 2.5})
    world.procs.start("gacc_ros.nodes.robot_controller", controller_params(wfile), PROFILE)
    world.wait_for_trace()
    start = world.wait_for_odom()
    world.spin(3.0)
    check_traces(world.traces, w)
    assert all(int(t[TRACE_SLICES["action"]]) == Action.MOVE_X for _, t in world.traces)
    end = world.odom[-1]
    dx, dy = end[1] - start[1], end[2] - start[2]
    assert direction == 0.0  # straight ahead in the robot's frame
    assert math.hypot(dx, dy) > 0.1  # it drove
    assert abs(commands.wrap(math.atan2(dy, dx) - start[3])) < math.radians(10)  # along its heading
    assert abs(commands.wrap(end[3] - start[3])) < math.radians(5)  # without turning


def test_random_controller_in_the_standin_arena_matches_the_simulation(world, tmp_path):
    team = np.random.default_rng(11).uniform(-1, 1, (3, 4, 24))
    wfile = export_controller(tmp_path, team, robot=2)
    # Near the west wall, facing it, with a type A and a type B lamp in view: non-zero inputs.
    world.procs.start("gacc_ros.nodes.standin_robot", {"start_x": 0.07, "start_y": 0.5, "start_yaw": math.pi,
                                                       "blocks": [0.2, 0.6, 1.0, 0.2, 0.4, 2.0]})
    world.procs.start("gacc_ros.nodes.robot_controller", controller_params(wfile), PROFILE)
    world.wait_for_trace()
    world.spin(3.0)
    check_traces(world.traces, team[2])
    assert max(t[:8].max() for _, t in world.traces) > 0.3  # the wall is seen by the IR inputs


def _grip(world, width, want, limit=30.0):
    """Publish one gripper message at a time until the stand-in reports carrying == want."""
    pub = world.node.create_publisher(Float64, "gripper", 10)
    end = world.now() + limit
    while not world.odom and world.now() < end:
        world.spin(0.1)
    while world.now() < end:
        if world.carrying and world.carrying[-1][1] == want:
            return
        pub.publish(Float64(data=width))  # toggles only if it arrives: then carrying changes
        world.spin(0.5)
    raise AssertionError(f"standin_robot never reported carrying = {want}")


def test_standin_gripper_keeps_its_width_like_the_simulated_one(world):
    # a type A lamp 3 cm away, a type B lamp 4 cm away; the gripper starts closed
    world.procs.start("gacc_ros.nodes.standin_robot", {"start_x": 0.5, "start_y": 0.5, "initial_gripper": 0,
                                                       "blocks": [0.53, 0.5, 1.0, 0.5, 0.54, 2.0]})
    end = world.now() + 30
    while not world.carrying and world.now() < end:
        world.spin(0.1)
    assert world.carrying and world.carrying[-1][1] is False
    _grip(world, 0.5, True)  # half width: grips the type A lamp, not the B one
    pub = world.node.create_publisher(Float64, "gripper", 10)
    while pub.get_subscription_count() == 0 and world.now() < end:
        world.spin(0.1)
    seen = len(world.carrying)
    pub.publish(Float64(data=0.5))
    world.spin(1.0)
    assert all(c for _, c in world.carrying[seen:])  # the same width keeps it
    seen = len(world.carrying)
    pub.publish(Float64(data=1.0))  # the other width drops A; the width stays full, so it takes B
    world.spin(1.5)
    changes = [c for _, c in world.carrying[seen:]]
    assert False in changes and changes[-1] is True and changes.index(False) < len(changes) - 1


def test_carrying_robot_drives_towards_the_zone(world, tmp_path):
    """Full loop: the stand-in grips the lamp it stands on and reports carrying; the controller,
    whose move is +x, then drives at the zone centre (0.5, 0.5) instead of east (I-13)."""
    w, direction = move_weights(mo1=0.0)
    assert direction == pytest.approx(0.0)
    wfile = export_controller(tmp_path, w[None], robot=0)
    world.procs.start("gacc_ros.nodes.standin_robot", {"start_x": 0.5, "start_y": 0.08, "start_yaw": 0.0,
                                                       "blocks": [0.5, 0.08, 1.0]})
    _grip(world, 0.5, True)
    world.procs.start("gacc_ros.nodes.robot_controller", controller_params(wfile), PROFILE)
    world.wait_for_trace()
    start = world.wait_for_odom()
    world.spin(3.0)
    check_traces(world.traces, w)
    end = world.odom[-1]
    dx, dy = end[1] - start[1], end[2] - start[2]
    assert math.hypot(dx, dy) > 0.1
    assert abs(commands.wrap(math.atan2(dy, dx) - math.pi / 2)) < math.radians(15)  # north, at the zone
    assert end[2] < 0.5  # not yet past the zone centre
    late = [t for _, t in world.traces][3:]
    assert late and all(t[TRACE_SLICES["carrying"]] == 1.0 for t in late)
    for t in late:
        mx, my = t[TRACE_SLICES["move"]]
        x, y = t[TRACE_SLICES["pose"]][:2]
        assert math.atan2(my, mx) == pytest.approx(math.atan2(ZONE[1] - y, ZONE[0] - x), abs=1e-9)


# ---------------------------------------------------------------- safety rules

def start_driving(world, tmp_path, **params):
    """A robot_controller that always moves straight ahead, running; returns the sensor play."""
    w, direction = move_weights()
    wfile = export_controller(tmp_path, w[None], robot=0)
    world.procs.start("gacc_ros.nodes.robot_controller", controller_params(wfile, **params), PROFILE)
    play = lambda: world.play([math.inf] * 8, [0.0] * 8, yaw=direction)  # noqa: E731
    world.wait_for_trace(play)
    return play


def test_command_timeout_stops_the_wheels_between_iterations(world, tmp_path):
    play = start_driving(world, tmp_path, control_rate_hz=1.0, command_timeout=0.3)
    world.cmds.clear()
    world.spin(3.5, play)
    cmds = list(world.cmds)  # in the order they were sent (one publisher, a reliable topic)
    moves = [k for k, c in enumerate(cmds) if c[1] > 0.0]
    assert len(moves) >= 2
    # the network sends one command an iteration (1 s); only the watchdog, command_timeout (0.3 s)
    # after a move, can send the zero that follows each move before the next iteration's move
    for k in moves[:-1]:
        assert cmds[k + 1][1:] == (0.0, 0.0), cmds[k:k + 3]



@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_sends_a_zero_twist_before_exit(world, tmp_path, signum):
    """Ctrl-C or SIGTERM of a driving controller: its last cmd_vel is a zero Twist (the
    command timeout is long here, so only the exit path can send it)."""
    play = start_driving(world, tmp_path, control_rate_hz=5.0, command_timeout=30.0)
    world.spin(1.0, play)
    assert world.cmds and world.cmds[-1][1] > 0.0  # driving
    proc = world.procs.procs[-1][0]
    sent = world.now()
    proc.send_signal(signum)
    end = sent + 10
    while proc.poll() is None and world.now() < end:
        world.spin(0.05, play)
    assert proc.returncode == 0
    world.spin(0.5)
    after = [c for c in world.cmds if c[0] > sent]
    assert after and after[-1][1:] == (0.0, 0.0)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_after_a_stop_signal_the_only_command_is_a_zero_twist(world, tmp_path, signum):
    """The controller is frozen (SIGSTOP) while driving, so that what it sent before the signal
    is all in; then the signal and SIGCONT: its next iteration is due at once, yet the one
    command after the signal is the zero Twist, and nothing follows it."""
    # readings stay fresh across the freeze: the iteration due at SIGCONT would drive
    play = start_driving(world, tmp_path, control_rate_hz=20.0, command_timeout=30.0, sensor_timeout=30.0)
    world.spin(1.0, play)
    assert world.cmds and world.cmds[-1][1] > 0.0  # driving
    proc = world.procs.procs[-1][0]
    proc.send_signal(signal.SIGSTOP)
    world.spin(1.0)  # in flight before the freeze: arrives now
    before = len(world.cmds)
    proc.send_signal(signum)
    proc.send_signal(signal.SIGCONT)
    end = world.now() + 10
    while proc.poll() is None and world.now() < end:
        world.spin(0.05)
    assert proc.returncode == 0
    world.spin(0.5)
    assert [c[1:] for c in world.cmds[before:]] == [(0.0, 0.0)]


def test_standin_stops_when_cmd_vel_stops(world):
    world.procs.start("gacc_ros.nodes.standin_robot", {"cmd_timeout": 0.4})
    pub = world.node.create_publisher(Twist, "cmd_vel", 10)
    go = Twist()
    go.linear.x = 0.1
    end = world.now() + 30
    while not world.odom and world.now() < end:
        world.spin(0.1)
    world.spin(1.5, lambda: pub.publish(go))
    moving = world.odom[-1]
    assert moving[4] == pytest.approx(0.1)
    world.spin(1.0)
    stopped = world.odom[-1]
    world.spin(0.5)
    assert stopped[4] == 0.0 and world.odom[-1][1:3] == stopped[1:3]


def test_speeds_are_clamped(world, tmp_path):
    w, direction = move_weights(mo1=-0.19)  # ahead and a little right: the law turns and drives at once
    assert -0.35 < direction < -0.15  # inside the align tolerance
    wfile = export_controller(tmp_path, w[None], robot=0)
    world.procs.start("gacc_ros.nodes.robot_controller", controller_params(
        wfile, cruise_speed=1.0, heading_gain=50.0, max_linear_speed=0.05, max_angular_speed=0.5), PROFILE)
    play = lambda: world.play([math.inf] * 8, [0.0] * 8, yaw=0.4)  # noqa: E731
    world.wait_for_trace(play)
    world.cmds.clear()
    world.spin(2.0, play)  # the law asks for about 0.5 m/s and -12 rad/s
    assert all(abs(v) <= 0.05 + 1e-12 and abs(w) <= 0.5 + 1e-12 for _, v, w in world.cmds)
    assert any(v == pytest.approx(0.05) for _, v, _ in world.cmds)
    assert any(w == pytest.approx(-0.5) for _, _, w in world.cmds)


@pytest.mark.parametrize("topic", ["ls3", "odom"])
def test_stale_sensor_stops_the_robot(world, tmp_path, topic):
    w, direction = move_weights()
    wfile = export_controller(tmp_path, w[None], robot=0)
    world.procs.start("gacc_ros.nodes.robot_controller", controller_params(wfile, sensor_timeout=0.3), PROFILE)
    skip = [()]
    play = lambda: world.play([math.inf] * 8, [0.0] * 8, yaw=direction, skip=skip[0])  # noqa: E731
    world.wait_for_trace(play)
    world.spin(1.0, play)
    assert any(v > 0 for _, v, _ in world.cmds)
    skip[0] = (topic,)
    t_stale = world.now()
    world.spin(1.5, play)
    late_cmds = [c for c in world.cmds if c[0] > t_stale + 0.5]
    assert late_cmds and all(v == 0.0 and w == 0.0 for _, v, w in late_cmds)
    assert not [t for t, _ in world.traces if t > t_stale + 0.5]  # the network is not stepped on old data
    skip[0] = ()
    t_back = world.now()
    world.spin(1.0, play)
    assert any(v > 0 for t, v, _ in world.cmds if t > t_back)  # fresh data: it moves again


# ---------------------------------------------------------------- rejected weights files

def _bad_file(tmp_path, case):
    path = wio.save_team(tmp_path / "run" / BEST_TEAM, np.zeros((2, 4, 24)), META)
    import json
    doc = json.loads(path.read_text())
    if case == "wrong shape":
        doc["weights"] = np.zeros((2, 3, 24)).tolist()
        msg = "weights have shape (2, 3, 24), expected (n, 4, 24)"
    elif case == "NaN":
        doc["weights"][1][2][3] = float("nan")
        msg = "weights contain NaN or infinite values"
    elif case == "out of range":
        doc["weights"][0][0][0] = -1.25
        msg = "weight -1.25 is outside the gene range [-1, 1]"
    elif case == "missing field":
        del doc["meta"]["generation"]
        msg = "missing field 'meta.generation'"
    elif case == "wrong version":
        doc["format_version"] = 99
        msg = f"unsupported format version 99 (this gacc_ros {__version__} reads 1)"
    else:
        doc = {"weights": doc["weights"]}
        msg = 'not a gacc_ros weights file (no "format": "gacc_ros.weights")'
    path.write_text(json.dumps(doc))
    return path, f"{path}: {msg}"


BAD = ["wrong shape", "NaN", "out of range", "missing field", "wrong version", "not a weights file"]


@pytest.mark.parametrize("case", BAD)
def test_export_rejects_bad_file_with_one_line(tmp_path, case):
    path, msg = _bad_file(tmp_path, case)
    res = gacc("export", str(path.parent), "--robot", "0", "--out", str(tmp_path / "out.json"))
    assert res.returncode == 2
    assert res.stderr.splitlines() == [f"gacc export: error: {msg}"]
    assert not (tmp_path / "out.json").exists()


@pytest.mark.parametrize("case", BAD)
def test_robot_controller_rejects_bad_file_with_one_line(tmp_path, case):
    path, msg = _bad_file(tmp_path, case)
    cmd = [sys.executable, "-m", "gacc_ros.nodes.robot_controller", "--ros-args", "--params-file", str(PROFILE),
           "-p", f"weights_file:={path}", "-r", "__ns:=/deploy_bad"]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert res.returncode == 2
    assert res.stderr.splitlines() == [f"robot_controller: error: {msg}"]


@pytest.mark.parametrize("param, message", [
    ("max_linear_speed:=-0.5", "parameter 'max_linear_speed' = -0.5 is outside [0.0, 10.0]"),
    ("ir_quadrants:=[7,6,5,4,3,2,1,0]", "parameter 'ir_quadrants' is no longer used: replaced by 'ir_bearings'"),
    ("light_bearings:=[0.0,1.0]", "parameter 'light_bearings' needs 8 entries, got 2"),
])
def test_robot_controller_rejects_bad_parameter_with_one_line(tmp_path, param, message):
    wfile = wio.save_controller(tmp_path / "c.json", np.zeros((4, 24)), META)
    cmd = [sys.executable, "-m", "gacc_ros.nodes.robot_controller", "--ros-args", "--params-file", str(PROFILE),
           "-p", f"weights_file:={wfile}", "-p", param, "-r", "__ns:=/deploy_bad"]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert res.returncode == 2
    assert len(res.stderr.splitlines()) == 1, res.stderr
    assert res.stderr.startswith(f"robot_controller: error: {message}"), res.stderr
