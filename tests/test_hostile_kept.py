"""Hostile kept results, table-driven (docs/limits.md, "Kept results"): run folders whose files
are garbage, another run's, another grid's, unbounded (a FIFO, a sparse giant, 10 000 columns),
not finite, or symbolic links out of the folder; grid.json files a report cannot plan from; and
reference tables with values out of range.

`gacc report DIR` refuses each in one line (exit 2, nothing written; the assertions of
tests/test_hostile_inputs.py). `gacc experiment` does not refuse a kept run it cannot trust: it
runs it again, so there the table is of `grid.run_state` with the grid's fingerprint, which must
say why (and a good run must pass, so each damage is what fails).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np
import pytest
import yaml

from gacc_ros.analysis import kept
from gacc_ros.experiment import grid
from gacc_ros.io import weights as wio
from test_hostile_inputs import test_bad_input_is_refused_in_one_line as refused_in_one_line

pytestmark = [pytest.mark.slow]

TINY = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "experiment_tiny.yaml").read_text())
RUN_HEAD = ["method", "env", "team", "run", "seed", "generations", "epochs", "iterations", "lifetime", "lesioned",
            "n_lesioned", "placed", "max_placeable"]


def rows_text(spec: dict, params: dict, lifetimes: int, lesioned=(False,), head=RUN_HEAD) -> str:
    """rows.csv of one run: one row per test lifetime and lesion state."""
    lines = [",".join(head)]
    for les in lesioned:
        for k in range(lifetimes):
            cell = {**spec, **params, "lifetime": k, "lesioned": les, "n_lesioned": 0, "placed": 3.0 + k,
                    "max_placeable": 40}
            lines.append(",".join(str(cell[c]) for c in head))
    return "\n".join(lines) + "\n"


def write_run(d: Path, spec: dict, params: dict, lifetimes: int, grid_dict: dict | None = None,
              lesioned=(False,)) -> None:
    """A finished run folder that passes analysis.kept.check_run (and grid_dict's digest)."""
    d.mkdir(parents=True, exist_ok=True)
    (d / kept.ROWS).write_text(rows_text(spec, params, lifetimes, lesioned))
    (d / kept.ROBOTS).write_text("lesioned,robot,S\nFalse,0,0.1\n")
    gens = params["generations"]
    (d / kept.LOG).write_text("".join(json.dumps({"generation": g, "best": 1.0 + g, "best_ever": 1.0 + g}) + "\n"
                                      for g in range(gens)))
    team = np.random.default_rng(spec["run"]).uniform(-1, 1, (spec["team"], 4, 24))
    wio.save_team(d / kept.BEST, team, {"method": spec["method"], "env": spec["env"], "generation": gens - 1,
                                        "seed": spec["seed"], "fitness": 1.0})
    marker = {"spec": spec, "generations": gens, **({"grid": kept.grid_digest(grid_dict)} if grid_dict else {})}
    (d / kept.MARKER).write_text(json.dumps(marker))


PARAMS = {"generations": 3, "epochs": 2, "iterations": 1000, "genotypes_per_population": 10}
GRID = {"name": "k", "methods": ["cone", "ccga"], "envs": ["4"], "teams": [20], "runs": 2, "seed": 0,
        "test_lifetimes": 2, "lesion_methods": [], "cpus_per_run": 1, "shaping": None, "params": PARAMS}


def good_kept(root: Path, grid_dict: dict = GRID) -> None:
    """A kept results folder that gacc report accepts: grid.json and its runs."""
    root.mkdir(parents=True)
    (root / grid.GRID_FILE).write_text(json.dumps(grid_dict))
    for method in grid_dict["methods"]:
        for run in range(grid_dict["runs"]):
            spec = {"method": method, "env": "4", "team": 20, "run": run, "seed": 100 + run}
            write_run(root / "runs" / method / "env4" / "team20" / f"run{run:02d}", spec, grid_dict["params"],
                      grid_dict["test_lifetimes"], grid_dict)


RUN0 = "runs/cone/env4/team20/run00"
RUN1 = "runs/cone/env4/team20/run01"
REF_HEAD = "env,team,strategy,waiters,placed,placed_sd,drops,zone_grips,capacity,blocks\n"


def _fifo(p: Path) -> None:
    p.unlink()
    os.mkfifo(p)


def _sparse(p: Path, size: int) -> None:
    with open(p, "r+b") as fh:
        fh.truncate(size)


def _nan_gene(p: Path) -> None:
    doc = json.loads(p.read_text())
    doc["weights"][0][0][0] = float("nan")
    p.write_text(json.dumps(doc))


def _grid_json(root: Path, **over) -> None:
    g = {**json.loads((root / grid.GRID_FILE).read_text()), **over}
    (root / grid.GRID_FILE).write_text(json.dumps({k: v for k, v in g.items() if v is not DROP}))


DROP = object()

# name -> (damage of a good kept folder, what the one line names)
DAMAGES = {
    "marker_garbage": (lambda r: (r / RUN0 / "done.json").write_text("{not json"), f"{RUN0}/done.json: not a readable"),
    "marker_copied": (lambda r: (r / RUN1 / "done.json").write_bytes((r / RUN0 / "done.json").read_bytes()),
                      f"{RUN1}/done.json: records another run"),
    "rows_other_run": (lambda r: (r / RUN0 / "rows.csv").write_bytes((r / RUN1 / "rows.csv").read_bytes()),
                       f"{RUN0}/rows.csv: line 2, column 'run': 1 is not this run's 0"),
    "env_renamed": (lambda r: (r / "runs/cone/env4").rename(r / "runs/cone/env9"),
                    "runs/cone/env9/team20/run00/done.json: records another run"),
    "rows_other_grid": (lambda r: (r / RUN0 / "rows.csv").write_text((r / RUN0 / "rows.csv").read_text()
                                                                    .replace(",1000,", ",40,")),
                        "column 'iterations': '40' is not the grid's 1000 (a run of another grid)"),
    "rows_header_only": (lambda r: (r / RUN0 / "rows.csv").write_text(",".join(RUN_HEAD) + "\n"),
                         "results table has a header but no rows"),
    "rows_one_lifetime": (lambda r: (r / RUN0 / "rows.csv").write_text(
        "".join((r / RUN0 / "rows.csv").read_text().splitlines(keepends=True)[:2])),
        "holds 1 unlesioned test lifetimes, the grid's run 2"),
    "rows_10000_columns": (lambda r: (r / RUN0 / "rows.csv").write_text(
        ",".join(RUN_HEAD + [f"x{i}" for i in range(10_000)]) + "\n"), "10013 columns, more than the limit of 1000"),
    "rows_bom": (lambda r: (r / RUN0 / "rows.csv").write_bytes(b"\xef\xbb\xbf" + (r / RUN0 / "rows.csv").read_bytes()),
                 "byte-order mark"),
    "log_nan": (lambda r: (r / RUN0 / "generations.jsonl").write_text('{"generation": 0, "best": NaN}\n'),
                "generations.jsonl: line 1: NaN is not a finite number"),
    "log_fifo": (lambda r: _fifo(r / RUN0 / "generations.jsonl"), "generations.jsonl: not a plain file"),
    "log_dev_zero": (lambda r: ((r / RUN0 / "generations.jsonl").unlink(),
                                (r / RUN0 / "generations.jsonl").symlink_to("/dev/zero")),
                     "generations.jsonl: not a plain file"),
    "log_huge": (lambda r: _sparse(r / RUN0 / "generations.jsonl", 5 << 30), "more than the limit of"),
    "log_short": (lambda r: (r / RUN0 / "generations.jsonl").write_text('{"generation": 0, "best": 1.0}\n'),
                  "holds 1 generations, done.json 3"),
    "best_nan": (lambda r: _nan_gene(r / RUN0 / "best_team.json"), "best_team.json"),
    "best_symlink_out": (lambda r: ((r / RUN0 / "best_team.json").unlink(),
                                    (r / RUN0 / "best_team.json").symlink_to("/etc/hostname")),
                         "best_team.json: not a plain file"),
    "best_sparse_3gb": (lambda r: _sparse(r / RUN0 / "best_team.json", 3 << 30), "more than the limit of"),
    "team_folder_x": (lambda r: (r / "runs/cone/env4/team20").rename(r / "runs/cone/env4/teamX"),
                      "teamX/run00: not a run folder"),
    "run_not_planned": (lambda r: write_run(r / "runs/cone/env4/team20/run02",
                                            {"method": "cone", "env": "4", "team": 20, "run": 2, "seed": 102},
                                            PARAMS, 2, GRID),
                        "run02/rows.csv: holds run 2 of cone in environment 4 at team 20, which grid.json beside "
                        "it does not plan"),
    "table_not_planned": (lambda r: (r / "results.csv").write_text((r / RUN0 / "rows.csv").read_text()
                                                                   .replace("cone,", "mesp,")),
                          "results.csv: holds run 0 of mesp in environment 4 at team 20, which grid.json"),
    "grid_no_methods": (lambda r: _grid_json(r, methods=DROP), "grid.json: 'methods' must be a non-empty list"),
    "grid_params_list": (lambda r: _grid_json(r, params=[1, 2]), "grid.json: 'params' must be a mapping"),
    "grid_methods_int": (lambda r: _grid_json(r, methods=3), "grid.json: 'methods' must be a non-empty list"),
    "grid_runs_1e12": (lambda r: _grid_json(r, runs=10**12), "grid.json: 'runs' must be a whole number in [1, 1000]"),
    "grid_params_lacking": (lambda r: _grid_json(r, params={"epochs": 2}), "grid.json: params 'generations' must be"),
    "grid_name_list": (lambda r: _grid_json(r, name=["a"]), "grid.json: 'name' must be text"),
    "grid_digest_other": (lambda r: _grid_json(r, seed=5), "run00/done.json: records another grid"),
    "ref_placed_1e300": (lambda r: (r / "reference.csv").write_text(REF_HEAD + "4,20,H1 dropper,0,1e300,0,0,0,40,40\n"),
                         "reference.csv: line 2, column 'placed': 1e+300 is above environment 4's"),
    "ref_unknown_env": (lambda r: (r / "reference.csv").write_text(REF_HEAD + "77,20,H1 dropper,0,3,0,0,0,40,40\n"),
                        "reference.csv: line 2: unknown environment '77'"),
    "ref_text_number": (lambda r: (r / "reference.csv").write_text(REF_HEAD + "4,20,H1 dropper,0,3,lots,0,0,40,40\n"),
                        "reference.csv: line 2, column 'placed_sd': 'lots' is not a finite number >= 0"),
}


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory):
    s = tmp_path_factory.mktemp("hostile_kept")
    good_kept(s / "good")
    for name, (damage, _) in DAMAGES.items():
        good_kept(s / name)
        damage(s / name)
    return s


def test_a_good_kept_folder_is_reported(sandbox, tmp_path, capsys):
    from gacc_ros.cli import main

    assert main(["report", str(sandbox / "good"), "--out", str(tmp_path / "rep")]) == 0, capsys.readouterr().err
    assert (tmp_path / "rep" / "report.md").is_file()


@pytest.mark.parametrize("name", list(DAMAGES))
def test_a_kept_folder_that_is_not_trusted_is_refused_in_one_line(sandbox, capsys, monkeypatch, tmp_path, name):
    argv = ["report", str(sandbox / name), "--out", str(sandbox / name / "report_out")]
    refused_in_one_line(sandbox, capsys, monkeypatch, tmp_path, "kept", name, argv, DAMAGES[name][1])


# ---------------------------------------------------------------- gacc experiment: run again, never merge

def _tiny(**over) -> grid.GridConfig:
    return grid.parse_config({**TINY, "lesion_methods": [], "test_lifetimes": 2, **over}, "tiny.yaml")


def _kept_run(tmp_path: Path, cfg: grid.GridConfig) -> tuple[Path, grid.GridRun, dict]:
    want = grid.fingerprint(cfg)
    s = cfg.specs()[0]
    d = s.directory(tmp_path / "kept")
    write_run(d, {"method": s.method, "env": s.env, "team": s.team, "run": s.run, "seed": s.seed},
              cfg.params, cfg.test_lifetimes, want)
    return d, s, want


def _other_params(d: Path, tmp_path: Path, cfg: grid.GridConfig) -> None:
    """The run's files as a grid of half the iterations wrote them (and its done.json's digest)."""
    other = _tiny(params={**TINY["params"], "iterations": cfg.params["iterations"] // 2})
    s = cfg.specs()[0]
    write_run(d, {"method": s.method, "env": s.env, "team": s.team, "run": s.run, "seed": s.seed},
              other.params, other.test_lifetimes, grid.fingerprint(other))


RESTORES = {
    "other_params": (_other_params, "records another grid"),
    "other_params_no_digest": (lambda d, t, c: (_other_params(d, t, c), (d / "done.json").write_text(
        json.dumps({k: v for k, v in json.loads((d / "done.json").read_text()).items() if k != "grid"}))),
        "is not the grid's"),
    "header_only": (lambda d, t, c: (d / "rows.csv").write_text((d / "rows.csv").read_text().splitlines()[0] + "\n"),
                    "header but no rows"),
    "bom": (lambda d, t, c: (d / "rows.csv").write_bytes(b"\xef\xbb\xbf" + (d / "rows.csv").read_bytes()),
            "byte-order mark"),
    "another_runs_rows": (lambda d, t, c: (d / "rows.csv").write_text((d / "rows.csv").read_text().replace(
        f",{c.specs()[0].seed},", ",12345,")), "column 'seed'"),
    "best_nan": (lambda d, t, c: _nan_gene(d / "best_team.json"), "best_team.json"),
    "best_symlink": (lambda d, t, c: ((t / "outside.json").write_bytes((d / "best_team.json").read_bytes()),
                                      (d / "best_team.json").unlink(),
                                      (d / "best_team.json").symlink_to(t / "outside.json")), "not a plain file"),
    "best_sparse": (lambda d, t, c: _sparse(d / "best_team.json", 3 << 30), "more than the limit of"),
    "log_fifo": (lambda d, t, c: _fifo(d / "generations.jsonl"), "not a plain file"),
}


@pytest.mark.parametrize("name", list(RESTORES))
def test_a_kept_run_that_is_not_trusted_runs_again(tmp_path, name):
    cfg = _tiny()
    d, s, want = _kept_run(tmp_path, cfg)
    assert grid.run_state(d, s, want) == (True, None)
    damage, why = RESTORES[name]
    damage(d, tmp_path, cfg)
    done, reason = grid.run_state(d, s, want)
    assert not done and why in reason, reason
    assert "\n" not in reason


def test_the_fingerprint_digest_covers_every_parameter():
    """A parameter nobody named here still changes the digest a kept run must match."""
    cfg = _tiny()
    base = kept.grid_digest(grid.fingerprint(cfg))
    for key, value in cfg.params.items():
        changed = {**grid.fingerprint(cfg), "params": {**cfg.params, key: f"not {value!r}"}}
        assert kept.grid_digest(changed) != base, key


def test_a_shaping_default_a_grid_never_ran_leaves_it_the_same_grid():
    """A grid from a shaped file never runs the shaping parameters: a default of theirs that
    changes between the grid's start and a resume (or its report) must not disown its runs,
    while a parameter it runs still does."""
    fp = grid.fingerprint(_tiny())
    assert fp["shaping"] is None
    older = {**fp, "params": {**{k: v for k, v in fp["params"].items() if k != "shaping_tasks"},
                              "shaping_restarts": 8}}
    assert kept.grid_digest(older) == kept.grid_digest(fp)
    assert kept.same_grid(kept.grid_digest(fp), older)
    raw = hashlib.sha256(json.dumps(fp, sort_keys=True, separators=(",", ":")).encode()).hexdigest()
    assert kept.same_grid(raw, fp)  # what runs recorded before the comparable form
    other = {**fp, "params": {**fp["params"], "mutation_prob": 0.5}}
    assert not kept.same_grid(kept.grid_digest(fp), other)
