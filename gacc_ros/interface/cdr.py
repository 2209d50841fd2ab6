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
A message received from elsewhere gives its shape by its own lengths (`read_shape`).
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

import functools
import operator
import struct

import numpy as np

from gacc_ros.interface import codec

HEADER = bytes((0, 1, 0, 0))  # CDR_LE, no options
_KEEP = 256  # layouts kept by `layout` (a MarkerArray's shape changes with every pick-up; a run sees many)
_LAYOUTS: dict[tuple, "Layout"] = {}
message_class = codec.message_class


def layout(msg_type, shape: dict | None = None) -> "Layout":
    """Layout(msg_type, shape), built once per process and kept (the most recent _KEEP)."""
    key = (codec.type_name(msg_type), repr(shape or {}))
    lay = _LAYOUTS.pop(key, None) or Layout(msg_type, shape)
    _LAYOUTS[key] = lay  # now the most recent
    if len(_LAYOUTS) > _KEEP:
        del _LAYOUTS[next(iter(_LAYOUTS))]
    return lay


def reload() -> None:
    """Read the message definitions again (they changed: tests) and forget the layouts."""
    codec.clear_caches()
    _LAYOUTS.clear()


def _spaced_runs(offs: np.ndarray) -> list[tuple[int, int]]:
    """offs split into runs of one spacing each, greedily: (start, end) index pairs."""
    runs, i, steps = [], 0, np.diff(offs).tolist()
    while i < len(offs):
        j = i + 1
        while j < len(steps) and steps[j] == steps[i]:
            j += 1
        runs.append((i, min(j, len(offs) - 1) + 1))
        i = runs[-1][1]
    return runs


def _put(buf: np.ndarray, offs: np.ndarray, values: np.ndarray) -> None:
    """values (n, k) of one leaf into the rows of buf (n, size) at offsets offs (k,): a
    strided copy for each run of evenly spaced offsets (a leaf in a sequence of messages is a
    few such runs), a gather where there are many."""
    if not len(offs):
        return
    n, w = len(buf), values.dtype.itemsize
    raw = np.ascontiguousarray(values).view(np.uint8).reshape(n, len(offs), w)
    if offs[-1] - offs[0] == w * (len(offs) - 1):  # contiguous
        buf[:, offs[0]:offs[0] + len(offs) * w] = raw.reshape(n, -1)
        return
    even = len(offs) > 1 and (np.diff(offs) == offs[1] - offs[0]).all()
    runs = [(0, len(offs))] if even else _spaced_runs(offs)
    if len(runs) > 1 + len(offs) // 4:
        buf[:, (offs[:, None] + np.arange(w)).ravel()] = raw.reshape(n, -1)
        return
    for i, j in runs:
        step = int(offs[i + 1] - offs[i]) if j - i > 1 else w
        view = np.lib.stride_tricks.as_strided(buf[:, offs[i]:], (n, j - i, w), (buf.strides[0], step, 1))
        view[...] = raw[:, i:j]


class Layout:
    """The byte layout of one message type at one shape.

    size: bytes per message (header included); leaves: path -> (offsets (k,) from the message
    start, numpy dtype); template (size,) uint8 with the header and every length written;
    defined (size,) bool: the bytes CDR fixes (all but padding).
    """

    def __init__(self, msg_type, shape: dict | None = None):
        self.type_name = codec.type_name(msg_type)  # 'pkg/msg/Type'; a class gives its name
        self.name = self.type_name.rsplit("/", 1)[-1]
        self.leaves: dict[str, tuple[list, np.dtype]] = {}
        self.strings: set[str] = set()  # leaves that are strings (their values are UTF-8 bytes)
        self.arrays: set[str] = set()  # leaves in an array or sequence (values a tuple, one or not)
        self._elements = 0  # > 0 while laying out the elements of an array or sequence of messages
        self._const: list[tuple[int, bytes]] = [(0, HEADER)]
        self._pos = 0  # where the next byte goes
        self._end = 0  # where Fast CDR's size computation has got to (see _leaf)
        self._struct(self.type_name, shape or {}, "")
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

    def _leaf(self, path: str, dt: np.dtype, count: int, sequence: bool = False, array: bool = False) -> None:
        offs = self.leaves.setdefault(path, ([], dt))[0]
        if array or self._elements:
            self.arrays.add(path)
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

    def _struct(self, type_name: str, shape: dict, prefix: str) -> None:
        for f in codec.fields(type_name):
            self._field(f, shape.get(f.name), prefix + f.name)

    def _field(self, f, shape, path: str) -> None:
        """One field of the definition (codec.fields): one value, a fixed array or a sequence."""
        if f.size is None and not f.sequence:
            return self._value(f.type, shape, path)
        if f.sequence:
            elements = shape if isinstance(shape, list) else int(shape or 0)
            self._length(len(elements) if isinstance(elements, list) else elements)
        else:
            elements = [{}] * f.size if not isinstance(shape, list) else shape
        if f.type in codec.DTYPES:
            self._leaf(path, np.dtype(codec.DTYPES[f.type]), len(elements) if isinstance(elements, list)
                       else elements, sequence=f.sequence, array=True)
            return
        self._elements += 1
        for element in elements if isinstance(elements, list) else [{}] * elements:
            self._value(f.type, element, path)
        self._elements -= 1

    def _value(self, kind: str, shape, path: str) -> None:
        if kind in codec.DTYPES:
            self._leaf(path, np.dtype(codec.DTYPES[kind]), 1)
        elif kind == "string":
            n = int(shape or 0)
            self.strings.add(path)
            self._length(n + 1)
            self._leaf(path, np.dtype("u1"), n)
            self._const.append((4 + self._pos, b"\0"))
            self._advance(1)
        else:
            self._struct(kind, shape or {}, path + ".")

    @functools.cached_property
    def record(self) -> "Record":
        """This layout's one-message codec (`Record`), built on first use."""
        return Record(self)

    # -- encoding ------------------------------------------------------------------------------
    def encode(self, values: dict, n: int) -> np.ndarray:
        """(n, size) uint8: n messages of this shape. values: path -> array broadcastable to
        (n, k) (k values of the leaf per message); missing leaves are zero; strings as bytes.
        A path inside a sequence this shape has empty (no leaf) must hold no values."""
        template, varying = self.template.copy(), []
        for path, value in values.items():
            if path not in self.leaves:
                if np.size(value) and not isinstance(value, (bytes, str)):
                    raise KeyError(f"{self.name}: no field {path} in this shape")
                continue
            offs, dt = self.leaves[path]
            if isinstance(value, (bytes, str)):
                value = np.frombuffer(value.encode() if isinstance(value, str) else value, np.uint8)
            value = np.asarray(value, dtype=dt)
            if value.ndim < 2 or value.shape[0] == 1:  # one value for every message: into the template once
                _put(template[None], offs, np.broadcast_to(value, (1, len(offs))))
            else:
                varying.append((offs, value))
        buf = np.tile(template, (n, 1))
        for offs, value in varying:
            _put(buf, offs, np.broadcast_to(value, (n, len(offs))))
        return buf

    def decode(self, buf) -> dict:
        """path -> (N, k) values of N encoded messages of this shape ((N, size) uint8 or a list of
        bytes, or one bytes). Raises ValueError when a message is not of this shape."""
        if isinstance(buf, (bytes, bytearray, memoryview)):
            buf = [buf]
        if not isinstance(buf, np.ndarray):
            sizes = {len(b) for b in buf}
            if sizes - {self.size}:
                raise ValueError(f"{self.name}: a message of {sorted(sizes - {self.size})[0]} bytes is not "
                                 f"of this shape ({self.size} bytes)")
            buf = np.frombuffer(b"".join(buf), np.uint8)
        buf = buf.reshape(-1, self.size)
        if not (buf[:, self.const_mask] == self.template[self.const_mask]).all():
            raise ValueError(f"{self.name}: a message is not of this shape (lengths or header differ)")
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
            code = codec.STRUCT[dt.kind + str(dt.itemsize)]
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
            raise ValueError(f"{self.layout.name}: {len(data)} bytes, this layout has {self.size}")
        flat = self._struct.unpack(data)
        for k, expected in self._consts:
            if flat[k] != expected:
                raise ValueError(f"{self.layout.name}: not of this layout (lengths or header differ)")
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
                raise KeyError(f"{self.layout.name}: no field {path} in this layout")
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
                raise ValueError(f"{self.layout.name}: {path} is not one run of values in this layout")
            one = at.stop - at.start == 1 and (path in self._string_runs or path not in self.layout.arrays)
            spans.append(at.start if one else at)
        return spans

    def packer(self, *paths: str):
        """`pack` of these leaves only, values given in this order: f(v1, v2, ...) -> bytes, a
        leaf of one value as a scalar (a string as bytes), an array or sequence as a list of its
        k values; the rest zero or empty. No dict per message: for the per-step topics."""
        spans, defaults, pack = self._spans(paths), self._defaults, self._struct.pack

        def packed(*values) -> bytes:
            flat = defaults.copy()
            for at, value in zip(spans, values):
                if at is not None:
                    flat[at] = value
            return pack(*flat)
        return packed

    def unpacker(self, *paths: str):
        """`unpack` of these leaves only: f(data) -> their values in this order (a leaf of one
        value as a scalar, a string as bytes, an array or sequence as a tuple, one value long
        or not); ValueError as unpack."""
        spans, consts, unpack, size, name = self._spans(paths), self._consts, self._struct.unpack, self.size, \
            self.layout.name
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


class _ShapeReader:
    """The shape of one message read from its bytes: the lengths of its strings and sequences,
    walked as `Layout` lays them out (Fast CDR's empty sequences included). ValueError for a
    length the bytes cannot hold."""

    def __init__(self, data):
        self.data, self.pos = memoryview(data), 0  # pos counts from the end of the CDR header

    def _take(self, n: int) -> None:
        self.pos += n
        if 4 + self.pos > len(self.data):
            raise ValueError(f"{len(self.data)} bytes: a length runs past the end")

    def _count(self) -> int:
        self.pos += -self.pos % 4
        at = 4 + self.pos
        self._take(4)
        return int.from_bytes(self.data[at:at + 4], "little")

    def struct(self, type_name: str) -> dict:
        shape = {}
        for f in codec.fields(type_name):
            value = self._field(f)
            if value:
                shape[f.name] = value
        return shape

    def _field(self, f):
        if f.size is None and not f.sequence:
            return self._value(f.type)
        n = self._count() if f.sequence else f.size
        if f.type in codec.DTYPES:
            width = np.dtype(codec.DTYPES[f.type]).itemsize
            if n:  # no alignment for an empty sequence's elements (Layout._leaf)
                self.pos += -self.pos % width
                self._take(width * n)
            return n if f.sequence else None
        if n > len(self.data):  # every element takes a byte at least
            raise ValueError(f"{len(self.data)} bytes: a sequence of {n} elements")
        elements = [self._value(f.type) for _ in range(n)]
        return elements if f.sequence or any(elements) else None

    def _value(self, kind: str):
        if kind in codec.DTYPES:
            width = np.dtype(codec.DTYPES[kind]).itemsize
            self.pos += -self.pos % width
            self._take(width)
            return None
        if kind == "string":
            n = self._count()
            if n < 1:
                raise ValueError("a string without its NUL")
            self._take(n)
            return n - 1
        return self.struct(kind) or None


def read_shape(msg_type, data) -> dict:
    """The shape of a message of msg_type from its bytes (`Layout`'s shape): for a message of
    a layout not known in advance. ValueError: bytes whose lengths run past their end."""
    return _ShapeReader(data).struct(codec.type_name(msg_type))


def unpacker_of(data, msg_type, *paths: str):
    """(`Record.unpacker` of these leaves at the shape data has, the bytes it reads): the
    decoder of one message of any shape. A message may end short of its layout's size by the
    bytes Fast CDR leaves undefined after an empty sequence (they read as zero), or run up to
    3 zero bytes past it (CDR's end padding); ValueError for anything else."""
    shape = read_shape(msg_type, data)
    lay = layout(msg_type, shape)
    extra = bytes(data[lay.size:])
    if len(extra) > 3 or extra.strip(b"\0"):
        raise ValueError(f"{len(data)} bytes: {len(extra)} bytes past the end of its {lay.size}")
    return lay.record.unpacker(*paths), bytes(data[:lay.size]).ljust(lay.size, b"\0")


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
    for f in codec.fields(codec.type_name(type(msg))):
        value = getattr(msg, f.name)
        if f.size is None and not f.sequence:
            if f.type == "string":
                out[f.name] = len(value.encode())
            elif f.type not in codec.DTYPES:
                out[f.name] = shape_of(value)
        elif f.type in codec.DTYPES:
            out[f.name] = len(value)
        elif f.type == "string":
            out[f.name] = [len(v.encode()) for v in value]
        else:
            out[f.name] = [shape_of(v) for v in value]
    return out


def values_of(msg, prefix: str = "", out: dict | None = None) -> dict:
    """path -> list of leaf values of an rclpy message, in the order `Layout` lays them out."""
    out = {} if out is None else out
    for f in codec.fields(codec.type_name(type(msg))):
        value, path = getattr(msg, f.name), prefix + f.name
        one = f.size is None and not f.sequence
        for v in [value] if one else value if f.type not in codec.DTYPES else ():
            if f.type == "string":
                out.setdefault(path, []).extend(v.encode())
            elif f.type in codec.DTYPES:
                out.setdefault(path, []).append(v)
            else:
                values_of(v, path + ".", out)
        if not one and f.type in codec.DTYPES:
            out.setdefault(path, []).extend(bytes(value) if isinstance(value, bytes) else list(value))
    return out


def fill(msg, values: dict):
    """msg with its fields set from path -> value ("step", "header.frame_id"; a scalar, or the
    leaf's values for an array or sequence), as the Python types rclpy takes; returns msg. A path
    through an array or sequence of messages ("robots.pose.x") holds one value per element on its
    leading axis; a sequence grows to that many elements."""
    nested: dict[str, dict] = {}
    for path, value in values.items():
        name, _, rest = path.partition(".")
        if rest:
            nested.setdefault(name, {})[rest] = value
            continue
        as_type, one = _leaf(codec.type_name(type(msg)), name)
        setattr(msg, name, as_type(value) if one else [as_type(v) for v in np.asarray(value).reshape(-1).tolist()])
    for name, inner in nested.items():
        f = codec.field(codec.type_name(type(msg)), name)
        if f.size is None and not f.sequence:
            fill(getattr(msg, name), inner)
        else:
            _fill_elements(getattr(msg, name), f.type, inner)
    return msg


def _leaf(msg_type: str, name: str) -> tuple:
    """(the Python type rclpy takes, whether the field holds one value) of field `name`."""
    f = codec.field(msg_type, name)
    return _PYTHON.get(f.type[:4], int), f.size is None and not f.sequence


def _fill_elements(items: list, msg_type: str, values: dict) -> None:
    """fill() of the elements of an array or sequence of msg_type messages, element j from row j
    of each value; the columns are read once, as Python lists (the world node's hot path)."""
    columns = []
    for path, value in values.items():
        *outer, name = path.split(".")
        owner = msg_type
        for part in outer:
            f = codec.field(owner, part)
            if f.size is not None or f.sequence:
                raise TypeError(f"{codec.short_name(msg_type)}.{path}: a sequence inside a sequence is not filled here")
            owner = f.type
        as_type, one = _leaf(owner, name)
        rows = np.asarray(value)
        columns.append((outer, name, as_type, one, rows.tolist() if one else rows.reshape(len(rows), -1).tolist()))
    count = max(len(c[-1]) for c in columns)
    cls = codec.message_class(msg_type)
    while len(items) < count:
        items.append(cls())
    for j in range(count):
        item = items[j]
        for outer, name, as_type, one, rows in columns:
            target = item
            for part in outer:
                target = getattr(target, part)
            setattr(target, name, as_type(rows[j]) if one else [as_type(v) for v in rows[j]])


_PYTHON = {"floa": float, "bool": bool, "stri": str}


def serialize(msg) -> bytes:
    """One rclpy message -> its CDR bytes, without rclpy (for writers that must not need it:
    the live view). The same bytes as rclpy's serializer on every byte CDR defines."""
    return Layout(type(msg), shape_of(msg)).encode(values_of(msg), 1).tobytes()
