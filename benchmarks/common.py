"""Shared setup of the world benchmarks: environment 10, random-weight network teams."""

from __future__ import annotations

import os
import resource

import numpy as np

from gacc_ros import params as P
from gacc_ros.task import environments
from gacc_ros.core import layout as F
from gacc_ros.world.state import new_epoch

ENV = "10"
# the kernel versions each benchmark measures side by side, interleaved (world/versions.py);
# GACC_BENCH_KERNELS=1 measures only the reference
KERNELS = tuple(int(k) for k in os.environ.get("GACC_BENCH_KERNELS", "1,2").split(","))


def setup(robots: int, worlds: int, seed: int = 0, kernel: int = 1):
    params = P.merge(P.defaults(), {"kernel": kernel})
    env = environments.get(ENV)
    cfg = F.make_cfg(params)
    weights = np.random.default_rng(seed).uniform(-1, 1, (worlds, robots, 4, 24))
    state = new_epoch(env, robots, cfg, np.arange(worlds) + seed, 0, np.zeros((worlds, robots), dtype=np.int64))
    counters = (np.zeros((worlds, robots, 8), dtype=np.int64), np.zeros((worlds, robots), dtype=np.int64))
    return params, env, cfg, weights, state, counters


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def conditions() -> dict:
    """What a figure was taken under: the machine is shared, so its load goes with every record."""
    return {"cpus": os.cpu_count() or 1, "load_1min": round(os.getloadavg()[0], 2)}
