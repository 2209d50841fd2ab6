"""The kernels' cache is shared by every clone of the same sources on a machine: a function
compiled in one clone is loaded, not compiled, in another at another path with other mtimes."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest

from tests.generated_msgs import ROOT

pytestmark = [pytest.mark.slow]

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


def test_gacc_compile_leaves_nothing_to_compile(tmp_path, ros_subprocess_env):
    """From an empty cache (a new machine, or .ci/run), `gacc compile` compiles what the
    commands then only load: an evolution recorded to a bag and the pymunk world compile nothing.
    Under .ci/run, which has just run `gacc compile` into an empty cache of its own, the cache is
    a copy of what that left (GACC_FRESH_KERNEL_CACHE), so CI compiles every kernel once."""
    cache = tmp_path / "cache"
    gacc = [sys.executable, "-m", "gacc_ros.cli"]
    env = {**ros_subprocess_env, "NUMBA_CACHE_DIR": str(cache)}
    fresh = os.environ.get("GACC_FRESH_KERNEL_CACHE")
    if fresh:
        shutil.copytree(fresh, cache)
    else:
        cache.mkdir()
        out = subprocess.run(gacc + ["compile"], capture_output=True, text=True, env=env, timeout=1800)
        assert out.returncode == 0, out.stderr
        assert out.stdout.splitlines()[-1].startswith("gacc compile: all kernels compiled or loaded in "), out.stdout
    files = sorted(p.relative_to(cache) for p in cache.rglob("*.nb[ic]"))  # one .nbc a compiled signature
    assert files
    for argv in (["evolve", "--method", "ccga", "--env", "2", "--team", "3", "--generations", "2", "--population", "6",
                  "--epochs", "1", "--iterations", "30", "--out", str(tmp_path / "run")],
                 ["simulate", "--env", "3", "--team", "4", "--iterations", "30", "--epochs", "1"]):
        run = subprocess.run(gacc + argv, capture_output=True, text=True, env=env, timeout=600)
        assert run.returncode == 0, run.stderr
        assert "gacc: compiling" not in run.stderr, run.stderr
    assert sorted(p.relative_to(cache) for p in cache.rglob("*.nb[ic]")) == files  # nothing compiled again
