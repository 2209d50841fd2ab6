"""Full ``ros2msg`` message definitions and type hashes, from the installed interface files.

A bag must carry each type's definition with every nested type, so that tools without our
packages (Foxglove, rosbags, mcap) can decode it. The text follows rosbag2's
LocalMessageDefinitionSource exactly: the root .msg text, then for each dependency (depth
first, sorted, each type once) a newline, a line of 80 '=', ``MSG: pkg/Type`` and its text.
No rclpy import here: the files are found through AMENT_PREFIX_PATH, the prefix the Python
package was imported from, and this interpreter's prefix.
"""

from __future__ import annotations

import importlib.util
import json
import os
import sys
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from gacc_ros.errors import GaccError

DELIMITER = "=" * 80
PRIMITIVES = frozenset(
    "bool byte char float32 float64 int8 uint8 int16 uint16 int32 uint32 int64 uint64 "
    "string wstring".split()
)


def split_type_name(type_name: str) -> tuple[str, str, str]:
    """'pkg/msg/Type' or 'pkg/Type' -> (pkg, 'msg', Type)."""
    parts = type_name.split("/")
    if len(parts) == 2:
        return parts[0], "msg", parts[1]
    if len(parts) == 3:
        return parts[0], parts[1], parts[2]
    raise GaccError(f"message type {type_name!r} is not of the form pkg/msg/Type")


def _prefixes(pkg: str) -> list[Path]:
    found = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    try:
        spec = importlib.util.find_spec(pkg)
    except (ImportError, ValueError):
        spec = None
    if spec and spec.origin:
        # <prefix>/lib/pythonX.Y/site-packages/<pkg>/__init__.py -> <prefix>
        found.append(Path(spec.origin).resolve().parents[4])
    found.append(Path(sys.prefix))
    return found


@lru_cache(maxsize=None)
def share_dir(pkg: str) -> Path:
    for prefix in _prefixes(pkg):
        if (prefix / "share" / pkg).is_dir():
            return prefix / "share" / pkg
    raise GaccError(
        f"interface package {pkg!r} not found (no share/{pkg} under AMENT_PREFIX_PATH or "
        f"{sys.prefix}); source its install/setup.sh"
    )


@lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    pkg, ns, name = split_type_name(type_name)
    path = share_dir(pkg) / ns / f"{name}.msg"
    if not path.is_file():
        raise GaccError(f"no definition file {path} for message type {type_name}")
    return path.read_text(encoding="utf-8")


@dataclass(frozen=True)
class Field:
    """One field of a .msg definition, in file order: its name, its type (a primitive such as
    'float64' or 'string', else 'pkg/Type') and its multiplicity: one value (size None,
    sequence False), a fixed array of size values, or a sequence (sequence True; size its
    bound or None). Bounds of bounded strings and sequences are not kept: CDR ignores them."""

    name: str
    type: str
    size: int | None = None
    sequence: bool = False


def parse(text: str, pkg: str) -> list[Field]:
    """The fields of a .msg text of package pkg, in order; constants and comments dropped,
    default values ignored."""
    out = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split(None, 2)
        if len(parts) < 2:
            raise GaccError(f"message definition of package {pkg}: line {raw.strip()!r} has no field name")
        token, name = parts[0], parts[1]
        if "=" in name or (len(parts) > 2 and parts[2].startswith("=")):
            continue  # a constant ("uint8 TYPE_A=1")
        base, bracket, bound = token.partition("[")
        base = base.split("<=", 1)[0]  # a bounded string ("string<=10")
        if base not in PRIMITIVES:
            base = base if "/" in base else f"{pkg}/{base}"
        if not bracket:
            out.append(Field(name, base))
        elif bound in ("]", "") or bound.startswith("<="):
            out.append(Field(name, base, int(bound[2:-1]) if bound.startswith("<=") else None, True))
        else:
            out.append(Field(name, base, int(bound.rstrip("]"))))
    return out


def dependencies(text: str, pkg: str) -> list[str]:
    """Sorted non-primitive field types of a .msg text, as 'pkg/Type'."""
    return sorted({f.type for f in parse(text, pkg) if f.type not in PRIMITIVES})


@lru_cache(maxsize=None)
def fields(type_name: str) -> tuple[Field, ...]:
    """The fields of an installed message type ('pkg/msg/Type' or 'pkg/Type'), read once."""
    return tuple(parse(msg_text(type_name), split_type_name(type_name)[0]))


def clear_caches() -> None:
    """Forget every definition read (and where it was found): for a definition that changed."""
    for cached in (share_dir, msg_text, fields, full_definition, type_hash):
        cached.cache_clear()


@lru_cache(maxsize=None)
def full_definition(type_name: str) -> str:
    """The complete ros2msg definition of ``type_name`` with all nested types."""
    seen: set[str] = set()

    def append(name: str, depth: int) -> str:
        if depth > 50:
            raise GaccError(f"message definition of {type_name} nests too deeply")
        pkg = split_type_name(name)[0]
        text = msg_text(name)
        out = text
        for dep in dependencies(text, pkg):
            if dep not in seen:
                seen.add(dep)
                out += f"\n{DELIMITER}\nMSG: {dep}\n" + append(dep, depth + 1)
        return out

    return append(type_name, 0)


@lru_cache(maxsize=None)
def type_hash(type_name: str) -> str | None:
    """The RIHS01 type description hash from share/<pkg>/msg/<Type>.json, or None if absent."""
    pkg, ns, name = split_type_name(type_name)
    try:
        path = share_dir(pkg) / ns / f"{name}.json"
        data = json.loads(path.read_text(encoding="utf-8"))
    except (GaccError, OSError, ValueError):
        return None
    full = f"{pkg}/{ns}/{name}"
    for entry in data.get("type_hashes", []):
        if entry.get("type_name") == full:
            return entry.get("hash_string")
    return None
