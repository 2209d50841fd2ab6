"""A team lifetime: E epochs of I iterations, each epoch a fresh random scenario (4.1).

`run_lifetimes` is shared by every evaluator; `step_epoch` is what differs (batch world or
pymunk world).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from gacc_ros.evaluation.base import EvalResult
from gacc_ros.task import fitness
from gacc_ros.core import layout
from gacc_ros.core.specialization import possible_switches
from gacc_ros.world.state import new_epoch

# step_epoch(state, weights, behaviour, switches, record) -> (stats (B, NSTAT), recording)
EpochStepper = Callable[..., tuple]


def check_teams(teams: np.ndarray, seeds: np.ndarray, n: int | None) -> tuple[np.ndarray, np.ndarray]:
    teams = np.ascontiguousarray(teams, dtype=np.float64)
    seeds = np.asarray(seeds, dtype=np.int64).reshape(-1)
    if teams.ndim != 4 or teams.shape[2:] != (4, 24):
        raise ValueError(f"teams must be (T, n, 4, 24), got {teams.shape}")
    if n is not None and teams.shape[1] != n:
        raise ValueError(f"teams have {teams.shape[1]} robots, the evaluator {n}")
    if len(seeds) != len(teams):
        raise ValueError(f"{len(teams)} teams but {len(seeds)} seeds")
    if not np.isfinite(teams).all():
        raise ValueError("teams contain NaN or infinite weights")
    return teams, seeds


def run_lifetimes(environment, params: dict, cfg: np.ndarray, teams: np.ndarray, seeds: np.ndarray, kinds: np.ndarray,
                  step_epoch: EpochStepper, on_epoch=None) -> EvalResult:
    """Evaluate T teams; on_epoch(epoch, state, recording) sees each epoch (for bags)."""
    T, n = teams.shape[:2]
    E, I = params["epochs"], params["iterations"]
    behaviour = np.zeros((T, n, 8), dtype=np.int64)
    switches = np.zeros((T, n), dtype=np.int64)
    stats = np.zeros((T, E, layout.NSTAT))
    counts = {name: np.zeros((T, n), dtype=np.int64) for name in layout.ROBOT_COUNTS}
    for e in range(E):
        state = new_epoch(environment, n, cfg, seeds, e, kinds)
        start = state.copy() if on_epoch else None
        stats[:, e], rec = step_epoch(state, teams, behaviour, switches, on_epoch is not None)
        for name, field in layout.ROBOT_COUNTS.items():
            counts[name] += state.ri[:, :, field]
        if on_epoch:
            rec.final = state
            on_epoch(e, start, rec)
    return collect(environment, cfg, stats, behaviour, switches, counts["placed"], I, counts)


def collect(environment, cfg: np.ndarray, stats: np.ndarray, behaviour: np.ndarray, switches: np.ndarray,
            robot_placed: np.ndarray, iterations: int, robot_counts: dict | None = None) -> EvalResult:
    """The EvalResult of T lifetimes out of their epochs' counts, whatever world ran them.

    stats (T, E, NSTAT) per epoch; behaviour (T, n, 8), switches (T, n), robot_placed (T, n)
    summed over the epochs; environment: the task.environments entry; robot_counts: name -> (T, n)
    (layout.ROBOT_COUNTS), where the world reports them.
    """
    n, E = behaviour.shape[1], stats.shape[1]
    fit = fitness.lifetime_fitness(environment.fitness, stats, n, iterations, cfg)
    return EvalResult(
        fitness=fit,
        placed=stats[:, :, layout.ST_PLACED].astype(np.int64),
        behaviour=behaviour,
        switches=switches,
        possible_switches=possible_switches(E, iterations, int(cfg[layout.C_PERIOD])),
        stats={name: stats[:, :, k] for k, name in enumerate(layout.STAT_NAMES)},
        robot_fitness=fitness.robot_fitness(environment.fitness, robot_placed, fit, E),
        robot_counts=dict(robot_counts or {}),
        robot_assists=None if robot_counts is None or "assists" not in robot_counts
        else fitness.robot_assists(environment.fitness, robot_counts["assists"], E),
    )
