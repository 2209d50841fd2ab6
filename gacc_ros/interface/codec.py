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


@lru_cache(maxsize=None)
def field(msg_type: str, name: str) -> msgdef.Field:
    """The field `name` of 'pkg/msg/Type' (KeyError: no such field)."""
    for f in fields(msg_type):
        if f.name == name:
            return f
    raise KeyError(f"{short_name(msg_type)} has no field {name}")


def clear_caches() -> None:
    """Forget every definition read: for definitions that changed (tests)."""
    msgdef.clear_caches()
    fields.cache_clear()
    field.cache_clear()
    _head_plan.cache_clear()


@lru_cache(maxsize=64)
def _head_plan(msg_type: str, paths: tuple[str, ...]) -> tuple:
    """The leaves of msg_type up to the last of paths, flattened: (alignment, struct or None for
    a string, index in paths or -1) each."""
    wanted, plan = {p: k for k, p in enumerate(paths)}, []

    def walk(name: str, prefix: str) -> None:
        for f in fields(name):
            if len(wanted) == sum(k >= 0 for *_, k in plan):
                return
            path = prefix + f.name
            if f.size is not None or f.sequence:
                raise ValueError(f"{short_name(msg_type)}.{path}: a sequence or array, not read by head")
            if f.type == "string":
                plan.append((4, None, wanted.get(path, -1)))
            elif f.type in DTYPES:
                code = DTYPES[f.type].lstrip("<")
                plan.append((int(code[1]), struct.Struct("<" + STRUCT[code]), wanted.get(path, -1)))
            else:
                walk(f.type, path + ".")

    walk(msg_type, "")
    missing = set(paths) - {paths[k] for *_, k in plan if k >= 0}
    if missing:
        raise KeyError(f"{short_name(msg_type)} has no field {sorted(missing)[0]}")
    return tuple(plan)


_LENGTH = struct.Struct("<I")


def head(msg_type, data, *paths: str) -> tuple:
    """The values of these leaves ("step", "header.frame_id") of a message's bytes, in this
    order (strings as bytes), read field by field up to the last of them, without decoding
    the rest. ValueError: bytes too short for them, or a sequence or array before them."""
    out = [None] * len(paths)
    pos = 4  # CDR aligns from the end of the 4-byte header
    try:
        for align, code, k in _head_plan(type_name(msg_type), paths):
            pos += -(pos - 4) % align
            if code is None:
                (n,) = _LENGTH.unpack_from(data, pos)
                if n < 1 or pos + 4 + n > len(data):
                    raise ValueError(f"{len(data)} bytes that are no {short_name(msg_type)} (no string of {n} bytes "
                                     f"at {pos})")
                value, pos = bytes(data[pos + 4:pos + 3 + n]), pos + 4 + n
            else:
                value, pos = code.unpack_from(data, pos)[0], pos + align
            if k >= 0:
                out[k] = value
    except struct.error as exc:
        raise ValueError(f"{len(data)} bytes that are no {short_name(msg_type)} ({exc})") from None
    return tuple(out)
