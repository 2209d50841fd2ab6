"""What the repository holds: no tool output committed, and a config for the paper's own scale."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from gacc_ros.experiment import grid

pytestmark = [pytest.mark.fast]

ROOT = Path(__file__).resolve().parents[1]


def test_no_tool_output_is_committed():
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    assert not [p for p in tracked if Path(p).name in (".coverage", ".pytest_cache") or p.endswith(".pyc")]
    ignored = subprocess.run(["git", "check-ignore", ".coverage"], cwd=ROOT, capture_output=True, text=True)
    assert ignored.returncode == 0, "a new .coverage would be committed"


def test_the_paper_scale_grid_is_the_papers():
    cfg = grid.load_config(ROOT / "config" / "experiment_paper_scale.yaml")
    assert tuple(cfg.teams) == (50,) and cfg.params["epochs"] == 10 and cfg.params["iterations"] == 1000
    assert cfg.params["generations"] == 100 and len(cfg.specs()) == 6 * 10 * 20


def test_ci_starts_from_an_empty_kernel_cache_compiled_before_the_tests():
    script = (ROOT / ".ci" / "run").read_text()
    steps = [line.strip() for line in script.splitlines() if line.strip() and not line.lstrip().startswith("#")]
    at = lambda text: next(k for k, line in enumerate(steps) if text in line)  # noqa: E731
    assert 'NUMBA_CACHE_DIR="$(mktemp -d' in script and "export NUMBA_CACHE_DIR" in script
    assert at("export NUMBA_CACHE_DIR") < at("gacc compile") < at("make test")
