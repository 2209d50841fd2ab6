"""A whole evolution generation at the paper's scale against the kernel alone.

CONE, environment 9, team 50, lifetimes of 10 x 1000 iterations, Table 1's population (200
genotypes per population: 50 + 10 lifetimes a generation), the process pool over every core,
from a random start. The generation's robot-steps per second count everything `run_generation`
does (ask, evaluation, tell: selection, recombination, mutation, GST/SST); the evaluation's
count only the pool's evaluate calls inside it. Their gap is the share outside the kernel, so a
regression in the algorithm's bookkeeping shows. Each record carries the machine's load.
"""

from __future__ import annotations

import os
import time

import numpy as np
from common import conditions

from gacc_ros import params as P
from gacc_ros.evaluation import PoolEvaluator
from gacc_ros.evolution import registry
from gacc_ros.evolution.base import run_generation

ENV, TEAM, GENERATIONS = "9", 50, 2


def run() -> list[dict]:
    params = P.merge(P.defaults(), {"epochs": 10, "iterations": 1000})
    workers = os.cpu_count() or 1
    algo = registry.create("cone", TEAM, params, 0)
    spent = {"evaluate": 0.0, "steps": 0}
    with PoolEvaluator(ENV, TEAM, params, workers=workers) as pool:
        def evaluate(teams, seeds):
            t = time.perf_counter()
            result = pool.evaluate(teams, seeds)
            spent["evaluate"] += time.perf_counter() - t
            spent["steps"] += len(seeds) * TEAM * params["epochs"] * params["iterations"]
            return result

        run_generation(algo, evaluate)  # starts and compiles the workers
        spent.update(evaluate=0.0, steps=0)
        t = time.perf_counter()
        for _ in range(GENERATIONS):
            run_generation(algo, evaluate)
        whole = time.perf_counter() - t
    cond = {"env": ENV, "robots": TEAM, "epochs": params["epochs"], "iterations": params["iterations"],
            "population": int(algo.pop_size), "processes": workers, "generations": GENERATIONS, **conditions()}
    return [
        {"name": "paper-scale generation", "value": round(whole / GENERATIONS, 3), "unit": "s", **cond},
        {"name": "paper-scale generation, whole", "value": round(spent["steps"] / whole), "unit": "robot-steps/s", **cond},
        {"name": "paper-scale generation, evaluation only", "value": round(spent["steps"] / spent["evaluate"]),
         "unit": "robot-steps/s", **cond},
        {"name": "share of the generation outside the evaluation", "value": round(1 - spent["evaluate"] / whole, 4),
         "unit": "fraction", **cond},
        {"name": "projected 100-generation run", "value": round(100 * whole / GENERATIONS / 60, 2), "unit": "min", **cond},
    ]
