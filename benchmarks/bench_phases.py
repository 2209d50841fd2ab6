"""Where a batch-world robot-step goes: each compiled phase timed alone (one world of 20 or
100 robots, environment 10, random-weight networks; and the team-50 grid's evolved CONE team
in environment 9, halfway through an epoch), in nanoseconds per robot-step. The
network is timed both ways the worlds run it: per robot (decide, as the pymunk world and the
nodes do) and across robots (decide_networks, the batch world's path)."""

from __future__ import annotations

import time

import numba
import numpy as np
from common import KERNELS, conditions, setup

from gacc_ros.control.network import robot_minor
from gacc_ros.control.policies import decide, decide_networks
from gacc_ros.world import actuators, contacts
from gacc_ros.core import layout as F
from gacc_ros.core.layout import C_GRID
from gacc_ros.world.state import Tally
from gacc_ros.world.step import R_CELL, R_HEAD, R_NEXT, act_only, scratch_shape, sense_only

ITERATIONS = 2000
EVOLVED_AFTER = 500  # iterations: the evolved team has gathered at the zone (placed about 57 blocks)
REPEATS = 5  # the fastest of five slices: on a loaded machine the least disturbed one


@numba.njit
def _sense(rf, ri, bf, bi, btype, cfg, si, sf, its):
    for _ in range(its):
        sense_only(rf, ri, bf, bi, btype, cfg, si, sf)


@numba.njit
def _decide(rf, ri, bf, bi, btype, cfg, w, sf, key, outputs, actions, its):
    for t in range(its):
        decide(rf, ri, bf, bi, btype, cfg, w, sf, key, t, outputs, actions, np.zeros(2, dtype=np.int64))


@numba.njit
def _decide_lanes(rf, wt, sf, outputs, actions, xin, hid, out, lanes, its):
    for _ in range(its):
        decide_networks(rf, wt, sf, outputs, actions, xin, hid, out, lanes)


@numba.njit
def _act(rf, ri, bf, bi, btype, cfg, si, outputs, actions, beh, sw, stats, its):
    g2, n = int(cfg[C_GRID]) ** 2, rf.shape[0]
    for t in range(its):  # the same outputs every iteration; the contacts keep robots in the arena
        act_only(rf, ri, bf, bi, btype, cfg, si, outputs, actions, Tally(beh, sw, stats), t)
        contacts.resolve(rf, cfg, 2, si[R_HEAD, :g2], si[R_NEXT, :n], si[R_CELL, :n])


@numba.njit
def _settle(rf, ri, bf, bi, btype, cfg, assembly, stats, its):
    for _ in range(its):
        actuators.settle(rf, ri, bf, bi, btype, cfg, assembly, stats)


def run() -> list[dict]:
    out = []
    for robots, evolved in ((20, None), (100, None), (50, EVOLVED_AFTER)):
        for _ in range(2):  # the kernels interleaved, twice, so a change of the machine's load shows
            for kernel in KERNELS:
                out += _phases(robots, kernel, evolved)
    return out


def _phases(robots: int, kernel: int, evolved_after: int | None) -> list[dict]:
    params, env, cfg, w, st, (beh, sw) = setup(robots, 1, kernel=kernel, evolved_after=evolved_after)
    rf, ri, bf, bi = st.rf[0], st.ri[0], st.bf[0], st.bi[0]
    g = int(cfg[F.C_GRID])
    si, sf = np.zeros(scratch_shape(cfg, robots, bf.shape[0]), dtype=np.int64), np.zeros((robots, 16))
    out, act, stats = np.zeros((robots, 4)), np.zeros(robots, dtype=np.int64), np.zeros(F.NSTAT)
    wt, lanes = robot_minor(w[0]), (np.zeros((20, robots)), np.zeros((4, robots)), np.zeros((4, robots)))
    phases = {
        "sensing (grids + IR + light)": lambda k: _sense(rf, ri, bf, bi, st.btype, cfg, si, sf, k),
        "controllers (the network, per robot)": lambda k: _decide(rf, ri, bf, bi, st.btype, cfg, w[0], sf, st.keys[0], out, act, k),
        "controllers (the network, across robots)": lambda k: _decide_lanes(rf, wt, sf, out, act, *lanes, kernel > 1, k),
        "actions and contacts": lambda k: _act(rf, ri, bf, bi, st.btype, cfg, si, out, act, beh[0], sw[0], stats, k),
        "carrying and placement": lambda k: _settle(rf, ri, bf, bi, st.btype, cfg, st.assembly(env.rule, 0), stats, k),
    }
    records = []
    for name, fn in phases.items():
        fn(2)  # compile
        times = []
        for _ in range(REPEATS):
            t = time.perf_counter()
            fn(ITERATIONS // REPEATS)
            times.append(time.perf_counter() - t)
        ns = min(times) / (ITERATIONS // REPEATS * robots) * 1e9
        records.append({"name": name, "value": round(ns, 1), "unit": "ns/robot-step", "robots": robots,
                        "env": env.name, "team": "random" if evolved_after is None else f"evolved, after {evolved_after}",
                        "kernel": kernel, **conditions()})
    return records
