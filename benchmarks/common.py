"""Shared setup of the world benchmarks: environment 10, random-weight network teams (or an
evolved team at work)."""

from __future__ import annotations

import os
import resource
from pathlib import Path

import numpy as np

from gacc_ros import params as P
from gacc_ros.task import environments
from gacc_ros.core import layout as F
from gacc_ros.io import weights as weights_io
from gacc_ros.world.batch import run_epoch
from gacc_ros.world.state import new_epoch
from gacc_ros.world.versions import VERSIONS

ENV = "10"
# the kernel versions each benchmark measures side by side, interleaved (world/versions.py): all
# of them, or GACC_BENCH_KERNELS's (=1: only the reference)
KERNELS = tuple(int(k) for k in os.environ.get("GACC_BENCH_KERNELS", ",".join(map(str, sorted(VERSIONS)))).split(","))


# an evolved team (the team-50 grid's CONE run 0, environment 9, docs/results/team50): its
# robots crowd the zone, which random-weight teams never do
EVOLVED = Path(__file__).resolve().parents[1] / "docs/results/team50/runs/cone/env9/team50/run00/best_team.json"


def setup(robots: int, worlds: int, seed: int = 0, kernel: int = 1, evolved_after: int | None = None):
    """evolved_after: instead of random weights and environment 10, EVOLVED's team in
    environment 9, its worlds advanced by that many iterations."""
    params = P.merge(P.defaults(), {"kernel": kernel})
    env = environments.get(ENV if evolved_after is None else "9")
    cfg = F.make_cfg(params)
    if evolved_after is None:
        weights = np.random.default_rng(seed).uniform(-1, 1, (worlds, robots, 4, 24))
    else:
        weights = np.repeat(weights_io.load(EVOLVED)[0][None], worlds, axis=0)
    state = new_epoch(env, robots, cfg, np.arange(worlds) + seed, 0, np.zeros((worlds, robots), dtype=np.int64))
    counters = (np.zeros((worlds, robots, 8), dtype=np.int64), np.zeros((worlds, robots), dtype=np.int64))
    if evolved_after:
        run_epoch(state, cfg, env.rule, weights, evolved_after, int(params["contact_iterations"]), *counters)
    return params, env, cfg, weights, state, counters


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def conditions() -> dict:
    """What a figure was taken under: the machine is shared, so its load goes with every record."""
    return {"cpus": os.cpu_count() or 1, "load_1min": round(os.getloadavg()[0], 2)}
