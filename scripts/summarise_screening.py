"""The roles screening factorial's table (config/screening/): per cell (credit x drop reading)
and run, the fittest CONE team's test phase in environment 9: blocks placed per epoch, zone
drops and zone grips per epoch, blocks handed on per epoch (dropped in the zone, placed by
another robot), the refused share of robot-iterations, the shares of gripper (MO-2) and light
(MO-3) actions, and the role labels over the whole test phase (I-21). The cell individual /
closed drop is runs 0-2 of CONE on environment 9 of docs/results/paper_length, which have the
same seeds and the same reading.

    python scripts/summarise_screening.py > docs/results/roles_screening/table.md
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results"
CELLS = [(c, d) for c in ("individual", "provenance", "team") for d in (0, 1)]
CONSTRUCTORS = ("constructor_a", "constructor_b", "constructor_dropping_a", "constructor_dropping_b",
                "constructor_idle_a", "constructor_idle_b")


def _csv(path: Path) -> list[dict]:
    with open(path, encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def run_dirs(credit: str, drop: int) -> list[Path]:
    if (credit, drop) == ("individual", 0):
        base = RESULTS / "paper_length" / "runs" / "cone" / "env9" / "team20"
        return [base / f"run{r:02d}" for r in range(3)]
    base = RESULTS / "roles_screening" / f"{credit}_drop{drop}" / "runs" / "cone" / "env9" / "team20"
    return sorted(p for p in base.glob("run*") if (p / "done.json").exists())


def run_row(run: Path) -> dict:
    rows = [r for r in _csv(run / "rows.csv") if r["lesioned"] == "False"]
    robots = [r for r in _csv(run / "robots.csv") if r["lesioned"] == "False"]
    epochs, iterations = int(rows[0]["epochs"]), int(rows[0]["iterations"])
    per_epoch = lambda key: float(np.mean([float(r[key]) for r in rows])) / epochs
    robot_sum = lambda key: sum(float(r.get(key) or 0.0) for r in robots)
    labels = [r["label"] for r in robots]
    return {
        "run": run.name, "placed": float(np.mean([float(r["placed"]) for r in rows])),
        "zone_drops": per_epoch("zone_drops"), "zone_grips": per_epoch("zone_grips"),
        "handed_on": robot_sum("assists_per_lifetime") / epochs if "assists_per_lifetime" in robots[0] else float("nan"),
        "refused_share": robot_sum("refused_per_lifetime") / (len(robots) * epochs * iterations),
        "mo2_share": float(np.mean([float(r["share_grip_a"]) + float(r["share_grip_b"]) for r in robots])),
        "mo3_share": float(np.mean([float(r["share_detect_a"]) + float(r["share_detect_b"]) for r in robots])),
        "constructors": sum(label in CONSTRUCTORS for label in labels),
        "labels": ", ".join(f"{n} {k}" for k, n in sorted({k: labels.count(k) for k in set(labels)}.items())),
        "best_fitness": float(json.loads((run / "done.json").read_text()).get("best_fitness", "nan"))
        if (run / "done.json").exists() else float("nan"),
    }


def main() -> None:
    keys = ("placed", "zone_drops", "zone_grips", "handed_on", "refused_share", "mo2_share", "mo3_share")
    print("# The roles screening factorial\n\n" + " ".join(__doc__.split("\n\n")[0].split()) + "\n\n"
          "Made by `python scripts/summarise_screening.py` from the committed run folders.\n")
    print("| credit | drop reading | runs | placed/epoch | zone drops/epoch | zone grips/epoch | handed on/epoch | "
          "refused share | MO-2 share | MO-3 share | constructors (of 20 per team) | labels |\n" + "|---" * 12 + "|")
    for credit, drop in CELLS:
        rows = [run_row(r) for r in run_dirs(credit, drop)]
        if not rows:
            print(f"| {credit} | {('closed', 'open')[drop]} | 0 | | | | | | | | | not run |")
            continue
        mean = {k: float(np.mean([r[k] for r in rows])) for k in keys}
        print(f"| {credit} | {('closed', 'open')[drop]} | {len(rows)} | {mean['placed']:.2f} | {mean['zone_drops']:.2f} | "
              f"{mean['zone_grips']:.2f} | {mean['handed_on']:.2f} | {mean['refused_share']:.3f} | "
              f"{mean['mo2_share']:.4f} | {mean['mo3_share']:.4f} | {', '.join(str(r['constructors']) for r in rows)} | "
              f"{'; '.join(r['labels'] for r in rows)} |", flush=True)
    print("\nPer run (test-phase means over 100 lifetimes of 2 x 1000 iterations):\n")
    print("| credit | drop reading | run | placed/epoch | zone drops/epoch | zone grips/epoch | handed on/epoch |\n"
          + "|---" * 7 + "|")
    for credit, drop in CELLS:
        for r in (run_row(p) for p in run_dirs(credit, drop)):
            print(f"| {credit} | {('closed', 'open')[drop]} | {r['run']} | {r['placed']:.2f} | {r['zone_drops']:.2f} | "
                  f"{r['zone_grips']:.2f} | {r['handed_on']:.2f} |")


if __name__ == "__main__":
    sys.exit(main())
