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
import dataclasses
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


@dataclasses.dataclass(frozen=True)
class Field:
    """One entry of the state every method keeps: the array `state()` writes, how `from_state`
    sets it back (None: the constructor sets it), and a new algorithm's array, which the
    constructor sets the same way (None: the constructor sets the attribute itself)."""

    key: str
    write: Callable[["Algorithm"], np.ndarray]
    read: Callable[["Algorithm", np.ndarray], None] | None = None
    fresh: Callable[["Algorithm"], np.ndarray] | None = None


def _into(attr: str, convert: Callable) -> Callable:
    return lambda algo, arr: setattr(algo, attr, convert(arr))


def _history(key: str, dtype, convert: Callable) -> Field:
    """One of the per-generation histories (the fittest team's fitness, inter, intra children)."""
    return Field(f"hist_{key}", lambda a: np.array(a.history[key], dtype=dtype),
                 lambda a, arr: a.history.__setitem__(key, [convert(x) for x in arr]), lambda a: np.zeros(0, dtype))


def _floats(arr) -> np.ndarray:
    return np.array(arr, dtype=np.float64)


# The common state, in checkpoint order; a method adds its own entries after these (CONE's
# S history and adaptation). The genes (`pop`) are the method's to create.
STATE = (
    Field("name", lambda a: np.array(a.name)),
    Field("team_size", lambda a: np.int64(a.n)),
    Field("generation", lambda a: np.int64(a.generation), _into("generation", int), lambda a: np.int64(0)),
    Field("rng", lambda a: rng_state(a.rng), _into("rng", rng_from_state)),
    Field("best_fitness", lambda a: np.float64(a.best_fitness), _into("best_fitness", float),
          lambda a: np.float64(-np.inf)),
    Field("best_team", lambda a: a.best_team.copy(), _into("best_team", _floats), lambda a: np.zeros((a.n, 4, 24))),
    _history("fitness", np.float64, float),
    _history("inter", np.int64, int),
    _history("intra", np.int64, int),
    Field("summary", lambda a: np.array(json.dumps(a.summary)), _into("summary", lambda x: json.loads(str(x))),
          lambda a: np.array("{}")),
    Field("pop", lambda a: a.pop.copy(), _into("pop", _floats)),
)


class Algorithm(abc.ABC):
    """Base of the ask/tell algorithms. Subclasses set `name` and implement `ask` and one
    round of `tell` (`_tell`); the public `tell` adds the generation's metrics."""

    name = "?"

    def __init__(self, team_size: int, params: dict, seed: int):
        self.n = int(team_size)
        self.params = dict(params)
        self.rng = np.random.Generator(np.random.PCG64(int(seed)))
        self.pop_size = self.population(params, self.n)  # P, genotypes per population (Table 1)
        self.round = 0  # 0: evaluate all genotypes next; 1: evaluate the elite next
        self.history: dict[str, list] = {}
        for field in STATE:  # generation, best_fitness, best_team, history, summary
            if field.fresh is not None:
                field.read(self, field.fresh(self))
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
        return {field.key: field.write(self) for field in STATE}

    def state(self) -> dict[str, np.ndarray]:
        """Plain arrays that from_state() restores exactly (between generations only)."""
        return self._base_state()

    @classmethod
    def from_state(cls, state: dict[str, np.ndarray], params: dict) -> "Algorithm":
        """The algorithm exactly as state() left it (checkpoint resume)."""
        algo = cls(int(state["team_size"]), params, 0)
        for field in STATE:
            if field.read is not None:
                field.read(algo, state[field.key])
        algo._load_extra(state)
        return algo

    def _load_extra(self, state: dict[str, np.ndarray]) -> None:
        """What a method keeps beyond the common state (CONE: S history, GST/SST)."""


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
