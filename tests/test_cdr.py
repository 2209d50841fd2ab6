"""The numpy CDR codec against rclpy's serializer, and the recorder's batch encoders
against the per-message builders they replace.

rclpy (Fast CDR) leaves alignment padding as it found the buffer, so bytes are compared where
CDR defines them (`Layout.defined`); the codec's own padding is zero, and rclpy reads the
codec's bytes back as the same message.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.generated_msgs import ROOT, command_msg, gm, sensors_msg  # noqa: F401

pytestmark = [pytest.mark.fast]

MSG_TYPES = sorted(p.stem for p in (ROOT / "msg_defs" / "gacc_msgs" / "msg").glob("*.msg"))
OTHER_TYPES = ["rosgraph_msgs/msg/Clock", "std_msgs/msg/String", "visualization_msgs/msg/MarkerArray"]
EDGE_FLOATS = [math.nan, math.inf, -math.inf, -0.0, 0.0, 5e-324, 1.7976931348623157e308]
LONG = 4096  # characters of the longest strings tried
# rosidl's primitive names (rclpy's introspection, independent of the codec's .msg reading)
ROSIDL = {"boolean": "u1", "octet": "u1", "char": "u1", "uint8": "u1", "int8": "i1", "uint16": "<u2", "int16": "<i2",
          "uint32": "<u4", "int32": "<i4", "uint64": "<u8", "int64": "<i8", "float": "<f4", "double": "<f8"}


def _class_of(namespaced):
    import importlib

    return getattr(importlib.import_module(".".join(namespaced.namespaces)), namespaced.name)


def _random_value(slot, rng, full: bool):
    """A random value for a field of rosidl type `slot`; full: long sequences and strings."""
    kind = type(slot).__name__
    if kind == "BasicType":
        dt = np.dtype(ROSIDL[slot.typename])
        if slot.typename == "boolean":
            return bool(rng.integers(2))
        if dt.kind == "f":
            if rng.random() < 0.5:
                return float(rng.choice(EDGE_FLOATS)) if dt.itemsize == 8 else float(rng.choice(EDGE_FLOATS[:5]))
            return float(np.float32(rng.normal() * 1e3)) if dt.itemsize == 4 else float(rng.normal() * 1e3)
        info = np.iinfo(dt)
        picks = [int(info.min), int(info.max), 0, int(rng.integers(max(int(info.min), -2**62), min(int(info.max), 2**62)))]
        return picks[int(rng.integers(len(picks)))]
    if kind in ("UnboundedString", "BoundedString"):
        piece = "".join(rng.choice(list("abc xyz_é✓"), 16))
        return piece * (LONG // 16) if full else piece[:int(rng.integers(0, 12))]
    if kind == "NamespacedType":
        return random_message(_class_of(slot), rng, full)
    primitive = type(slot.value_type).__name__ == "BasicType"
    count = slot.size if kind == "Array" else (int(rng.integers(100, 300)) if full and primitive
                                               else int(rng.integers(0, 4)))
    return [_random_value(slot.value_type, rng, full) for _ in range(count)]


def random_message(cls, rng, full: bool = False):
    msg = cls()
    for (name, _), slot in zip(cls.get_fields_and_field_types().items(), cls.SLOT_TYPES):
        setattr(msg, name, _random_value(slot, rng, full))
    return msg


def _check(msg):
    from rclpy.serialization import deserialize_message, serialize_message

    from gacc_ros.interface import cdr

    layout = cdr.Layout(type(msg), cdr.shape_of(msg))
    ours = layout.encode(cdr.values_of(msg), 1)[0]
    ref = np.frombuffer(serialize_message(msg), np.uint8)
    assert ref.size == layout.size
    assert np.array_equal(ours[layout.defined], ref[layout.defined])
    assert not ours[~layout.defined].any()  # padding: zeros
    back = deserialize_message(ours.tobytes(), type(msg))
    assert serialize_message(back)[:4] == ref[:4].tobytes()
    decoded = layout.decode(ours[None])
    record = cdr.Record(layout)  # the one-message-at-a-time codec of the same layout
    fields = record.unpack(serialize_message(msg))
    for path, values in cdr.values_of(msg).items():
        want = np.asarray(values, dtype=decoded[path].dtype)
        assert np.array_equal(decoded[path][0], want, equal_nan=True), path
        got = np.frombuffer(fields[path], np.uint8) if path in layout.strings else np.asarray(fields[path], want.dtype)
        assert np.array_equal(got.reshape(want.shape), want, equal_nan=True), path
    assert record.pack(fields) == ours.tobytes()
    read = cdr.Layout(type(msg), cdr.read_shape(type(msg), ref.tobytes()))  # the shape its bytes give
    assert np.array_equal(read.template, layout.template) and read.leaves.keys() == layout.leaves.keys()
    assert all(np.array_equal(read.leaves[p][0], offs) for p, (offs, _) in layout.leaves.items())


@pytest.mark.parametrize("type_name", [f"gacc_msgs/msg/{t}" for t in MSG_TYPES] + OTHER_TYPES)
def test_codec_matches_rclpy_on_random_messages(ros_workspace, type_name):
    from gacc_ros.interface import cdr

    cls = cdr.message_class(type_name)
    rng = np.random.default_rng(abs(hash(type_name)) % 2**32)
    _check(cls())  # defaults: empty sequences and strings
    for k in range(6):
        _check(random_message(cls, rng, full=k == 0))


def test_a_batch_is_encoded_at_once_and_decoded_back(ros_workspace):
    from rclpy.serialization import serialize_message

    from gacc_ros.interface import cdr

    rng = np.random.default_rng(3)
    msgs = [random_message(gm.RobotSensors, rng) for _ in range(40)]
    for i, m in enumerate(msgs):  # the header's frame_id is a string: one batch is one shape
        m.header.frame_id = f"robot_{i % 10}/base_link"
    layout = cdr.Layout(gm.RobotSensors, cdr.shape_of(msgs[0]))
    paths = cdr.values_of(msgs[0]).keys()
    values = {p: np.array([cdr.values_of(m)[p] for m in msgs]) for p in paths}
    buf = layout.encode(values, len(msgs))
    for m, row in zip(msgs, buf):
        assert np.array_equal(row[layout.defined], np.frombuffer(serialize_message(m), np.uint8)[layout.defined])
    decoded = layout.decode(cdr.split(buf))
    assert np.array_equal(decoded["ir"], values["ir"], equal_nan=True)
    with pytest.raises(ValueError, match="not of this shape"):
        cdr.Layout(gm.MotorCommand, {"outputs": 4}).decode(serialize_message(gm.MotorCommand(outputs=[1.0] * 3)))


def _synthetic_recording(rng, I=25, n=4, Q=9):
    """A Recording with blocks picked up, carried and placed at random: many message shapes."""
    from gacc_ros.core import layout as F
    from gacc_ros.world.batch import Recording

    rec = Recording.empty(1, I, n, Q, True)
    rec.pose[:] = rng.uniform(-1, 10, rec.pose.shape)
    rec.pose[0, 3, 1, 2] = math.nan
    rec.actions[:] = rng.integers(0, 4, rec.actions.shape)
    rec.outputs[:] = rng.random(rec.outputs.shape)
    rec.inputs[:] = rng.random(rec.inputs.shape)
    rec.setting[:] = rng.integers(0, 3, rec.setting.shape)
    rec.blocks[..., :2] = rng.uniform(0, 10, (1, I + 1, Q, 2))
    placed_from = rng.integers(1, 2 * I, Q)  # a block, once placed, stays placed
    state = np.where(np.arange(I + 1)[:, None] >= placed_from[None], F.PLACED,
                     rng.choice([F.FREE, F.CARRIED], (I + 1, Q)))
    rec.blocks[0, :, :, 2] = state
    rec.blocks[0, :, :, 3] = np.where(state == F.PLACED, placed_from % 2, -1)
    rec.carrying[:] = np.where(rng.random((1, I + 1, n)) < 0.5, rng.integers(0, Q, (1, I + 1, n)), -1)
    rec.placed[:] = np.cumsum(rng.integers(0, 2, (1, I + 1)), axis=1)
    return rec


def test_a_value_for_every_message_encodes_as_that_value_repeated(ros_workspace):
    """Layout.encode writes a leaf's one value for all messages into its template once: the
    bytes are those of the value given once per message, whatever the leaf's spacing."""
    from gacc_ros.interface import cdr

    rng = np.random.default_rng(5)
    msg = random_message(gm.RobotSensors, rng)
    layout = cdr.Layout(gm.RobotSensors, cdr.shape_of(msg))
    one = {p: np.asarray(v) for p, v in cdr.values_of(msg).items() if p in layout.leaves}
    n = 7
    each = {p: np.repeat(np.atleast_1d(v)[None], n, axis=0) for p, v in one.items()}
    want = layout.encode(each, n)
    assert np.array_equal(layout.encode(one, n), want)
    assert np.array_equal(layout.encode({p: v[:1] for p, v in each.items()}, n), want)  # (1, k): one for all
    ir = rng.uniform(size=(n, len(layout.leaves["ir"][0])))  # one leaf per message, the rest for all
    mixed = layout.encode({**one, "ir": ir}, n)
    assert np.array_equal(layout.decode(mixed)["ir"], ir)
    assert np.array_equal(mixed[:, layout.const_mask], want[:, layout.const_mask])


@pytest.mark.parametrize("offs", [[4], [4, 8], [8, 16, 24], [4, 8, 12, 20, 28, 36, 38, 40, 50], list(range(0, 90, 3)) + [100],
                                  [1, 5, 7, 20, 22, 24, 40, 45, 60]])
def test_a_leaf_is_put_where_its_offsets_say(offs):
    """cdr._put's strided runs, contiguous copy and gather each put value k of message m at
    offs[k] of row m, and nothing elsewhere."""
    from gacc_ros.interface import cdr

    rng = np.random.default_rng(len(offs))
    offs = np.array(offs, np.int64)
    values = rng.integers(0, 1 << 16, (5, len(offs))).astype("<u2")
    buf = np.zeros((5, 128), np.uint8)
    cdr._put(buf, offs, values)
    want = np.zeros((5, 128), np.uint8)
    want[:, (offs[:, None] + np.arange(2)).ravel()] = values.view(np.uint8)
    assert np.array_equal(buf, want)


def test_recorded_epoch_encoders_match_the_message_builders(ros_workspace):
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    from gacc_ros import params as P
    from gacc_ros.core import layout as F
    from gacc_ros.interface import cdr, messages
    from gacc_ros.io import markers
    from gacc_ros.recording import batch_encode

    rng = np.random.default_rng(11)
    rec = _synthetic_recording(rng, n=12)  # robot_9 and robot_10: two frame_id lengths
    I, n, Q = rec.actions.shape[1], rec.pose.shape[2], rec.blocks.shape[2]
    btype = rng.integers(0, 2, Q)
    cfg = F.make_cfg(P.defaults())
    dt = 0.1
    seconds = 12.3 + np.arange(I + 1) * dt
    env, seed, epoch = "4", 2**63 + 5, 3

    def same(data, msg):
        ref = np.frombuffer(serialize_message(msg), np.uint8)
        got = np.frombuffer(data, np.uint8)
        layout = cdr.Layout(type(msg), cdr.shape_of(msg))
        assert got.size == ref.size and np.array_equal(got[layout.defined], ref[layout.defined])

    states = batch_encode.world_states(rec, 0, btype, env, seed, epoch, dt, I, np.arange(I + 1) * dt)
    drawn = batch_encode.marker_arrays(rec, 0, btype, cfg, seconds)
    clocks = batch_encode.clock(seconds)
    step_s = np.arange(I + 1) * dt
    robots, sizes = batch_encode.robot_steps(rec, 0, btype, step_s)
    ends = np.cumsum(sizes)

    def robot_message(t, k):  # message k of step t's row: robot k // 2's sensors (k even) or command (k odd)
        return robots[t, ends[k] - sizes[k]:ends[k]].tobytes()
    shapes = set()
    for t in range(I + 1):
        now = float(seconds[t])
        same(clocks[t], Clock(clock=messages.time(now)))
        ws = messages.recorded_world_state(rec, 0, t, btype, env, seed, epoch, dt, I)
        same(states[t], ws)
        drawing = markers.build(markers.state_at(rec, 0, t, btype), 0, cfg, messages.time(now))
        same(drawn[t], drawing)
        shapes.add(str(cdr.shape_of(ws)) + str(cdr.shape_of(drawing)))
        if t < I:
            for i in range(n):
                k = int(rec.carrying[0, t, i])
                want = sensors_msg(t, i, rec.inputs[0, t, i], rec.setting[0, t, i], 0, k,
                                        messages.carried_type(k, btype), float(step_s[t]))
                same(robot_message(t, 2 * i), want)
                same(robot_message(t, 2 * i + 1), command_msg(t, i, rec.outputs[0, t, i], rec.actions[0, t, i], answers=want))
    assert len(shapes) > 5  # the groups by shape were exercised


def _write_epoch_per_message(bag, rec, e, seconds, btype, cfg, env, seed, dt, I, n) -> None:
    """The oracle of the batch recorder (record_lifetime's write_epoch): one rclpy message built
    by the builders and serialized per sample, in the recorder's order."""
    from rosgraph_msgs.msg import Clock

    from gacc_ros.interface import messages, tf, topics
    from gacc_ros.io import markers

    for t in range(I + 1):
        now = float(seconds[t])
        ns = int(round(now * 1e9))
        bag.write(topics.CLOCK, Clock(clock=messages.time(now)), ns)
        bag.write(topics.STATE, messages.recorded_world_state(rec, 0, t, btype, env, seed, e, dt, I, stamp=now), ns)
        bag.write(topics.MARKERS, markers.build(markers.state_at(rec, 0, t, btype), 0, cfg, messages.time(now)), ns)
        bag.write(tf.TF, tf.robots(messages.time(now), rec.pose[0, t]), ns)
        if t == I:
            break
        for i in range(n):
            k = int(rec.carrying[0, t, i])
            sensed = sensors_msg(t, i, rec.inputs[0, t, i], rec.setting[0, t, i], 0, k,
                                      messages.carried_type(k, btype), now)  # stamped as the step's /clock
            bag.write(topics.sensors_topic(i), sensed, ns)
            bag.write(topics.command_topic(i), command_msg(t, i, rec.outputs[0, t, i], rec.actions[0, t, i],
                                                                answers=sensed), ns)


def test_a_batch_recorded_lifetime_reads_back_like_the_per_message_one(tmp_path, ros_workspace):
    """Both readers (rosbags with the bag's own types, mcap's ROS 2 decoder) see the lifetime
    recorded from batches exactly as the one written a message at a time: topics, times,
    sequence numbers and every field. Small chunks: write_batch splits them."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    from gacc_ros import params as P
    from gacc_ros.io.bag_reader import read_messages
    from gacc_ros.io.bag_writer import BagWriter
    from gacc_ros.recording.recorder import record_lifetime
    from tests.test_bag import assert_same

    params = P.merge(P.defaults(), {"epochs": 2, "iterations": 12})
    team = np.random.default_rng(4).uniform(-1, 1, (3, 4, 24))
    with BagWriter(tmp_path / "old", chunk_size=8192) as bag:
        record_lifetime(bag, "1", team, 9, params, 0, 1.5, write_epoch=_write_epoch_per_message)
    with BagWriter(tmp_path / "new", chunk_size=8192) as bag:
        end = record_lifetime(bag, "1", team, 9, params, 0, 1.5)
    assert end == pytest.approx(1.5 + 2 * 13 * params["iteration_dt"])

    def rosbags(path):
        with AnyReader([path], default_typestore=get_typestore(Stores.EMPTY)) as reader:
            return [(c.topic, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()]

    def mcap(path):
        with open(path / f"{path.name}_0.mcap", "rb") as f:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            out = [(ch.topic, (m.log_time, m.sequence), d) for _, ch, m, d in reader.iter_decoded_messages()]
            return out, reader.get_summary().statistics

    written = list(read_messages(tmp_path / "old"))  # rclpy messages of the per-message path
    new = rosbags(tmp_path / "new")
    assert len(new) == len(written) == 2 * (13 * 4 + 12 * 6) + 1  # per step clock, state, markers, tf; sensors, commands
    for (topic, _, t, msg), (topic_b, t_b, b) in zip(written, new):
        assert (topic, t) == (topic_b, t_b)
        assert_same(msg, b, topic)
    (old, old_stats), (new, new_stats) = mcap(tmp_path / "old"), mcap(tmp_path / "new")
    assert new_stats.chunk_count > 3 and new_stats.message_count == old_stats.message_count
    assert new_stats.channel_message_counts == old_stats.channel_message_counts
    for (_, _, _, msg), (topic, key, _), (topic_b, key_b, b) in zip(written, old, new):
        assert (topic, key) == (topic_b, key_b)
        assert_same(msg, b, topic)


def test_world_state_puts_every_value_where_its_field_says(ros_workspace):
    """messages.world_state by hand: the values both WorldState builders read
    (messages.world_state_fields) land on their robots and blocks, optional fields too."""
    from gacc_ros.core import layout as F
    from gacc_ros.interface import messages

    pose = np.array([[1.0, 2.0, 0.5], [3.0, 4.0, -0.5], [5.0, 6.0, 3.0]])
    blocks = np.array([[7.0, 8.0, F.CARRIED, -1], [4.9, 5.1, F.PLACED, 2]])
    ws = messages.world_state(1.25, "9", 7, 2, 40, 1000, True, pose, [1, 2, 0], [0, -1, 0], blocks,
                              np.array([1, 0]), [messages.structure(2, [1], [1])], 3.0, actions=[3, 0, 1],
                              outputs=np.arange(12.0).reshape(3, 4) / 12, gripper=[1, 2, 0],
                              speeds=([0.1, 0.2, 0.3], [-1.0, 0.0, 1.0]), faults_now=[False, True, False],
                              counts={"robot_placed": [0, 1, 0], "behaviour": np.ones((3, 8), int)})
    assert (ws.header.stamp.sec, ws.header.stamp.nanosec, ws.env, ws.seed, ws.epoch) == (1, 250_000_000, "9", 7, 2)
    assert (ws.step, ws.iterations, ws.done, ws.fitness) == (40, 1000, True, 3.0)
    assert [r.robot_id for r in ws.robots] == [0, 1, 2]
    assert [(r.pose.x, r.pose.y, r.pose.theta) for r in ws.robots] == [tuple(p) for p in pose.tolist()]
    assert [(r.light_setting, r.carried_block, r.last_action, r.gripper_setting) for r in ws.robots] == [
        (1, 0, 3, 1), (2, -1, 0, 2), (0, 0, 1, 0)]
    assert list(ws.robots[1].outputs) == [4 / 12, 5 / 12, 6 / 12, 7 / 12]
    assert [(r.linear_speed, r.angular_speed, r.fault) for r in ws.robots] == [
        (0.1, -1.0, False), (0.2, 0.0, True), (0.3, 1.0, False)]
    assert [(b.block_id, b.type, b.pose.x, b.carried_by, b.placed, b.structure_id) for b in ws.blocks] == [
        (0, 2, 7.0, 2, False, -1), (1, 1, 4.9, -1, True, 2)]  # robots 0 and 2 claim block 0: the later wins
    assert list(ws.robot_placed) == [0, 1, 0] and list(ws.behaviour) == [1] * 24
    assert [s.structure_id for s in ws.structures] == [2]
    bare = messages.world_state(0.0, "1", 0, 0, 0, 10, False, np.zeros((2, 3)), [0, 0], [-1, -1], np.zeros((0, 4)),
                                np.zeros(0, int), [], 0.0)
    assert len(bare.robots) == 2 and len(bare.blocks) == 0 and bare.robots[0].last_action == 0
