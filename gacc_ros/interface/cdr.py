"""Batches of ROS 2 messages <-> CDR bytes with numpy, byte-identical to
`rclpy.serialization.serialize_message` on every byte CDR defines.

The wire format is plain CDR, little endian (encapsulation header 00 01 00 00): each primitive
aligned to its own size (at most 8) counted from the end of the header, strings as a uint32
length (bytes + 1) then the bytes and a NUL, sequences as a uint32 count then their elements,
fixed arrays and nested messages inline. No trailing padding, except that rclpy's serializer
(Fast CDR) does not align the (absent) elements of an empty sequence yet counts that alignment
in the message's size: such a message ends in up to 4 undefined bytes, and the fields after the
empty sequence sit where a strict CDR reader does not look for them (so gacc_msgs avoids empty
float64 sequences before other fields; WorldState.stats is a fixed array).

A message's byte layout is fixed once its *shape* is: the length of each sequence and string.
Some types have one shape only (gacc_msgs Pose2D, RobotState, BlockState; Clock);
every other type (sequences, strings, a std_msgs/Header's frame_id: RobotSensors, MotorCommand,
WorldState, Structure, ControllerWeights, GenerationSummary, LifetimeResult, MarkerArray, String)
has one layout per shape, so a batch is
encoded in one go per shape (`Layout(type, shape)`), and callers group their samples by shape.
The services' request/response types and anything with wide strings are not handled: use rclpy.

Padding: the codec writes zeros; rclpy (Fast CDR) may leave padding bytes as it found them, so
comparisons use `Layout.defined`, the mask of bytes the format fixes (header, lengths, values).

A shape mirrors the message: {field: shape} with, per field, an int for a sequence of
primitives or a string (its element / UTF-8 byte count), a list of element shapes (or an int
count of elements without variable parts) for a sequence of messages, a dict for a nested
message. Fields left out are empty. Leaves are named by their dotted path ("robots.pose.x");
a leaf's values are (N, k): k counts that field over every element of the enclosing sequences,
in message order.
"""

from __future__ import annotations

import importlib
import operator
import struct

import numpy as np

HEADER = bytes((0, 1, 0, 0))  # CDR_LE, no options
_BASIC = {
    "boolean": "u1", "octet": "u1", "char": "u1", "uint8": "u1", "int8": "i1", "uint16": "<u2", "int16": "<i2",
    "uint32": "<u4", "int32": "<i4", "uint64": "<u8", "int64": "<i8", "float": "<f4", "double": "<f8",
}


# struct's standard-size codes of the numpy dtypes above
_STRUCT = {"u1": "B", "i1": "b", "u2": "H", "i2": "h", "u4": "I", "i4": "i", "u8": "Q", "i8": "q", "f4": "f", "f8": "d"}


def message_class(type_name: str):
    """The rclpy class of 'pkg/msg/Type' (or 'pkg/Type')."""
    parts = type_name.split("/")
    return getattr(importlib.import_module(f"{parts[0]}.msg"), parts[-1])


def _class_of(namespaced):
    return getattr(importlib.import_module(".".join(namespaced.namespaces)), namespaced.name)


def _fields(cls):
    return list(zip(cls.get_fields_and_field_types(), cls.SLOT_TYPES))


class Layout:
    """The byte layout of one message type at one shape.

    size: bytes per message (header included); leaves: path -> (offsets (k,) from the message
    start, numpy dtype); template (size,) uint8 with the header and every length written;
    defined (size,) bool: the bytes CDR fixes (all but padding).
    """

    def __init__(self, msg_type, shape: dict | None = None):
        self.cls = message_class(msg_type) if isinstance(msg_type, str) else msg_type
        self.leaves: dict[str, tuple[list, np.dtype]] = {}
        self.strings: set[str] = set()  # leaves that are strings (their values are UTF-8 bytes)
        self._const: list[tuple[int, bytes]] = [(0, HEADER)]
        self._pos = 0  # where the next byte goes
        self._end = 0  # where Fast CDR's size computation has got to (see _leaf)
        self._struct(self.cls, shape or {}, "")
        self.size = 4 + self._end
        self.template = np.zeros(self.size, np.uint8)
        self.defined = np.zeros(self.size, bool)
        for at, data in self._const:
            self.template[at:at + len(data)] = np.frombuffer(data, np.uint8)
            self.defined[at:at + len(data)] = True
        for path, (offs, dt) in list(self.leaves.items()):
            offs = np.asarray(offs, np.int64)
            self.leaves[path] = (offs, dt)
            for o in offs:
                self.defined[o:o + dt.itemsize] = True
        self.const_mask = self.defined.copy()
        for offs, dt in self.leaves.values():
            for o in offs:
                self.const_mask[o:o + dt.itemsize] = False

    # -- building ------------------------------------------------------------------------------
    def _align(self, n: int) -> None:
        self._pos += -self._pos % n
        self._end += -self._end % n

    def _advance(self, n: int) -> None:
        self._pos += n
        self._end += n

    def _leaf(self, path: str, dt: np.dtype, count: int, sequence: bool = False) -> None:
        offs = self.leaves.setdefault(path, ([], dt))[0]
        if sequence and count == 0:
            # Fast CDR writes no padding for the elements of an empty sequence, but its size
            # computation counts it: the message ends with that many undefined bytes.
            self._end += -self._end % dt.itemsize
            return
        self._align(dt.itemsize)
        offs.extend(4 + self._pos + dt.itemsize * np.arange(count))
        self._advance(dt.itemsize * count)

    def _length(self, n: int) -> None:
        self._align(4)
        self._const.append((4 + self._pos, int(n).to_bytes(4, "little")))
        self._advance(4)

    def _struct(self, cls, shape: dict, prefix: str) -> None:
        for name, slot in _fields(cls):
            self._field(slot, shape.get(name), prefix + name)

    def _field(self, slot, shape, path: str) -> None:
        kind = type(slot).__name__
        if kind == "BasicType":
            self._leaf(path, np.dtype(_BASIC[slot.typename]), 1)
        elif kind in ("UnboundedString", "BoundedString"):
            n = int(shape or 0)
            self.strings.add(path)
            self._length(n + 1)
            self._leaf(path, np.dtype("u1"), n)
            self._const.append((4 + self._pos, b"\0"))
            self._advance(1)
        elif kind == "NamespacedType":
            self._struct(_class_of(slot), shape or {}, path + ".")
        elif kind in ("Array", "UnboundedSequence", "BoundedSequence"):
            if kind == "Array":
                elements = [{}] * slot.size if not isinstance(shape, list) else shape
            else:
                elements = shape if isinstance(shape, list) else int(shape or 0)
                self._length(len(elements) if isinstance(elements, list) else elements)
            inner = slot.value_type
            if type(inner).__name__ == "BasicType":
                self._leaf(path, np.dtype(_BASIC[inner.typename]), len(elements) if isinstance(elements, list)
                           else elements, sequence=kind != "Array")
            else:
                if not isinstance(elements, list):
                    elements = [{}] * elements
                for element in elements:
                    self._field(inner, element, path)
        else:
            raise TypeError(f"{self.cls.__name__}: field {path} of kind {kind} has no CDR layout here (use rclpy)")

    # -- encoding ------------------------------------------------------------------------------
    def encode(self, values: dict, n: int) -> np.ndarray:
        """(n, size) uint8: n messages of this shape. values: path -> array broadcastable to
        (n, k) (k values of the leaf per message); missing leaves are zero; strings as bytes.
        A path inside a sequence this shape has empty (no leaf) must hold no values."""
        buf = np.tile(self.template, (n, 1))
        for path, value in values.items():
            if path not in self.leaves:
                if np.size(value) and not isinstance(value, (bytes, str)):
                    raise KeyError(f"{self.cls.__name__}: no field {path} in this shape")
                continue
            offs, dt = self.leaves[path]
            if isinstance(value, (bytes, str)):
                value = np.frombuffer(value.encode() if isinstance(value, str) else value, np.uint8)
            arr = np.ascontiguousarray(np.broadcast_to(np.asarray(value, dtype=dt), (n, len(offs))))
            raw = arr.view(np.uint8).reshape(n, -1)
            w = dt.itemsize
            if len(offs) and offs[-1] - offs[0] == w * (len(offs) - 1):  # contiguous
                buf[:, offs[0]:offs[0] + raw.shape[1]] = raw
            elif len(offs) > 1 and (np.diff(offs) == offs[1] - offs[0]).all():  # evenly spaced: a strided view
                step = int(offs[1] - offs[0])
                view = np.lib.stride_tricks.as_strided(buf[:, offs[0]:], (n, len(offs), w), (buf.strides[0], step, 1))
                view[...] = raw.reshape(n, len(offs), w)
            elif len(offs):
                buf[:, (offs[:, None] + np.arange(w)).ravel()] = raw
        return buf

    def decode(self, buf) -> dict:
        """path -> (N, k) values of N encoded messages of this shape ((N, size) uint8 or a list of
        bytes, or one bytes). Raises ValueError when a message is not of this shape."""
        if isinstance(buf, (bytes, bytearray, memoryview)):
            buf = [buf]
        if not isinstance(buf, np.ndarray):
            sizes = {len(b) for b in buf}
            if sizes - {self.size}:
                raise ValueError(f"{self.cls.__name__}: a message of {sorted(sizes - {self.size})[0]} bytes is not "
                                 f"of this shape ({self.size} bytes)")
            buf = np.frombuffer(b"".join(buf), np.uint8)
        buf = buf.reshape(-1, self.size)
        if not (buf[:, self.const_mask] == self.template[self.const_mask]).all():
            raise ValueError(f"{self.cls.__name__}: a message is not of this shape (lengths or header differ)")
        out = {}
        for path, (offs, dt) in self.leaves.items():
            w = dt.itemsize
            raw = np.ascontiguousarray(buf[:, (offs[:, None] + np.arange(w)).ravel()])
            out[path] = raw.view(dt).reshape(buf.shape[0], len(offs))
        return out


class Record:
    """One message of a fixed layout <-> bytes with one `struct` call: the graph's per-robot
    messages, one at a time, where a numpy batch would cost more than it saves.

    unpack(data) -> {path: value}: a tuple of the leaf's k values, bytes for a string; raises
    ValueError when data is not of this layout (size, header or lengths differ). Padding is
    not read. pack(values) -> bytes: values as unpack returns them (a scalar for a one-value
    leaf too); leaves left out are zero or empty. Byte-identical to `Layout.encode`.
    """

    def __init__(self, layout: Layout):
        self.layout = layout
        items = []  # (offset, size, struct code, what): a leaf value, a constant run
        for path, (offs, dt) in layout.leaves.items():
            if path in layout.strings:  # one run of bytes per string (several inside a sequence)
                for run in _runs(offs):
                    items.append((int(run[0]), len(run), f"{len(run)}s", path))
                continue
            code = _STRUCT[dt.kind + str(dt.itemsize)]
            for o in offs:
                items.append((int(o), dt.itemsize, code, path))
        for run in _runs(np.flatnonzero(layout.const_mask)):
            items.append((int(run[0]), len(run), f"{len(run)}s", None))
        items.sort()
        fmt, at, self._consts, self._slots = "<", 0, [], {}
        for k, (offset, size, code, path) in enumerate(items):
            fmt += "x" * (offset - at) + code
            at = offset + size
            if path is None:
                self._consts.append((k, layout.template[offset:offset + size].tobytes()))
            else:
                self._slots.setdefault(path, []).append(k)
        fmt += "x" * (layout.size - at)
        self._struct = struct.Struct(fmt)
        self._defaults = [b"" if path is None or path in layout.strings else 0 for _, _, _, path in items]
        for k, data in self._consts:
            self._defaults[k] = data
        # a leaf's slots are consecutive unless it sits in a sequence of messages
        self._paths = [(path, slice(ks[0], ks[-1] + 1) if ks[-1] - ks[0] == len(ks) - 1 else ks)
                       for path, ks in self._slots.items()]
        self._slot_of = dict(self._paths)
        self._empty = {path: b"" if path in layout.strings else () for path in layout.leaves if path not in self._slots}
        self._string_runs = {path: np.cumsum([items[k][1] for k in self._slots[path]])[:-1].tolist()
                             for path in layout.strings if path in self._slots}
        self.size = layout.size

    def unpack(self, data) -> dict:
        if len(data) != self.size:
            raise ValueError(f"{self.layout.cls.__name__}: {len(data)} bytes, this layout has {self.size}")
        flat = self._struct.unpack(data)
        for k, expected in self._consts:
            if flat[k] != expected:
                raise ValueError(f"{self.layout.cls.__name__}: not of this layout (lengths or header differ)")
        out = dict(self._empty)
        for path, at in self._paths:
            value = flat[at] if isinstance(at, slice) else tuple(flat[k] for k in at)
            out[path] = b"".join(value) if path in self._string_runs else value
        return out

    def pack(self, values: dict) -> bytes:
        flat = list(self._defaults)
        for path, value in values.items():
            at = self._slot_of.get(path)
            if at is None and path in self._empty and not len(value):
                continue
            if at is None:
                raise KeyError(f"{self.layout.cls.__name__}: no field {path} in this layout")
            if path in self._string_runs:
                value = value.encode() if isinstance(value, str) else bytes(value)
                cuts = self._string_runs[path]
                value = [value[a:b] for a, b in zip([0, *cuts], [*cuts, len(value)])]
            elif not isinstance(value, (tuple, list, np.ndarray)):
                value = (value,)
            if isinstance(at, slice):
                flat[at] = value
            else:
                for k, v in zip(at, value, strict=True):
                    flat[k] = v
        return self._struct.pack(*flat)

    def _spans(self, paths) -> list:
        spans = []
        for path in paths:
            if path in self._empty:  # an empty string or sequence: nothing to read or write
                spans.append(None)
                continue
            at = self._slot_of.get(path)
            if not isinstance(at, slice) or self._string_runs.get(path):
                raise ValueError(f"{self.layout.cls.__name__}: {path} is not one run of values in this layout")
            one = at.stop - at.start == 1 and (path in self._string_runs or len(self.layout.leaves[path][0]) == 1)
            spans.append(at.start if one else at)
        return spans

    def packer(self, *paths: str):
        """`pack` of these leaves only, values given in this order: f(v1, v2, ...) -> bytes, a
        one-value leaf as a scalar (a string as bytes), longer ones as a list of k values; the
        rest zero or empty. No dict per message: for the per-step topics."""
        spans, defaults, pack = self._spans(paths), self._defaults, self._struct.pack

        def packed(*values) -> bytes:
            flat = defaults.copy()
            for at, value in zip(spans, values):
                if at is not None:
                    flat[at] = value
            return pack(*flat)
        return packed

    def unpacker(self, *paths: str):
        """`unpack` of these leaves only: f(data) -> their values in this order (a one-value leaf
        as a scalar, a string as bytes, longer ones as tuples); ValueError as unpack."""
        spans, consts, unpack, size, name = self._spans(paths), self._consts, self._struct.unpack, self.size, \
            self.layout.cls.__name__
        empties = [self._empty.get(path) for path in paths]
        # one C call each to pick the values and the constants (this runs per robot and step)
        picks = [at for at in spans if at is not None]
        pick = operator.itemgetter(*picks) if len(picks) > 1 else (lambda flat: (flat[picks[0]],)) if picks \
            else (lambda flat: ())
        check = operator.itemgetter(*(k for k, _ in consts)) if consts else None
        expected = tuple(v for _, v in consts) if len(consts) > 1 else consts[0][1] if consts else None
        filled = [k for k, at in enumerate(spans) if at is None]

        def unpacked(data) -> tuple:
            if len(data) != size:
                raise ValueError(f"{name}: {len(data)} bytes, this layout has {size}")
            flat = unpack(data)
            if check is not None and check(flat) != expected:
                raise ValueError(f"{name}: not of this layout (lengths or header differ)")
            out = pick(flat)
            if filled:
                out = list(out)
                for k in filled:
                    out.insert(k, empties[k])
                out = tuple(out)
            return out
        return unpacked


def _runs(offsets) -> list:
    """Sorted offsets split into runs of consecutive ones."""
    offsets = np.asarray(offsets, np.int64)
    return np.split(offsets, np.flatnonzero(np.diff(offsets) != 1) + 1) if len(offsets) else []


def split(buf: np.ndarray) -> list[bytes]:
    """The messages of an (N, size) encoded batch, one bytes object each."""
    data, size = buf.tobytes(), buf.shape[1]
    return [data[i:i + size] for i in range(0, len(data), size)]


def shape_of(msg) -> dict:
    """The shape of an rclpy message (for checks and rclpy-built messages)."""
    out = {}
    for name, slot in _fields(type(msg)):
        value, kind = getattr(msg, name), type(slot).__name__
        if kind in ("UnboundedString", "BoundedString"):
            out[name] = len(value.encode())
        elif kind == "NamespacedType":
            out[name] = shape_of(value)
        elif kind in ("UnboundedSequence", "BoundedSequence", "Array"):
            if type(slot.value_type).__name__ == "BasicType":
                out[name] = len(value)
            else:
                out[name] = [shape_of(v) for v in value]
    return out


def values_of(msg, prefix: str = "", out: dict | None = None) -> dict:
    """path -> list of leaf values of an rclpy message, in the order `Layout` lays them out."""
    out = {} if out is None else out
    for name, slot in _fields(type(msg)):
        value, kind, path = getattr(msg, name), type(slot).__name__, prefix + name
        if kind == "BasicType":
            out.setdefault(path, []).append(value)
        elif kind in ("UnboundedString", "BoundedString"):
            out.setdefault(path, []).extend(value.encode())
        elif kind == "NamespacedType":
            values_of(value, path + ".", out)
        elif type(slot.value_type).__name__ == "BasicType":
            out.setdefault(path, []).extend(bytes(value) if isinstance(value, bytes) else list(value))
        else:
            for v in value:
                values_of(v, path + ".", out)
    return out


def serialize(msg) -> bytes:
    """One rclpy message -> its CDR bytes, without rclpy (for writers that must not need it:
    the live view). The same bytes as rclpy's serializer on every byte CDR defines."""
    return Layout(type(msg), shape_of(msg)).encode(values_of(msg), 1).tobytes()
