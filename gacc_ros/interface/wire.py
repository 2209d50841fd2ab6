"""The graph's per-step messages as CDR bytes (issue 17): what world_node, controller_node and
the graph evaluator publish and take with rclpy's raw publish/subscribe, so that no Python
message is built or converted per robot and step.

Each codec gives exactly the bytes `rclpy.serialization.serialize_message` gives for the message
`gacc_ros.interface.messages` builds from the same values (tests/test_wire.py), and decodes to
a view with the message's field names (`msg.step`, `msg.ir`, ...), so the validators
(`messages.check_command`, `validation.sensors`) read either. A message of another layout (a
MotorCommand with a wrong number of outputs, say) falls back to rclpy's deserializer.

Every message here starts with a std_msgs/Header: its frame_id's length sits at bytes 12..15
(after the CDR header and the stamp), and it is the only string, so one Record per frame_id
length covers every sender.
"""

from __future__ import annotations

import functools
import struct
from types import SimpleNamespace

import numpy as np

from gacc_ros.interface import cdr, messages, tf

_FRAME_LEN = slice(12, 16)  # CDR header (4), stamp (8), then frame_id's length (NUL included)


_LAYOUTS: dict[tuple, cdr.Layout] = {}


def layout(cls, shape: dict) -> cdr.Layout:
    """The Layout of a message class at a shape, built once per process."""
    key = (cls, repr(shape))
    if key not in _LAYOUTS:
        _LAYOUTS[key] = cdr.Layout(cls, shape)
    return _LAYOUTS[key]


def per_robot(msg_type, shape: dict, vals: dict, I: int, n: int, seconds: np.ndarray) -> np.ndarray:
    """(I, n) -> bytes of a per-robot message (RobotSensors, MotorCommand) stamped seconds[t]
    in robot i's frame. vals: path -> (I * n, k) values, step-major. Robots are encoded in groups
    of equal frame_id length (robot_9 and robot_10 differ in shape)."""
    cls = cdr.message_class(msg_type) if isinstance(msg_type, str) else msg_type
    ns = np.round(np.asarray(seconds)[:I] * 1e9).astype(np.int64)  # as messages.stamp
    sec, nsec = ns // 1_000_000_000, ns % 1_000_000_000
    out = np.empty((I, n), dtype=object)
    for size, robots, frames in _frame_groups(n):
        lay = layout(cls, {**shape, "header": {"frame_id": size}})
        values = {k: np.asarray(v).reshape(I, n, -1)[:, robots].reshape(I * len(robots), -1) for k, v in vals.items()}
        values["header.stamp.sec"] = np.repeat(sec, len(robots))[:, None]
        values["header.stamp.nanosec"] = np.repeat(nsec, len(robots))[:, None]
        values["header.frame_id"] = np.tile(frames, (I, 1))
        out[:, robots] = np.array(cdr.split(lay.encode(values, I * len(robots))), dtype=object).reshape(I, len(robots))
    return out


@functools.lru_cache(maxsize=16)
def _frame_groups(n: int) -> list:
    """(frame_id length, its robots, their frame_ids (k, length) uint8) per length, n robots."""
    frames = [tf.robot_frame(i).encode() for i in range(n)]
    out = []
    for size in sorted({len(f) for f in frames}):
        robots = [i for i in range(n) if len(frames[i]) == size]
        out.append((size, robots, np.frombuffer(b"".join(frames[i] for i in robots), np.uint8).reshape(len(robots), size)))
    return out


class _Codec:
    """Records of one message type, one per frame_id length (and fixed sequence lengths)."""

    def __init__(self, type_name: str, sequences: dict | None = None):
        self.cls = cdr.message_class(type_name)
        self.sequences = dict(sequences or {})
        self._records: dict[int, cdr.Record] = {}

    def record(self, frame_len: int) -> cdr.Record:
        rec = self._records.get(frame_len)
        if rec is None:
            rec = cdr.Record(layout(self.cls, {"header": {"frame_id": frame_len}, **self.sequences}))
            self._records[frame_len] = rec
        return rec

    def fields(self, data: bytes) -> dict | None:
        """path -> value of a message of this codec's layout, or None (another layout)."""
        frame_len = int.from_bytes(data[_FRAME_LEN], "little") - 1
        try:
            return self.record(frame_len).unpack(data)
        except ValueError:
            return None

    def rclpy_message(self, data: bytes):
        from rclpy.serialization import deserialize_message

        return deserialize_message(bytes(data), self.cls)


class SensorsWire(_Codec):
    """gacc_msgs/RobotSensors."""

    def __init__(self):
        super().__init__("gacc_msgs/msg/RobotSensors")

    def encode(self, step: int, inputs, light_setting, gripper_setting, carried_block, btype,
               seconds: float) -> list[bytes]:
        """Every robot's message of one step, robot i's as messages.sensors(step, i, inputs[i],
        light_setting[i], ...) gives it: inputs (n, 16), the settings and carried blocks (n,),
        btype (Q,) the block types."""
        n = len(inputs)
        vals = {"step": np.full((n, 1), step), "robot_id": np.arange(n)[:, None], "ir": inputs[:, :8],
                "light": inputs[:, 8:16], "light_setting": light_setting[:, None],
                "gripper_setting": gripper_setting[:, None], "carried_block": carried_block[:, None],
                "carried_type": messages.carried_types(carried_block, btype)[:, None]}
        return list(per_robot(self.cls, {}, vals, 1, n, np.array([seconds]))[0])

    def decode(self, data: bytes):
        """A view with RobotSensors' fields (header as stamp (sec, nanosec) and frame_id)."""
        f = self.fields(data)
        if f is None:
            m = self.rclpy_message(data)
            return SimpleNamespace(stamp=(m.header.stamp.sec, m.header.stamp.nanosec), frame_id=m.header.frame_id,
                                   step=m.step, robot_id=m.robot_id, ir=tuple(m.ir), light=tuple(m.light),
                                   light_setting=m.light_setting, gripper_setting=m.gripper_setting,
                                   carried_type=m.carried_type, carried_block=m.carried_block)
        return SimpleNamespace(stamp=(f["header.stamp.sec"][0], f["header.stamp.nanosec"][0]),
                               frame_id=f["header.frame_id"].decode(), step=f["step"][0], robot_id=f["robot_id"][0],
                               ir=f["ir"], light=f["light"], light_setting=f["light_setting"][0],
                               gripper_setting=f["gripper_setting"][0], carried_type=f["carried_type"][0],
                               carried_block=f["carried_block"][0])


class CommandWire(_Codec):
    """gacc_msgs/MotorCommand with its 4 outputs (other lengths decode through rclpy)."""

    def __init__(self):
        super().__init__("gacc_msgs/msg/MotorCommand", {"outputs": 4})

    def encode(self, step: int, robot: int, outputs_row, action: int, answers) -> bytes:
        """The bytes of messages.command(...) answering the decoded sensors `answers`."""
        frame = answers.frame_id.encode()
        return self.record(len(frame)).pack({
            "header.stamp.sec": answers.stamp[0], "header.stamp.nanosec": answers.stamp[1], "header.frame_id": frame,
            "step": int(step), "robot_id": int(robot), "action": int(action),
            "outputs": [float(v) for v in outputs_row]})

    def decode(self, data: bytes):
        """A view with MotorCommand's step, robot_id, action and outputs."""
        f = self.fields(data)
        if f is None:
            m = self.rclpy_message(data)
            return SimpleNamespace(step=m.step, robot_id=m.robot_id, action=m.action, outputs=tuple(m.outputs))
        return SimpleNamespace(step=f["step"][0], robot_id=f["robot_id"][0], action=f["action"][0],
                               outputs=f["outputs"])


class ClockWire:
    """rosgraph_msgs/Clock."""

    def __init__(self):
        self._record = cdr.Record(cdr.Layout("rosgraph_msgs/msg/Clock"))

    def encode(self, seconds: float) -> bytes:
        sec, nanosec = messages.stamp(seconds)
        return self._record.pack({"clock.sec": sec, "clock.nanosec": nanosec})


class RobotsTFWire:
    """tf2_msgs/TFMessage world -> robot_<i>/base_link of n robots (`tf.robots`)."""

    def __init__(self, n: int):
        frames = [{"header": {"frame_id": len(tf.WORLD)}, "child_frame_id": len(tf.robot_frame(i))} for i in range(n)]
        self._record = cdr.Record(cdr.Layout(tf.TYPE, {"transforms": frames}))
        self._frames = {"transforms.header.frame_id": tf.WORLD.encode() * n,
                        "transforms.child_frame_id": "".join(tf.robot_frame(i) for i in range(n)).encode()}
        self.n = n

    def encode(self, seconds: float, pose) -> bytes:
        """pose (n, 3) x, y, heading; the bytes of tf.robots(messages.time(seconds), pose)."""
        sec, nanosec = messages.stamp(seconds)
        z, w = tf.quaternions(pose[:, 2])
        return self._record.pack({**self._frames, "transforms.header.stamp.sec": [sec] * self.n,
                                  "transforms.header.stamp.nanosec": [nanosec] * self.n,
                                  "transforms.transform.translation.x": [float(v) for v in pose[:, 0]],
                                  "transforms.transform.translation.y": [float(v) for v in pose[:, 1]],
                                  "transforms.transform.rotation.z": z, "transforms.transform.rotation.w": w})


def _aligned(pos: int, size: int) -> int:
    """pos (from the message's first byte) moved up to CDR's alignment of size (counted after the 4-byte header)."""
    return pos + (-(pos - 4)) % size


def world_state_head(data: bytes) -> tuple[int, str, int, int]:
    """(step, env, seed, epoch) of gacc_msgs/WorldState bytes: the fields before its first
    sequence, read without decoding the robots and blocks (a recorder that waits for the final
    state of an epoch reads only these of every other one)."""
    pos = 16 + int.from_bytes(data[_FRAME_LEN], "little")  # after the header's frame_id
    pos = _aligned(pos, 4)
    (step, env_len), pos = struct.unpack_from("<II", data, pos), pos + 8
    env = bytes(data[pos:pos + env_len - 1]).decode()
    pos = _aligned(pos + env_len, 8)
    seed, epoch = struct.unpack_from("<QI", data, pos)
    return step, env, seed, epoch
