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


MAX_NAME = 100  # characters of a node name or a namespace (interface.parameters.MAX_NAME)
ROS_NAME = r"[A-Za-z_][A-Za-z0-9_]*"


def processes(data: dict) -> list[tuple[str, str]]:
    """(node name, executable) for each process section, in file order; a node name that is no
    ROS name (a space, a '/') is refused here rather than by rcl in the child."""
    out = []
    for section in data:
        name = node_name(str(section))
        if name is None:
            continue
        if len(name) > MAX_NAME or not re.fullmatch(ROS_NAME, name):
            raise ConfigError(f"section '{str(section)[:MAX_NAME]}': '{name[:MAX_NAME]}' is not a node name "
                              f"(letters, digits, _; no leading digit; at most {MAX_NAME} characters)")
        exe = next((e for prefix, e in EXECUTABLES if name.startswith(prefix)), None)
        if exe is None:
            raise ConfigError(f"section '{section}' is not world*, controller* or evolution_manager*")
        out.append((name, exe))
    if not out:
        raise ConfigError("no process section (world*, controller* or evolution_manager*): nothing to start")
    return out


def effective(data: dict, fqn: str, key: str, default):
    """The value of `key` a node `fqn` gets from the file's sections (rcl applies the matching
    sections in file order, a later one replacing an earlier one's value)."""
    from gacc_ros.nodes.param_sources import pattern_matches

    value = default
    for section, body in data.items():
        values = (body or {}).get("ros__parameters") or {}
        if key in values and pattern_matches(str(section), fqn):
            value = values[key]
    return value


def check_robots(data: dict, procs: list[tuple[str, str]], ns: str = "") -> None:
    """Each robot of the team is run by one controller at most, and every controller's
    robot_ids are robots of the team (0 .. robots - 1, the world's `robots`)."""
    worlds = [n for n, exe in procs if exe == "world_node"]
    robots = effective(data, f"{ns}/{worlds[0]}", "robots", 3) if worlds else None
    owner: dict[int, str] = {}
    for name, exe in procs:
        if exe != "controller_node":
            continue
        for rid in effective(data, f"{ns}/{name}", "robot_ids", [0]):
            if rid in owner:
                raise ConfigError(f"robot {rid} is in the robot_ids of both {owner[rid]} and {name}")
            if robots is not None and not 0 <= rid < robots:
                raise ConfigError(f"{name}: robot_ids holds {rid}, beyond the team of {robots} robots (0-{robots - 1})")
            owner[rid] = name


def namespace(ns: str) -> str:
    """`teamA`, `/teamA/` -> `/teamA`; empty or `/` -> `` (the root namespace). ConfigError if a
    token is no ROS name (letters, digits, underscores, not starting with a digit)."""
    ns = ns.strip().strip("/")
    if len(ns) > MAX_NAME:
        raise ConfigError(f"namespace of {len(ns)} characters, more than the limit of {MAX_NAME}")
    bad = [t for t in ns.split("/") if not re.fullmatch(ROS_NAME, t)] if ns else []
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
