"""The report of an experiment grid (sections 5 and 6): Figures 6-9, Table 6 beside the paper's,
the significance table, normality, the specialization fractions and the paper's findings
checked one by one.

    gacc report runs/local/results.csv --out docs/results

Reads the tidy results.csv of gacc_ros.experiment.grid (and grid.json beside it, for the scale),
or a grid's kept results folder (grid key `results`: runs/*/env*/team*/run*/rows.csv, each
run's rows read and checked, whatever runs are there so far). A partial grid is reported as it
stands: cells with fewer runs than grid.json plans are listed as incomplete.
Writes, in OUT: report.md, table6.md/.csv, significance.md/.csv, normality.csv,
specialization.md/.csv, figure6-7_methods_team<N>.png, figure8-9_ablations_team<N>.png,
figure_specialization.png, and (with a benchmark file) the projection of the paper's grid.

Unit of analysis: one data set is one (method, lesioned, environment, team size); its values
are the runs' mean test-phase performances (the unit the paper's 20 runs give: "task
performance was calculated over 100 lifetimes and 20 simulation runs"). The same tests over
all test lifetimes pooled (n = runs x lifetimes, lifetimes of one team are not independent
samples of the method) are in significance.csv with unit = lifetime. Beside every unpaired
test, the paired one (stats.paired_ttest): runs matched by run seed (a paired grid gives every
method of a cell the same seeds and test layouts; a per-method grid has no pairs but the
lesion's), lifetimes by (run seed, lifetime).
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from gacc_ros.analysis import reference_cells, stats
from gacc_ros.analysis.testing import GROUPS
from gacc_ros.analysis.world_study import REFERENCE
from gacc_ros.errors import ConfigError
from gacc_ros.io.atomic import write_atomic
from gacc_ros.params import load_yaml

PAPER = Path(__file__).resolve().parents[2] / "config" / "paper_table6.yaml"
MAIN = ("cone", "mesp", "ccga")
ABLATIONS = ("cone-1", "cone-2", "cone-3")
LESIONED = "cone_lesioned"
COLORS = {"ccga": "#1f77b4", "mesp": "#ff7f0e", "cone": "#2ca02c", "cone-1": "#9467bd", "cone-2": "#8c564b",
          "cone-3": "#e377c2", LESIONED: "#7f7f7f"}
FAMILIES = {
    "methods": [("ccga", "mesp"), ("ccga", "cone"), ("mesp", "cone")],
    "lesion": [("cone", LESIONED)],
    "ablation": [("cone", a) for a in ABLATIONS] + [(a, b) for a in ABLATIONS for b in ("ccga", "mesp")],
}
FLOOR = 0.01  # below 1% of the placeable blocks a comparison of methods says nothing
SHOWN_GROUPS = ("constructor", "constructor_idle", "idle", "mover", "gripper", "detector", "any_specialised")


# ---------------------------------------------------------------- data

def _bool(v: str) -> bool:
    return str(v).strip().lower() in ("true", "1")


KEPT_ROWS = "runs/*/env*/team*/run*/rows.csv"  # a kept results folder (experiment.store)


def load_results(path: str | Path, grid: dict | None = None) -> list[dict]:
    """A grid's results.csv (or its folder, or its kept results folder), every cell checked
    (gacc_ros.analysis.tables). A kept folder is read run by run, each run's files checked as
    `gacc experiment` checks a fresh run's (analysis.kept.check_run) against grid.json (`grid`)."""
    from gacc_ros.analysis import kept
    from gacc_ros.analysis.tables import KEY, read_results

    path = Path(path)
    if path.is_dir() and not (path / "results.csv").exists():
        folders = kept.run_folders(path)
        if not folders:
            raise ConfigError(f"{path}: holds neither results.csv nor finished runs ({KEPT_ROWS} with done.json)")
        rows, seen = [], {}
        for d in folders:
            f = d / "rows.csv"
            for r in kept.check_run(d, kept.run_folder(d, path), grid):
                key = tuple(r[k] for k in KEY)
                if key in seen:
                    raise ConfigError(f"{f}: repeats the rows of {seen[key]}")
                seen[key] = f
                rows.append(r)
    else:
        rows = read_results(path / "results.csv" if path.is_dir() else path)
    for r in rows:
        r["dataset"] = LESIONED if (r["lesioned"] and r["method"] == "cone") else (
            f"{r['method']}_lesioned" if r["lesioned"] else r["method"])
    return rows


def env_key(e: str):
    return (0, int(e)) if str(e).isdigit() else (1, str(e))


def run_table(rows: list[dict]) -> list[dict]:
    """One record per (dataset, env, team, run): mean test performance and the run's columns."""
    by = defaultdict(list)
    for r in rows:
        by[(r["dataset"], r["env"], r["team"], r["run"])].append(r)
    out = []
    for (ds, env, team, run), rs in by.items():
        first = rs[0]
        rec = {"dataset": ds, "method": first["method"], "env": env, "team": team, "run": run,
               "seed": first.get("seed") or None, "generations": _int(first.get("generations")),
               "epochs": _int(first.get("epochs")), "iterations": _int(first.get("iterations")),
               "placed": float(np.mean([r["placed"] for r in rs])), "lifetimes": len(rs),
               "drops": float(np.mean([float(r.get("drops") or 0) for r in rs])),
               "n_lesioned": int(first.get("n_lesioned") or 0),
               "max_placeable": int(first.get("max_placeable") or 0),
               "evolve_seconds": float(first.get("evolve_seconds") or 0.0),
               "seconds_per_generation": float(first.get("seconds_per_generation") or 0.0),
               "best_fitness": float(first.get("best_fitness") or 0.0)}
        for g in GROUPS:
            rec[f"team_{g}"] = _bool(first.get(f"team_{g}", "False"))
        out.append(rec)
    return sorted(out, key=lambda r: (r["dataset"], env_key(r["env"]), r["team"], r["run"]))


def _int(v) -> int | None:
    return int(v) if v not in (None, "") else None


def datasets(rows: list[dict], runs: list[dict], unit: str) -> dict[tuple, dict[str, list[float]]]:
    """(env, team) -> dataset -> values (per-run means, or every lifetime)."""
    groups: dict[tuple, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    for r in (runs if unit == "run" else rows):
        groups[(r["env"], r["team"])][r["dataset"]].append(r["placed"])
    return {k: dict(v) for k, v in sorted(groups.items(), key=lambda kv: (env_key(kv[0][0]), kv[0][1]))}


def paired_datasets(rows: list[dict], runs: list[dict], unit: str) -> dict[tuple, dict[str, dict]]:
    """(env, team) -> dataset -> pairing key -> value: the run seed (unit run) or (run seed,
    lifetime). A table without seeds pairs a run only with its own lesioned team ((method, run));
    a data set in which a key repeats (seeds not one per run) has no pairs."""
    groups: dict[tuple, dict] = defaultdict(lambda: defaultdict(dict))
    broken = set()
    for r in (runs if unit == "run" else rows):
        seed = r.get("seed") or (r["method"], r["run"])
        key = seed if unit == "run" else (seed, r["lifetime"])
        sets = groups[(r["env"], r["team"])]
        if key in sets[r["dataset"]]:
            broken.add((r["env"], r["team"], r["dataset"]))
        sets[r["dataset"]][key] = r["placed"]
    return {c: {ds: v for ds, v in sets.items() if (*c, ds) not in broken} for c, sets in groups.items()}


def significance(rows, runs) -> list[dict]:
    """Unpaired and paired tests per family and cell (stats.compare). Pairs are keyed by run seed,
    so a per-method grid's methods have none; where a table has no seeds, runs pair by number."""
    out = []
    for unit in ("run", "lifetime"):
        groups, keyed = datasets(rows, runs, unit), paired_datasets(rows, runs, unit)
        for fam, pairs in FAMILIES.items():
            for r in stats.compare(groups, pairs, family="cell", keyed=keyed):
                env, team = r.pop("cell")
                out.append({"unit": unit, "family": fam, "env": env, "team": team, **r})
    return out


def normality(rows, runs) -> list[dict]:
    out = []
    for unit in ("run", "lifetime"):
        for (env, team), sets in datasets(rows, runs, unit).items():
            for ds, vals in sorted(sets.items()):
                out.append({"unit": unit, "dataset": ds, "env": env, "team": team, **stats.normality(vals).as_dict()})
    return out


# ---------------------------------------------------------------- tables

def _fmt(x, digits=2) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}f}" if abs(x) >= 1e-3 or x == 0 else f"{x:.1e}"
    return str(x)


def md_table(headers: list[str], body: list[list]) -> str:
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(_fmt(c) for c in row) + " |" for row in body]
    return "\n".join(lines) + "\n"


def write_csv(path: Path, recs: list[dict]) -> None:
    """recs as CSV (every key of any record a column), written whole or not at all."""
    if not recs:
        write_atomic(path, "")
        return
    cols = list(recs[0])
    for r in recs:
        cols += [k for k in r if k not in cols]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    w.writerows(recs)
    write_atomic(path, buf.getvalue())


def _mean(runs, ds, env, team):
    v = [r["placed"] for r in runs if r["dataset"] == ds and r["env"] == env and r["team"] == team]
    return (float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else 0.0, len(v)) if v else None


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
            ours = [_mean(runs, c, e, n) for n in teams]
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


ENV_GROUPS = (("1-3", {"1", "2", "3"}), ("4-10", {str(k) for k in range(4, 11)}))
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
    from gacc_ros.analysis.testing import CONSTRUCTOR_IDLE, LABEL_KEYS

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
    """A generation log, bounded and finite (analysis.kept.read_log); a line a kill cut short
    says nothing and is left out."""
    from gacc_ros.analysis.kept import read_log

    return read_log(path, strict=False)


def _summary(log: list[dict]) -> dict:
    """analysis.dynamics.summarise of one run's log; a method without GST and SST (MESP, CCGA)
    gets the fitness columns only (its threshold columns are None)."""
    from gacc_ros.analysis.dynamics import summarise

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
    (analysis.dynamics: the slope), the share of inter-population children, the GDM's and SDM's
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


# ---------------------------------------------------------------- figures

def _bars(ax, runs, envs, team, names, paper_rows=None, paper_idx=None):
    width = 0.8 / max(1, len(names))
    x = np.arange(len(envs))
    for k, ds in enumerate(names):
        ms = [_mean(runs, ds, e, team) for e in envs]
        mean = [m[0] if m else np.nan for m in ms]
        sd = [m[1] if m else 0 for m in ms]
        ax.bar(x + (k - (len(names) - 1) / 2) * width, mean, width, yerr=sd, capsize=2, color=COLORS.get(ds),
               label=("lesioned CONE" if ds == LESIONED else ds.upper()))
        if paper_rows and paper_idx is not None:
            pv = [paper_rows.get(str(e), {}).get(ds, [np.nan, np.nan])[paper_idx] for e in envs]
            ax.plot(x + (k - (len(names) - 1) / 2) * width, pv, "o", mfc="none", mec=COLORS.get(ds), ms=6)
    caps = [next((r["max_placeable"] for r in runs if r["env"] == e), np.nan) for e in envs]
    ax.plot(x, caps, "k_", ms=18, label="most placeable per epoch")
    ax.set_xticks(x, [f"env {e}" for e in envs])
    ax.set_ylabel("blocks placed in correct sequence (per epoch)")
    ax.legend(fontsize=7)


def _save(fig, out: Path, name: str) -> str:
    """Write and close a figure; its file name."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    write_atomic(out / name, lambda fh: fig.savefig(fh, format="png", dpi=110))
    plt.close(fig)
    return name


def figures(runs: list[dict], out: Path, paper: dict, ref: list[dict] | None = None) -> list[str]:
    """Figures 6-9 and the specializations chart; `ref` (reference_cells.load): the best
    hand-written team of each cell drawn beside the methods."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    made = []
    envs = sorted({r["env"] for r in runs}, key=env_key)
    teams = sorted({r["team"] for r in runs})
    prow = (paper or {}).get("table6", {}).get("rows", {})
    for n in teams:
        present = {r["dataset"] for r in runs if r["team"] == n}  # a figure draws only what ran at this size
        idx = 0 if n <= 75 else 1  # the paper's nearest team size: 50 (Figure 6) or 100 (Figure 7)
        names = [m for m in ("ccga", "mesp", "cone") if m in present]
        if names:
            fig, ax = plt.subplots(figsize=(max(5, 1.4 * len(envs) + 2), 4))
            _bars(ax, runs, envs, n, names, prow, idx)
            best = [max((r["placed"] for r in ref or () if r["env"] == e and r["team"] == n), default=np.nan)
                    for e in envs]
            if not np.all(np.isnan(best)):
                ax.plot(np.arange(len(envs)), best, "_", color="0.45", ms=22, mew=2.5, linestyle="none",
                        label="best hand-written team")
                ax.legend(fontsize=7)
            ax.set_title(f"Figures 6/7: test-phase task performance, team {n}\n"
                         f"(bars: ours, mean +- SD over runs; circles: paper, team {(50, 100)[idx]})", fontsize=9)
            made.append(_save(fig, out, f"figure6-7_methods_team{n}.png"))
        names = [m for m in ("cone",) + ABLATIONS if m in present]
        # only the environments the ablations ran in: elsewhere a panel would hold CONE alone
        ablated = [e for e in envs if any(r["env"] == e and r["team"] == n and r["dataset"] in ABLATIONS for r in runs)]
        if len(names) > 1 and ablated:
            fig, ax = plt.subplots(figsize=(max(6.5, 1.4 * len(ablated) + 4), 4))
            _bars(ax, runs, ablated, n, names)
            ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)  # clear of the bars
            ax.set_title(f"Figures 8/9: CONE and its ablations, team {n}, mean +- SD over runs\n"
                         f"(CONE-1: without GDM, CONE-2: without SDM, CONE-3: without both)", fontsize=9)
            made.append(_save(fig, out, f"figure8-9_ablations_team{n}.png"))
    recs, _ = spec_table(runs)
    if recs:
        made.append(_specialization_figure(runs, recs, out))
    return made


def _display_name(dataset: str) -> str:
    return "lesioned CONE" if dataset == LESIONED else dataset.upper()


def _envs_ran(runs: list[dict], dataset: str, group: str) -> str:
    """The environments of a data set's environment group that have runs, e.g. '4, 6, 9, 10'."""
    members = dict(ENV_GROUPS)[group]
    return ", ".join(sorted({r["env"] for r in runs if r["dataset"] == dataset and r["env"] in members}, key=env_key))


def _specialization_figure(runs: list[dict], recs: list[dict], out: Path) -> str:
    """The fraction of fittest teams with each specialization, per data set: only the
    specializations some team shows get a bar and a legend entry; the others are named."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 4))
    labels = [f"{_display_name(r['dataset'])}\nenv{'s' if ',' in _envs_ran(runs, r['dataset'], r['envs']) else ''} "
              f"{_envs_ran(runs, r['dataset'], r['envs'])}" for r in recs]
    x = np.arange(len(recs))
    groups = SHOWN_GROUPS[:-1]
    shown = [g for g in groups if any(r[g] > 0 for r in recs)] or list(groups[:1])
    w = 0.8 / len(shown)
    colours = dict(zip(groups, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for k, g in enumerate(shown):
        ax.bar(x + (k - (len(shown) - 1) / 2) * w, [r[g] for r in recs], w, label=g, color=colours.get(g))
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel("fraction of teams")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)  # beside, not over, the bars
    absent = [g for g in groups if g not in shown]
    none = f"; no team had a {', '.join(absent)} robot" if absent else ""
    ax.set_title(f"Specializations that emerged (5.2): fraction of fittest teams with >= 1 such robot{none}", fontsize=9)
    return _save(fig, out, "figure_specialization.png")


# ---------------------------------------------------------------- findings

def _verdict(k: int, total: int, flat: bool = False, against: int = 0) -> str:
    """k of total cells agree with the paper; `against` cells significantly contradict it."""
    if total == 0:
        return "not tested (no such cells in this grid)"
    if flat:
        return "not testable (floor: every team compared placed under 1% of the placeable blocks)"
    if k == total:
        return "reproduced"
    if against and not k:
        return "reversed" if against == total else f"reversed in {against} of {total} cells"
    return "partly reproduced" if k else "not reproduced"


def _pair(r: dict | None) -> str:
    """'CONE 14.2 vs CCGA 9.1, p 0.003 (Bonferroni 0.009)' for one comparison."""
    if r is None:
        return "-"
    text = (f"{r['b'].upper()} {r['mean_b']:.2f} vs {r['a'].upper()} {r['mean_a']:.2f}, p {_fmt(r['p'], 3)}"
            f" (Bonferroni {_fmt(r['p_bonferroni'], 3)}{', significant' if r['significant'] else ''})")
    if r.get("n_pairs", 0) >= 2:
        text += (f", paired by seed ({r['n_pairs']} pairs) p {_fmt(r['p_paired'], 3)} (Bonferroni "
                 f"{_fmt(r['p_paired_bonferroni'], 3)}{', significant' if r['significant_paired'] else ''})")
    return text


def paired_view(sig: list[dict]) -> list[dict]:
    """The comparisons that have at least 2 pairs, with the paired test in the unpaired one's
    place: findings() over them gives each finding's verdict by paired tests."""
    return [{**r, "t": r["t_paired"], "p": r["p_paired"], "p_bonferroni": r["p_paired_bonferroni"],
             "significant": r["significant_paired"], "higher": r["higher_paired"]}
            for r in sig if r.get("n_pairs", 0) >= 2]


def incomplete_cells(runs: list[dict], grid_cfg: dict | None) -> list[tuple[str, str, int, int, int]]:
    """(method, env, team, runs there, runs planned) for every cell of grid.json's blocks that has
    fewer finished runs than planned (a grid still running, or one that lost runs)."""
    from gacc_ros.analysis.kept import blocks

    if not grid_cfg:
        return []
    planned = defaultdict(set)
    for methods, envs, teams, n in blocks(grid_cfg):  # checked (kept.check_grid): at most MAX_GRID_RUNS runs
        for m in methods:
            for e in envs:
                for t in teams:
                    planned[(m, str(e), int(t))].update(range(int(n)))
    have = defaultdict(set)
    for r in runs:
        if r["dataset"] == r["method"]:  # unlesioned
            have[(r["method"], r["env"], r["team"])].add(r["run"])
    return [(m, e, t, len(have[(m, e, t)] & want), len(want))
            for (m, e, t), want in sorted(planned.items(), key=lambda kv: (kv[0][0], env_key(kv[0][1]), kv[0][2]))
            if len(have[(m, e, t)] & want) < len(want)]


def findings(runs: list[dict], sig: list[dict], norm: list[dict], paper: dict) -> list[tuple[str, str, str, str]]:
    """(name, paper's claim, ours, verdict) for each of the paper's findings."""
    claims = (paper or {}).get("findings", {})
    s = [r for r in sig if r["unit"] == "run"]
    hard = lambda e: str(e).isdigit() and int(e) >= 4  # noqa: E731
    out = []
    allzero = all(r["placed"] == 0 for r in runs)
    zero_note = " All evolved teams placed 0 blocks in every test lifetime, so no difference can appear." if allzero else ""

    def flat(names, pred) -> bool:
        """Every run of these data sets in these environments placed nothing."""
        rs = [r for r in runs if r["dataset"] in names and pred(r["env"])]
        return bool(rs) and all(r["placed"] < FLOOR * max(1, r["max_placeable"]) for r in rs)

    def cells(fam, pred):
        return sorted({(r["env"], r["team"]) for r in s if r["family"] == fam and pred(r["env"])},
                      key=lambda c: (env_key(c[0]), c[1]))

    def get(fam, env, team, a, b):
        for r in s:
            if r["family"] == fam and r["env"] == env and r["team"] == team and {r["a"], r["b"]} == {a, b}:
                return r
        return None

    # 1. CONE vs CCGA/MESP, envs 4-10
    cs = [c for c in cells("methods", hard) if get("methods", *c, "ccga", "cone") and get("methods", *c, "mesp", "cone")]
    win = [c for c in cs if all(get("methods", *c, o, "cone")["higher"] == "cone" for o in ("ccga", "mesp"))]
    lose = [c for c in cs if any(get("methods", *c, o, "cone")["higher"] == o for o in ("ccga", "mesp"))]
    higher = [c for c in cs if all(get("methods", *c, o, "cone")["mean_b"] > get("methods", *c, o, "cone")["mean_a"]
                                   for o in ("ccga", "mesp"))]
    detail = "; ".join(f"env {e} team {n}: " + ", ".join(_pair(get("methods", e, n, o, "cone")) for o in ("ccga", "mesp"))
                       for e, n in cs)
    out.append(("CONE vs CCGA/MESP, environments 4-10", claims.get("methods_4_10", ""),
                f"CONE significantly above both in {len(win)} of {len(cs)} (env, team) cells, significantly below "
                f"one of them in {len(lose)}; its mean is above both in {len(higher)} of {len(cs)}. {detail}.{zero_note}",
                _verdict(len(win), len(cs), flat(MAIN, hard), len(lose))))
    # 2. envs 1-3
    cs = [c for c in cells("methods", lambda e: not hard(e))]
    quiet = [c for c in cs if not any(r["significant"] and r["higher"] == "cone" for r in s
                                      if r["family"] == "methods" and (r["env"], r["team"]) == c)]
    detail = "; ".join(f"env {e} team {n}: " + ", ".join(_pair(get("methods", e, n, o, "cone")) for o in ("ccga", "mesp"))
                       for e, n in cs)
    out.append(("CONE vs CCGA/MESP, environments 1-3", claims.get("methods_1_3", ""),
                f"no significant CONE advantage in {len(quiet)} of {len(cs)} cells. {detail}.{zero_note}",
                _verdict(len(quiet), len(cs), flat(MAIN, lambda e: not hard(e)))))
    # 3. lesion
    cs = [c for c in cells("lesion", lambda e: True) if get("lesion", *c, "cone", LESIONED)]
    drop = [c for c in cs if get("lesion", *c, "cone", LESIONED)["higher"] == "cone"]
    cone_runs = [r for r in runs if r["dataset"] == LESIONED]
    with_c = sum(r["n_lesioned"] > 0 for r in cone_runs)
    detail = "; ".join(f"env {e} team {n}: {_pair(get('lesion', e, n, 'cone', LESIONED))}" for e, n in cs)
    out.append(("Lesion drop", claims.get("lesion", ""),
                f"lesioned teams significantly below unlesioned in {len(drop)} of {len(cs)} cells ({detail}); constructors "
                f"emerged (and were replaced) in {with_c} of {len(cone_runs)} CONE teams"
                + (" - with no constructor the lesioned team is the unlesioned one." if with_c == 0 else ".")
                + zero_note, _verdict(len(drop), len(cs), flat(("cone", LESIONED), lambda e: True))
                if with_c else "not testable (no constructors emerged)"))
    # 4. ablation collapse
    cs = [c for c in cells("ablation", hard)]
    ok = []
    for c in cs:
        pairs = [get("ablation", *c, "cone", a) for a in ABLATIONS]
        pairs = [p for p in pairs if p]
        if pairs and all(p["higher"] == "cone" for p in pairs):
            ok.append(c)
    same = [r for r in s if r["family"] == "ablation" and r["a"] in ABLATIONS]
    comparable = sum(not r["significant"] for r in same)
    above = [c for c in cs if any((p := get("ablation", *c, "cone", a)) and p["higher"] == a for a in ABLATIONS)]
    detail = "; ".join(f"env {e} team {n}: " + ", ".join(_pair(get("ablation", e, n, "cone", a)) for a in ABLATIONS)
                       for e, n in cs)
    out.append(("Ablation collapse (CONE-1/2/3)", claims.get("ablation", ""),
                f"CONE significantly above every ablation in {len(ok)} of {len(cs)} cells of environments 4-10, "
                f"an ablation significantly above CONE in {len(above)}; "
                f"ablations comparable to CCGA/MESP in {comparable} of {len(same)} comparisons. {detail}.{zero_note}",
                _verdict(len(ok), len(cs), flat(("cone",) + ABLATIONS, hard), len(above))))
    # 5. specializations
    recs, _ = spec_table(runs, paper)
    desc = "; ".join(f"{r['dataset']} envs {r['envs']}: constructor {r['constructor']:.2f}, constructor/idle "
                     f"{r['constructor_idle']:.2f}, idle {r['idle']:.2f}, any {r['any_specialised']:.2f}"
                     for r in recs if r["dataset"] in MAIN)
    cone_hard = [r for r in recs if r["dataset"] == "cone" and r["envs"] == "4-10"]
    others_c = [r for r in recs if r["dataset"] in ("ccga", "mesp") and r["constructor"] > 0]
    if cone_hard and cone_hard[0]["constructor"] > 0 and not others_c:
        verdict = "partly reproduced (constructors only under CONE)"
    elif cone_hard:
        verdict = "not reproduced"
    else:
        verdict = "not tested (no CONE teams in environments 4-10)"
    out.append(("Specializations (fraction of teams)", claims.get("specialization", ""), desc + ".", verdict))
    # 6. normality
    n = [r for r in norm if r["unit"] == "run" and r["normal"] is not None]
    k = sum(r["normal"] for r in n)
    untestable = sum(r["normal"] is None for r in norm if r["unit"] == "run")
    out.append(("Normality (KS)", claims.get("normality", ""),
                f"{k} of {len(n)} testable run-level data sets normal by Lilliefors' KS (p >= 0.05); {untestable} "
                f"not testable (fewer than 3 runs or zero variance).", _verdict(k, len(n))))
    return out


# ---------------------------------------------------------------- projection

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


# ---------------------------------------------------------------- the report

def _json_input(path, what: str, kind: type):
    from gacc_ros.validation.files import read_text

    try:
        data = json.loads(read_text(path, what))
    except (ValueError, RecursionError):
        raise ConfigError(f"{path}: {what} is not valid JSON") from None
    if not isinstance(data, kind) or (kind is list and not all(isinstance(r, dict) and isinstance(r.get("name"), str)
                                                              for r in data)):
        raise ConfigError(f"{path}: {what} is not a JSON {'list of named records' if kind is list else 'mapping'}")
    return data


def make_report(results: str | Path, out: str | Path, paper_path: str | Path | None = None,
                bench_path: str | Path | None = None, command: str | None = None) -> Path:
    from gacc_ros.analysis.kept import check_grid

    results = Path(results)
    out = Path(out)
    grid_file = results.parent / "grid.json" if results.is_file() else results / "grid.json"
    grid_cfg = check_grid(_json_input(grid_file, "grid file", dict), str(grid_file)) if grid_file.exists() else None
    rows = load_results(results, grid_cfg)  # every input is read and checked before anything is written
    paper = load_yaml(paper_path or PAPER)
    bench = _json_input(bench_path, "benchmark file", list) if bench_path else None
    ref_path = (results.parent if results.is_file() else results) / reference_cells.FILE
    ref = reference_cells.load(ref_path) if ref_path.exists() else None
    runs = run_table(rows)
    dyn, dyn_md = dynamics_table(results.parent if results.is_file() else results, runs)  # read before writing
    sig = significance(rows, runs)
    norm = normality(rows, runs)
    try:
        t6, t6_md = table6(runs, paper)
        found = findings(runs, sig, norm, paper)
        paired = paired_view(sig)
        found_paired = findings(runs, paired, norm, paper) if paired else None
        bench_md = projection_md(bench) if bench else None
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
        if paper_path is None and bench_path is None:
            raise
        raise ConfigError(f"{paper_path or bench_path}: not in the format gacc report reads "
                          f"({type(exc).__name__}: {exc})") from None
    sp, sp_md = spec_table(runs, paper)
    lab, lab_md = label_table(rows)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "labels.csv", lab)
    write_csv(out / "table6.csv", t6)
    write_atomic(out / "table6.md", t6_md)
    write_csv(out / "significance.csv", sig)
    write_csv(out / "normality.csv", norm)
    write_csv(out / "specialization.csv", sp)
    write_atomic(out / "specialization.md", sp_md)
    write_csv(out / "runs.csv", runs)
    sig_run = [r for r in sig if r["unit"] == "run"]
    sig_md = md_table(["family", "env", "team", "a", "b", "n a", "n b", "mean a", "mean b", "t", "p", "m",
                       "p Bonferroni", "significant", "higher", "pairs", "p paired", "p paired Bonferroni",
                       "significant paired"],
                      [[r["family"], r["env"], r["team"], r["a"], r["b"], r["n_a"], r["n_b"], r["mean_a"], r["mean_b"],
                        r["t"], r["p"], r["bonferroni_m"], r["p_bonferroni"], "yes" if r["significant"] else "no",
                        r["higher"], r.get("n_pairs", 0), r.get("p_paired"), r.get("p_paired_bonferroni"),
                        "-" if r.get("n_pairs", 0) < 2 else "yes" if r["significant_paired"] else "no"]
                       for r in sig_run])
    write_atomic(out / "significance.md", sig_md)
    figs = figures(runs, out, paper, ref)
    if bench is not None:
        write_atomic(out / "bench_experiment.json", json.dumps(bench, indent=1) + "\n")

    md = ["# Reproduction report: CONE vs CCGA/MESP on GACC (sections 5 and 6)\n"]
    if command:
        md.append(f"Made by:\n\n```\n{command}\n```\n")
    md.append(f"Source table: `{results}` ({len(rows)} rows, {len({(r['dataset'], r['env'], r['team'], r['run']) for r in runs})} "
              f"test phases).\n")
    gens = sorted({(r["generations"], r["epochs"], r["iterations"]) for r in runs if r["generations"] is not None})
    if gens:
        md.append("Runs of " + "; ".join(f"{g} generations of {e} x {i}-iteration lifetimes" for g, e, i in gens)
                  + " (`runs.csv` gives each run's).\n")
    missing = incomplete_cells(runs, grid_cfg)
    if missing:
        md.append(f"**Incomplete grid**: {len(missing)} cell(s) have fewer finished runs than grid.json plans; "
                  "their statistics use the runs there: "
                  + "; ".join(f"{m} env {e} team {t}: {k} of {n}" for m, e, t, k, n in missing) + ".\n")
    if grid_cfg:
        p = grid_cfg["params"]
        md.append("## Scale\n")
        blocks = grid_cfg.get("cells") or [[grid_cfg["methods"], grid_cfg["envs"], grid_cfg["teams"], grid_cfg["runs"]]]
        shape = " + ".join(f"{', '.join(m)} x environments {', '.join(e)} x teams {', '.join(map(str, n))} x {r} runs"
                           for m, e, n, r in blocks)
        md.append(f"Grid `{grid_cfg['name']}`: {shape}; budget "
                  f"{('genotypes', 'lifetimes')[int(p.get('budget', 0))]} (E-12a); "
                  f"{('team', 'individual', 'provenance')[int(p.get('credit', p.get('individual_credit', 1)))]} credit (E-16, E-17); "
                  f"{p['generations']} generations; "
                  f"{p['genotypes_per_population'] or '10000 / team'} genotypes per population; lifetimes of "
                  f"{p['epochs']} epochs x {p['iterations']} iterations; {grid_cfg['test_lifetimes']} test lifetimes; "
                  f"lesion on {', '.join(grid_cfg['lesion_methods']) or 'none'}; shaping "
                  f"{'off' if not grid_cfg['shaping'] else json.dumps(grid_cfg['shaping'])}; grid seed {grid_cfg['seed']}.\n")
        md.append("Paper: CCGA, MESP, CONE and CONE-1/2/3 x environments 1-10 x teams 50, 100 x 20 runs; 100 "
                  "generations; 200 / 100 genotypes per population (Table 1); lifetimes of 10 epochs x 1000 "
                  "iterations; 100 test lifetimes.\n")
    md.append("## The paper's findings against ours\n")
    md.append("Statistics on run-level data sets (each value: a run's mean over its test lifetimes), two-sided "
              "Student's t-tests, Bonferroni at 0.95 with m = the comparisons in the (environment, team, family) cell. "
              "The last column: the same verdict by paired t-tests, runs matched by run seed (the same seeds and "
              "test layouts for every method of a cell in a paired grid; `-`: no pairs in this grid).\n")
    by_paired = {f[0]: f[3] for f in found_paired or ()}
    md.append(md_table(["finding", "paper", "ours", "verdict", "verdict, paired by seed"],
                       [list(f) + [by_paired.get(f[0], "-") if f[0] != "Normality (KS)" else "-"] for f in found]))
    md.append("\n## Table 6: blocks placed per epoch, ours beside the paper's\n")
    md.append("Ours: mean over runs of the test-phase mean; the paper's A / B are teams 50 / 100. "
              "`max/epoch` is the most blocks a perfect team can place (gacc_ros.task.capacity).\n")
    md.append(t6_md)
    if ref:
        ref_recs, ref_md = reference_cells.table(ref, runs, env_key)
        write_csv(out / "reference_cells.csv", ref_recs)
        md.append("\n## The hand-written reference strategies beside each cell\n")
        md.append(f"Blocks placed per epoch in the same environment and team size: the evolved methods' test-phase "
                  f"means (as in Table 6) beside hand-written teams (`{ref_path}`, made by `gacc study "
                  f"--reference-only`; the strategies: gacc_ros/analysis/world_study.py REFERENCE). A ratio well "
                  f"above 1 says the world rewards a behaviour that evolution did not find.\n")
        md += [f"- {name}: {what}" for name, what in REFERENCE.items()]
        md.append("")
        md += ref_md
    md.append("\n## Figures\n")
    md += [f"![{f}]({f})\n" for f in figs]
    md.append("\n## Significance (run level)\n")
    md.append(sig_md)
    md.append("\nThe lifetime-level tests (n = runs x lifetimes) are in `significance.csv` (unit = lifetime); "
              "normality per data set in `normality.csv`.\n")
    md.append("\n## Specializations (5.2)\n")
    md.append("Fraction of the fittest teams with at least one robot of each specialization over the test phase "
              "(label rules: gacc_ros/core/specialization.py, gacc_ros/analysis/testing.py).\n")
    md.append(sp_md)
    md.append("\nThe label distribution: share of a fittest team's robots with each label in a test lifetime "
              "(mean over lifetimes and runs; `labels.csv`).\n")
    md.append(lab_md)
    if dyn:
        write_csv(out / "dynamics.csv", dyn)
        md.append("\n## Evolution dynamics (2.3, 2.4)\n")
        md.append("Training fitness of the fittest team at the first and last generation, its climb per generation "
                  "over the last 10 (the slope; still rising means the runs stopped early), the share of children "
                  "made by inter-population recombination, the mean fraction of candidate sub-population pairs the "
                  "GDM and of population pairs the SDM judged similar, and the share of generations where that "
                  "fraction lay inside (0.1, 0.9) (the metric passes some pairs and refuses others), GST and SST "
                  "moves up and down per run, the mean S of the fittest controllers, the distinct labels and "
                  "specialised controllers among them (CONE), and the blocks dropped per lifetime in training "
                  "(where the log has them) and by the fittest team in its test phase (means over runs; "
                  "`dynamics.csv`; analysis/dynamics.py).\n")
        md.append(dyn_md)
    per_method = defaultdict(list)
    for r in runs:
        if r["dataset"] in MAIN + ABLATIONS:
            per_method[r["dataset"]].append(r)
    md.append("\n## Cost of this grid\n")
    md.append(md_table(["method", "runs", "mean evolution s/run", "mean s/generation", "mean best training fitness"],
                       [[m, len(v), float(np.mean([r["evolve_seconds"] for r in v])),
                         float(np.mean([r["seconds_per_generation"] for r in v])),
                         float(np.mean([r["best_fitness"] for r in v]))] for m, v in sorted(per_method.items())]))
    if bench is not None:
        md.append("\n## Projected wall time of the paper's full grid\n")
        md.append(bench_md)
    write_atomic(out / "report.md", "\n".join(md))
    return out / "report.md"
