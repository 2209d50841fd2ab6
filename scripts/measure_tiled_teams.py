"""How jammed are the evolved teams? The fittest teams of a grid's runs, each robot's
controller repeated over teams of other sizes (robot i gets controller i mod 20): blocks placed
per epoch (and per robot), the share of robot-iterations whose placement was refused (a robot
holding a block the sequence rule does not want yet), and drops per epoch. A share near 0.7
(the heuristic of 6.2) means a jam that dropping resolves; a share near 0.1 bounds what a
dropping reflex can free. The last columns measure that reflex: the same teams, the same seeds,
with the dropper's zone behaviour written over the networks (layout.KIND_NETWORK_DROPPER: drop
a refused block; in the zone with nothing in hand, no gripper or light action), then the
fetcher's (KIND_NETWORK_FETCHER: that, and first take a zone block that may be placed now,
the constructors' part of 6.1, with the world's knowledge of what may be placed).

    python scripts/measure_tiled_teams.py docs/results/paper_length --env 4 6 9 10 --teams 20 50 \
        --methods cone ccga mesp > docs/results/paper_length/jam.md

--drop-reading 1 measures the same under the open drop (I-9b): a probe that drops keeps its
gripper open and forages on, instead of closing it for the rest of the epoch (the evolved
networks never reopen it), so the reflexes' cost is no longer that of lost robots.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from gacc_ros import params as P
from gacc_ros.core import layout
from gacc_ros.evaluation import make_evaluator
from gacc_ros.io import weights as wio


def measure(results: Path, env: str, team_size: int, methods, params: dict, lifetimes: int, seed: int):
    seeds = np.arange(lifetimes, dtype=np.int64) + seed
    iterations = params["epochs"] * params["iterations"]
    epochs = lifetimes * params["epochs"]
    rows = []
    with make_evaluator(env, team_size, params, 1) as ev:
        for method in methods:
            runs = sorted((results / "runs" / method / f"env{env}").glob("team*/run*/best_team.json"))
            got = []
            for path in runs:
                team, _ = wio.load(path)
                teams = np.repeat(np.resize(team, (team_size,) + team.shape[1:])[None], lifetimes, axis=0)
                r, drop, fetch = (ev.evaluate(teams, seeds, kinds=k) for k in
                                  (layout.KIND_NETWORK, layout.KIND_NETWORK_DROPPER, layout.KIND_NETWORK_FETCHER))
                got.append((r.placed.mean(), r.robot_counts["refused"].sum() / (lifetimes * team_size * iterations),
                            r.robot_counts["drops"].sum() / epochs, drop.placed.mean(),
                            drop.robot_counts["drops"].sum() / epochs, fetch.placed.mean()))
            if got:
                placed, refused, drops, drop_placed, drop_drops, fetch_placed = np.mean(got, axis=0)
                rows.append({"method": method, "team": team_size, "runs": len(got), "placed": placed,
                             "per_robot": placed / team_size, "refused_share": refused, "drops": drops,
                             "drop_placed": drop_placed, "drop_drops": drop_drops, "fetch_placed": fetch_placed})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path, help="a grid's kept results folder (runs/<method>/env<E>/...)")
    ap.add_argument("--env", nargs="+", default=["9"])
    ap.add_argument("--teams", type=int, nargs="+", default=[20, 50])
    ap.add_argument("--methods", nargs="+", default=["cone", "ccga"])
    ap.add_argument("--lifetimes", type=int, default=10)
    ap.add_argument("--epochs", type=int, default=2, help="epochs of 1000 iterations per lifetime")
    ap.add_argument("--seed", type=int, default=500)
    ap.add_argument("--drop-reading", type=int, choices=(0, 1), default=0,
                    help="0: a drop closes the gripper (the grids' reading); 1: the open drop (I-9b)")
    args = ap.parse_args()
    params = P.merge(P.defaults(), {"epochs": args.epochs, "iterations": 1000, "drop_reading": args.drop_reading},
                     "measure")
    about = " ".join(__doc__.split("\n\n")[0].split())
    print("# The evolved teams' jam, and what dropping and fetching would pay them\n\n" + about + "\n\nMade by "
          f"`python scripts/measure_tiled_teams.py {' '.join(sys.argv[1:])}` ({args.lifetimes} lifetimes of "
          f"{args.epochs} x 1000 iterations, seeds {args.seed}..{args.seed + args.lifetimes - 1}).\n")
    print("| env | method | team | runs | placed/epoch | per robot | refused share | drops/epoch | with the drop "
          "reflex: placed/epoch | its drops/epoch | with the drop and fetch reflex: placed/epoch |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|")
    for env in args.env:
        for n in args.teams:
            for r in measure(args.results, env, n, args.methods, params, args.lifetimes, args.seed):
                print(f"| {env} | {r['method']} | {r['team']} | {r['runs']} | {r['placed']:.2f} | "
                      f"{r['per_robot']:.2f} | "
                      f"{r['refused_share']:.3f} | {r['drops']:.2f} | {r['drop_placed']:.2f} | {r['drop_drops']:.2f} | "
                      f"{r['fetch_placed']:.2f} |", flush=True)


if __name__ == "__main__":
    main()
