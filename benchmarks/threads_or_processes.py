"""Numba threads against the process pool, for one batch of worlds (a candidate of the speed
issue, measured rather than built): 64 worlds of 100 robots, environment 10, random-weight
teams, 1 x 500 iterations, split over 1 or 2 threads that each run the batch world's epoch
loop compiled with nogil=True, and over PoolEvaluator's 2 processes, interleaved for 3 rounds.

    python benchmarks/threads_or_processes.py [KERNEL]

Prints M robot-steps/s of each round. The nogil loop is `batch._run_epoch`'s own source,
compiled here without the GIL; the project's worlds keep the process pool (docs/performance.md).
"""

from __future__ import annotations

import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import fields, replace

import numba
import numpy as np
from common import setup

from gacc_ros import params as P
from gacc_ros.control.network import robot_minor
from gacc_ros.core.layout import empty_stats
from gacc_ros.evaluation import PoolEvaluator
from gacc_ros.world import batch
from gacc_ros.world.state import Tally

WORLDS, ROBOTS, ITERATIONS = 64, 100, 500


def main() -> None:
    kernel = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    epoch = numba.njit(nogil=True)(batch._run_epoch.py_func)
    params, env, cfg, weights, state, (beh, sw) = setup(ROBOTS, WORLDS, kernel=kernel)

    def part(sl: slice):
        """The worlds of sl: their own state and counters (a thread writes only its own)."""
        kw = {f.name: (a[sl].copy() if isinstance(a := getattr(state, f.name), np.ndarray) and a.ndim
                       and a.shape[0] == WORLDS else a) for f in fields(state)}
        return replace(state, **kw), np.ascontiguousarray(weights[sl]), beh[sl].copy(), sw[sl].copy()

    def run(work) -> None:
        st, w, b, s = work
        rec = batch.Recording.empty(st.shape[0], ITERATIONS, ROBOTS, st.shape[2], False)
        epoch(st.arrays(env.rule), batch.Team(w, robot_minor(w)), Tally(b, s, empty_stats(st.shape[0])),
              rec.trajectory(), batch.Epoch(cfg, ITERATIONS, int(params["contact_iterations"])))

    run(part(slice(0, 2)))  # compile
    teams = np.random.default_rng(0).uniform(-1, 1, (WORLDS, ROBOTS, 4, 24))
    pool_params = P.merge(P.defaults(), {"epochs": 1, "iterations": ITERATIONS, "kernel": kernel})
    rates: dict[str, list[float]] = {}
    for _ in range(3):
        for threads in (1, 2):
            works = [part(slice(j * WORLDS // threads, (j + 1) * WORLDS // threads)) for j in range(threads)]
            t = time.perf_counter()
            with ThreadPoolExecutor(threads) as ex:
                list(ex.map(run, works))
            rates.setdefault(f"{threads} thread(s)", []).append(WORLDS * ROBOTS * ITERATIONS / (time.perf_counter() - t))
        with PoolEvaluator("10", ROBOTS, pool_params, workers=2) as pool:
            pool.evaluate(teams[:2], np.arange(2))  # start and compile in the workers
            t = time.perf_counter()
            pool.evaluate(teams, np.arange(WORLDS))
            rates.setdefault("2 processes", []).append(WORLDS * ROBOTS * ITERATIONS / (time.perf_counter() - t))
    for name, values in rates.items():
        print(f"{name}: {' '.join(f'{v / 1e6:.2f}' for v in values)} M robot-steps/s")


if __name__ == "__main__":
    main()
