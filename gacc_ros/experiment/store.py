"""A grid's small results kept in the repository, so that a grid longer than one working
session resumes from a fresh clone (grid config key `results`, docs/experiments.md).

Each finished run's small files go to RESULTS/runs/<method>/env<E>/team<N>/run<R>/ as the run
finishes: its results rows (rows.csv), per-robot test-phase rows (robots.csv), fittest team
(best_team.json), generation log (generations.jsonl) and done.json. No checkpoints, no bags.
`gacc experiment` counts a run kept there as done and copies its files into OUT.

A run folder appears whole: the files are written into a hidden sibling (`.partial-*`) that is
then renamed into place, so a commit taken at any moment (scripts/commit_grid_results.sh) never
holds half a run; done.json is copied last in either direction.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from gacc_ros.evolution.rundir import BEST_TEAM, DONE as MARKER, LOG, ROBOTS, ROWS
from gacc_ros.io.atomic import write_atomic

SMALL = (ROWS, ROBOTS, BEST_TEAM, LOG)  # then MARKER
PARTIAL = ".partial-"


def _copy(src: Path, dst: Path) -> None:
    """Each small file's bytes, read bounded and never through a symbolic link (a kept run's
    files were checked by analysis.kept.check_run; a link swapped in since is not followed)."""
    from gacc_ros.validation.files import read_bytes

    for name in SMALL + (MARKER,):
        path = src / name
        if path.is_file() and not path.is_symlink():
            write_atomic(dst / name, read_bytes(path, "kept run file"))


def publish(run_dir: Path, kept_dir: Path) -> Path:
    """Write a finished run's small files from its run folder to its folder in the results folder."""
    run_dir, kept_dir = Path(run_dir), Path(kept_dir)
    kept_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = kept_dir.parent / f"{PARTIAL}{kept_dir.name}-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    _copy(run_dir, tmp)
    if kept_dir.exists():
        shutil.rmtree(kept_dir)  # an untrusted copy; a kill right here leaves the run not kept, never half kept
    os.replace(tmp, kept_dir)
    return kept_dir


def restore(kept_dir: Path, run_dir: Path) -> None:
    """Copy a kept run's small files into its run folder in OUT (done.json last)."""
    Path(run_dir).mkdir(parents=True, exist_ok=True)
    _copy(Path(kept_dir), Path(run_dir))
