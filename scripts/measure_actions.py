"""Why do evolved networks never choose the gripper (MO-2) or light (MO-3) action? For each
controller, the outputs of its networks over recorded lifetimes (env 9 by default, the team
cloned from a controller file or a grid's fittest teams): how often each output is the
argmax (the action of 3.3.5), each output's mean, and the margin by which the best move
output (MO-0, MO-1) beats the best other one (MO-2, MO-3), over all iterations and over those
in which the robot holds a block in the zone (where a drop could pay, 5.2.2).

    python scripts/measure_actions.py docs/results/paper_length/shaped.json \\
        docs/results/paper_length/runs/cone/env9/team20/run0*/best_team.json > docs/results/roles/actions.md
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from gacc_ros import params as P
from gacc_ros.core import layout
from gacc_ros.evaluation.batch import BatchEvaluator
from gacc_ros.io import weights as W


def team_of(path: Path, n: int) -> np.ndarray:
    """(n, 4, 24): a team file as it is, a controller file cloned over n robots."""
    w, _ = W.load(path)
    return np.repeat(w[None], n, axis=0) if w.ndim == 2 else w


def measure(team: np.ndarray, env: str, params: dict, lifetimes: int, seed: int) -> dict:
    outputs, held_in_zone = [], []
    cfg = layout.make_cfg(params)
    lo, hi = cfg[layout.C_ZONE_LO], cfg[layout.C_ZONE_HI]

    def keep(epoch, start, rec):
        outputs.append(rec.outputs.reshape(-1, 4))
        xy = rec.pose[:, :-1, :, :2]
        zone = ((xy >= lo) & (xy <= hi)).all(axis=-1)
        held_in_zone.append((zone & (rec.carrying[:, :-1] >= 0)).reshape(-1))

    ev = BatchEvaluator(env, len(team), params)
    ev.evaluate(np.repeat(team[None], lifetimes, axis=0), np.arange(seed, seed + lifetimes), on_epoch=keep)
    o, z = np.concatenate(outputs), np.concatenate(held_in_zone)
    margin = np.maximum(o[:, 0], o[:, 1]) - np.maximum(o[:, 2], o[:, 3])
    wins = np.bincount(o.argmax(axis=1), minlength=4) / len(o)
    return {"wins": wins, "mean": o.mean(axis=0), "margin": np.median(margin),
            "close": float((margin < 0.05).mean()), "zone_share": float(z.mean()),
            "zone_margin": float(np.median(margin[z])) if z.any() else float("nan"),
            "out_w": float(np.abs(team[:, :, 20:]).mean())}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("controllers", type=Path, nargs="+", help="controller or team weights files")
    ap.add_argument("--env", default="9")
    ap.add_argument("--team", type=int, default=20, help="robots a controller file is cloned over")
    ap.add_argument("--lifetimes", type=int, default=5)
    ap.add_argument("--seed", type=int, default=700)
    ap.add_argument("--drop-reading", type=int, choices=(0, 1), default=0, help="I-9b: the reading of a grid's runs")
    args = ap.parse_args()
    params = P.merge(P.defaults(), {"epochs": 1, "iterations": 1000, "drop_reading": args.drop_reading}, "measure")
    print("# Which action the networks choose, and by how much\n\n" + " ".join(__doc__.split("\n\n")[0].split())
          + f"\n\nMade by `python scripts/measure_actions.py {' '.join(sys.argv[1:])}` ({args.lifetimes} lifetimes "
          f"of 1 x 1000 iterations in environment {args.env}, seeds {args.seed}..{args.seed + args.lifetimes - 1}, "
          f"drop reading {args.drop_reading}).\n")
    print("| controller | MO-0 wins | MO-1 wins | MO-2 wins | MO-3 wins | mean MO-0..3 | median margin | "
          "margin < 0.05 | holding in the zone | median margin there | mean abs output weight |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|")
    for path in args.controllers:
        r = measure(team_of(path, args.team), args.env, params, args.lifetimes, args.seed)
        print(f"| {path} | " + " | ".join(f"{v:.4f}" for v in r["wins"]) + " | "
              + ", ".join(f"{v:.2f}" for v in r["mean"]) + f" | {r['margin']:.3f} | {r['close']:.4f} | "
              f"{r['zone_share']:.3f} | {r['zone_margin']:.3f} | {r['out_w']:.2f} |", flush=True)


if __name__ == "__main__":
    main()
