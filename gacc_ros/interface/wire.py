"""The graph's per-step messages as CDR bytes: what world_node, controller_node and
the graph evaluator publish and take with rclpy's raw publish/subscribe, so that no Python
message is built or converted per robot and step.

Each codec gives the bytes `rclpy.serialization.serialize_message` gives for the message
`gacc_ros.interface.messages` builds from the same values, on every byte CDR defines (padding is
zero; tests/test_wire.py), and decodes to
a view with the message's field names (`msg.step`, `msg.ir`, ...), so the validators
(`messages.check_command`, `validation.sensors`) read either. A message of another layout (a
MotorCommand with a wrong number of outputs, say) falls back to rclpy's deserializer.

Every message here starts with a std_msgs/Header: its frame_id's length sits at bytes 12..15
(after the CDR header and the stamp), and it is the only string, so one Record per frame_id
length covers every sender.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

from gacc_ros.interface import cdr, codec, messages, tf

_FRAME_LEN = slice(12, 16)  # CDR header (4), stamp (8), then frame_id's length (NUL included)


layout = cdr.layout  # recording/batch_encode.py takes its layouts from here too


def per_robot_groups(msg_type, shape: dict, vals: dict, I: int, n: int, seconds: np.ndarray) -> list:
    """A per-robot message (RobotSensors, MotorCommand) of every (step, robot), stamped seconds[t]
    in robot i's frame, as (robots, (I, k, size) uint8) per group of robots whose frame_ids
    have one length (robot_9 and robot_10 differ in shape), robots a slice of 0..n-1.
    vals: path -> (I * n, k) values, step-major."""
    sec, nsec = messages.stamps(np.asarray(seconds)[:I])
    out = []
    for size, robots, frames in _frame_groups(n):
        lay = layout(msg_type, {**shape, "header": {"frame_id": size}})
        k = len(frames)
        values = {path: np.asarray(v).reshape(I, n, -1)[:, robots].reshape(I * k, -1) for path, v in vals.items()}
        values["header.stamp.sec"] = np.repeat(sec, k)[:, None]
        values["header.stamp.nanosec"] = np.repeat(nsec, k)[:, None]
        values["header.frame_id"] = np.tile(frames, (I, 1))
        out.append((robots, lay.encode(values, I * k).reshape(I, k, -1)))
    return out


@functools.lru_cache(maxsize=16)
def _robot_frames(n: int, prefix: str = "") -> list[bytes]:
    return [(prefix + tf.robot_frame(i)).encode() for i in range(n)]


@functools.lru_cache(maxsize=16)
def _frame_groups(n: int) -> list:
    """(frame_id length, its robots, their frame_ids (k, length) uint8) per length, n robots."""
    frames = _robot_frames(n)
    out = []
    for size in sorted({len(f) for f in frames}):
        ids = [i for i in range(n) if len(frames[i]) == size]
        robots = slice(ids[0], ids[-1] + 1)  # frame names grow with the index: a range of robots
        assert ids == list(range(n))[robots]
        out.append((size, robots, np.frombuffer(b"".join(frames[i] for i in ids), np.uint8).reshape(len(ids), size)))
    return out


class _Codec:
    """One message type's per-step codec: a packer and an unpacker of the fields it carries per
    frame_id length (and fixed sequence lengths), built on first use."""

    FIELDS: tuple[str, ...] = ()  # the leaves encode and decode carry, in their order

    def __init__(self, type_name: str, sequences: dict | None = None):
        self.type_name = type_name
        self.cls = cdr.message_class(type_name)  # rclpy's, for messages of other layouts
        self.sequences = dict(sequences or {})
        self._codecs: dict[int, tuple] = {}

    def codec(self, frame_len: int) -> tuple:
        """(pack, unpack) of FIELDS for a frame_id of frame_len bytes."""
        pair = self._codecs.get(frame_len)
        if pair is None:
            rec = cdr.Record(layout(self.type_name, {"header": {"frame_id": frame_len}, **self.sequences}))
            pair = self._codecs[frame_len] = (rec.packer(*self.FIELDS), rec.unpacker(*self.FIELDS))
        return pair

    def values(self, data: bytes) -> tuple | None:
        """FIELDS of a message of this codec's layout, or None (another layout: use rclpy)."""
        frame_len = int.from_bytes(data[_FRAME_LEN], "little") - 1
        if not 0 <= frame_len <= len(data) - 16:  # a length the data cannot hold: not ours to build a layout for
            return None
        try:
            return self.codec(frame_len)[1](data)
        except ValueError:
            return None

    def rclpy_values(self, data: bytes) -> tuple:
        """FIELDS of rclpy's decoding of data (`rclpy_message`), as `values` gives them."""
        msg, out = self.rclpy_message(data), []
        for path in self.FIELDS:
            value = functools.reduce(getattr, path.split("."), msg)
            out.append(value.encode() if isinstance(value, str) else value if isinstance(value, (int, float))
                       else tuple(value))
        return tuple(out)

    def rclpy_message(self, data: bytes):
        """rclpy's decoding of data; ValueError for bytes that are no such message. rclpy's
        deserializer stops where the message ends, so bytes past that are refused here: a
        message re-encodes to its own length, plus at most CDR's 3 zero bytes of end padding."""
        from rclpy.serialization import deserialize_message, serialize_message

        try:
            msg = deserialize_message(bytes(data), self.cls)
            size = len(serialize_message(msg))
        except Exception as exc:  # noqa: BLE001 - rclpy raises its own error types
            raise ValueError(f"{len(data)} bytes that are no {self.cls.__name__} ({exc})") from None
        extra = bytes(data[size:])
        if len(extra) > 3 or extra.strip(b"\0"):
            raise ValueError(f"{len(data)} bytes that are no {self.cls.__name__} ({len(extra)} bytes past its end)")
        return msg


class SensorsView(NamedTuple):
    """A decoded RobotSensors (a tuple: built in one call per robot and step)."""

    sec: int
    nanosec: int
    frame: bytes
    step: int
    robot_id: int
    ir: tuple
    light: tuple
    light_setting: int
    gripper_setting: int
    carried_type: int
    carried_block: int

    @property
    def stamp(self) -> tuple[int, int]:
        return self.sec, self.nanosec

    @property
    def frame_id(self) -> str:
        return self.frame.decode()


class CommandView(NamedTuple):
    """A decoded MotorCommand: the fields the world reads."""

    step: int
    robot_id: int
    action: int
    outputs: tuple


class SensorsWire(_Codec):
    """gacc_msgs/RobotSensors."""

    FIELDS = ("header.stamp.sec", "header.stamp.nanosec", "header.frame_id", "step", "robot_id", "ir", "light",
              "light_setting", "gripper_setting", "carried_type", "carried_block")

    def __init__(self, frame_prefix: str = ""):
        super().__init__("gacc_msgs/msg/RobotSensors")
        self.frame_prefix = frame_prefix  # before each robot's frame (a namespaced world's, tf.py)

    def encode(self, step: int, inputs, light_setting, gripper_setting, carried_block, btype,
               seconds: float) -> list[bytes]:
        """Every robot's message of one step, robot i's as messages.sensors(step, i, inputs[i],
        light_setting[i], ...) gives it: inputs (n, 16), the settings and carried blocks (n,),
        btype (Q,) the block types. One struct call per robot (for one step that beats numpy's
        per-call overhead)."""
        sec, nanosec = _stamp(seconds)
        rows = zip(_robot_frames(len(inputs), self.frame_prefix), inputs[:, :8].tolist(), inputs[:, 8:16].tolist(),
                   np.asarray(light_setting).tolist(), np.asarray(gripper_setting).tolist(),
                   messages.carried_types(carried_block, btype).tolist(), np.asarray(carried_block).tolist())
        step = int(step)
        return [self.codec(len(frame))[0](sec, nanosec, frame, step, i, ir, light, setting, grip, ctype, block)
                for i, (frame, ir, light, setting, grip, ctype, block) in enumerate(rows)]

    def decode(self, data: bytes) -> "SensorsView":
        """A view with RobotSensors' fields (the header as stamp (sec, nanosec) and frame_id)."""
        v = self.values(data)
        return SensorsView._make(self.rclpy_values(data) if v is None else v)


class CommandWire(_Codec):
    """gacc_msgs/MotorCommand with its 4 outputs (other lengths decode through rclpy)."""

    FIELDS = ("header.stamp.sec", "header.stamp.nanosec", "header.frame_id", "step", "robot_id", "action", "outputs")

    def __init__(self):
        super().__init__("gacc_msgs/msg/MotorCommand", {"outputs": 4})

    def encode(self, step: int, robot: int, outputs_row, action: int, answers) -> bytes:
        """The bytes of messages.command(...) answering the decoded sensors `answers`."""
        frame = answers.frame
        return self.codec(len(frame))[0](answers.sec, answers.nanosec, frame, int(step), int(robot), int(action),
                                         outputs_row.tolist() if isinstance(outputs_row, np.ndarray)
                                         else [float(v) for v in outputs_row])

    def decode(self, data: bytes) -> "CommandView":
        """A view with MotorCommand's step, robot_id, action and outputs."""
        v = self.values(data)
        return CommandView._make((self.rclpy_values(data) if v is None else v)[3:])


class ClockWire:
    """rosgraph_msgs/Clock."""

    def __init__(self):
        self._record = cdr.Record(cdr.Layout("rosgraph_msgs/msg/Clock"))

    def encode(self, seconds: float) -> bytes:
        sec, nanosec = _stamp(seconds)
        return self._record.pack({"clock.sec": sec, "clock.nanosec": nanosec})


class RobotsTFWire:
    """tf2_msgs/TFMessage world -> robot_<i>/base_link of n robots (`tf.robots`), every frame
    after frame_prefix (a namespaced world's, tf.py)."""

    def __init__(self, n: int, frame_prefix: str = ""):
        world, robots = frame_prefix + tf.WORLD, [frame_prefix + tf.robot_frame(i) for i in range(n)]
        frames = [{"header": {"frame_id": len(world)}, "child_frame_id": len(r)} for r in robots]
        self._record = cdr.Record(cdr.Layout(tf.TYPE, {"transforms": frames}))
        self._frames = {"transforms.header.frame_id": world.encode() * n,
                        "transforms.child_frame_id": "".join(robots).encode()}
        self.n = n

    def encode(self, seconds: float, pose) -> bytes:
        """pose (n, 3) x, y, heading; the bytes of tf.robots(messages.time(seconds), pose)."""
        sec, nanosec = _stamp(seconds)
        z, w = tf.quaternions(pose[:, 2])
        return self._record.pack({**self._frames, "transforms.header.stamp.sec": [sec] * self.n,
                                  "transforms.header.stamp.nanosec": [nanosec] * self.n,
                                  "transforms.transform.translation.x": [float(v) for v in pose[:, 0]],
                                  "transforms.transform.translation.y": [float(v) for v in pose[:, 1]],
                                  "transforms.transform.rotation.z": z, "transforms.transform.rotation.w": w})


def _stamp(seconds: float) -> tuple[int, int]:
    """messages.stamp with sec as the int32 CDR writes: rclpy wraps a sec past 2**31 (68 years
    of simulated time), struct would refuse it."""
    sec, nanosec = messages.stamp(seconds)
    return (sec + 2**31) % 2**32 - 2**31, nanosec


def world_state_head(data: bytes) -> tuple[int, str, int, int]:
    """(step, env, seed, epoch) of gacc_msgs/WorldState bytes: the fields before its first
    sequence, read without decoding the robots and blocks (a recorder that waits for the final
    state of an epoch reads only these of every other one). ValueError: bytes too short or
    not UTF-8 where env is."""
    step, env, seed, epoch = codec.head("gacc_msgs/msg/WorldState", data, "step", "env", "seed", "epoch")
    try:
        return step, env.decode(), seed, epoch
    except UnicodeDecodeError as exc:
        raise ValueError(f"{len(data)} bytes that are no WorldState ({exc})") from None
