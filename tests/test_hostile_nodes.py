"""Hostile node arguments, table-driven (docs/limits.md, "Node arguments"): a `--ros-args` that
rcl refuses (an unclosed `-p` list, a remapped node name that is no name, a 10 kB namespace, a
log level that does not exist) and a `-p` value with a YAML tag, which rcl takes but is no
plain value. Every node process (nodes/entry.py) prints one line naming the argument and exits
2: no RCLError or yaml traceback, no rcl log line beside it.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

pytestmark = [pytest.mark.slow]

NODES = ("world_node", "controller_node", "evolution_manager", "robot_controller", "standin_robot")
BAD = {
    "unclosed_list": (["-p", "robot_ids:=[0,"], "-p 'robot_ids:=[0,': not a plain YAML value"),
    "tagged_value": (["-p", "robot_ids:=!!python/tuple [1]"], "-p 'robot_ids:=!!python/tuple [1]': not a plain"),
    "bad_node_name": (["-r", "__node:=bad-name"], "--ros-args: failed to initialize rcl: Couldn't parse remap rule: "
                                                  "'-r __node:=bad-name'"),
    "namespace_10kb": (["-r", "__ns:=/" + "a" * 10_000], "--ros-args: error creating node: invalid node namespace"),
    "log_level": (["--log-level", "bogus"], "--ros-args: failed to initialize rcl: Couldn't parse log level"),
}
# the world's own parameter with a form: a -p value is checked as a params file's is
WORLD_ONLY = {"frame_prefix_slash": (["-p", "frame_prefix:=/teamA/"], "parameter 'frame_prefix' must be empty or names")}
# every case on two nodes; the first and the last on every node (all share nodes/entry.py)
CASES = [(n, c) for n in ("world_node", "standin_robot") for c in BAD] + [
    (n, c) for n in NODES if n not in ("world_node", "standin_robot") for c in ("unclosed_list", "namespace_10kb")] + [
    ("world_node", c) for c in WORLD_ONLY]
BAD.update(WORLD_ONLY)


@pytest.mark.parametrize("node, case", CASES, ids=[f"{n}-{c}" for n, c in CASES])
def test_bad_ros_args_are_one_line_and_exit_2(ros_subprocess_env, node, case):
    args, needle = BAD[case]
    res = subprocess.run([sys.executable, "-m", f"gacc_ros.nodes.{node}", "--ros-args", *args],
                         env=ros_subprocess_env, capture_output=True, text=True, timeout=120)
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2, res.stderr[-2000:]
    assert len(lines) == 1, res.stderr[-2000:]
    assert "Traceback" not in res.stderr and lines[0].startswith(f"{node}: error: "), lines[0]
    assert needle in lines[0] and len(lines[0]) < 600, lines[0][:600]
