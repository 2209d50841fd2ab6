"""The per-robot and per-step messages as CDR bytes: what world_node, controller_node and
the graph evaluator publish and take with rclpy's raw publish/subscribe, so that no Python
message is built or converted per robot and step, and what the recorder writes of a recorded
epoch's sensors and commands. RobotSensors and MotorCommand have one codec each
(`SensorsWire`, `CommandWire`): a batch of steps and one message, from the same layouts.

Each codec gives the bytes `rclpy.serialization.serialize_message` gives for a message of the
same values, on every byte CDR defines (padding is zero; tests/test_wire.py), and decodes to
a view with the message's field names (`msg.step`, `msg.ir`, ...), so the validators
(`messages.check_command`, `validation.sensors`) read either. A message of another layout (a
MotorCommand with a wrong number of outputs, say) is read by the layout its own lengths give.

Every message here starts with a std_msgs/Header: its frame_id's length sits at bytes 12..15
(after the CDR header and the stamp), and it is the only string, so one Record per frame_id
length covers every sender.
"""

from __future__ import annotations

import collections
import functools

import numpy as np

from gacc_ros.interface import cdr, codec, messages, tf

_FRAME_LEN = slice(12, 16)  # CDR header (4), stamp (8), then frame_id's length (NUL included)


layout = cdr.layout  # recording/batch_encode.py takes its layouts from here too


@functools.lru_cache(maxsize=16)
def _robot_ids(n: int) -> list[int]:
    return list(range(n))


@functools.lru_cache(maxsize=16)
def _robot_frames(n: int, prefix: str = "") -> list[bytes]:
    return [(prefix + tf.robot_frame(i)).encode() for i in range(n)]


@functools.lru_cache(maxsize=16)
def _frame_groups(n: int, prefix: str = "") -> list:
    """(frame_id length, its robots, their frame_ids (k, length) uint8) per length, n robots."""
    frames = _robot_frames(n, prefix)
    out = []
    for size in sorted({len(f) for f in frames}):
        ids = [i for i in range(n) if len(frames[i]) == size]
        robots = slice(ids[0], ids[-1] + 1)  # frame names grow with the index: a range of robots
        assert ids == list(range(n))[robots]
        out.append((size, robots, np.frombuffer(b"".join(frames[i] for i in ids), np.uint8).reshape(len(ids), size)))
    return out


class _Packers(dict):
    """frame_id length -> `cdr.Record.packer` of the header and these leaves, built on first use."""

    def __init__(self, codec: "_Codec", paths: tuple):
        super().__init__()
        self.codec, self.paths = codec, ("header.stamp.sec", "header.stamp.nanosec", "header.frame_id", *paths)

    def __missing__(self, frame_len: int):
        pack = self[frame_len] = self.codec.record(frame_len).packer(*self.paths)
        return pack


class _Codec:
    """One per-robot message type's codec, laid out from its definition (interface/codec.py)
    once per frame_id length (and fixed sequence lengths): the robots' messages of many steps
    at once with numpy (`encode_steps`, `cdr.Layout`: the recorder), and one message with one
    struct call (`cdr.Record` of the same layout: the graph's per-step packers and the
    unpacker of every leaf into a view), byte for byte the batch's message. Built on first use."""

    frame_prefix = ""  # before each robot's frame (a namespaced world's, tf.py)

    def __init__(self, type_name: str, view_base: type, sequences: dict | None = None):
        self.type_name = type_name
        self.sequences = dict(sequences or {})
        self.FIELDS = tuple(self._layout(0).leaves)  # every leaf, in message order
        self.View = _view(view_base, self.FIELDS)
        self._unpackers: dict[int, object] = {}
        self._packers: dict[tuple, _Packers] = {}

    def _layout(self, frame_len: int) -> cdr.Layout:
        return layout(self.type_name, {"header": {"frame_id": frame_len}, **self.sequences})

    def record(self, frame_len: int) -> cdr.Record:
        return cdr.Record(self._layout(frame_len))

    def encode_steps(self, vals: dict, I: int, n: int, seconds: np.ndarray) -> list:
        """Every robot's message of I steps, step t stamped seconds[t] in robot i's frame, as
        (robots, (I, k, size) uint8) per group of robots whose frame_ids have one length
        (robot_9 and robot_10 differ in shape), robots a slice of 0..n-1. vals: path -> (I * n,
        k) values, step-major (messages.<type>_fields of the steps)."""
        sec, nsec = messages.stamps(np.asarray(seconds)[:I])
        out = []
        for size, robots, frames in _frame_groups(n, self.frame_prefix):
            k = len(frames)
            values = {path: np.asarray(v).reshape(I, n, -1)[:, robots].reshape(I * k, -1) for path, v in vals.items()}
            values["header.stamp.sec"] = np.repeat(sec, k)[:, None]
            values["header.stamp.nanosec"] = np.repeat(nsec, k)[:, None]
            values["header.frame_id"] = np.tile(frames, (I, 1))
            out.append((robots, self._layout(size).encode(values, I * k).reshape(I, k, -1)))
        return out

    def packers(self, paths: tuple) -> _Packers:
        """frame_id length -> pack(sec, nanosec, frame, *values of paths) -> bytes."""
        found = self._packers.get(paths)
        if found is None:
            found = self._packers[paths] = _Packers(self, paths)
        return found

    def values(self, data: bytes) -> tuple | None:
        """FIELDS of a message of this codec's layout, or None (another layout)."""
        frame_len = int.from_bytes(data[_FRAME_LEN], "little") - 1
        if not 0 <= frame_len <= len(data) - 16:  # a length the data cannot hold: not ours to build a layout for
            return None
        unpack = self._unpackers.get(frame_len)
        if unpack is None:
            unpack = self._unpackers[frame_len] = self.record(frame_len).unpacker(*self.FIELDS)
        try:
            return unpack(data)
        except ValueError:
            return None

    def decode(self, data: bytes):
        """A view of every field of the message (the header as sec, nanosec, frame (bytes); a
        nested field's name with _ for .); a message of another layout (a sender's other
        sequence lengths) by the layout its bytes give (`cdr.unpacker_of`). ValueError: bytes
        that are no such message."""
        v = self.values(data)
        if v is None:
            try:
                unpack, body = cdr.unpacker_of(data, self.type_name, *self.FIELDS)
                v = unpack(body)
            except ValueError as exc:
                raise ValueError(f"{len(data)} bytes that are no {codec.short_name(self.type_name)} ({exc})") from None
        return self.View._make(v)


_HEADER_NAMES = {"header.stamp.sec": "sec", "header.stamp.nanosec": "nanosec", "header.frame_id": "frame"}


@functools.lru_cache(maxsize=None)
def _view(base: type, paths: tuple) -> type:
    """A named tuple of these leaves (a tuple: built in one call per robot and step)."""
    names = [_HEADER_NAMES.get(p, p.replace(".", "_")) for p in paths]
    return type(base.__name__, (collections.namedtuple(base.__name__, names), base), {"__slots__": ()})


class HeaderView:
    """What a decoded per-step message adds to its fields: the header's stamp and frame_id."""

    __slots__ = ()

    @property
    def stamp(self) -> tuple[int, int]:
        return self.sec, self.nanosec

    @property
    def frame_id(self) -> str:
        return self.frame.decode()


class SensorsView(HeaderView):
    """A decoded RobotSensors: sec, nanosec, frame, then its fields by name."""

    __slots__ = ()


class CommandView(HeaderView):
    """A decoded MotorCommand: sec, nanosec, frame, then its fields by name."""

    __slots__ = ()


def _columns(values, n: int) -> list:
    """Each value (a scalar, a list or an array of n rows) as a list of n Python values."""
    out = []
    for v in values:
        if isinstance(v, np.ndarray) and v.ndim:
            out.append(v.tolist())
        elif isinstance(v, list):
            out.append(v)
        else:
            out.append([v.item() if isinstance(v, np.generic) else v] * n)
    return out


class SensorsWire(_Codec):
    """gacc_msgs/RobotSensors."""

    def __init__(self, frame_prefix: str = ""):
        super().__init__("gacc_msgs/msg/RobotSensors", SensorsView)
        self.frame_prefix = frame_prefix

    def encode(self, step: int, inputs, light_setting, gripper_setting, carried_block, btype,
               seconds: float) -> list[bytes]:
        """Every robot's message of one step (messages.sensors_fields of robot i's values),
        `encode_steps`' bytes of that step: inputs (n, 16), the settings and carried blocks (n,),
        btype (Q,) the block types. One struct call per robot (for one step that beats numpy's
        per-call overhead)."""
        sec, nanosec = _stamp(seconds)
        n = len(inputs)
        fields = messages.sensors_fields(int(step), _robot_ids(n), np.asarray(inputs), np.asarray(light_setting),
                                         np.asarray(gripper_setting), np.asarray(carried_block),
                                         messages.carried_types(carried_block, btype))
        packers = self.packers(tuple(fields))
        return [packers[len(frame)](sec, nanosec, frame, *row)
                for frame, row in zip(_robot_frames(n, self.frame_prefix), zip(*_columns(fields.values(), n)))]


class CommandWire(_Codec):
    """gacc_msgs/MotorCommand with its 4 outputs (other lengths decode by their own layout)."""

    def __init__(self):
        super().__init__("gacc_msgs/msg/MotorCommand", CommandView, {"outputs": 4})
        # one command a robot and step: a packer in the arguments' order spares a dict a message
        self._direct = self.packers(messages.COMMAND_ARGUMENTS)

    def encode(self, step: int, robot: int, outputs_row, action: int, answers) -> bytes:
        """One robot's command (messages.command_fields) answering the decoded sensors
        `answers` (their stamp and frame), `encode_steps`' bytes of that robot and step."""
        frame, outputs = answers.frame, (outputs_row.tolist() if isinstance(outputs_row, np.ndarray)
                                         else [float(v) for v in outputs_row])
        return self._direct[len(frame)](answers.sec, answers.nanosec, frame, int(step), int(robot), outputs,
                                        int(action))


class ClockWire:
    """rosgraph_msgs/Clock."""

    def __init__(self):
        self._record = cdr.Record(cdr.Layout("rosgraph_msgs/msg/Clock"))

    def encode(self, seconds: float) -> bytes:
        sec, nanosec = _stamp(seconds)
        return self._record.pack({"clock.sec": sec, "clock.nanosec": nanosec})


class RobotsTFWire:
    """The world's tf2_msgs/TFMessage of n robots (`tf.robots`: world -> robot_<i>/odom,
    robot_<i>/odom -> robot_<i>/base_link, and with root the common root), every frame after
    frame_prefix (tf.py's conventions): one message with one struct call (`encode`), or a batch
    of steps with numpy (`encode_batch`), the same bytes."""

    def __init__(self, n: int, frame_prefix: str = "", root: bool = False):
        links = tf.robot_links(n, frame_prefix, root)
        frames = [{"header": {"frame_id": len(parent)}, "child_frame_id": len(child)} for parent, child, _ in links]
        self.layout = layout(tf.TYPE, {"transforms": frames})
        self._frames = {"transforms.header.frame_id": "".join(p for p, _, _ in links).encode(),
                        "transforms.child_frame_id": "".join(c for _, c, _ in links).encode()}
        self.fixed = len(links) - n  # identity transforms before the robots' poses
        self.n = n

    @functools.cached_property
    def _record(self) -> cdr.Record:
        return cdr.Record(self.layout)

    def encode(self, seconds: float, pose) -> bytes:
        """pose (n, 3) x, y, heading; the bytes of tf.robots(messages.time(seconds), pose, ...)."""
        sec, nanosec = _stamp(seconds)
        z, w = tf.quaternions(pose[:, 2])
        k, zeros = self.fixed + self.n, [0.0] * self.fixed
        return self._record.pack({**self._frames, "transforms.header.stamp.sec": [sec] * k,
                                  "transforms.header.stamp.nanosec": [nanosec] * k,
                                  "transforms.transform.translation.x": zeros + [float(v) for v in pose[:, 0]],
                                  "transforms.transform.translation.y": zeros + [float(v) for v in pose[:, 1]],
                                  "transforms.transform.rotation.z": zeros + z,
                                  "transforms.transform.rotation.w": [1.0] * self.fixed + w})

    def encode_batch(self, seconds, pose) -> np.ndarray:
        """(T, size) uint8: `encode(seconds[t], pose[t])` for each of T steps; seconds (T,), pose (T, n, 3)."""
        seconds, pose = np.asarray(seconds, np.float64), np.asarray(pose, np.float64)
        T, k = len(seconds), self.fixed + self.n
        sec, nanosec = messages.stamps(seconds)
        z, w = (np.array(q, np.float64).reshape(T, self.n) for q in tf.quaternions(pose[:, :, 2].ravel()))

        def robots(v, fill: float) -> np.ndarray:  # the fixed transforms first, then the robots'
            return np.concatenate([np.full((T, self.fixed), fill), v], axis=1)
        return self.layout.encode({**self._frames, "transforms.header.stamp.sec": np.repeat(sec[:, None], k, 1),
                                   "transforms.header.stamp.nanosec": np.repeat(nanosec[:, None], k, 1),
                                   "transforms.transform.translation.x": robots(pose[:, :, 0], 0.0),
                                   "transforms.transform.translation.y": robots(pose[:, :, 1], 0.0),
                                   "transforms.transform.rotation.z": robots(z, 0.0),
                                   "transforms.transform.rotation.w": robots(w, 1.0)}, T)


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
