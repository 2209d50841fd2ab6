"""What the repository holds: no tool output committed, and a config for the paper's own scale."""

from __future__ import annotations

import subprocess
from pathlib import Path

from gacc_ros.experiment import grid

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
