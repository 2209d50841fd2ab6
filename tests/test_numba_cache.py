"""The kernels' cache is shared by every clone of the same sources on a machine: a function
compiled in one clone is loaded, not compiled, in another at another path with other mtimes."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

from tests.generated_msgs import ROOT

CALL = ("import json, gacc_ros, gacc_ros.control.rng as r; r.uniform(3, 4); "
        "s = r.uniform.stats; print(json.dumps([sum(s.cache_hits.values()), sum(s.cache_misses.values())]))")


def _clone(where):
    shutil.copytree(ROOT / "gacc_ros", where / "gacc_ros", ignore=shutil.ignore_patterns("__pycache__"))
    return where


def _hits_misses(clone, cache) -> list[int]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env.update(PYTHONPATH=str(clone), XDG_CACHE_HOME=str(cache))
    out = subprocess.run([sys.executable, "-c", CALL], capture_output=True, text=True, env=env, cwd=clone, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_a_second_clone_loads_what_the_first_compiled(tmp_path):
    first, second = _clone(tmp_path / "a"), _clone(tmp_path / "b")
    os.utime(second / "gacc_ros" / "control" / "rng.py", (1e9, 1e9))  # another mtime too
    cache = tmp_path / "cache"
    assert _hits_misses(first, cache) == [0, 1]  # compiled
    assert _hits_misses(second, cache) == [1, 0]  # loaded
    (second / "gacc_ros" / "control" / "rng.py").write_text(
        (second / "gacc_ros" / "control" / "rng.py").read_text().replace("0x9E3779B97F4A7C15", "0x9E3779B97F4A7C17"))
    assert _hits_misses(second, cache)[1] == 1  # changed sources compile afresh
