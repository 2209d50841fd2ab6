"""Where a node's parameters came from: its command line resolved as rcl resolves it, so a
node can say which file section or `-p` gave each key parameter, and warn when a `-p` lost.

rcl gathers every `--params-file` section and every `-p` (which it files under `/**`) into
one list of node-name patterns, in the order each pattern first appears on the command line;
rclpy then applies the patterns that match the node's full name in that order, a later one
replacing an earlier one's value. So a node-named section that first appears after `/**`
beats a `-p`, and one that appears before it loses (config/graph.yaml puts `/**` last).
tests/test_graph_params.py checks this model against rclpy's own result.
"""

from __future__ import annotations

import re
from typing import Any

import yaml

from gacc_ros.validation.yamlfile import load_mapping

SHARED = "/**"


def pattern_matches(pattern: str, fqn: str) -> bool:
    """rcl's node-name wildcards: `/**` is any number of namespace tokens, `*` one token."""
    pattern = pattern if pattern.startswith("/") else "/" + pattern
    regex = ""
    for token in re.split(r"(/\*\*|\*)", pattern):
        regex += {"/**": "(/[^/]+)*", "*": "[^/]+"}.get(token, re.escape(token))
    return re.fullmatch(regex, fqn) is not None


def _ros_args(argv: list[str]) -> list[str]:
    """The arguments inside `--ros-args ... [--]` segments (the only ones rcl reads)."""
    out, inside = [], False
    for a in argv:
        if a == "--ros-args":
            inside = True
        elif a == "--" and inside:
            inside = False
        elif inside:
            out.append(a)
    return out


def entries(argv: list[str]) -> list[tuple[str, dict[str, tuple[Any, str]]]]:
    """(pattern, {key: (value, where)}) in rcl's order; a later value of a key in the same
    pattern replaces the earlier one, as in rcl."""
    table: dict[str, dict[str, tuple[Any, str]]] = {}
    args = _ros_args(argv)
    for i, a in enumerate(args[:-1]):
        if a == "--params-file":
            path = args[i + 1]
            for name, section in load_mapping(path, "params file").items():
                name = name if str(name).startswith("/") else "/" + str(name)
                values = (section or {}).get("ros__parameters") or {}
                slot = table.setdefault(name, {})
                for key, value in values.items():
                    slot[key] = (value, f"{path} [{name}]")
        elif a in ("-p", "--param") and ":=" in args[i + 1]:
            key, text = args[i + 1].split(":=", 1)
            table.setdefault(SHARED, {})[key] = (yaml.safe_load(text), f"-p {args[i + 1]}")
    return list(table.items())


def sources(argv: list[str], fqn: str) -> dict[str, list[str]]:
    """key -> every place that set it for the node `fqn`, in the order rcl applies them (the
    last one is the value the node gets)."""
    out: dict[str, list[str]] = {}
    for pattern, values in entries(argv):
        if pattern_matches(pattern, fqn):
            for key, (_, where) in values.items():
                out.setdefault(key, []).append(where)
    return out


def report(argv: list[str], fqn: str, values: dict[str, Any]) -> tuple[str, list[str]]:
    """One log line `key=value (from where)` for the given keys, and a warning for each `-p`
    that a later-applied file section overrode."""
    found = sources(argv, fqn)
    parts, warnings = [], []
    for key, value in values.items():
        where = found.get(key, [])
        parts.append(f"{key}={value!r} ({where[-1] if where else 'default'})")
        for lost in where[:-1]:
            if lost.startswith("-p "):
                warnings.append(f"parameter '{key}': '{lost}' lost to {where[-1]} (rcl applies a node's "
                                "sections in the order they first appear: give the file's /** section last)")
    return "parameters: " + ", ".join(parts), warnings


def log(node, argv: list[str], keys) -> None:
    """Log where the node's key parameters came from (and warn about lost `-p`s)."""
    values = {k: node.get_parameter(k).value for k in keys}
    values = {k: list(v) if hasattr(v, "tolist") or isinstance(v, (list, tuple)) else v for k, v in values.items()}
    line, warnings = report(argv, node.get_fully_qualified_name(), values)
    node.get_logger().info(line)
    for w in warnings:
        node.get_logger().warning(w)
