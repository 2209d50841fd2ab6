"""Can a team express the paper's roles? How often robots drop a refused block in the zone and
pick a dropped block up there (5.1, 6.1), for random networks and for mutants of a team.

The measure behind interpretation I-7b (docs/interpretations.md): a drop in the zone is a drop
of a refused block, because a carrier entering the zone tries to place in that iteration
(world/actuators.settle) and drops at the earliest in the next one.
"""

from __future__ import annotations

import numpy as np

from gacc_ros.evaluation.base import EvalResult


def role_fractions(result: EvalResult) -> dict[str, float]:
    """Fractions over the robots (and teams) of `result`: ever refused in the zone, ever dropped
    there, ever gripped a block there (a dropped one), and the team's blocks placed per epoch."""
    c = result.robot_counts
    return {"placed": float(np.mean(result.fitness)),
            "robots_refused": float(np.mean(c["refused"] > 0)),
            "robots_zone_drop": float(np.mean(c["zone_drops"] > 0)),
            "robots_zone_grip": float(np.mean(c["zone_grips"] > 0)),
            "teams_zone_drop": float(np.mean(c["zone_drops"].sum(axis=1) > 0)),
            "teams_zone_grip": float(np.mean(c["zone_grips"].sum(axis=1) > 0))}


def random_teams(rng: np.random.Generator, teams: int, robots: int, gene_range: float = 1.0) -> np.ndarray:
    """(T, n, 4, 24) uniform random networks."""
    return rng.uniform(-gene_range, gene_range, (teams, robots, 4, 24))


def mutant_teams(team: np.ndarray, rng: np.random.Generator, teams: int, params: dict) -> np.ndarray:
    """(T, n, 4, 24) burst-mutated copies of `team` (n, 4, 24), as the evolution makes children (4.4)."""
    from gacc_ros.evolution.operators import burst_mutation

    base = np.broadcast_to(np.asarray(team, dtype=np.float64), (teams,) + np.shape(team))
    return burst_mutation(np.array(base), rng, params["mutation_prob"], params["cauchy_scale"],
                          params["gene_range"])
