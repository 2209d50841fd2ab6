"""The grid's results as the report reads them (section 5): every run's test-phase rows checked,
one record per run, the data sets of each (environment, team) cell, and the significance and
normality tests over them (analysis.stats)."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from gacc_ros.analysis import stats
from gacc_ros.analysis.protocol.test_phase import GROUPS
from gacc_ros.errors import ConfigError

PAPER = Path(__file__).resolve().parents[3] / "config" / "paper_table6.yaml"
MAIN = ("cone", "mesp", "ccga")
ABLATIONS = ("cone-1", "cone-2", "cone-3")
LESIONED = "cone_lesioned"
FAMILIES = {
    "methods": [("ccga", "mesp"), ("ccga", "cone"), ("mesp", "cone")],
    "lesion": [("cone", LESIONED)],
    "ablation": [("cone", a) for a in ABLATIONS] + [(a, b) for a in ABLATIONS for b in ("ccga", "mesp")],
}
SHOWN_GROUPS = ("constructor", "constructor_idle", "idle", "mover", "gripper", "detector", "any_specialised")
ENV_GROUPS = (("1-3", {"1", "2", "3"}), ("4-10", {str(k) for k in range(4, 11)}))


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
    planned = planned_runs(grid) if grid is not None else None
    if path.is_dir() and not (path / "results.csv").exists():
        folders = kept.run_folders(path)
        if not folders:
            raise ConfigError(f"{path}: holds neither results.csv nor finished runs ({KEPT_ROWS} with done.json)")
        rows, seen = [], {}
        for d in folders:
            f = d / "rows.csv"
            checked = kept.check_run(d, kept.run_folder(d, path), grid)
            _check_planned(checked, planned, f)
            for r in checked:
                key = tuple(r[k] for k in KEY)
                if key in seen:
                    raise ConfigError(f"{f}: repeats the rows of {seen[key]}")
                seen[key] = f
                rows.append(r)
    else:
        table = path / "results.csv" if path.is_dir() else path
        rows = read_results(table)
        _check_planned(rows, planned, table)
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


def placed_mean(runs, ds, env, team):
    v = [r["placed"] for r in runs if r["dataset"] == ds and r["env"] == env and r["team"] == team]
    return (float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else 0.0, len(v)) if v else None


def planned_runs(grid_cfg: dict) -> dict[tuple[str, str, int], set[int]]:
    """(method, env, team) -> the run numbers grid.json's blocks plan there."""
    from gacc_ros.analysis.kept import blocks

    planned = defaultdict(set)
    for methods, envs, teams, n in blocks(grid_cfg):  # checked (kept.check_grid): at most MAX_GRID_RUNS runs
        for m in methods:
            for e in envs:
                for t in teams:
                    planned[(m, str(e), int(t))].update(range(int(n)))
    return dict(planned)


def _check_planned(rows: list[dict], planned: dict | None, source: Path) -> None:
    """Every row is of a run grid.json plans (None: no grid.json): a table or run folder of
    another grid, mixed in, would otherwise enter its statistics unseen."""
    if planned is None:
        return
    for r in rows:
        if r["run"] not in planned.get((r["method"], str(r["env"]), r["team"]), ()):
            raise ConfigError(f"{source}: holds run {r['run']} of {r['method']} in environment {r['env']} at team "
                              f"{r['team']}, which grid.json beside it does not plan")


def incomplete_cells(runs: list[dict], grid_cfg: dict | None) -> list[tuple[str, str, int, int, int]]:
    """(method, env, team, runs there, runs planned) for every cell of grid.json's blocks that has
    fewer finished runs than planned (a grid still running, or one that lost runs)."""
    if not grid_cfg:
        return []
    planned = planned_runs(grid_cfg)
    have = defaultdict(set)
    for r in runs:
        if r["dataset"] == r["method"]:  # unlesioned
            have[(r["method"], r["env"], r["team"])].add(r["run"])
    return [(m, e, t, len(have[(m, e, t)] & want), len(want))
            for (m, e, t), want in sorted(planned.items(), key=lambda kv: (kv[0][0], env_key(kv[0][1]), kv[0][2]))
            if len(have[(m, e, t)] & want) < len(want)]
