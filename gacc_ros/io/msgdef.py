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


def dependencies(text: str, pkg: str) -> list[str]:
    """Sorted non-primitive field types of a .msg text, as 'pkg/Type'."""
    deps = set()
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        # first token is the type, also for constants ("int32 ARROW=0"); drop array and
        # string bounds ("Point[<=5]", "string<=10")
        base = line.split()[0].split("[", 1)[0].split("<=", 1)[0]
        if base in PRIMITIVES:
            continue
        deps.add(base if "/" in base else f"{pkg}/{base}")
    return sorted(deps)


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
