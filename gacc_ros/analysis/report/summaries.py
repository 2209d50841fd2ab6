"""The report's tables (sections 5, 5.2, 6): Table 6 beside the paper's, the specializations and
labels per data set, how each cell's evolutions went, and the projection of the paper's grid;
each as records (for CSV) and markdown."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from gacc_ros.analysis.report.results import ABLATIONS, ENV_GROUPS, LESIONED, SHOWN_GROUPS, placed_mean, env_key
from gacc_ros.analysis.writers import md_table


def table6(runs: list[dict], paper: dict) -> tuple[list[dict], str]:
    envs = sorted({r["env"] for r in runs}, key=env_key)
    teams = sorted({r["team"] for r in runs})
    cols = ["cone", LESIONED, "ccga", "mesp"] + [a for a in ABLATIONS if any(r["dataset"] == a for r in runs)]
    prow = (paper or {}).get("table6", {}).get("rows", {})
    recs, body = [], []
    for e in envs:
        cap = next((r["max_placeable"] for r in runs if r["env"] == e), 0)
        rec = {"env": e, "max_placeable": cap}
        line = [e, cap]
        for c in cols:
            ours = [placed_mean(runs, c, e, n) for n in teams]
            for n, m in zip(teams, ours):
                rec[f"{c}_team{n}"] = None if m is None else round(m[0], 3)
            line.append(" / ".join("-" if m is None else f"{m[0]:.2f}" for m in ours))
            if c in ("cone", LESIONED, "ccga", "mesp"):
                pv = prow.get(str(e), {}).get(c)
                rec[f"{c}_paper_50_100"] = "" if pv is None else f"{pv[0]}/{pv[1]}"
                line.append("-" if pv is None else f"{pv[0]} / {pv[1]}")
        recs.append(rec)
        body.append(line)
    heads = ["env", "max/epoch"]
    for c in cols:
        label = "lesioned CONE" if c == LESIONED else c.upper()
        heads.append(f"{label} ours (team {' / '.join(map(str, teams))})")
        if c in ("cone", LESIONED, "ccga", "mesp"):
            heads.append(f"{label} paper (50 / 100)")
    return recs, md_table(heads, body)


PAPER_GROUPS = ("constructor", "constructor_idle")  # the 5.2 percentages the paper gives per method


def _by_group(rows: list[dict]):
    """(data set, environment group, its rows) for every pair that has rows."""
    for ds in sorted({r["dataset"] for r in rows}):
        for label, envs in ENV_GROUPS:
            rs = [r for r in rows if r["dataset"] == ds and r["env"] in envs]
            if rs:
                yield ds, label, rs


def spec_table(runs: list[dict], paper: dict | None = None) -> tuple[list[dict], str]:
    """Fraction of fittest teams with each specialization (5.2), per data set and environment
    group, beside the paper's percentages (environments 4-10; none emerged in 1-3)."""
    given = (paper or {}).get("specializations", {})
    recs = []
    for ds, label, rs in _by_group(runs):
        rec = {"dataset": ds, "envs": label, "teams": len(rs)}
        for g in SHOWN_GROUPS:
            rec[g] = round(float(np.mean([r[f"team_{g}"] for r in rs])), 3)
        for g in PAPER_GROUPS:
            pv = given.get(ds, {}).get(g) if label == "4-10" else (0.0 if ds in given else None)
            rec[f"paper_{g}"] = pv
        recs.append(rec)
    body = [[r["dataset"], r["envs"], r["teams"]] + [r[g] for g in SHOWN_GROUPS] + [r[f"paper_{g}"] for g in PAPER_GROUPS]
            for r in recs]
    return recs, md_table(["data set", "envs", "teams"] + list(SHOWN_GROUPS) + [f"paper {g}" for g in PAPER_GROUPS],
                          body)


def label_table(rows: list[dict]) -> tuple[list[dict], str]:
    """The label distribution (5.2): share of a fittest team's robots with each label, mean
    over its test lifetimes and the runs, per data set and environment group."""
    from gacc_ros.analysis.protocol.test_phase import CONSTRUCTOR_IDLE, LABEL_KEYS

    names = [k for k in list(LABEL_KEYS.values()) + [CONSTRUCTOR_IDLE] if rows and f"n_{k}" in rows[0]]
    recs = []
    for ds, label, rs in _by_group(rows):
        rec = {"dataset": ds, "envs": label, "lifetimes": len(rs)}
        for k in names:
            rec[k] = round(float(np.mean([float(r[f"n_{k}"]) / max(1, int(r["team"])) for r in rs])), 4)
        recs.append(rec)
    body = [[r["dataset"], r["envs"], r["lifetimes"]] + [r[k] for k in names] for r in recs]
    return recs, md_table(["data set", "envs", "lifetimes"] + names, body)


def _jsonl(path: Path) -> list[dict]:
    """A generation log, bounded and finite (evolution.rundir.read_log); a line a kill cut short
    says nothing and is left out."""
    from gacc_ros.evolution.rundir import read_log

    return read_log(path, strict=False)


def _summary(log: list[dict]) -> dict:
    """analysis.studies.dynamics.summarise of one run's log; a method without GST and SST (MESP, CCGA)
    gets the fitness columns only (its threshold columns are None)."""
    from gacc_ros.analysis.studies.dynamics import summarise

    adaptive = all(isinstance(g.get("gst"), (int, float)) and isinstance(g.get("sst"), (int, float)) for g in log)
    rec = summarise(log if adaptive else [{**g, "gst": 0.0, "sst": 0.0} for g in log])
    if not adaptive:
        rec.update({k: None for k in ("gst_up", "gst_down", "sst_up", "sst_down")})
    return rec


DYNAMICS = ("gdm_in_band", "sdm_in_band", "gdm_similar_mean", "sdm_similar_mean", "gst_up", "gst_down", "sst_up",
            "sst_down", "climb_last_10")


def dynamics_table(grid_dir: Path, runs: list[dict] | None = None) -> tuple[list[dict], str]:
    """How each cell's evolutions went, from the runs' generations.jsonl (2.3, 2.4): training
    fitness at the first and last generation and its climb per generation over the last 10
    (analysis.studies.dynamics: the slope), the share of inter-population children, the GDM's and SDM's
    similar fractions (their means, and the share of generations inside the band that passes
    some pairs and refuses others), GST and SST moves up and down, mean S, the labels and
    specialised controllers among CONE's fittest, the blocks dropped per lifetime in training
    (where the log has them) and (from `runs`) by the fittest team in its test phase; means over
    runs. Empty when no run folders are beside results.csv (or in the kept results folder)."""
    from gacc_ros.analysis.kept import run_folder

    per = defaultdict(list)
    for path in sorted(Path(grid_dir).glob("runs/*/*/*/*/generations.jsonl")):
        where = run_folder(path.parent, grid_dir)  # a folder not named as gacc names them is refused
        log = [g for g in _jsonl(path) if all(isinstance(g.get(k), (int, float)) for k in ("best", "best_ever"))]
        if log:
            per[(where["method"], where["env"], where["team"])].append(log)
    recs = []
    for (method, env, team), logs in sorted(per.items(), key=lambda kv: (kv[0][0], env_key(kv[0][1]), kv[0][2])):
        def mean(f):
            vals = [v for log in logs for v in map(f, log) if isinstance(v, (int, float))]
            return round(float(np.mean(vals)), 4) if vals else None

        def over_runs(key):
            vals = [v for v in (s[key] for s in summaries) if v is not None]
            return round(float(np.mean(vals)), 4) if vals else None

        summaries = [_summary(log) for log in logs]
        drops = [r["drops"] for r in runs or () if (r["dataset"], r["env"], r["team"]) == (method, env, team)]
        recs.append({"method": method, "env": env, "team": team, "runs": len(logs),
                     "generations": int(np.mean([len(log) for log in logs])),
                     "best_first": round(float(np.mean([log[0]["best"] for log in logs])), 3),
                     "best_last": round(float(np.mean([log[-1]["best"] for log in logs])), 3),
                     **{k: over_runs(k) for k in DYNAMICS},
                     "inter_share": mean(lambda g: g.get("inter", 0) / max(1, g.get("inter", 0) + g.get("intra", 0))),
                     "mean_S": mean(lambda g: g.get("mean_S")), "labels": mean(lambda g: g.get("labels")),
                     "specialised": mean(lambda g: g.get("specialised")),
                     "train_drops": mean(lambda g: g.get("drops")),  # where a log carries them
                     "test_drops": round(float(np.mean(drops)), 3) if drops else None})
    heads = ["method", "env", "team", "runs", "generations", "best_first", "best_last", "climb_last_10", "inter_share",
             "gdm_similar_mean", "sdm_similar_mean", "gdm_in_band", "sdm_in_band", "gst_up", "gst_down", "sst_up",
             "sst_down", "mean_S", "labels", "specialised", "train_drops", "test_drops"]
    return recs, md_table(heads, [[r[h] for h in heads] for r in recs]) if recs else ""


def projection_md(bench: list[dict]) -> str:
    gens = [r for r in bench if r["name"].startswith("generation_")]
    walls = [r for r in bench if r["name"].startswith("paper_grid_wall_")]
    lines = ["Measured at paper scale (CPU seconds of one single-threaded process on this machine, "
             "benchmarks/bench_experiment.py; Table 1 sizes, 10 epochs x 1000 iterations, environment 10, "
             "one generation each; other environments scaled by their measured lifetime cost):\n",
             md_table(["method", "team", "genotypes/population", "lifetimes/generation", "s/generation"],
                      [[r["method"], r["team"], r["population"], r.get("lifetimes_per_generation"), r["value"]]
                       for r in gens])]
    if walls:
        lines.append("\nProjected wall time of the paper's grid (6 methods x 10 envs x teams 50/100 x 20 runs x 100 "
                     "generations = 2400 runs, plus test phases and CONE lesions), one run per CPU:\n")
        lines.append(md_table(["CPUs", "wall time [h]", "core-hours", "longest run [h]"],
                              [[r["cpus"], r["value"], r["core_hours"], r["longest_run_hours"]] for r in walls]))
    return "\n".join(lines)
