"""What CONE, MESP and CCGA share: the ask/tell contract, the run RNG, exact pickle-free
state, the fittest team.

The contract (every registered method; tests/test_contracts.py checks it):
- `ask() -> (teams (T, n, 4, 24) float64, seeds (T,) int64)`: the lifetimes to evaluate next;
- `tell(result: EvalResult)` with the result of exactly those T lifetimes; it returns the
  generation's metrics (the `summary` dict: generation, best, mean, best_ever, gst, sst,
  inter, intra, ...) after the generation's last round, else None.
A generation is several ask/tell rounds (2.4 steps 2 and 3; 4.4); `run_generation` is the one
loop over them. `done_generation` is True between generations, the only time `state()` may
be taken. Every random draw comes from one
PCG64 stream seeded by the run seed; its state is stored as a JSON string in the state dict,
so `from_state` continues the same stream bit for bit.
"""

from __future__ import annotations

import abc
import json
from typing import Callable

import numpy as np

from gacc_ros.evaluation.base import EvalResult
from gacc_ros.evolution import operators as ops
from gacc_ros.params import MAX_SEED, population_size

SEED_HIGH = MAX_SEED + 1  # evaluation seeds are drawn in [0, 2**62): they fit int64 and the evaluator's SeedSequence


def rng_state(rng: np.random.Generator) -> np.ndarray:
    """The bit generator's state (128-bit ints included) as a 0-d unicode array, no pickle."""
    return np.array(json.dumps(rng.bit_generator.state))


def rng_from_state(text: np.ndarray) -> np.random.Generator:
    rng = np.random.Generator(np.random.PCG64())
    rng.bit_generator.state = json.loads(str(text))
    return rng


class Algorithm(abc.ABC):
    """Base of the ask/tell algorithms. Subclasses set `name` and implement `ask` and one
    round of `tell` (`_tell`); the public `tell` adds the generation's metrics."""

    name = "?"

    def __init__(self, team_size: int, params: dict, seed: int):
        self.n = int(team_size)
        self.params = dict(params)
        self.rng = np.random.Generator(np.random.PCG64(int(seed)))
        self.pop_size = self.population(params, self.n)  # P, genotypes per population (Table 1)
        self.generation = 0
        self.round = 0  # 0: evaluate all genotypes next; 1: evaluate the elite next
        self.best_fitness = -np.inf
        self.best_team = np.zeros((self.n, 4, 24))
        self.history: dict[str, list] = {"fitness": [], "inter": [], "intra": []}
        self.summary: dict = {}
        self.generation_seed = 0

    @classmethod
    def population(cls, params: dict, team_size: int) -> int:
        """Genotypes per population under the run's budget (E-12a); CONE-type methods always
        keep Table 1's (or the explicit) size."""
        return population_size(params, team_size)

    @property
    def done_generation(self) -> bool:
        return self.round == 0

    @abc.abstractmethod
    def ask(self) -> tuple[np.ndarray, np.ndarray]:
        """The next round's lifetimes: teams (T, n, 4, 24) float64 and seeds (T,) int64."""

    @abc.abstractmethod
    def _tell(self, result: EvalResult) -> None:
        """Take the result of the lifetimes the last `ask` returned (one round)."""

    def tell(self, result: EvalResult) -> dict | None:
        """Take the result of the last ask's T lifetimes; the generation's metrics (a copy of
        `summary`, with 'generation' the number of the generation that ended, counted from 1) when
        this round ended the generation, else None."""
        self._tell(result)
        if not self.done_generation:
            return None
        # numbered from 1: the generation that just ended
        self.summary = {"generation": self.generation, **{k: v for k, v in self.summary.items() if k != "generation"}}
        if "drops" in result.stats:  # blocks dropped per lifetime in the generation's last round (6.1's droppers)
            self.summary["drops"] = float(result.stats["drops"].sum(axis=1).mean())
        return dict(self.summary)

    def _credit(self, result: EvalResult) -> np.ndarray:
        """(T, n): the fitness robot i's genotypes receive from each lifetime (E-16, E-17)."""
        return result.credit(self.params["credit"], self.params["provenance_weight"])

    def _mutate(self, genes: np.ndarray) -> np.ndarray:
        """Step 6 (2.4): burst mutation of every gene with probability mutation_prob."""
        p = self.params
        return ops.burst_mutation(genes, self.rng, p["mutation_prob"], p["cauchy_scale"], p["gene_range"])

    def _seeds(self, trials: int) -> np.ndarray:
        """All lifetimes of one generation share its seed (common random numbers): every
        genotype meets the same epochs, so ranks compare genotypes, not scenarios."""
        return np.full(trials, self.generation_seed, dtype=np.int64)

    def _start_generation(self) -> None:
        self.generation_seed = int(self.rng.integers(0, SEED_HIGH))

    def _record_best(self, result: EvalResult, teams: np.ndarray) -> int:
        """The fittest elite lifetime of this generation; keep the fittest team ever seen."""
        k = int(np.argmax(result.fitness))
        if result.fitness[k] > self.best_fitness:
            self.best_fitness = float(result.fitness[k])
            self.best_team = np.array(teams[k], dtype=np.float64)
        return k

    # --- state -------------------------------------------------------------------------
    def _base_state(self) -> dict[str, np.ndarray]:
        if not self.done_generation:
            raise RuntimeError("state() is only defined between generations")
        return {
            "name": np.array(self.name), "team_size": np.int64(self.n), "generation": np.int64(self.generation),
            "rng": rng_state(self.rng), "best_fitness": np.float64(self.best_fitness),
            "best_team": self.best_team.copy(),
            "hist_fitness": np.array(self.history["fitness"], dtype=np.float64),
            "hist_inter": np.array(self.history["inter"], dtype=np.int64),
            "hist_intra": np.array(self.history["intra"], dtype=np.int64),
            "summary": np.array(json.dumps(self.summary)),
            "pop": self.pop.copy(),
        }

    def state(self) -> dict[str, np.ndarray]:
        """Plain arrays that from_state() restores exactly (between generations only)."""
        return self._base_state()

    @classmethod
    def from_state(cls, state: dict[str, np.ndarray], params: dict) -> "Algorithm":
        """The algorithm exactly as state() left it (checkpoint resume)."""
        algo = cls(int(state["team_size"]), params, 0)
        algo._load_base(state)
        algo.pop = np.array(state["pop"], dtype=np.float64)
        algo._load_extra(state)
        return algo

    def _load_extra(self, state: dict[str, np.ndarray]) -> None:
        """What a method keeps beyond the common state (CONE: S history, GST/SST)."""

    def _load_base(self, state: dict[str, np.ndarray]) -> None:
        self.generation = int(state["generation"])
        self.rng = rng_from_state(state["rng"])
        self.best_fitness = float(state["best_fitness"])
        self.best_team = np.array(state["best_team"], dtype=np.float64)
        self.history = {"fitness": [float(x) for x in state["hist_fitness"]],
                        "inter": [int(x) for x in state["hist_inter"]],
                        "intra": [int(x) for x in state["hist_intra"]]}
        self.summary = json.loads(str(state["summary"]))
        self.round = 0


def run_generation(algo: Algorithm, evaluate: Callable[[np.ndarray, np.ndarray], EvalResult]):
    """One generation: ask/tell rounds until it ends. Returns (metrics, last round's result,
    lifetimes evaluated)."""
    lifetimes = 0
    while True:
        teams, seeds = algo.ask()
        result = evaluate(teams, seeds)
        lifetimes += len(seeds)
        metrics = algo.tell(result)
        if metrics is not None:
            return metrics, result, lifetimes
