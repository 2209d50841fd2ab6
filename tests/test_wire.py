"""The graph's per-step messages as bytes (interface/wire.py) against rclpy's own serializer of
messages whose fields are set by name (tests/generated_msgs.py): what world_node and
controller_node publish raw is what rclpy would publish, and what they take raw decodes to the
fields rclpy would give."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.generated_msgs import command_msg, gm, sensors_msg  # noqa: F401

pytestmark = [pytest.mark.fast]


def _same(data: bytes, msg) -> bool:
    """data equals rclpy's bytes of msg wherever CDR defines them (rclpy leaves padding as found)."""
    from rclpy.serialization import serialize_message

    from gacc_ros.interface import cdr

    ref = np.frombuffer(serialize_message(msg), np.uint8)
    got = np.frombuffer(data, np.uint8)
    layout = cdr.Layout(type(msg), cdr.shape_of(msg))
    return got.size == ref.size and np.array_equal(got[layout.defined], ref[layout.defined])


def test_sensors_of_a_step_are_rclpys_messages_of_those_values(ros_workspace):
    from gacc_ros.interface import messages, wire

    rng = np.random.default_rng(5)
    n = 12  # robot_9 and robot_10: two frame_id lengths
    inputs = rng.random((n, 16))
    inputs[3, 2], inputs[4, 9], inputs[5, 0] = math.nan, math.inf, -0.0
    light, grip = rng.integers(0, 3, n), rng.integers(0, 3, n)
    carried, btype = rng.integers(-1, 6, n), rng.integers(0, 2, 6)
    datas = wire.SensorsWire().encode(17, inputs, light, grip, carried, btype, 2**31 + 0.3)
    assert len(datas) == n
    for i, data in enumerate(datas):
        want = sensors_msg(17, i, inputs[i], light[i], grip[i], carried[i], messages.carried_type(carried[i], btype),
                                2**31 + 0.3)
        assert _same(data, want), i


def test_sensors_decode_to_rclpys_fields_from_any_sender(ros_workspace):
    from rclpy.serialization import serialize_message

    from gacc_ros.interface import wire

    codec = wire.SensorsWire()
    for frame in ("robot_3/base_link", "", "epuck1/base_link"):  # another sender's frame: another layout
        m = sensors_msg(4, 3, np.linspace(0, 1, 16), 2, 1, 7, 1, 0.5)
        m.header.frame_id = frame
        v = codec.decode(serialize_message(m))
        assert (v.step, v.robot_id, v.light_setting, v.gripper_setting, v.carried_type, v.carried_block) == (4, 3, 2, 1, 1, 7)
        assert v.ir == tuple(m.ir) and v.light == tuple(m.light)
        assert v.frame_id == frame and v.stamp == (0, 500_000_000)


def test_a_command_answers_the_sensors_it_decoded(ros_workspace):
    from rclpy.serialization import serialize_message

    from gacc_ros.interface import wire

    sensors = sensors_msg(9, 11, np.zeros(16), 1, 1, -1, 0, 12.25)
    answers = wire.SensorsWire().decode(serialize_message(sensors))
    outputs = [0.1, math.nan, 1.0, 5e-324]
    data = wire.CommandWire().encode(9, 11, outputs, 2, answers)
    assert _same(data, command_msg(9, 11, outputs, 2, answers=sensors))
    sensors.header.frame_id = ""  # a sender without frames: an empty string has no bytes to write
    unframed = wire.CommandWire().encode(9, 11, outputs, 2, wire.SensorsWire().decode(serialize_message(sensors)))
    assert _same(unframed, command_msg(9, 11, outputs, 2, answers=sensors))
    back = wire.CommandWire().decode(data)
    assert (back.step, back.robot_id, back.action) == (9, 11, 2)
    assert np.array_equal(back.outputs, outputs, equal_nan=True)


def test_a_command_of_another_layout_is_read_by_its_own_layout_and_refused(ros_workspace):
    """A wrong number of outputs is another CDR layout: it decodes by the layout its lengths give
    (each field as rclpy reads it), and the world's check refuses it with the reason."""
    from rclpy.serialization import deserialize_message, serialize_message

    from gacc_ros.interface import messages, wire

    for outputs, why in (([0.2, 0.3, 0.4], "outputs has 3 values"), ([0.1] * 5, "outputs has 5 values"),
                         ([0.5], "outputs has 1 values"), ([], "outputs has 0 values"),
                         ([0.1, 0.2, math.inf, 0.0], "NaN or infinity")):
        sent = command_msg(2, 0, outputs, 1)
        sent.header.frame_id = "epuck/base_link"
        for pad in (b"", b"\0" * 3):  # CDR's end padding
            v = wire.CommandWire().decode(serialize_message(sent) + pad)
            assert v.outputs == tuple(outputs) and why in messages.check_command(v, 0)
            back = deserialize_message(serialize_message(sent), type(sent))
            assert (v.step, v.robot_id, v.action, v.frame_id, v.stamp) == \
                (back.step, back.robot_id, back.action, back.header.frame_id, (0, 0))
        with pytest.raises(ValueError, match="4 bytes past the end"):
            wire.CommandWire().decode(serialize_message(sent) + bytes(4))
    good = wire.CommandWire().decode(serialize_message(command_msg(2, 0, [0.1, 0.2, 0.3, 0.4], 3)))
    assert messages.check_command(good, 0) is None
    assert "robot_id 0 on robot 1's topic" in messages.check_command(good, 1)


def test_clock_and_tf_are_the_builders_messages(ros_workspace):
    from rosgraph_msgs.msg import Clock

    from gacc_ros.interface import messages, tf, wire

    for seconds in (0.0, 0.1 * 7, 123456.789):
        assert _same(wire.ClockWire().encode(seconds), Clock(clock=messages.time(seconds)))
    pose = np.random.default_rng(2).uniform(-4, 4, (12, 3))
    pose[0, 2] = -0.0
    assert _same(wire.RobotsTFWire(12).encode(3.3, pose), tf.robots(messages.time(3.3), pose))
    assert _same(wire.RobotsTFWire(12, "teamA/", root=True).encode(3.3, pose),
                 tf.robots(messages.time(3.3), pose, "teamA/", root=True))


def test_tf_batch_is_the_one_message_encoding_per_step(ros_workspace):
    from gacc_ros.interface import cdr, wire

    poses = np.random.default_rng(3).uniform(-4, 4, (5, 11, 3))
    poses[2, 4, 2] = -0.0
    seconds = np.array([0.0, 0.1, 0.7, 99.95, 123456.789])
    for args in ((11,), (11, "teamA/", True)):
        w = wire.RobotsTFWire(*args)
        assert cdr.split(w.encode_batch(seconds, poses)) == [w.encode(s, p) for s, p in zip(seconds, poses)]


def test_a_record_refuses_bytes_of_another_layout(ros_workspace):
    from rclpy.serialization import serialize_message

    from gacc_ros.interface import cdr

    record = cdr.Record(cdr.Layout(gm.MotorCommand, {"header": {"frame_id": 17}, "outputs": 4}))
    ok = serialize_message(command_msg(1, 0, [0.1] * 4, 0))
    assert record.unpack(ok)["outputs"] == (0.1,) * 4
    with pytest.raises(ValueError, match="bytes, this layout has"):
        record.unpack(ok[:-8])
    # same size, other lengths: a frame_id 8 bytes longer and 1 output fewer
    other = command_msg(1, 0, [0.1] * 3, 0)
    other.header.frame_id = "robot_0/base_link_extra_"
    data = serialize_message(other)
    assert len(data) == record.size
    with pytest.raises(ValueError, match="not of this layout"):
        record.unpack(data)


def test_the_head_of_a_world_state_is_read_without_decoding_it(ros_workspace):
    from rclpy.serialization import serialize_message

    from tests.test_cdr import random_message

    rng = np.random.default_rng(8)
    from gacc_ros.interface import wire

    for k in range(8):
        m = random_message(gm.WorldState, rng, full=k == 0)
        m.env = ["4", "", "env10", "é✓" * k][k % 4]
        m.header.frame_id = "world"[: k % 6]
        assert wire.world_state_head(serialize_message(m)) == (m.step, m.env, m.seed, m.epoch)
    with pytest.raises(ValueError, match="12 bytes that are no WorldState"):
        wire.world_state_head(b"\x00\x01\x00\x00" + bytes(8))


def test_a_frame_length_the_message_cannot_hold_is_refused(ros_workspace):
    """A sender's declared frame_id length is read from its bytes: one larger than the message
    builds no layout, and the message is refused."""
    from rclpy.serialization import serialize_message

    from gacc_ros.interface import wire

    data = bytearray(serialize_message(sensors_msg(1, 0, np.zeros(16), 0, 0, -1, 0)))
    data[12:16] = (2**31).to_bytes(4, "little")
    codec = wire.SensorsWire()
    assert codec.values(bytes(data)) is None
    with pytest.raises(ValueError, match="bytes that are no RobotSensors"):
        codec.decode(bytes(data))
    assert not codec._unpackers  # no layout was built for it


def test_one_message_is_the_batch_of_steps_message(ros_workspace):
    """Each codec's one-message encoder (struct) writes its batch encoder's (numpy) bytes of
    that robot and step, frame prefixes and both frame_id lengths included."""
    from gacc_ros.interface import messages, wire
    from gacc_ros.recording.batch_encode import _per_robot_step

    rng = np.random.default_rng(11)
    I, n = 3, 12
    inputs, light, grip = rng.random((I, n, 16)), rng.integers(0, 3, (I, n)), rng.integers(0, 3, (I, n))
    carried, btype = rng.integers(-1, 6, (I, n)), rng.integers(0, 2, 6)
    outputs, actions = rng.random((I, n, 4)), rng.integers(0, 4, (I, n))
    seconds = np.array([0.0, 0.1, 2**31 + 0.3])
    steps, robots = np.arange(I)[:, None], np.arange(n)[None, :]

    def flat(fields: dict) -> dict:  # as the recorder flattens them: (I * n, k), step-major
        return _per_robot_step(fields, I, n)

    for prefix in ("", "teamA/"):
        sensors = wire.SensorsWire(prefix)
        batch = sensors.encode_steps(flat(messages.sensors_fields(steps, robots, inputs, light, grip, carried,
                                                                  messages.carried_types(carried, btype))),
                                     I, n, seconds)
        assert len(batch) == 2  # robot_9 and robot_10: two frame_id lengths
        for t in range(I):
            one = sensors.encode(t, inputs[t], light[t], grip[t], carried[t], btype, seconds[t])
            assert [row.tobytes() for group, data in batch for row in data[t]] == one
    commands = wire.CommandWire()
    batch = commands.encode_steps(flat(messages.command_fields(steps, robots, outputs, actions)), I, n, seconds)
    for t in range(I):
        answers = [wire.SensorsWire().decode(d) for d in wire.SensorsWire().encode(t, inputs[t], light[t], grip[t],
                                                                                   carried[t], btype, seconds[t])]
        one = [commands.encode(t, i, outputs[t, i], int(actions[t, i]), answers[i]) for i in range(n)]
        assert [row.tobytes() for group, data in batch for row in data[t]] == one
