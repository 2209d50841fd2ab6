"""Every message type's fields, read once from its installed .msg definition (gacc_msgs from
msg_defs/, built by `make setup`; the ROS types from their packages' share/), the one
statement of a message's layout: `cdr.Layout` (numpy batches, recording/batch_encode.py) and
`cdr.Record` (one `struct` call a message, interface/wire.py) are laid out from it, and
`head` reads a message's leading fields with it. A field added to a .msg file reaches all of
them with no other edit (tests/test_codec.py).
"""

from __future__ import annotations

import importlib
import struct
from functools import lru_cache

from gacc_ros.io import msgdef

# numpy dtype of each CDR primitive (ROS 2 char and byte are octets); strings are handled apart
DTYPES = {"bool": "u1", "byte": "u1", "char": "u1", "uint8": "u1", "int8": "i1", "uint16": "<u2", "int16": "<i2",
          "uint32": "<u4", "int32": "<i4", "uint64": "<u8", "int64": "<i8", "float32": "<f4", "float64": "<f8"}
STRUCT = {"u1": "B", "i1": "b", "u2": "H", "i2": "h", "u4": "I", "i4": "i", "u8": "Q", "i8": "q", "f4": "f", "f8": "d"}


def type_name(msg_type) -> str:
    """'pkg/msg/Type' of a type name ('pkg/Type' too) or of an rclpy message class."""
    if isinstance(msg_type, str):
        return "/".join(msgdef.split_type_name(msg_type))
    pkg, ns = msg_type.__module__.split(".")[:2]  # gacc_msgs.msg._robot_sensors
    return f"{pkg}/{ns}/{msg_type.__name__}"


def short_name(msg_type) -> str:
    return type_name(msg_type).rsplit("/", 1)[-1]


def message_class(msg_type):
    """The rclpy class of a type name (or the class itself)."""
    if not isinstance(msg_type, str):
        return msg_type
    pkg, ns, name = msgdef.split_type_name(msg_type)
    return getattr(importlib.import_module(f"{pkg}.{ns}"), name)


@lru_cache(maxsize=None)
def fields(msg_type: str) -> tuple[msgdef.Field, ...]:
    """The fields of 'pkg/msg/Type' in .msg order, nested types as 'pkg/msg/Type'; TypeError
    for a type CDR is not laid out for here (wide strings: use rclpy)."""
    out = []
    for f in msgdef.fields(msg_type):
        if f.type == "wstring":
            raise TypeError(f"{short_name(msg_type)}: field {f.name} of type wstring has no CDR layout here (use rclpy)")
        kind = f.type if f.type in msgdef.PRIMITIVES else type_name(f.type)
        out.append(msgdef.Field(f.name, kind, f.size, f.sequence))
    return tuple(out)


def clear_caches() -> None:
    """Forget every definition read: for definitions that changed (tests)."""
    msgdef.clear_caches()
    fields.cache_clear()


def _aligned(pos: int, size: int) -> int:
    return pos + (-(pos - 4)) % size  # CDR aligns from the end of the 4-byte header


def head(msg_type, data, *paths: str) -> tuple:
    """The values of these leaves ("step", "header.frame_id") of a message's bytes, in this
    order (strings as bytes), read field by field up to the last of them, without decoding
    the rest. ValueError: bytes too short for them, or a sequence or array before them."""
    wanted, found = set(paths), {}

    def walk(name: str, prefix: str, pos: int) -> int:
        for f in fields(name):
            if len(found) == len(wanted):
                return pos
            path = prefix + f.name
            if f.size is not None or f.sequence:
                raise ValueError(f"{short_name(msg_type)}.{path}: a sequence or array, not read by head")
            if f.type == "string":
                pos = _aligned(pos, 4)
                (n,) = struct.unpack_from("<I", data, pos)
                if n < 1 or pos + 4 + n > len(data):
                    raise ValueError(f"{len(data)} bytes: no string of {n} bytes at {pos}")
                value, pos = bytes(data[pos + 4:pos + 3 + n]), pos + 4 + n
            elif f.type in DTYPES:
                code = DTYPES[f.type].lstrip("<")
                pos = _aligned(pos, int(code[1]))
                value, pos = struct.unpack_from("<" + STRUCT[code], data, pos)[0], pos + int(code[1])
            else:
                pos = walk(f.type, path + ".", pos)
                continue
            if path in wanted:
                found[path] = value
        return pos

    try:
        walk(type_name(msg_type), "", 4)
    except struct.error as exc:
        raise ValueError(f"{len(data)} bytes that are no {short_name(msg_type)} ({exc})") from None
    if len(found) < len(wanted):
        raise KeyError(f"{short_name(msg_type)} has no field {sorted(wanted - set(found))[0]}")
    return tuple(found[p] for p in paths)
