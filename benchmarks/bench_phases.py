"""Where a batch-world robot-step goes: each compiled phase timed alone (one world, 100
robots, environment 10, random-weight networks), in nanoseconds per robot-step."""

from __future__ import annotations

import time

import numba
import numpy as np
from common import ENV, setup

from gacc_ros.control.policies import decide
from gacc_ros.world import actuators
from gacc_ros.core import layout as F
from gacc_ros.world.step import sense_only

ROBOTS, ITERATIONS = 100, 2000


@numba.njit
def _sense(rf, ri, bf, bi, btype, cfg, si, sf, its):
    for _ in range(its):
        sense_only(rf, ri, bf, bi, btype, cfg, si, sf)


@numba.njit
def _decide(rf, ri, bf, bi, btype, cfg, w, sf, key, outputs, actions, its):
    for t in range(its):
        decide(rf, ri, bf, bi, btype, cfg, w, sf, key, t, outputs, actions)


@numba.njit
def _settle(rf, ri, bf, bi, btype, cfg, cells, sizes, ns, rem, rule, stats, its):
    for _ in range(its):
        actuators.settle(rf, ri, bf, bi, btype, cfg, cells, sizes, ns, rem, rule, stats)


def run() -> list[dict]:
    params, env, cfg, w, st, _ = setup(ROBOTS, 1)
    rf, ri, bf, bi = st.rf[0], st.ri[0], st.bf[0], st.bi[0]
    g = int(cfg[F.C_GRID])
    si, sf = np.zeros((4, max(g * g, ROBOTS, bf.shape[0])), dtype=np.int64), np.zeros((ROBOTS, 16))
    out, act, stats = np.zeros((ROBOTS, 4)), np.zeros(ROBOTS, dtype=np.int64), np.zeros(F.NSTAT)
    phases = {
        "sensing (grids + IR + light)": lambda k: _sense(rf, ri, bf, bi, st.btype, cfg, si, sf, k),
        "controllers (the network)": lambda k: _decide(rf, ri, bf, bi, st.btype, cfg, w[0], sf, st.keys[0], out, act, k),
        "carrying and placement": lambda k: _settle(rf, ri, bf, bi, st.btype, cfg, st.cells[0], st.sizes[0],
                                                    st.n_structures[0], st.remaining[0], env.rule, stats, k),
    }
    records = []
    for name, fn in phases.items():
        fn(2)  # compile
        t = time.perf_counter()
        fn(ITERATIONS)
        ns = (time.perf_counter() - t) / (ITERATIONS * ROBOTS) * 1e9
        records.append({"name": name, "value": round(ns, 1), "unit": "ns/robot-step", "robots": ROBOTS, "env": ENV})
    return records
