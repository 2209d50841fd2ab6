"""The experiment grid on a real local Ray instance (2 CPUs): the tidy table, skipping finished
runs, and resuming after the driver (and the Ray instance it started) is SIGKILLed."""

from __future__ import annotations

import csv
import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from gacc_ros import params as P
from gacc_ros.experiment import grid
from gacc_ros.cli import main
from gacc_ros.task.capacity import max_placeable

pytestmark = [pytest.mark.fast, pytest.mark.usefixtures("compiled_kernels")]

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "config" / "experiment_tiny.yaml"
TIMING = {"evolve_seconds", "seconds_per_generation", "test_seconds"}


def gacc(*args, cwd=None, **kw) -> subprocess.Popen:
    code = "import sys; from gacc_ros.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.Popen([sys.executable, "-c", code, *map(str, args)], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True, **kw)


def finish(proc: subprocess.Popen, timeout: float = 120) -> tuple[int, str]:
    out, _ = proc.communicate(timeout=timeout)
    return proc.returncode, out


def read(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def session_pids(sid: int) -> list[int]:
    """Processes in session `sid` (the driver we started and the Ray instance it started)."""
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":
            pids.append(int(entry.name))
    return pids


def kill_session(sid: int) -> None:
    for _ in range(20):
        pids = session_pids(sid)
        if not pids:
            return
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.1)


@pytest.mark.slow
def test_tiny_grid_on_local_ray(tmp_path):
    out = tmp_path / "tiny"
    rc, log = finish(gacc("experiment", "--config", TINY, "--out", out, "--num-cpus", 2))
    assert rc == 0, log
    # no silent wait: Ray's start and the submitted runs are said before the first run's line
    assert log.index("starting Ray on 2 CPU(s) ...") < log.index("run(s) submitted") < log.index("[1/"), log
    cfg = grid.load_config(TINY)
    rows = read(out / grid.RESULTS)
    assert list(rows[0]) == grid.columns()
    runs = cfg.specs()
    lesioned = [s for s in runs if s.method in cfg.lesion_methods]
    assert len(rows) == (len(runs) + len(lesioned)) * cfg.test_lifetimes
    keys = {(r["method"], r["env"], r["team"], r["run"], r["lifetime"], r["lesioned"]) for r in rows}
    assert len(keys) == len(rows)
    seeds = {(s.method, s.env, str(s.team), str(s.run)): s.seed for s in runs}
    cap, exact = max_placeable("1")
    for r in rows:
        assert int(r["seed"]) == seeds[(r["method"], r["env"], r["team"], r["run"])]
        assert int(r["max_placeable"]) == cap and r["max_placeable_exact"] == str(exact)
        assert 0 <= float(r["placed"]) <= cap
        assert r["lesioned"] in ("True", "False")
        assert r["lesioned"] == "False" or r["method"] in cfg.lesion_methods
        label_cols = [c for c in grid.columns() if c.startswith("n_") and c not in
                      ("n_lesioned", "n_specialised", "n_constructor_idle")]
        assert sum(int(r[c]) for c in label_cols) == int(r["team"])
        assert int(r["generations"]) == cfg.params["generations"]
    # every run's lifetimes 0..L-1 in each lesion state
    for s in runs:
        got = sorted(int(r["lifetime"]) for r in rows if r["method"] == s.method and r["run"] == str(s.run)
                     and r["lesioned"] == "False")
        assert got == list(range(cfg.test_lifetimes))
    # same command again: nothing reruns
    rc, log = finish(gacc("experiment", "--config", TINY, "--out", out, "--num-cpus", 2))
    assert rc == 0 and "0 runs ran, 4 skipped" in log, log


@pytest.mark.slow
def test_killed_grid_resumes_without_redoing_finished_runs(tmp_path):
    config = tmp_path / "kill.yaml"
    config.write_text(yaml.safe_dump({
        "name": "kill", "methods": ["cone", "mesp"], "envs": ["1"], "teams": [4], "runs": 3, "test_lifetimes": 3,
        "params": {"generations": 25, "epochs": 1, "iterations": 40, "genotypes_per_population": 8}}))
    cfg = grid.load_config(config)
    out = tmp_path / "killed"
    proc = gacc("experiment", "--config", config, "--out", out, "--num-cpus", 2)
    dirs = [s.directory(out) for s in cfg.specs()]
    deadline = time.monotonic() + 90
    while sum(grid.is_done(d) for d in dirs) < 2:
        assert proc.poll() is None, proc.communicate()[0]
        assert time.monotonic() < deadline, "no run finished in time"
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)  # the driver ...
    kill_session(proc.pid)  # ... and the Ray instance it started, workers mid-run included
    proc.wait()
    proc.stdout.close()
    finished = [d for d in dirs if grid.is_done(d)]
    partial = [d for d in dirs if not grid.is_done(d) and (d / "checkpoint.npz").exists()]
    assert 2 <= len(finished) < len(dirs)
    snapshot = {p: (p.stat().st_mtime_ns, p.read_bytes()) for d in finished for p in d.iterdir()}

    rc, log = finish(gacc("experiment", "--config", config, "--out", out, "--num-cpus", 2))
    assert rc == 0, log
    assert f"{len(dirs) - len(finished)} runs ran, {len(finished)} skipped" in log, log
    for p, (mtime, data) in snapshot.items():
        assert p.stat().st_mtime_ns == mtime and p.read_bytes() == data, f"{p} was rewritten"
    for d in partial:
        assert json.loads((d / grid.MARKER).read_text())["resumed"] is True
    rows = read(out / grid.RESULTS)
    assert len(rows) == (6 + 3) * 3

    # the resumed grid's table equals an uninterrupted one (timing columns aside)
    rc, log = finish(gacc("experiment", "--config", config, "--out", tmp_path / "whole", "--num-cpus", 2))
    assert rc == 0, log
    whole = read(tmp_path / "whole" / grid.RESULTS)
    strip = lambda rs: [{k: v for k, v in r.items() if k not in TIMING} for r in rs]  # noqa: E731
    assert strip(rows) == strip(whole)


def test_run_seed_is_a_pure_function_of_the_run():
    a = grid.run_seed(0, "cone", "4", 50, 3)
    assert a == grid.run_seed(0, "cone", "4", 50, 3)
    others = {grid.run_seed(0, "mesp", "4", 50, 3), grid.run_seed(0, "cone", "5", 50, 3),
              grid.run_seed(0, "cone", "4", 100, 3), grid.run_seed(0, "cone", "4", 50, 4),
              grid.run_seed(1, "cone", "4", 50, 3)}
    assert a not in others and len(others) == 5
    assert 0 <= a < 2 ** 62
    # pinned: a change here changes every run of every grid
    assert grid.paired_seed(0, "1", 4, 0) == grid.load_config(TINY).specs()[0].seed
    assert grid.run_seed(0, "cone", "1", 4, 0) == 3827795870285865087
    assert grid.paired_seed(0, "1", 4, 0) == 358376158099590207


def test_paired_grids_share_seeds_across_methods_and_per_method_grids_keep_theirs():
    raw = {"methods": ["cone", "mesp", "ccga"], "envs": ["1", "4"], "teams": [4], "runs": 2}
    paired = grid.parse_config(raw)
    assert paired.seeding == "paired" and paired.as_dict()["seeding"] == "paired"
    by = {}
    for s in paired.specs():
        by.setdefault((s.env, s.team, s.run), set()).add(s.seed)
    assert len(by) == 4 and all(len(v) == 1 for v in by.values())  # one seed per cell and run, every method
    assert len({next(iter(v)) for v in by.values()}) == 4  # ... and different runs differ
    # run by run: run 0 of every method before run 1
    assert [(s.method, s.env, s.run) for s in paired.specs()][:4] == [
        ("cone", "1", 0), ("mesp", "1", 0), ("ccga", "1", 0), ("cone", "4", 0)]
    old = grid.parse_config({**raw, "seeding": "per_method"})
    assert all(s.seed == grid.run_seed(0, s.method, s.env, s.team, s.run) for s in old.specs())
    assert "seeding" not in old.as_dict()  # the grid.json of a grid made before pairing still matches
    assert [s.method for s in old.specs()][:4] == ["cone"] * 4
    for name in ("comparison", "local", "env4", "credit_individual", "credit_team"):
        cfg = grid.load_config(ROOT / "config" / f"experiment_{name}.yaml")
        assert cfg.seeding == "per_method", name  # committed grids reproduce
    with pytest.raises(grid.ConfigError, match="'seeding' must be one of"):
        grid.parse_config({**raw, "seeding": "by_method"})


def test_every_committed_grid_loads_and_the_ten_epoch_grid_pairs_with_the_paper_length_one():
    configs = sorted((ROOT / "config").glob("experiment_*.yaml")) + sorted((ROOT / "config" / "screening").glob("*.yaml"))
    assert len(configs) >= 14
    for path in configs:
        cfg = grid.load_config(path)
        assert cfg.specs(), path.name
        assert cfg.shaped is None or (ROOT / cfg.shaped).is_file(), path.name  # its start is committed
    ten = grid.load_config(ROOT / "config" / "experiment_ten_epochs.yaml")
    two = {(s.method, s.env, s.team, s.run): s.seed
           for s in grid.load_config(ROOT / "config" / "experiment_paper_length.yaml").specs()}
    assert ten.params["epochs"] == 10 and two  # ... and the 2-epoch grid is what it is paired with
    assert all(s.seed == two[(s.method, s.env, s.team, s.run)] for s in ten.specs())  # same seeds and test layouts
    for path in sorted((ROOT / "config" / "screening").glob("*.yaml")):  # the factorial's cells pair with it too
        cell = grid.load_config(path)
        assert all(s.seed == two[(s.method, s.env, s.team, s.run)] for s in cell.specs()), path.name


@pytest.mark.parametrize("bad, needle", [
    ({"methods": ["cone", "nope"]}, "unknown method 'nope'"),
    ({"envs": ["11"]}, "unknown environment '11'"),
    ({"envs": ["shape-1"]}, "shaping task"),
    ({"teams": [0]}, "team sizes"),
    ({"runs": 0}, "'runs'"),
    ({"colour": "red"}, "unknown key"),
    ({"params": {"epochs": 0}}, "'epochs'"),
    ({"lesion_methods": ["ccga"]}, "lesion_methods"),
])
def test_bad_config_is_one_line_exit_2(tmp_path, capsys, bad, needle):
    raw = yaml.safe_load(TINY.read_text())
    raw.update(bad)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw))
    assert main(["experiment", "--config", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err, err


def test_a_different_grid_in_the_same_out_is_refused(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    cfg = grid.load_config(TINY)
    grid._fingerprint_check(out, cfg)
    raw = yaml.safe_load(TINY.read_text())
    raw["runs"] = 3
    path = tmp_path / "other.yaml"
    path.write_text(yaml.safe_dump(raw))
    assert main(["experiment", "--config", str(path), "--out", str(out)]) == 2
    assert "holds a different grid" in capsys.readouterr().err


def test_makespan_longest_first():
    assert grid.makespan([], 4) == 0.0
    assert grid.makespan([10, 10, 10, 10], 4) == 10
    assert grid.makespan([10, 10, 10, 10], 2) == 20
    assert grid.makespan([7, 5, 4, 3, 1], 2) == 10  # LPT: {7, 3} {5, 4, 1}
    assert grid.makespan([10, 10], 4, cpus_per_run=2) == 10


def _synthetic_results(path: Path, env4: dict | None = None) -> None:
    """A results table in which CONE clearly beats CCGA/MESP and the ablations in env 4, and
    its lesioned teams (with constructors) fall back; env 1: all alike. env4 overrides levels."""
    import numpy as np

    rng = np.random.default_rng(0)
    rows = []
    level = {"1": {**{m: 5.0 for m in ("cone", "mesp", "ccga", "cone-1", "cone-2", "cone-3")}, "les": 2.0},
             "4": {"cone": 30.0, "mesp": 20.0, "ccga": 20.0, "cone-1": 20.0, "cone-2": 20.0, "cone-3": 20.0, "les": 12.0,
                   **(env4 or {})}}
    for env, lv in level.items():
        for method in ("cone", "mesp", "ccga", "cone-1", "cone-2", "cone-3"):
            for run in range(6):
                mean_run = rng.normal(lv[method], 1.0)
                for lesioned in ((False, True) if method == "cone" else (False,)):
                    base = rng.normal(lv["les"], 1.0) if lesioned else mean_run
                    for k in range(5):
                        rows.append({"method": method, "env": env, "team": 20, "run": run, "seed": 100 + run, "lifetime": k,
                                     "lesioned": lesioned, "n_lesioned": 3 if method == "cone" else 0,
                                     "placed": round(base + rng.normal(0, 0.5), 3), "max_placeable": 40,
                                     "team_constructor": method == "cone" and env == "4", "team_any_specialised": True,
                                     "n_mover": 15 if method == "cone" else 20, "n_constructor_a": 5 if method == "cone" else 0})
    grid.write_csv(path, rows, list(rows[0]))


def test_report_on_a_synthetic_table(tmp_path):
    from gacc_ros.analysis.report import findings, make, results
    from gacc_ros.params import load_yaml

    _synthetic_results(tmp_path / "results.csv")
    md = make.make_report(tmp_path / "results.csv", tmp_path / "rep", command="gacc report x --out y").read_text()
    rows = results.load_results(tmp_path / "results.csv")
    runs = results.run_table(rows)
    found = {f[0]: f for f in findings.findings(runs, results.significance(rows, runs),
                                                results.normality(rows, runs), load_yaml(results.PAPER))}
    assert found["CONE vs CCGA/MESP, environments 4-10"][3] == "reproduced"
    assert found["CONE vs CCGA/MESP, environments 1-3"][3] == "reproduced"
    assert found["Lesion drop"][3] == "reproduced"
    assert found["Ablation collapse (CONE-1/2/3)"][3] == "reproduced"
    assert found["Specializations (fraction of teams)"][3].startswith("partly reproduced")
    assert "gacc report x --out y" in md and "| 4 | 40 |" in md
    for name in ("table6.csv", "table6.md", "significance.csv", "normality.csv", "specialization.csv",
                 "figure6-7_methods_team20.png", "figure8-9_ablations_team20.png"):
        assert (tmp_path / "rep" / name).stat().st_size > 0
    assert "reference strategies beside each cell" not in md  # no reference.csv beside the table
    sig = read(tmp_path / "rep" / "significance.csv")
    methods_env4 = [r for r in sig if r["unit"] == "run" and r["family"] == "methods" and r["env"] == "4"]
    assert len(methods_env4) == 3 and all(r["bonferroni_m"] == "3" for r in methods_env4)
    # paired by seed: every method's run r has seed 100 + r, so each comparison has 6 pairs
    assert all(r["n_pairs"] == "6" and float(r["p_paired"]) < 0.05 / 3 for r in methods_env4 if "cone" in (r["a"], r["b"]))
    assert "verdict, paired by seed" in md and "paired by seed (6 pairs) p " in md
    paired = {f[0]: f[3] for f in findings.findings(runs, findings.paired_view(results.significance(rows, runs)),
                                                    results.normality(rows, runs), load_yaml(results.PAPER))}
    assert paired["CONE vs CCGA/MESP, environments 4-10"] == "reproduced"
    lesion4 = next(r for r in sig if r["unit"] == "run" and r["family"] == "lesion" and r["env"] == "4")
    assert lesion4["n_pairs"] == "6" and lesion4["significant_paired"] == "True"  # a run and its lesioned team
    assert {(r["generations"], r["epochs"]) for r in read(tmp_path / "rep" / "runs.csv")} == {("", "")}


def test_projection_of_the_paper_grid():
    recs = [{"name": f"epoch_env{e}", "value": 0.5 if e < 10 else 1.0, "env": str(e)} for e in range(1, 11)]
    recs += [{"name": f"generation_{m}_team{n}", "value": v, "method": m, "team": n, "lifetimes_per_generation": lt}
             for (m, n, v, lt) in (("cone", 50, 10.0, 60), ("ccga", 50, 40.0, 240), ("cone", 100, 10.0, 30),
                                   ("ccga", 100, 40.0, 120))]
    p = grid.project_paper_grid(recs, cpus=2400)
    assert p["runs"] == 2400
    # longest: CCGA, env 10, team 100: 100 generations x 40 s + 100 test lifetimes x 40/120 s
    assert p["longest_run_hours"] == pytest.approx((100 * 40 + 100 * 40 / 120) / 3600)
    assert p["wall_hours"] == pytest.approx(p["longest_run_hours"])  # one CPU per run
    one = grid.project_paper_grid(recs, cpus=1)
    assert one["wall_hours"] == pytest.approx(one["core_hours"])
    per_env = [0.5] * 9 + [1.0]
    cone = sum(100 * 10.0 * f + 100 * 10.0 / lt * f * 2 for f in per_env for lt in (60, 30)) * 20
    assert one["core_hours"] > cone / 3600  # cone alone is a part of it


def test_cells_make_a_grid_of_blocks():
    raw = {"name": "cells", "methods": ["cone", "ccga"], "envs": ["1", "4"], "teams": [4], "runs": 2,
           "seeding": "per_method", "cells": [{}, {"envs": ["4"], "teams": [6]}, {"methods": ["cone-1"], "envs": ["4"], "runs": 1},
                     {"envs": ["1"]}]}  # the last repeats runs of the first: listed once
    cfg = grid.parse_config(raw)
    got = [(s.method, s.env, s.team, s.run) for s in cfg.specs()]
    want = ([(m, e, 4, r) for m in ("cone", "ccga") for e in ("1", "4") for r in range(2)]
            + [(m, "4", 6, r) for m in ("cone", "ccga") for r in range(2)] + [("cone-1", "4", 4, 0)])
    assert got == want
    assert cfg.methods == ("cone", "ccga", "cone-1")
    assert all(s.seed == grid.run_seed(0, s.method, s.env, s.team, s.run) for s in cfg.specs())
    plain = grid.parse_config({k: v for k, v in raw.items() if k != "cells"})
    assert "cells" not in plain.as_dict() and "cells" in cfg.as_dict()  # old grids keep their fingerprint


@pytest.mark.parametrize("cells, needle", [
    ([{"seed": 3}], "cells[0]: unknown key(s) ['seed']"),
    ([{"methods": ["cone-9"]}], "unknown method 'cone-9'"),
    ([{}, {"envs": ["shape-1"]}], "cells[1]: 'shape-1' is a shaping task"),
    ([{"runs": 0}], "cells[0]: 'runs' must be a whole number"),
    ([], "'cells' must be a non-empty list"),
])
def test_bad_cells_are_refused(cells, needle):
    raw = {"methods": ["cone"], "envs": ["1"], "teams": [4], "cells": cells}
    with pytest.raises(grid.ConfigError) as err:
        grid.parse_config(raw)
    assert needle in str(err.value)


def test_report_says_reversed_and_gives_p_values_and_label_shares(tmp_path):
    from gacc_ros.analysis.report import findings, results, summaries
    from gacc_ros.params import load_yaml

    _synthetic_results(tmp_path / "results.csv", env4={"ccga": 36.0, "mesp": 36.0, "cone-1": 36.0, "cone-2": 36.0,
                                                       "cone-3": 36.0})
    rows = results.load_results(tmp_path / "results.csv")
    runs = results.run_table(rows)
    found = {f[0]: f for f in findings.findings(runs, results.significance(rows, runs),
                                                results.normality(rows, runs), load_yaml(results.PAPER))}
    name, _, ours, verdict = found["CONE vs CCGA/MESP, environments 4-10"]
    assert verdict == "reversed"
    assert "CONE 30." in ours and "vs CCGA" in ours and ", p " in ours and "significant" in ours
    assert found["Ablation collapse (CONE-1/2/3)"][3] == "reversed"
    labels, md = summaries.label_table(rows)
    cone4 = next(r for r in labels if r["dataset"] == "cone" and r["envs"] == "4-10")
    ccga4 = next(r for r in labels if r["dataset"] == "ccga" and r["envs"] == "4-10")
    assert cone4["mover"] == 0.75 and cone4["constructor_a"] == 0.25 and ccga4["mover"] == 1.0
    spec, spec_md = summaries.spec_table(runs, load_yaml(results.PAPER))
    cone_spec = next(r for r in spec if r["dataset"] == "cone" and r["envs"] == "4-10")
    assert cone_spec["constructor"] == 1.0 and cone_spec["paper_constructor"] == 0.4
    assert "paper constructor" in spec_md


@pytest.mark.slow
def test_kept_results_resume_a_grid_on_a_fresh_clone(tmp_path):
    """A grid with `results` and `shaped` keeps each finished run's small files in the
    repository; a fresh clone (the kept folder and the config, no runs/) skips them, runs again
    what is missing or untrusted (a corrupt done.json), and gives the same table; the report
    reads the kept folder and names the cells a partial grid lacks."""
    import shutil

    import numpy as np

    from gacc_ros.analysis.report import make
    from gacc_ros.io import weights as wio

    first = tmp_path / "clone1"
    first.mkdir()
    raw = {**yaml.safe_load(TINY.read_text()), "name": "kept", "results": "docs/results/kept", "shaped": "shaped.json"}
    (first / "grid.yaml").write_text(yaml.safe_dump(raw))
    genes = np.random.default_rng(5).uniform(-1.0, 1.0, (4, 24))
    wio.save_controller(first / "shaped.json", genes, {"method": "shaping", "env": "shape-7", "generation": 0,
                                                       "seed": 1, "fitness": 0.0, "gene_range": 10.0})
    rc, log = finish(gacc("experiment", "--config", "grid.yaml", "--num-cpus", 2, cwd=first))
    assert rc == 0 and "start: the shaped controller shaped.json" in log, log
    cfg = grid.load_config(first / "grid.yaml")
    kept = first / "docs" / "results" / "kept"
    for s in cfg.specs():
        d = s.directory(kept)
        assert sorted(p.name for p in d.iterdir()) == ["best_team.json", "done.json", "generations.jsonl",
                                                       "robots.csv", "rows.csv"], d
        assert (d / "rows.csv").read_bytes() == (s.directory(first / "runs" / "kept") / "rows.csv").read_bytes()
    held = json.loads((kept / grid.GRID_FILE).read_text())
    assert held == json.loads((first / "runs" / "kept" / grid.GRID_FILE).read_text())
    assert held["shaped_sha256"] == hashlib.sha256((first / "shaped.json").read_bytes()).hexdigest()
    assert not list(kept.rglob(".partial-*"))

    clone = tmp_path / "clone2"
    clone.mkdir()
    for name in ("grid.yaml", "shaped.json"):
        shutil.copy(first / name, clone / name)
    shutil.copytree(first / "docs", clone / "docs")
    specs = cfg.specs()
    ckept = clone / "docs" / "results" / "kept"
    (specs[0].directory(ckept) / grid.MARKER).write_text("{not json")
    shutil.rmtree(specs[3].directory(ckept))
    rc, log = finish(gacc("experiment", "--config", "grid.yaml", "--num-cpus", 2, cwd=clone))
    assert rc == 0, log
    assert "2 runs ran, 2 skipped" in log and "(2 from docs/results/kept)" in log, log
    assert f"{specs[0].key}: {specs[0].directory(Path('docs/results/kept')) / grid.MARKER}: not a readable run " \
           "marker; running it again" in log, log
    strip = lambda rs: [{k: v for k, v in r.items() if k not in TIMING} for r in rs]  # noqa: E731
    assert strip(read(clone / "runs" / "kept" / grid.RESULTS)) == strip(read(first / "runs" / "kept" / grid.RESULTS))
    assert grid.is_done(specs[0].directory(ckept), specs[0]) and grid.is_done(specs[3].directory(ckept), specs[3])

    # the report over the kept folder itself; then over a partial one
    md = make.make_report(ckept, tmp_path / "rep").read_text()
    assert "Incomplete grid" not in md and "2 generations of 1 x 40-iteration lifetimes" in md
    runs_csv = read(tmp_path / "rep" / "runs.csv")
    dyn = {r["method"]: r for r in read(tmp_path / "rep" / "dynamics.csv")}  # from the kept generation logs
    assert dyn["cone"]["runs"] == "2" and dyn["cone"]["gst_up"] != "" and dyn["mesp"]["gdm_similar_mean"] == ""  # MESP judges none
    assert dyn["cone"]["generations"] == "2" and float(dyn["cone"]["test_drops"]) >= 0
    assert {(r["generations"], r["epochs"], r["iterations"]) for r in runs_csv} == {("2", "1", "40")}
    shutil.rmtree(specs[3].directory(ckept))
    md = make.make_report(ckept, tmp_path / "rep2").read_text()
    assert "Incomplete grid**: 1 cell(s)" in md and f"{specs[3].method} env 1 team 4: 1 of 2" in md, md


def test_report_sets_the_reference_strategies_beside_each_cell(tmp_path):
    import numpy as np

    from gacc_ros.analysis.report import make, results

    _synthetic_results(tmp_path / "results.csv")
    head = "env,team,strategy,waiters,placed,placed_sd,drops,zone_grips,capacity,blocks\n"
    (tmp_path / "reference.csv").write_text(head + "4,20,H0 heuristic,0,10.0,1.0,0,0,40,40\n"
                                            "4,20,H3 fetcher,0,36.0,2.0,9,8,40,40\n")
    md = make.make_report(tmp_path / "results.csv", tmp_path / "rep").read_text()
    assert "## The hand-written reference strategies beside each cell" in md
    cell = read(tmp_path / "rep" / "reference_cells.csv")
    assert [c["env"] for c in cell] == ["4"]  # env 1 has no reference rows
    rows = results.run_table(results.load_results(tmp_path / "results.csv"))
    cone = np.mean([r["placed"] for r in rows if r["dataset"] == "cone" and r["env"] == "4"])
    assert cell[0]["best_strategy"] == "H3 fetcher"
    assert float(cell[0]["best_over_evolved"]) == pytest.approx(36.0 / cone)  # CONE is the best evolved there


def test_committed_grids_still_match_their_configs_after_parameters_were_added():
    """grid.json files written before credit, drop_reading, regrip_delay, shaping_restarts, ...
    existed: their configs still resume them (the new parameters read as recorded), and a real
    difference is still refused."""
    import dataclasses

    for name in ("paper_length", "ten_epochs"):
        cfg = grid.load_config(ROOT / "config" / f"experiment_{name}.yaml")
        grid._fingerprint_check(ROOT / "docs" / "results" / name, cfg)  # raises if it differs
        other = dataclasses.replace(cfg, params=P.merge(cfg.params, {"drop_reading": 1}))
        with pytest.raises(grid.ConfigError, match="differs in params"):
            grid._fingerprint_check(ROOT / "docs" / "results" / name, other)
