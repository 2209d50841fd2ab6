"""Hostile input to the scripts, table-driven (docs/limits.md, "Scripts"):
scripts/commit_grid_results.sh given folder names that git would read as pathspec magic or
globs (`k*`, `:(top)`, `:!k`, `k[1]`) commits that folder and nothing else; and
scripts/measure_tiled_teams.py refuses each bad argument or file in one line, exit 2, before it
prints anything (no table header, no NaN rows, no traceback).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gacc_ros.io import weights as wio

pytestmark = [pytest.mark.fast]

ROOT = Path(__file__).resolve().parents[1]
COMMIT = ROOT / "scripts" / "commit_grid_results.sh"
MEASURE = ROOT / "scripts" / "measure_tiled_teams.py"
GIT_ENV = {**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
           "GIT_COMMITTER_EMAIL": "t@t", "GIT_CONFIG_GLOBAL": os.devnull, "GIT_CONFIG_NOSYSTEM": "1"}
FOLDERS = ("k*", ":(top)", ":!k", "k[1]", "k", "kother", "k1")


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=repo, env=GIT_ENV, check=True, capture_output=True, text=True).stdout


@pytest.mark.parametrize("name", ["k*", ":(top)", ":!k", "k[1]"])
def test_commit_grid_results_commits_the_named_folder_only(tmp_path, name):
    repo = tmp_path / "repo"
    repo.mkdir()
    _git(repo, "init", "-q")
    (repo / "README").write_text("x\n")
    _git(repo, "add", "README")
    _git(repo, "commit", "-qm", "start")
    for folder in FOLDERS:
        (repo / folder / "runs").mkdir(parents=True)
        (repo / folder / "runs" / "done.json").write_text("{}\n")
    (repo / name / ".partial-run00-1").mkdir()
    (repo / name / ".partial-run00-1" / "rows.csv").write_text("half\n")
    (repo / "README").write_text("changed\n")
    res = subprocess.run(["bash", str(COMMIT), "--once", name], cwd=repo, env=GIT_ENV, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    committed = _git(repo, "show", "--name-only", "--format=", "HEAD").split("\n")
    assert sorted(f for f in committed if f) == [f"{name}/runs/done.json"]
    left = _git(repo, "status", "--porcelain", "--untracked-files=all", "-z").split("\0")
    assert " M README" in left and f"?? {name}/.partial-run00-1/rows.csv" in left
    assert all(f"?? {f}/runs/done.json" in left for f in FOLDERS if f != name)


# ---------------------------------------------------------------- measure_tiled_teams.py

def _kept(root: Path) -> None:
    d = root / "runs" / "cone" / "env9" / "team20" / "run00"
    d.mkdir(parents=True)
    wio.save_team(d / "best_team.json", np.zeros((20, 4, 24)),
                  {"method": "cone", "env": "9", "generation": 0, "seed": 0, "fitness": 0.0})


def _nan_team(root: Path) -> None:
    p = root / "runs" / "cone" / "env9" / "team20" / "run00" / "best_team.json"
    doc = json.loads(p.read_text())
    doc["weights"][0][0][0] = float("nan")
    p.write_text(json.dumps(doc))


def _fifo_team(root: Path) -> None:
    p = root / "runs" / "cone" / "env9" / "team20" / "run00" / "best_team.json"
    p.unlink()
    os.mkfifo(p)


MEASURES = {  # name -> (arguments after the folder, damage of the kept folder, what the line names)
    "missing_folder": (["no_such"], None, "no_such: no such results folder"),
    "unknown_method": (["--methods", "conex"], None, "--methods: unknown method 'conex'"),
    "method_without_runs": (["--methods", "ccga"], None, "--methods ccga: no best_team.json under"),
    "team_zero": (["--teams", "0"], None, "--teams: 0 is not a team size in [1, 1000]"),
    "team_huge": (["--teams", "100000000"], None, "--teams: 100000000 is not a team size in [1, 1000]"),
    "lifetimes_zero": (["--lifetimes", "0"], None, "argument --lifetimes: 0 must be in [1, 10000]"),
    "lifetimes_negative": (["--lifetimes", "-3"], None, "argument --lifetimes: -3 must be in [1, 10000]"),
    "lifetimes_times_team": (["--lifetimes", "10000", "--teams", "1000"], None,
                             "10000 lifetimes x 1000 robots = 10000000 robot-lifetimes, more than the limit"),
    "unknown_env": (["--env", "77"], None, "--env: unknown environment '77'"),
    "epochs_zero": (["--epochs", "0"], None, "--epochs: 'epochs' = 0 is outside"),
    "nan_team": ([], _nan_team, "best_team.json"),
    "fifo_team": ([], _fifo_team, "best_team.json: is not a regular file"),
}


@pytest.mark.parametrize("name", list(MEASURES))
def test_measure_tiled_teams_refuses_bad_input_in_one_line(tmp_path, name):
    args, damage, needle = MEASURES[name]
    _kept(tmp_path / "kept")
    if damage:
        damage(tmp_path / "kept")
    folder = [] if args[:1] == ["no_such"] else ["kept"]
    res = subprocess.run([sys.executable, str(MEASURE), *folder, "--env", "9", "--teams", "20", "--methods", "cone",
                          "--lifetimes", "1", *args], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2, (res.stdout, res.stderr[-2000:])
    assert res.stdout == "", res.stdout
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr[-2000:]
    assert needle in lines[0], lines[0]
