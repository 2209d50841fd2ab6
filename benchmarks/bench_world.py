"""The pymunk reference world's speed: environment 10, 50 and 100 robots."""

from __future__ import annotations

import time

from common import ENV, setup

from gacc_ros.world import pymunk_world

ITERATIONS = 200


def rate(robots: int) -> float:
    params, env, cfg, weights, state, (beh, sw) = setup(robots, 1)
    pymunk_world.run_epoch(state.copy(), cfg, env.rule, params, weights, 5, beh, sw)  # compile, warm up
    t = time.perf_counter()
    pymunk_world.run_epoch(state, cfg, env.rule, params, weights, ITERATIONS, beh, sw)
    return ITERATIONS / (time.perf_counter() - t)


def run() -> list[dict]:
    out = []
    for robots in (50, 100):
        its = rate(robots)
        cond = {"robots": robots, "env": ENV, "world": "pymunk", "controllers": "random-weight networks"}
        out.append({"name": "pymunk world iterations", "value": round(its, 1), "unit": "iterations/s", **cond})
        out.append({"name": "pymunk world robot-steps", "value": round(its * robots), "unit": "robot-steps/s", **cond})
    return out
