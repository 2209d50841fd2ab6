"""A whole evolution generation at the paper's scale against the kernel alone.

CONE, environment 9, team 50, lifetimes of 10 x 1000 iterations, Table 1's population (200
genotypes per population: 50 + 10 lifetimes a generation), the process pool over every core,
from a random start. The generation's robot-steps per second count everything `run_generation`
does (ask, evaluation, tell: selection, recombination, mutation, GST/SST); the evaluation's
count only the pool's evaluate calls inside it. Their gap is the share outside the kernel, so a
regression in the algorithm's bookkeeping shows. Each kernel version (common.KERNELS) runs its
own algorithm and pool, on one worker and on every core, their generations interleaved, so the
speed-up of every core over one worker is measured on the same work. Each record carries the
machine's load.
"""

from __future__ import annotations

import os
import time

import numpy as np
from common import KERNELS, conditions

from gacc_ros import params as P
from gacc_ros.evaluation import PoolEvaluator
from gacc_ros.evolution import registry
from gacc_ros.evolution.base import run_generation

ENV, TEAM, GENERATIONS = "9", 50, 2


class _Timed:
    """One kernel version's algorithm and pool, with the time its evaluations took."""

    def __init__(self, kernel: int, workers: int):
        self.params = P.merge(P.defaults(), {"epochs": 10, "iterations": 1000, "kernel": kernel})
        self.algo = registry.create("cone", TEAM, self.params, 0)
        self.pool = PoolEvaluator(ENV, TEAM, self.params, workers=workers)
        self.evaluate_s = self.whole_s = 0.0
        self.steps = 0

    def evaluate(self, teams, seeds):
        t = time.perf_counter()
        result = self.pool.evaluate(teams, seeds)
        self.evaluate_s += time.perf_counter() - t
        self.steps += len(seeds) * TEAM * self.params["epochs"] * self.params["iterations"]
        return result

    def generation(self) -> None:
        t = time.perf_counter()
        run_generation(self.algo, self.evaluate)
        self.whole_s += time.perf_counter() - t


def run() -> list[dict]:
    cores = os.cpu_count() or 1
    counts = sorted({1, cores})  # one worker and every core: the scaling of a generation, measured
    timed = {(kernel, workers): _Timed(kernel, workers) for kernel in KERNELS for workers in counts}
    try:
        for one in timed.values():
            one.generation()  # starts and compiles the workers
            one.evaluate_s = one.whole_s = one.steps = 0
        for _ in range(GENERATIONS):
            for one in timed.values():  # interleaved: the versions and worker counts share the machine's load
                one.generation()
    finally:
        for one in timed.values():
            one.pool.close()
    records = [r for (kernel, workers), one in timed.items() for r in _records(one, kernel, workers)]
    for kernel in KERNELS:
        if cores > 1:
            records.append({"name": "generation speed-up, every core over one worker", "unit": "x",
                            "value": round(timed[(kernel, 1)].whole_s / timed[(kernel, cores)].whole_s, 3),
                            "env": ENV, "robots": TEAM, "processes": cores, "kernel": kernel, **conditions()})
    return records


def _records(one: _Timed, kernel: int, workers: int) -> list[dict]:
    whole, params = one.whole_s, one.params
    cond = {"env": ENV, "robots": TEAM, "epochs": params["epochs"], "iterations": params["iterations"],
            "population": int(one.algo.pop_size), "processes": workers, "generations": GENERATIONS,
            "kernel": kernel, **conditions()}
    return [
        {"name": "paper-scale generation", "value": round(whole / GENERATIONS, 3), "unit": "s", **cond},
        {"name": "paper-scale generation, whole", "value": round(one.steps / whole), "unit": "robot-steps/s", **cond},
        {"name": "paper-scale generation, evaluation only", "value": round(one.steps / one.evaluate_s),
         "unit": "robot-steps/s", **cond},
        {"name": "share of the generation outside the evaluation", "value": round(1 - one.evaluate_s / whole, 4),
         "unit": "fraction", **cond},
        {"name": "projected 100-generation run", "value": round(100 * whole / GENERATIONS / 60, 2), "unit": "min", **cond},
    ]
