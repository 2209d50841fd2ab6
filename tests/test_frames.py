"""Frames: std_msgs/Header in the gacc_msgs messages with a place or a time, TF
from the world node and the stand-in robot, and bags of the old definitions still read.

A subscriber on /tf stands in for a tf2 listener (tf2_ros has no wheel): it must see
world -> robot_3/base_link at the pose the world state of the same stamp reports.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from tests.test_graph import Proc

pytestmark = [pytest.mark.fast, pytest.mark.ros, pytest.mark.usefixtures("compiled_kernels")]

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture()
def probe(ros_workspace):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("frames_probe", context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    yield node, ex
    ex.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=ctx)


def spin_until(ex, done, seconds: float) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end and not done():
        ex.spin_once(timeout_sec=0.05)
    return done()


def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


@pytest.mark.slow
def test_world_node_broadcasts_world_to_robot_frames(tmp_path, probe, ros_subprocess_env):
    from gacc_msgs.msg import WorldState
    from tf2_msgs.msg import TFMessage

    from gacc_ros.interface import tf, topics

    node, ex = probe
    params = tmp_path / "world.yaml"
    params.write_text(yaml.safe_dump({"/**": {"ros__parameters": {
        "env": "1", "robots": 5, "iterations": 100000, "seed": 4, "mode": "free", "rate_hz": 50.0,
        "autostart": True, "start_timeout": 0.0, "state_every": 1, "markers_every": 0}}}))
    world = Proc([sys.executable, "-m", "gacc_ros.nodes.world_node", "--ros-args", "--params-file", str(params)],
                 ros_subprocess_env)
    transforms, states = {}, {}
    node.create_subscription(TFMessage, tf.TF, lambda m: [transforms.setdefault(
        (t.header.frame_id, t.child_frame_id, stamp_ns(t.header.stamp)), t) for t in m.transforms], tf.qos())
    node.create_subscription(WorldState, topics.STATE, lambda m: states.setdefault(stamp_ns(m.header.stamp), m),
                             topics.state_qos())
    try:
        def paired():
            return [s for s in states if ("robot_3/odom", "robot_3/base_link", s) in transforms and states[s].step > 3]
        assert spin_until(ex, lambda: len(paired()) >= 5, 180), world.text()[-2000:]
    finally:
        assert world.stop() == 0, world.text()[-2000:]
    for s in paired():
        msg, t = states[s], transforms[("robot_3/odom", "robot_3/base_link", s)]
        odom = transforms[(tf.WORLD, "robot_3/odom", s)]  # simulated odometry does not drift: identity
        assert (odom.transform.translation.x, odom.transform.translation.y, odom.transform.rotation.w) == (0.0, 0.0, 1.0)
        assert msg.header.frame_id == tf.WORLD
        pose = msg.robots[3].pose
        assert (t.transform.translation.x, t.transform.translation.y, t.transform.translation.z) == (pose.x, pose.y, 0.0)
        yaw = 2.0 * math.atan2(t.transform.rotation.z, t.transform.rotation.w)
        assert math.remainder(yaw - pose.theta, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    assert {c for (_, c, _) in transforms} == {f"robot_{i}/{f}" for i in range(5) for f in ("odom", "base_link")}


def test_standin_robot_frames_are_prefixed_by_its_namespace(probe, ros_subprocess_env):
    from nav_msgs.msg import Odometry
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import Range
    from tf2_msgs.msg import TFMessage

    from gacc_ros.interface import tf

    node, ex = probe
    robot = Proc([sys.executable, "-m", "gacc_ros.nodes.standin_robot", "--ros-args", "-r", "__ns:=/epuck7"],
                 ros_subprocess_env)
    dynamic, static, odom, ranges = [], [], [], []
    node.create_subscription(TFMessage, "/tf", lambda m: dynamic.extend(m.transforms), tf.qos())  # global /tf
    node.create_subscription(TFMessage, "/tf_static", lambda m: static.extend(m.transforms), tf.static_qos())
    node.create_subscription(Odometry, "/epuck7/odom", odom.append, qos_profile_sensor_data)
    node.create_subscription(Range, "/epuck7/ps2", ranges.append, qos_profile_sensor_data)
    try:
        assert spin_until(ex, lambda: dynamic and static and odom and ranges, 120), robot.text()[-2000:]
    finally:
        assert robot.stop() == 0, robot.text()[-2000:]
    assert {(t.header.frame_id, t.child_frame_id) for t in dynamic} == {("epuck7/odom", "epuck7/base_link")}
    children = {t.child_frame_id: t for t in static}
    assert set(children) == {f"epuck7/{kind}{k}" for kind in ("ps", "ls") for k in range(8)}
    assert {t.header.frame_id for t in static} == {"epuck7/base_link"}
    assert (odom[0].header.frame_id, odom[0].child_frame_id) == ("epuck7/odom", "epuck7/base_link")
    assert ranges[0].header.frame_id == "epuck7/ps2"
    # a sensor sits on the rim at its bearing, facing out (REP 103: counter-clockwise from +x)
    from gacc_ros.deploy.config import EPUCK_BEARINGS

    ps2 = children["epuck7/ps2"].transform
    b = EPUCK_BEARINGS[2]
    assert math.atan2(ps2.translation.y, ps2.translation.x) == pytest.approx(math.remainder(b, 2 * math.pi))
    assert 2.0 * math.atan2(ps2.rotation.z, ps2.rotation.w) == pytest.approx(math.remainder(b, 2 * math.pi))


def test_headers_of_recorded_messages_and_old_bags_still_read(tmp_path, ros_workspace):
    """A new recording carries the headers, as does the committed sample bag; a bag of older
    definitions (a bare stamp, no header) decodes from its own schemas."""
    from gacc_ros import params as P
    from gacc_ros.io.bag_reader import read_messages
    from gacc_ros.recording.recorder import record_lifetime
    from gacc_ros.io.bag_writer import BagWriter

    p = P.merge(P.defaults(), {"epochs": 1, "iterations": 5})
    team = np.random.default_rng(2).uniform(-1, 1, (3, 4, 24))
    with BagWriter(tmp_path / "bag") as bag:
        record_lifetime(bag, "1", team, 9, p, 0, 0.0)
    seen = {}
    for topic, _, _, msg in read_messages(tmp_path / "bag"):
        seen.setdefault(topic, []).append(msg)
    assert {m.header.frame_id for m in seen["/world/state"]} == {"world"}
    assert [stamp_ns(m.header.stamp) for m in seen["/world/state"]] == [round(t * p["iteration_dt"] * 1e9) for t in range(6)]
    sensed, cmd = seen["/robot_2/sensors"], seen["/robot_2/motor_cmd"]
    assert {m.header.frame_id for m in sensed + cmd} == {"robot_2/base_link"}
    assert [stamp_ns(m.header.stamp) for m in cmd] == [stamp_ns(m.header.stamp) for m in sensed] == \
        [stamp_ns(s.header.stamp) for s in seen["/world/state"][:5]]
    sample = {}  # the committed sample, recorded with today's messages
    for topic, _, _, msg in read_messages(ROOT / "bags" / "sample", topics=["/world/state", "/robot_0/sensors"]):
        sample.setdefault(topic, msg)
    assert sample["/world/state"].header.frame_id == "world" and sample["/world/state"].env == "4"
    assert len(sample["/world/state"].robots) == 10
    assert sample["/robot_0/sensors"].header.frame_id == "robot_0/base_link" and len(sample["/robot_0/sensors"].ir) == 8
    # a bag of an older WorldState (a bare stamp, no header) decodes from the definition it stores
    import struct

    from mcap.writer import Writer

    old_def = ("builtin_interfaces/Time stamp\nuint32 step\n" + "=" * 80 +
               "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n")
    with open(tmp_path / "old.mcap", "wb") as f:
        w = Writer(f)
        w.start(profile="ros2")
        schema = w.register_schema(name="gacc_msgs/msg/WorldState", encoding="ros2msg", data=old_def.encode())
        channel = w.register_channel(topic="/world/state", message_encoding="cdr", schema_id=schema)
        w.add_message(channel, log_time=0, publish_time=0, data=b"\x00\x01\x00\x00" + struct.pack("<iII", 3, 5, 7))
        w.finish()
    ((_, _, _, msg),) = list(read_messages(tmp_path / "old.mcap"))
    assert (msg.stamp.sec, msg.stamp.nanosec, msg.step) == (3, 5, 7) and not hasattr(msg, "header")
