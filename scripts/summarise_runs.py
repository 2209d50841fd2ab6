"""Summarise `gacc evolve` + `gacc test-phase` run folders: test-phase blocks placed per epoch,
drops and grips in the zone, the robots' roles (I-21), the lesion, and CONE's dynamics
(gacc_ros.analysis.studies.dynamics). Prints markdown tables and writes one CSV row per run.

    python scripts/summarise_runs.py RUN_DIR [RUN_DIR ...] --csv runs.csv
"""

from __future__ import annotations

import argparse
import csv
import json
from collections import Counter
from pathlib import Path

import numpy as np

from gacc_ros.analysis.studies.dynamics import summarise
from gacc_ros.analysis.writers import cell, md_table, write_csv
from gacc_ros.evolution.rundir import read_log


def _rows(path: Path) -> list[dict]:
    with open(path, encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def run_summary(run: Path) -> dict:
    record = json.loads((run / "best_team.json").read_text())["meta"]
    out = {"run": run.name, "method": record.get("method"), "env": record.get("env"), "seed": record.get("seed")}
    out.update(summarise(read_log(run / "generations.jsonl")))
    rows = _rows(run / "test_rows.csv")
    plain = [r for r in rows if r["lesioned"] in ("False", "false", "0")]
    lesioned = [r for r in rows if r not in plain]
    placed = np.array([float(r["placed"]) for r in plain])
    out.update({"test_mean": float(placed.mean()), "test_sd": float(placed.std(ddof=1)),
                "lifetimes": len(plain),
                "lifetimes_with_zone_drop": int(sum(int(r.get("zone_drops", 0)) > 0 for r in plain)),
                "lifetimes_with_zone_grip": int(sum(int(r.get("zone_grips", 0)) > 0 for r in plain)),
                "zone_drops_per_lifetime": float(np.mean([int(r.get("zone_drops", 0)) for r in plain])),
                "zone_grips_per_lifetime": float(np.mean([int(r.get("zone_grips", 0)) for r in plain])),
                "lesion_mean": float(np.mean([float(r["placed"]) for r in lesioned])) if lesioned else None,
                "n_lesioned": int(lesioned[0]["n_lesioned"]) if lesioned else 0})
    robots = _rows(run / "test_robots.csv")
    labels = Counter(r["label"] for r in robots if r.get("lesioned", "False") in ("False", "false", "0"))
    out["labels"] = " ".join(f"{k}:{v}" for k, v in sorted(labels.items()))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--csv", type=Path, default=None)
    a = ap.parse_args()
    summaries = [run_summary(r) for r in a.runs if (r / "test_rows.csv").exists()]
    cols = ["run", "test_mean", "test_sd", "lesion_mean", "n_lesioned", "lifetimes_with_zone_drop",
            "lifetimes_with_zone_grip", "zone_drops_per_lifetime", "zone_grips_per_lifetime", "best_ever",
            "climb_last_10", "gdm_in_band", "sdm_in_band", "gst_up", "gst_down", "sst_up", "sst_down", "labels"]
    print(md_table(cols, ([s[c] for c in cols] for s in summaries), fmt=lambda x: cell(x, 3)), end="")
    if a.csv and summaries:
        write_csv(a.csv, summaries)

if __name__ == "__main__":
    main()
