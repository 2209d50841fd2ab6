"""The message codec is laid out from the .msg definitions (interface/codec.py): a field added
to a definition reaches the codec's encoder, the recorder's batch encoders and the graph's
per-step bytes with no other edit. The oracle is independent of the codec: rosbags' CDR
reader with types parsed from the edited definitions, against rclpy's decoding of the same
messages encoded before the edit."""

from __future__ import annotations

import os
import shutil

import numpy as np
import pytest

from tests.generated_msgs import ROOT, gm  # noqa: F401

pytestmark = [pytest.mark.fast]

SENSORS, COMMAND, STATE = (f"gacc_msgs/msg/{t}" for t in ("RobotSensors", "MotorCommand", "WorldState"))


@pytest.fixture
def definitions(tmp_path, monkeypatch, ros_workspace):
    """edit(type, after, line): msg_defs' gacc_msgs definitions, copied under a prefix searched
    first, with `line` added after the field line starting with `after`."""
    from gacc_ros.interface import cdr

    prefix = tmp_path / "prefix"
    shutil.copytree(ROOT / "msg_defs" / "gacc_msgs" / "msg", prefix / "share" / "gacc_msgs" / "msg")
    monkeypatch.setenv("AMENT_PREFIX_PATH", f"{prefix}{os.pathsep}{os.environ.get('AMENT_PREFIX_PATH', '')}")
    cdr.reload()

    def edit(name: str, after: str, line: str) -> None:
        path = prefix / "share" / "gacc_msgs" / "msg" / f"{name}.msg"
        lines = path.read_text().splitlines()
        at = next(k for k, text in enumerate(lines) if text.startswith(after + " "))
        path.write_text("\n".join(lines[:at + 1] + [line] + lines[at + 1:]) + "\n")
        cdr.reload()

    yield edit
    cdr.reload()  # the installed definitions again once the prefix is gone


def _typestore(*type_names):
    """rosbags' types parsed from the definitions the codec now reads (bag_writer's text)."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    from gacc_ros.io import msgdef

    store = get_typestore(Stores.EMPTY)
    for name in type_names:
        store.register(get_types_from_msg(msgdef.full_definition(name), name))
    return store


def _encoded() -> dict:
    """Bytes of each path: the graph's per-step sensors and command (wire), a recorded epoch's
    sensors, commands and world states (batch_encode); by type."""
    from gacc_ros.interface import wire
    from gacc_ros.recording import batch_encode
    from tests.test_cdr import _synthetic_recording

    rng = np.random.default_rng(21)
    n = 12
    inputs = rng.random((n, 16))
    light, grip, carried, btype = rng.integers(0, 3, n), rng.integers(0, 3, n), rng.integers(-1, 6, n), \
        rng.integers(0, 2, 9)
    sensed = wire.SensorsWire().encode(17, inputs, light, grip, carried, btype, 3.3)
    commanded = [wire.CommandWire().encode(17, i, rng.random(4), 2, wire.SensorsWire().decode(sensed[i]))
                 for i in range(n)]
    rec = _synthetic_recording(rng, I=6, n=n)
    I, dt = rec.actions.shape[1], 0.1
    step_s = np.arange(I + 1) * dt
    rows, sizes = batch_encode.robot_steps(rec, 0, btype, step_s)
    ends = np.cumsum(sizes)
    parts = [rows[t, end - size:end].tobytes() for t in range(I) for end, size in zip(ends, sizes)]
    states = batch_encode.world_states(rec, 0, btype, "env4", 2**63 + 5, 3, dt, I, step_s)
    return {SENSORS: sensed + parts[0::2], COMMAND: commanded + parts[1::2], STATE: states}


def test_a_field_added_to_a_definition_reaches_every_encoder(definitions):
    """A float64 in the middle of RobotSensors and WorldState (after a uint32 and a string:
    new padding), a uint32 sequence in MotorCommand and WorldState: every path writes the new
    layout, its old fields as before and the new ones zero or empty, and reads it back."""
    from rclpy.serialization import deserialize_message

    from gacc_ros.interface import cdr, wire
    from tests.test_bag import assert_same

    before = _encoded()
    views = {name: [codec().decode(d)._asdict() for d in before[name]]
             for name, codec in ((SENSORS, wire.SensorsWire), (COMMAND, wire.CommandWire))}
    definitions("RobotSensors", "uint32 robot_id", "float64 throwaway")
    definitions("MotorCommand", "uint32 robot_id", "uint32[] throwaway_seq")
    definitions("WorldState", "string env", "float64 throwaway")
    definitions("WorldState", "RobotState[] robots", "uint32[] throwaway_seq")
    after = _encoded()
    store = _typestore(SENSORS, COMMAND, STATE)
    for type_name, datas in after.items():
        assert len(datas) == len(before[type_name]) >= 7
        for old, new in zip(before[type_name], datas):
            assert len(new) > len(old)  # the field is there
            got = store.deserialize_cdr(new, type_name)
            assert_same(deserialize_message(old, cdr.message_class(type_name)), got, type_name)
            if type_name != COMMAND:
                assert got.throwaway == 0.0
            if type_name != SENSORS:
                assert len(got.throwaway_seq) == 0
    for name, codec, added in ((SENSORS, wire.SensorsWire, {"throwaway": 0.0}),
                               (COMMAND, wire.CommandWire, {"throwaway_seq": ()})):
        for old, new in zip(views[name], after[name]):  # the wire decoders' views gain the field
            assert codec().decode(new)._asdict() == {**old, **added}
    for t, new in enumerate(after[STATE]):  # the head's seed now sits behind the new float64
        assert wire.world_state_head(new) == (t, "env4", 2**63 + 5, 3)


def test_an_added_field_carries_values_through_the_codec(definitions):
    """The codec's encoder and its one-struct-call view write the new fields' values; rosbags
    reads them back."""
    from gacc_ros.interface import cdr

    definitions("WorldState", "string env", "float64 throwaway")
    definitions("WorldState", "RobotState[] robots", "uint32[] throwaway_seq")
    shape = {"header": {"frame_id": 5}, "env": 2, "robots": 2, "throwaway_seq": 3}
    values = {"header.frame_id": b"world", "env": b"e4", "seed": 2**64 - 1, "epoch": 7, "throwaway": -2.5,
              "robots.robot_id": [0, 1], "robots.pose.x": [0.5, -1.0], "throwaway_seq": [1, 2, 2**32 - 1],
              "stats": np.arange(15.0)}
    layout = cdr.Layout(STATE, shape)
    data = layout.encode(values, 1)[0].tobytes()
    assert cdr.Record(layout).pack(values) == data
    got = _typestore(STATE).deserialize_cdr(data, STATE)
    assert (got.header.frame_id, got.env, got.seed, got.epoch, got.throwaway) == ("world", "e4", 2**64 - 1, 7, -2.5)
    assert [r.pose.x for r in got.robots] == [0.5, -1.0] and list(got.throwaway_seq) == [1, 2, 2**32 - 1]
    assert list(got.stats) == list(range(15))
    decoded = layout.decode(data)
    assert decoded["throwaway"][0, 0] == -2.5 and decoded["throwaway_seq"][0].tolist() == [1, 2, 2**32 - 1]


def test_a_field_without_a_layout_is_refused(definitions):
    from gacc_ros.interface import cdr

    definitions("Pose2D", "float64 y", "wstring label")
    with pytest.raises(TypeError, match="label of type wstring has no CDR layout here"):
        cdr.Layout("gacc_msgs/msg/Pose2D")


def test_definitions_are_parsed_as_ros_2_writes_them():
    from gacc_ros.io.msgdef import Field, dependencies, parse

    text = """# a comment
uint8 KIND_A=1          # a constant
int32 KIND_B = -2
float64 x 0.5           # a default value
string<=5 name
Point[<=3] nearest
float64[4] quad
uint8[] data # bytes
std_msgs/Header header
"""
    assert parse(text, "geometry_msgs") == [
        Field("x", "float64"), Field("name", "string"), Field("nearest", "geometry_msgs/Point", 3, True),
        Field("quad", "float64", 4), Field("data", "uint8", None, True), Field("header", "std_msgs/Header")]
    assert dependencies(text, "geometry_msgs") == ["geometry_msgs/Point", "std_msgs/Header"]


def test_a_value_for_an_added_field_is_one_edit(definitions, monkeypatch):
    """A RobotSensors field's value is stated once, in messages.sensors_fields (the edit is
    simulated here: half the robot index): the graph's per-step bytes and the batch recorder
    carry it (rclpy's builder would too once `make setup` rebuilt gacc_msgs)."""
    from gacc_ros.interface import messages

    definitions("RobotSensors", "uint32 robot_id", "float64 throwaway")
    sensors_fields = messages.sensors_fields
    monkeypatch.setattr(messages, "sensors_fields", lambda step, robot, *rest: {
        **sensors_fields(step, robot, *rest), "throwaway": np.asarray(robot) * 0.5})
    store = _typestore(SENSORS)
    encoded = _encoded()
    for data in encoded[SENSORS]:
        got = store.deserialize_cdr(data, SENSORS)
        assert got.throwaway == got.robot_id * 0.5
    assert len({store.deserialize_cdr(d, SENSORS).throwaway for d in encoded[SENSORS]}) > 5


def _msg_defs_fields(type_name: str) -> list[str]:
    """The fields of a gacc_msgs type in msg_defs/ (the source the package is built from), but its header."""
    from gacc_ros.io import msgdef

    pkg, _, name = type_name.split("/")
    text = (ROOT / "msg_defs" / pkg / "msg" / f"{name}.msg").read_text()
    return [f.name for f in msgdef.parse(text, pkg) if f.name != "header"]


def test_the_command_arguments_name_every_field_of_the_definition():
    """messages.COMMAND_ARGUMENTS, the data the per-step command packer is laid out from: one
    argument of command_fields per field, each field of msg_defs' MotorCommand once."""
    import inspect

    from gacc_ros.interface import messages

    stated = messages.COMMAND_ARGUMENTS
    assert sorted(stated) == sorted(_msg_defs_fields(COMMAND)) and len(set(stated)) == len(stated)
    assert len(inspect.signature(messages.command_fields).parameters) == len(stated)
    assert list(messages.command_fields(1, 2, 3, 4).items()) == list(zip(stated, (1, 2, 3, 4)))


def test_the_sensors_fields_name_every_field_of_the_definition():
    from gacc_ros.interface import messages

    stated = messages.sensors_fields(0, 0, np.zeros(16), 0, 0, -1, 0)
    assert sorted(stated) == sorted(_msg_defs_fields(SENSORS))
