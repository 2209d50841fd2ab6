"""Before/after of a robot sensing what it holds and the structures' lights (carry_light,
placed_light; interpretation I-7b): the fractions of random networks and of mutants of an
evolved team that drop a refused block in the zone and that grip a dropped block there
(gacc_ros.analysis.studies.roles). Prints a markdown table and writes JSON.

    python scripts/measure_roles.py --team docs/results/world/a_only_team.json --out roles.json \
        --configs carry_light=0,placed_light=0 carry_light=1,placed_light=1
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from gacc_ros import params as P
from gacc_ros.analysis.studies.roles import mutant_teams, random_teams, role_fractions
from gacc_ros.evaluation.batch import PoolEvaluator
from gacc_ros.io import weights as wio


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--team", required=True, help="an evolved team's weights file (its mutants are measured)")
    ap.add_argument("--envs", nargs="+", default=["4", "9"])
    ap.add_argument("--teams", type=int, default=50, help="random teams and mutants per cell")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=None)
    ap.add_argument("--configs", nargs="+", default=["carry_light=0,placed_light=0", "carry_light=1,placed_light=1"],
                    help="parameter sets compared, each KEY=VALUE[,KEY=VALUE]")
    a = ap.parse_args()
    team, _ = wio.load(a.team)
    rows = []
    for env in a.envs:
        for config in a.configs:
            overrides = {k: int(v) for k, v in (kv.split("=") for kv in config.split(","))}
            p = P.merge(P.defaults(), {"epochs": 2, "iterations": 1000, **overrides})
            with PoolEvaluator(env, team.shape[0], p, a.workers) as ev:
                for source in ("random", "mutants"):
                    rng = np.random.default_rng(7)
                    teams = (random_teams(rng, a.teams, team.shape[0]) if source == "random"
                             else mutant_teams(team, rng, a.teams, p))
                    row = {"env": env, "config": config, "teams": source,
                           **role_fractions(ev.evaluate(teams, np.arange(a.teams)))}
                    rows.append(row)
                    print(json.dumps(row), flush=True)
    keys = ["placed", "robots_refused", "robots_zone_drop", "robots_zone_grip", "teams_zone_drop", "teams_zone_grip"]
    print("| env | teams | parameters | " + " | ".join(keys) + " |")
    print("|---" * (3 + len(keys)) + "|")
    for r in rows:
        print(f"| {r['env']} | {r['teams']} | {r['config']} | " + " | ".join(f"{r[k]:.3f}" for k in keys) + " |")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
