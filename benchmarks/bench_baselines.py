"""The baseline teams: heuristic (6.2) and random controllers, 50 robots, full
Table 1 lifetimes (10 epochs x 1000 iterations), 20 seeds, environments 1, 4 and 10, in the
batch world. Values are blocks placed per epoch (mean over seeds), with the standard deviation."""

from __future__ import annotations

import numpy as np

from gacc_ros import params as P
from gacc_ros.evaluation import BatchEvaluator
from gacc_ros.core import layout as F

SEEDS, ROBOTS = 20, 50


def run() -> list[dict]:
    out = []
    for env in ("1", "4", "10"):
        ev = BatchEvaluator(env, ROBOTS, P.defaults())
        for name, kind in (("heuristic", F.KIND_HEURISTIC), ("random", F.KIND_RANDOM)):
            fit = ev.evaluate(np.zeros((SEEDS, ROBOTS, 4, 24)), np.arange(SEEDS), kinds=kind).fitness
            out.append({"name": f"{name} team", "value": round(float(fit.mean()), 3), "unit": "blocks/epoch",
                        "std": round(float(fit.std()), 3), "env": env, "robots": ROBOTS, "seeds": SEEDS,
                        "epochs": 10, "iterations": 1000})
    return out
