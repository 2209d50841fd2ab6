"""Hostile input on the experiment grid and its report, table-driven (docs/limits.md): a grid's
limits on its totals after cells expand, output and kept-results paths that would leave the
repository, a shaped start that is not there, and results tables that repeat rows, carry a
byte-order mark, claim more blocks than an environment holds, or are not UTF-8.

Every case runs the real CLI entry point in this process, from a working folder inside a
sandbox, and must give exit status 2, one stderr line naming the input, no traceback, no
"internal error", and leave the sandbox (every path's size, mtime and inode) as it was. The
ones that are not refusals (a corrupt done.json is run again) are below the table.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from gacc_ros.cli import main
from gacc_ros.experiment import grid
# the same assertions as the older table: exit 2, one line naming the input, no traceback, sandbox unchanged
from test_hostile_inputs import test_bad_input_is_refused_in_one_line as refused_in_one_line
from test_hostile_kept import rows_text, write_run

pytestmark = [pytest.mark.slow, pytest.mark.usefixtures("compiled_kernels")]

TINY = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "experiment_tiny.yaml").read_text())
ALL_METHODS = ["cone", "mesp", "ccga", "cone-1", "cone-2", "cone-3"]
ALL_ENVS = [str(e) for e in range(1, 11)]


def _grid(**over) -> str:
    return yaml.safe_dump({**TINY, **over})


GRIDS = {
    # each cell 60 000 runs, under the limit; together 120 000
    "g_cells_sum.yaml": _grid(methods=ALL_METHODS, envs=ALL_ENVS, teams=[4], runs=1000,
                              cells=[{}, {"teams": [5]}]),
    # the top level is small (4 robots x 1000); a cell's team of 1000 x 1000 genotypes is not
    "g_cell_genotypes.yaml": _grid(params={**TINY["params"], "genotypes_per_population": 1000},
                                   cells=[{}, {"teams": [1000]}]),
    "g_name_escape.yaml": _grid(name="../../escaped"),
    "g_name_deep.yaml": _grid(name="../../../../tmp/x"),
    "g_name_slash.yaml": _grid(name="a/b"),
    "g_name_dotdot.yaml": _grid(name=".."),
    "g_results_absolute.yaml": _grid(results="/tmp/kept"),
    "g_results_escape.yaml": _grid(results="docs/../../kept"),
    "g_shaped_escape.yaml": _grid(shaped="../shaped.json"),
    "g_shaped_missing.yaml": _grid(shaped="no_such_shaped.json"),
    "g_shaped_garbage.yaml": _grid(shaped="garbage_shaped.json"),
    "g_shaped_symlink_out.yaml": _grid(shaped="link_out/shaped.json"),
    "g_shaped_and_shaping.yaml": _grid(shaped="garbage_shaped.json", shaping={"generations": 1}),
    "g_seeding_unknown.yaml": _grid(seeding="by_method"),
    "g_results_file.yaml": _grid(results="a_file.txt"),
    "g_results_under_file.yaml": _grid(results="a_file.txt/kept"),
    "g_results_symlink_out.yaml": _grid(results="link_out/kept"),
    "g_out_in_results.yaml": _grid(results="kept_here"),
    "g_out_list.yaml": _grid(out=["a", "b"]),
    "g_tiny.yaml": _grid(),  # a good grid, for the flags that are not
}

HEAD = "method,env,team,run,seed,lifetime,lesioned,n_lesioned,placed,max_placeable\n"
BODY = "".join(f"{m},4,20,{r},{100 + r},{k},False,0,{3.0 + r + k},40\n"
               for m in ("cone", "ccga") for r in range(3) for k in range(2))
TABLES = {
    "t_rows_three_times.csv": (HEAD + BODY * 3).encode(),
    "t_one_row_twice.csv": (HEAD + BODY + BODY.splitlines(keepends=True)[4]).encode(),
    "t_bom.csv": b"\xef\xbb\xbf" + (HEAD + BODY).encode(),
    "t_placed_1e300.csv": (HEAD + BODY.replace(",3.0,40", ",1e300,40", 1)).encode(),
    "t_placed_above_env.csv": (HEAD + BODY.replace(",3.0,40", ",40.5,40", 1)).encode(),  # env 4 holds 40
    "t_non_utf8.csv": (HEAD + BODY).encode().replace(b"ccga", b"cc\xffga", 1),
}

CASES = [(f"grid:{name}", ["experiment", "--config", name, "--num-cpus", "1"], needle) for name, needle in (
    ("g_cells_sum.yaml", "add up to 120000 runs"),
    ("g_cell_genotypes.yaml", "1000 robots x 1000 genotypes"),
    ("g_name_escape.yaml", "'name' must be one plain folder name"),
    ("g_name_deep.yaml", "'name' must be one plain folder name"),
    ("g_name_slash.yaml", "'name'"),
    ("g_name_dotdot.yaml", "'name'"),
    ("g_results_absolute.yaml", "'results' must be a relative path"),
    ("g_results_escape.yaml", "'results' must be a relative path"),
    ("g_shaped_escape.yaml", "'shaped' must be a relative path"),
    ("g_shaped_missing.yaml", "no_such_shaped.json: no such shaped controller file"),
    ("g_shaped_garbage.yaml", "garbage_shaped.json"),
    ("g_shaped_symlink_out.yaml", "'shaped' link_out/shaped.json: leads outside the repository"),
    ("g_shaped_and_shaping.yaml", "'shaping' must then be null"),
    ("g_seeding_unknown.yaml", "'seeding' must be one of paired, per_method"),
    ("g_results_file.yaml", "'results' a_file.txt: a_file.txt is a file, not a folder"),
    ("g_results_under_file.yaml", "'results' a_file.txt/kept: a_file.txt is a file, not a folder"),
    ("g_results_symlink_out.yaml", "'results' link_out/kept: leads outside the repository"),
    ("g_out_list.yaml", "'out' must be a folder path (printable text), got ['a', 'b']"),
)] + [("grid:g_out_in_results.yaml", ["experiment", "--config", "g_out_in_results.yaml", "--out", "kept_here/out"],
       "kept_here/out: is inside the grid's 'results' folder kept_here"),
    ("grid:out_newline", ["experiment", "--config", "g_tiny.yaml", "--out", "runs/a\nb"], "--out 'runs/a\\nb': a folder name with a newline")] + [
    (f"report:{name}", ["report", name, "--out", "report_out"], needle) for name, needle in (
    ("t_rows_three_times.csv", "line 14 repeats line 2"),
    ("t_one_row_twice.csv", "line 14 repeats line 6"),
    ("t_bom.csv", "byte-order mark"),
    ("t_placed_1e300.csv", "1e+300 is above environment 4's most placeable blocks per epoch (40)"),
    ("t_placed_above_env.csv", "40.5 is above environment 4's most placeable"),
    ("t_non_utf8.csv", "t_non_utf8.csv: results table is not UTF-8"),
    ("kept_bad", "kept_bad/runs/cone/env4/team20/run00/rows.csv: results table is not UTF-8"),
    ("kept_twice", "kept_twice/runs/cone/env4/team20/run01/rows.csv: line 2, column 'run': 0 is not this run's 1"),
    ("kept_empty", "holds neither results.csv nor finished runs"),
    ("kept_ref_columns", "reference.csv: columns"),
    ("kept_ref_strategy", "reference.csv: line 2: unknown strategy 'H9 magic'"),
    ("kept_ref_nan", "reference.csv: line 2, column 'placed': 'nan' is not a finite number"),
)]

REF_HEAD = "env,team,strategy,waiters,placed,placed_sd,drops,zone_grips,capacity,blocks\n"
REFERENCES = {
    "kept_ref_columns": "env,team,placed\n4,20,3.0\n",
    "kept_ref_strategy": REF_HEAD + "4,20,H9 magic,0,3.0,0.1,0,0,40,40\n",
    "kept_ref_nan": REF_HEAD + "4,20,H1 dropper,0,nan,0.1,0,0,40,40\n",
}


def _kept(root: Path, runs: dict) -> None:
    """A kept results folder: {(method, run): rows.csv bytes, or None for the run's own good rows},
    each run's other files good (test_hostile_kept.write_run)."""
    for (method, run), data in runs.items():
        d = root / "runs" / method / "env4" / "team20" / f"run{run:02d}"
        write_run(d, {"method": method, "env": "4", "team": 20, "run": run, "seed": 100 + run},
                  {"generations": 2, "epochs": 2, "iterations": 1000}, 2)
        if data is not None:
            (d / "rows.csv").write_bytes(data)


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory):
    s = tmp_path_factory.mktemp("hostile_grid")
    work = s / "work" / "repo"  # the working folder: '../../escaped' would land in the sandbox
    work.mkdir(parents=True)
    for name, text in GRIDS.items():
        (work / name).write_text(text)
    for name, data in TABLES.items():
        (work / name).write_bytes(data)
    (work / "garbage_shaped.json").write_text("{not json")
    (work / "a_file.txt").write_text("a file, not a folder")
    (s / "outside").mkdir()
    (s / "outside" / "shaped.json").write_text("{not json")  # read, it would be refused as garbage: not reached
    (work / "link_out").symlink_to(s / "outside")
    _kept(work / "kept_bad", {("cone", 0): (HEAD + BODY).encode().replace(b"cone", b"co\xffne", 1)})
    run0 = rows_text({"method": "cone", "env": "4", "team": 20, "run": 0, "seed": 100},
                     {"generations": 2, "epochs": 2, "iterations": 1000}, 2)
    _kept(work / "kept_twice", {("cone", 0): None, ("cone", 1): run0.encode()})  # run 0's rows copied into run 1
    (work / "kept_empty" / "runs").mkdir(parents=True)
    for name, text in REFERENCES.items():  # a good kept folder whose reference table is not
        _kept(work / name, {("cone", 0): None})
        (work / name / "reference.csv").write_text(text)
    return s


@pytest.mark.parametrize("case, argv, needle", CASES, ids=[c[0] for c in CASES])
def test_hostile_grid_input_is_refused_in_one_line(sandbox, capsys, monkeypatch, tmp_path, case, argv, needle):
    monkeypatch.chdir(sandbox / "work" / "repo")
    refused_in_one_line(sandbox, capsys, monkeypatch, tmp_path, *case.split(":"), argv, needle)


def test_a_second_driver_on_one_out_is_refused(sandbox, capsys, monkeypatch, tmp_path):
    """While one `gacc experiment` holds OUT's lock, a second on the same OUT is refused in one
    line and writes nothing (the lock is the first driver's flock; here the test holds it)."""
    import fcntl
    import os

    work = sandbox / "work" / "repo"
    monkeypatch.chdir(work)
    held = work / "held_out"
    held.mkdir()
    fd = os.open(held / grid.LOCK_FILE, os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        refused_in_one_line(sandbox, capsys, monkeypatch, tmp_path, "grid", "lock",
                            ["experiment", "--config", "g_tiny.yaml", "--out", "held_out", "--num-cpus", "1"],
                            "held_out: another gacc experiment is running on this folder")
    finally:
        os.close(fd)


def test_every_table_and_grid_file_is_a_case():
    named = {a for c in CASES for a in c[1]}
    assert set(GRIDS) | set(TABLES) <= named


# ---------------------------------------------------------------- not refusals: run again

def _spec() -> grid.GridRun:
    return grid.GridRun("cone", "1", 4, 0, grid.paired_seed(0, "1", 4, 0))


def _finished(d: Path, spec: grid.GridRun) -> None:
    d.mkdir(parents=True, exist_ok=True)
    grid.write_csv(d / grid.ROWS, [{c: 0 for c in grid.columns()}], grid.columns())
    (d / grid.MARKER).write_text(json.dumps({"spec": {"method": spec.method, "env": spec.env, "team": spec.team,
                                                      "run": spec.run, "seed": spec.seed}}))


@pytest.mark.parametrize("damage, why", [
    (lambda d: (d / grid.MARKER).write_text("{not json"), "not a readable run marker"),
    (lambda d: (d / grid.MARKER).write_bytes(b"\xff\xfe"), "not a readable run marker"),
    (lambda d: (d / grid.MARKER).write_text("[1, 2]"), "not a readable run marker"),
    (lambda d: (d / grid.MARKER).write_text('{"spec": {"method": "ccga"}}'), "records another run"),
    (lambda d: (d / grid.ROWS).write_bytes(b"method,env\xff\n"), "not UTF-8"),
    (lambda d: (d / grid.ROWS).write_text("a,b\n1,2\n"), "lacks column method"),
    (lambda d: (d / grid.ROWS).unlink(), "rows.csv"),
])
def test_an_untrusted_marker_is_not_a_finished_run(tmp_path, damage, why):
    spec = _spec()
    d = tmp_path / "run"
    _finished(d, spec)
    assert grid.run_state(d, spec) == (True, None)
    damage(d)
    done, reason = grid.run_state(d, spec)
    assert not done and why in reason, reason
    assert grid.run_state(tmp_path / "never_ran", spec) == (False, None)
