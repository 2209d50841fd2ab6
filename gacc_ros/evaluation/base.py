"""The Evaluator interface: team genotypes and seeds in, fitness and behaviour statistics out."""

from __future__ import annotations

import dataclasses
from typing import Protocol

import numpy as np

from gacc_ros.core.specialization import degree

CREDIT_TEAM, CREDIT_INDIVIDUAL, CREDIT_PROVENANCE = 0, 1, 2  # the `credit` parameter's values


@dataclasses.dataclass
class EvalResult:
    """Outcome of T team lifetimes (section 4.1: a lifetime is E epochs of I iterations).

    fitness (T,)        the environment's fitness per lifetime (GACC: mean blocks placed per epoch)
    placed (T, E)       blocks placed in correct sequence, per epoch
    behaviour (T, n, 8) per-robot iteration counts of each `Behaviour` category
    switches (T, n)     action switches A of equation 1 (section 2.2)
    possible_switches   N of equation 1: E * (I - 1)
    stats               name -> (T, E) array, read by the shaping fitness functions
    robot_fitness (T, n) each robot's own share: GACC, the blocks it placed per epoch; other
                        environments, the team's fitness (E-16: individual credit)
    robot_assists (T, n) GACC: blocks per epoch that the robot dropped in the zone and another
                        robot then placed (E-17: provenance credit); other environments 0
    robot_counts        name -> (T, n) per-robot counts summed over the lifetime's epochs
                        (layout.ROBOT_COUNTS: placed, drops, refused placement attempts; I-21);
                        empty where the evaluator does not report them
    """

    fitness: np.ndarray
    placed: np.ndarray
    behaviour: np.ndarray
    switches: np.ndarray
    possible_switches: int
    stats: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    robot_fitness: np.ndarray | None = None
    robot_counts: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    robot_assists: np.ndarray | None = None

    def credit(self, mode: int, weight: float = 0.0) -> np.ndarray:
        """The fitness each robot's genotypes receive, (T, n), by the `credit` parameter: 0 the
        team's (2.1: "collectively evaluated"), 1 the robot's own (E-16), 2 its own plus
        `weight` for each block it dropped in the zone that another robot placed (E-17)."""
        if mode == CREDIT_TEAM or self.robot_fitness is None:
            return np.repeat(self.fitness[:, None], self.behaviour.shape[1], axis=1)
        if mode == CREDIT_PROVENANCE and self.robot_assists is not None:
            return self.robot_fitness + weight * self.robot_assists
        return self.robot_fitness

    def specialization(self) -> np.ndarray:
        """S = A / N per robot (equation 1), shape (T, n)."""
        return degree(self.switches, self.possible_switches)

    def __getitem__(self, index) -> "EvalResult":
        """The same result restricted to some lifetimes (an index or slice over T)."""
        idx = np.atleast_1d(np.arange(len(self.fitness))[index])
        return EvalResult(
            self.fitness[idx], self.placed[idx], self.behaviour[idx], self.switches[idx],
            self.possible_switches, {k: v[idx] for k, v in self.stats.items()},
            None if self.robot_fitness is None else self.robot_fitness[idx],
            {k: v[idx] for k, v in self.robot_counts.items()},
            None if self.robot_assists is None else self.robot_assists[idx],
        )

    @staticmethod
    def concatenate(parts: list["EvalResult"]) -> "EvalResult":
        return EvalResult(
            np.concatenate([p.fitness for p in parts]),
            np.concatenate([p.placed for p in parts]),
            np.concatenate([p.behaviour for p in parts]),
            np.concatenate([p.switches for p in parts]),
            parts[0].possible_switches,
            {k: np.concatenate([p.stats[k] for p in parts]) for k in parts[0].stats},
            None if any(p.robot_fitness is None for p in parts) else np.concatenate([p.robot_fitness for p in parts]),
            {k: np.concatenate([p.robot_counts[k] for p in parts]) for k in parts[0].robot_counts
             if all(k in p.robot_counts for p in parts)},
            None if any(p.robot_assists is None for p in parts) else np.concatenate([p.robot_assists for p in parts]),
        )


class Evaluator(Protocol):
    """Maps team genotypes to fitness; every entry of gacc_ros.evaluation.REGISTRY is one.

    evaluate(teams (T, n, 4, 24) float64 controller weights (docs/architecture.md),
    seeds (T,) int) -> EvalResult over the T lifetimes. The same (team, seed) gives the same
    result in any batch and any number of processes. close() frees what the evaluator holds
    (worker processes, ROS clients); an evaluator is also a context manager that closes.
    """

    env: str
    params: dict

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray) -> EvalResult: ...

    def close(self) -> None: ...

    def __enter__(self) -> "Evaluator": ...

    def __exit__(self, *exc) -> None: ...


class Closing:
    """close() (nothing to free by default) and context-manager use, for evaluators."""

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()
