"""The processes of a graph params file, as `gacc graph` and launch/gacc_graph.launch.py start
them (no ROS imported here, so the launch file and the cli share it).

A section `world*`, `controller*` or `evolution_manager*` (or the same name under `/**/`, which
matches it in any namespace) is one process of world_node, controller_node or
evolution_manager, its node name the section's last name; `/**` and other wildcards hold
parameters only.
"""

from __future__ import annotations

import re

from gacc_ros.errors import ConfigError

EXECUTABLES = (("world", "world_node"), ("controller", "controller_node"), ("evolution_manager", "evolution_manager"))


def node_name(section: str) -> str | None:
    """The node a section names, or None for a parameters-only wildcard (`/**`, `/**/*`)."""
    name = section[len("/**/"):] if section.startswith("/**/") else section
    if name.startswith("/") or "*" in name or not name:
        return None
    return name


def processes(data: dict) -> list[tuple[str, str]]:
    """(node name, executable) for each process section, in file order."""
    out = []
    for section in data:
        name = node_name(section)
        if name is None:
            continue
        exe = next((e for prefix, e in EXECUTABLES if name.startswith(prefix)), None)
        if exe is None:
            raise ConfigError(f"section '{section}' is not world*, controller* or evolution_manager*")
        out.append((name, exe))
    return out


def namespace(ns: str) -> str:
    """`teamA`, `/teamA/` -> `/teamA`; empty or `/` -> `` (the root namespace). ConfigError if a
    token is no ROS name (letters, digits, underscores, not starting with a digit)."""
    ns = ns.strip().strip("/")
    bad = [t for t in ns.split("/") if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", t)] if ns else []
    if bad:
        raise ConfigError(f"namespace '{ns}': '{bad[0]}' is not a ROS name (letters, digits, _; no leading digit)")
    return f"/{ns}" if ns else ""


def ros_args(name: str, params_file: str, ns: str = "", use_sim_time: bool = False) -> list[str]:
    """The --ros-args of one process: the params file, then the node name, the namespace and
    use_sim_time (after the file, so it wins; with a namespace the clock is the namespace's
    /clock, which the world publishes there)."""
    ns = namespace(ns)
    args = ["--ros-args", "--params-file", params_file, "-r", f"__node:={name}"]
    if ns:
        args += ["-r", f"__ns:={ns}"]
    if use_sim_time:
        args += ["-p", "use_sim_time:=true"] + (["-r", f"/clock:={ns}/clock"] if ns else [])
    return args
