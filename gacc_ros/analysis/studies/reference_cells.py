"""The hand-written reference strategies beside each cell of a grid (6.2's heuristic and the
division of labour of 5.1 and 6.1 written in): what a team that drops refused blocks and
fetches in the zone places in the same environment and team size, next to what evolution
found there. Reads the reference.csv that `gacc study --reference-only` writes.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from gacc_ros.analysis.studies.world_study import REFERENCE, REFERENCE_COLS
from gacc_ros.errors import ConfigError
from gacc_ros.validation.files import read_text

FILE = "reference.csv"
EVOLVED = ("cone", "ccga", "mesp")


def load(path: Path) -> list[dict]:
    """reference.csv's rows, every cell checked; one ConfigError line naming the file."""
    text = read_text(path, "reference strategies table")
    reader = csv.DictReader(io.StringIO(text.lstrip("\ufeff")))
    if reader.fieldnames != REFERENCE_COLS:
        raise ConfigError(f"{path}: columns {reader.fieldnames} are not a reference table's "
                          f"({', '.join(REFERENCE_COLS)}; made by gacc study --reference-only)")
    from gacc_ros.analysis.tables import _amount, _count, most_placeable
    from gacc_ros.params import MAX_TEAM

    kinds = {"team": _count, "waiters": _count, "capacity": _count, "blocks": _count, "placed": _amount,
             "placed_sd": _amount, "drops": _amount, "zone_grips": _amount}
    rows = []
    for k, r in enumerate(reader, 2):
        if None in r or None in r.values():
            raise ConfigError(f"{path}: line {k} has not the header's {len(REFERENCE_COLS)} fields")
        if r["strategy"] not in REFERENCE:
            raise ConfigError(f"{path}: line {k}: unknown strategy {r['strategy']!r} (one of {', '.join(REFERENCE)})")
        if not _env_known(r["env"]):
            raise ConfigError(f"{path}: line {k}: unknown environment {r['env']!r}")
        cells = {}
        for col, kind in kinds.items():
            try:
                cells[col] = kind(r[col].strip())
            except ValueError as exc:
                raise ConfigError(f"{path}: line {k}, column '{col}': {r[col]!r} is not {exc}") from None
        if not 1 <= cells["team"] <= MAX_TEAM:
            raise ConfigError(f"{path}: line {k}, column 'team': {cells['team']} is outside [1, {MAX_TEAM}]")
        if cells["placed"] > most_placeable(r["env"]):
            raise ConfigError(f"{path}: line {k}, column 'placed': {cells['placed']!r} is above environment "
                              f"{r['env']}'s most placeable blocks per epoch ({most_placeable(r['env'])})")
        rows.append({**r, "placed": cells["placed"], "team": cells["team"], "placed_sd": cells["placed_sd"]})
    return rows


def _env_known(name: str) -> bool:
    from gacc_ros.errors import GaccError
    from gacc_ros.task import environments

    try:
        return environments.get(name).robots is None
    except GaccError:
        return False


def table(ref: list[dict], runs: list[dict], env_order) -> tuple[list[dict], str]:
    """One record per (env, team) cell of `runs` that the reference table covers: the evolved
    methods' mean test-phase placed per epoch, then each strategy's; and the markdown table.
    env_order: the sort key of environment names (the report's)."""
    import numpy as np

    from gacc_ros.analysis.writers import md_table

    cells = sorted({(r["env"], r["team"]) for r in runs}, key=lambda c: (env_order(c[0]), c[1]))
    recs = []
    for env, team in cells:
        mine = [r for r in ref if r["env"] == env and r["team"] == team]
        if not mine:
            continue
        rec = {"env": env, "team": team}
        for m in EVOLVED:
            v = [r["placed"] for r in runs if r["dataset"] == m and r["env"] == env and r["team"] == team]
            rec[m] = float(np.mean(v)) if v else None
        for r in mine:
            rec[r["strategy"]] = r["placed"]
        best = max(mine, key=lambda r: r["placed"])
        top = max((rec[m] for m in EVOLVED if rec[m] is not None), default=None)
        rec["best_strategy"] = best["strategy"]
        rec["best_over_evolved"] = None if not top else best["placed"] / top
        recs.append(rec)
    heads = ["env", "team", *(m.upper() for m in EVOLVED), *REFERENCE, "best hand-written / best evolved"]
    fmt = lambda v: "-" if v is None else f"{v:.2f}"  # noqa: E731
    body = [[rec["env"], str(rec["team"]), *(fmt(rec[m]) for m in EVOLVED), *(fmt(rec.get(s)) for s in REFERENCE),
             fmt(rec["best_over_evolved"])] for rec in recs]
    return recs, md_table(heads, body, fmt=str)
