"""The batch evaluator's speed against the pymunk world, measured in the same run.

Environment 10, random-weight network teams, one epoch of ITERATIONS iterations per world;
20 robots (the evolution runs' team), 50 and 100 (the paper's). Each record carries the
machine's load when it was taken.
"""

from __future__ import annotations

import os
import time

import numpy as np
from common import ENV, KERNELS, conditions, peak_rss_mb, setup

from gacc_ros import params as P
from gacc_ros.evaluation import PoolEvaluator
from gacc_ros.world import batch, pymunk_world

ITERATIONS = 500


def batch_rate(robots: int, worlds: int, kernel: int = 1) -> float:
    params, env, cfg, weights, state, (beh, sw) = setup(robots, worlds, kernel=kernel)
    batch.run_epoch(state.copy(), cfg, env.rule, weights, 5, 2, beh.copy(), sw.copy())  # compile, warm up
    t = time.perf_counter()
    batch.run_epoch(state, cfg, env.rule, weights, ITERATIONS, int(params["contact_iterations"]), beh, sw)
    return worlds * robots * ITERATIONS / (time.perf_counter() - t)


def pool_rate(robots: int, worlds: int, workers: int, kernel: int = 1) -> float:
    params = P.merge(P.defaults(), {"epochs": 1, "iterations": ITERATIONS, "kernel": kernel})
    teams = np.random.default_rng(0).uniform(-1, 1, (worlds, robots, 4, 24))
    with PoolEvaluator(ENV, robots, params, workers=workers) as pool:
        pool.evaluate(teams[:workers], np.arange(workers))  # start and compile in the workers
        t = time.perf_counter()
        pool.evaluate(teams, np.arange(worlds))
        return worlds * robots * ITERATIONS / (time.perf_counter() - t)


def pymunk_rate(robots: int) -> float:
    params, env, cfg, weights, state, (beh, sw) = setup(robots, 1)
    pymunk_world.run_epoch(state.copy(), cfg, env.rule, params, weights, 5, beh, sw)
    t = time.perf_counter()
    pymunk_world.run_epoch(state, cfg, env.rule, params, weights, 100, beh, sw)
    return robots * 100 / (time.perf_counter() - t)


def run() -> list[dict]:
    out = []
    for robots in (20, 50, 100):
        cond = {"env": ENV, "iterations": ITERATIONS, "controllers": "random-weight networks", **conditions()}
        reference = pymunk_rate(robots)
        out.append({"name": "pymunk world", "value": round(reference), "unit": "robot-steps/s", "robots": robots,
                    "processes": 1, **cond})
        for worlds in (1, 8, 32, 64):
            for kernel in KERNELS:  # interleaved: the versions share the machine's load
                r = batch_rate(robots, worlds, kernel)
                out.append({"name": "batch world", "value": round(r), "unit": "robot-steps/s", "robots": robots,
                            "batch": worlds, "processes": 1, "kernel": kernel, **cond})
        workers = os.cpu_count() or 1
        for kernel in KERNELS:
            r = pool_rate(robots, 64, workers, kernel)
            out.append({"name": "batch world, process pool", "value": round(r), "unit": "robot-steps/s",
                        "robots": robots, "batch": 64, "processes": workers, "kernel": kernel, **cond})
            out.append({"name": "pool speed-up over pymunk", "value": round(r / reference, 1), "unit": "x",
                        "robots": robots, "batch": 64, "processes": workers, "kernel": kernel, **cond})
    out.append({"name": "peak memory (this process, all of the above)", "value": round(peak_rss_mb(), 1),
                "unit": "MB", "batch": 64, "robots": 100, **cond, **conditions()})
    return out
