"""The kernel versions (world/versions.py) against each other: one batch-world epoch of each,
interleaved round by round in one process, so that both see the same load.

Environment 10, random-weight network teams, 8 worlds of 20, 50 and 100 robots, ROUNDS rounds
of ITERATIONS iterations per version. The fastest round is the figure least disturbed by other
work on the machine; the median is given beside it.
"""

from __future__ import annotations

import time

import numpy as np
from common import ENV, KERNELS, conditions, setup

from gacc_ros.world import batch

ITERATIONS, WORLDS, ROUNDS = 200, 8, 15


def _round(robots: int, kernel: int, seed: int) -> float:
    params, env, cfg, weights, state, (beh, sw) = setup(robots, WORLDS, seed, kernel=kernel)
    t = time.perf_counter()
    batch.run_epoch(state, cfg, env.rule, weights, ITERATIONS, int(params["contact_iterations"]), beh, sw)
    return time.perf_counter() - t


def run() -> list[dict]:
    out = []
    for robots in (20, 50, 100):
        for kernel in KERNELS:
            _round(robots, kernel, 0)  # compile, warm up
        times = {kernel: [] for kernel in KERNELS}
        for r in range(ROUNDS):
            for kernel in KERNELS:
                times[kernel].append(_round(robots, kernel, r))
        steps = WORLDS * robots * ITERATIONS
        cond = {"robots": robots, "env": ENV, "batch": WORLDS, "iterations": ITERATIONS, "rounds": ROUNDS,
                "processes": 1, **conditions()}
        for kernel in KERNELS:
            best, median = min(times[kernel]), float(np.median(times[kernel]))
            out.append({"name": "batch world, fastest round", "value": round(steps / best), "unit": "robot-steps/s",
                        "kernel": kernel, **cond})
            out.append({"name": "batch world, median round", "value": round(steps / median), "unit": "robot-steps/s",
                        "kernel": kernel, **cond})
        if len(KERNELS) > 1:
            first, last = KERNELS[0], KERNELS[-1]
            out.append({"name": f"kernel {last} over kernel {first}, fastest rounds",
                        "value": round(min(times[first]) / min(times[last]), 3), "unit": "x", **cond})
    return out
