"""The kernels compiled without reference counting (gacc_ros.jit) give the same bits
as the same source compiled with it, and the grid lists are the ones a plain Python loop builds.

Each kernel's reference is numba.njit of its own Python function: reference counting on, the
inlined helpers inlined the same way. Both advance copies of a real environment-10 world for
many iterations, and every array they write is compared by equality, not a tolerance.
"""

from __future__ import annotations

import functools

import numba
import numpy as np
import pytest

from gacc_ros.world import versions
from gacc_ros import params as P
from gacc_ros.control import network
from gacc_ros.core import layout as F
from gacc_ros.task import environments
from gacc_ros.world import actuators, contacts, grid, sensors
from gacc_ros.world.state import Tally, new_epoch

pytestmark = [pytest.mark.fast]


@functools.cache  # one reference a kernel: every case has the same argument types, so it compiles once
def _reference(kernel):
    return numba.njit(kernel.py_func)


def _grid_lists(xs, ys, keep, cell, g):
    """head/nxt as grid.build documents them, by a Python loop: each cell's items in
    increasing index order, -1 ends a list and marks a left-out item."""
    head, nxt = np.full(g * g, -1), np.full(len(xs), -1)
    last = {}
    for i in range(len(xs)):
        if not keep[i]:
            continue
        cx = min(max(int(xs[i] / cell), 0), g - 1)
        cy = min(max(int(ys[i] / cell), 0), g - 1)
        c = cx * g + cy
        if c in last:
            nxt[last[c]] = i
        else:
            head[c] = i
        last[c] = i
    return head, nxt


def test_grid_lists_are_the_python_loops_lists():
    rng = np.random.default_rng(5)
    g, cell = 7, 0.5
    xs, ys = rng.uniform(-0.3, g * cell + 0.3, 300), rng.uniform(-0.3, g * cell + 0.3, 300)  # some outside: clamped
    states = rng.integers(0, 3, 300)
    head, nxt, cells = np.zeros(g * g, dtype=np.int64), np.zeros(300, dtype=np.int64), np.zeros(300, dtype=np.int64)
    grid.build(xs, ys, cell, g, head, nxt, cells)
    ref_head, ref_nxt = _grid_lists(xs, ys, np.ones(300, dtype=bool), cell, g)
    np.testing.assert_array_equal(head, ref_head)
    np.testing.assert_array_equal(nxt, ref_nxt)
    ref_cells = np.clip((xs / cell).astype(int), 0, g - 1) * g + np.clip((ys / cell).astype(int), 0, g - 1)
    np.testing.assert_array_equal(cells, ref_cells)
    grid.build_where(xs, ys, states, 1, cell, g, head, nxt)
    ref_head, ref_nxt = _grid_lists(xs, ys, states == 1, cell, g)
    np.testing.assert_array_equal(head, ref_head)
    np.testing.assert_array_equal(nxt, ref_nxt)


def test_the_table_by_type_is_a_sort_by_type_cell_and_index():
    rng = np.random.default_rng(6)
    g, cell = 7, 0.5
    xs, ys = rng.uniform(-0.3, g * cell + 0.3, 300), rng.uniform(-0.3, g * cell + 0.3, 300)
    states, types = rng.integers(0, 3, 300), rng.integers(0, 2, 300)
    start, order = np.full(2 * g * g + 1, 7, dtype=np.int64), np.zeros(300, dtype=np.int64)
    grid.build_by_type(xs, ys, states, 1, types, cell, g, start, order)
    cx = np.clip((xs / cell).astype(int), 0, g - 1)
    cy = np.clip((ys / cell).astype(int), 0, g - 1)
    key = types * g * g + cx * g + cy
    kept = np.flatnonzero(states == 1)
    ref = kept[np.lexsort((kept, key[kept]))]  # by key, then index
    np.testing.assert_array_equal(order[: len(kept)], ref)
    for k in range(2 * g * g):
        np.testing.assert_array_equal(order[start[k]:start[k + 1]], ref[key[ref] == k])
    assert start[0] == 0 and start[-1] == len(kept)


def _world(n, seed, kernel=1):
    params = P.merge(P.defaults(), {"kernel": kernel})
    env = environments.get("10")
    cfg = F.make_cfg(params)
    state = new_epoch(env, n, cfg, [seed], 0, np.zeros((1, n), dtype=np.int64))
    weights = np.random.default_rng(seed).uniform(-1, 1, (n, 4, 24))
    return env, cfg, state, weights


def _iterate(sense, act, forward, state, cfg, weights, iterations):
    """The batch world's iteration with the given sensing, actions and network (all robots
    networks); returns every array they wrote, per iteration."""
    rf, ri, bf, bi, btype = state.rf[0], state.ri[0], state.bf[0], state.bi[0], state.btype
    n, Q, g = rf.shape[0], bf.shape[0], int(cfg[F.C_GRID])
    head = [np.zeros(g * g, dtype=np.int64) for _ in range(2)] + [np.zeros(2 * g * g + 1, dtype=np.int64)]
    nxt = [np.zeros(n, dtype=np.int64), np.zeros(Q, dtype=np.int64), np.zeros(Q, dtype=np.int64)]
    cells = np.zeros(n, dtype=np.int64)
    inputs, hid, out = np.zeros((n, 16)), np.zeros((4, n)), np.zeros((4, n))
    behaviour, switches, stats = np.zeros((n, 8), dtype=np.int64), np.zeros(n, dtype=np.int64), np.zeros(F.NSTAT)
    wt = network.robot_minor(weights)
    trace = []
    for t in range(iterations):
        grid.build(rf[:, F.X], rf[:, F.Y], cfg[F.C_CELL], g, head[0], nxt[0], cells)
        grid.build_where(bf[:, 0], bf[:, 1], bi[:, F.BSTATE], F.FREE, cfg[F.C_CELL], g, head[1], nxt[1])
        grid.build_by_type(bf[:, 0], bf[:, 1], bi[:, F.BSTATE], F.PLACED, btype, cfg[F.C_CELL], g, head[2], nxt[2])
        sense(rf, ri, bf, bi, btype, cfg, head[0], nxt[0], head[1], nxt[1], head[2], nxt[2], inputs)
        forward(wt, np.vstack([inputs.T, rf[:, F.HIDDEN:F.HIDDEN + 4].T]), hid, out)
        rf[:, F.HIDDEN:F.HIDDEN + 4] = hid.T
        actions = np.argmax(out, axis=0)  # the first of the highest, as policies._argmax4
        act(rf, ri, bf, bi, btype, cfg, out.T.copy(), actions, Tally(behaviour, switches, stats), t, head[1], nxt[1])
        contacts.resolve(rf, cfg, 2, head[0], nxt[0], cells)
        trace.append([a.copy() for a in (rf, ri, bf, bi, inputs, hid, out, behaviour, switches, stats)])
    return trace


@pytest.mark.parametrize("kernel", sorted(versions.VERSIONS))
@pytest.mark.parametrize("n", [20, 100])
def test_kernels_are_their_reference_counted_compilation_bit_for_bit(n, kernel):
    env, cfg, state, weights = _world(n, 11, kernel)
    fast = _iterate(sensors.sense, actuators.act, network.forward_robot_minor, state.copy(), cfg, weights, 300)
    ref = _iterate(_reference(sensors.sense), _reference(actuators.act), _reference(network.forward_robot_minor),
                   state.copy(), cfg, weights, 300)
    rf, stats = fast[-1][0], fast[-1][9]
    assert stats[F.ST_MOVED] > 0.0 and (rf[:, F.IR_SEEN] > 0.0).any()  # robots moved and met obstacles
    for t, (a, b) in enumerate(zip(fast, ref)):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y, err_msg=f"iteration {t}")


# A lifetime in the batch world and the network on random inputs; a digest of every result.
_FALLBACK_SCRIPT = """
import hashlib, json
import numpy as np
from gacc_ros import jit, params as P
from gacc_ros.control import network
from gacc_ros.evaluation import BatchEvaluator
params = P.merge(P.defaults(), {"epochs": 1, "iterations": 80})
rng = np.random.default_rng(4)
teams = rng.uniform(-1, 1, (3, 6, 4, 24))
res = BatchEvaluator("4", 6, params).evaluate(teams, np.array([1, 2, 3]))
out, hid = network.step(rng.uniform(-1, 1, (50, 4, 24)), rng.uniform(0, 1, (50, 16)), rng.uniform(0, 1, (50, 4)))
h = hashlib.sha256()
for a in (res.fitness, res.placed, res.behaviour, res.switches, *res.stats.values(), out, hid):
    h.update(np.ascontiguousarray(a).tobytes())
print(json.dumps({"nrt_option": jit.NRT_OPTION, "direct_exp": jit.DIRECT_EXP is not None, "digest": h.hexdigest()}))
"""


def _digest(plain: bool) -> dict:
    import json
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}  # each variant its own cache
    env["GACC_PLAIN_NJIT"] = "1" if plain else "0"
    done = subprocess.run([sys.executable, "-c", _FALLBACK_SCRIPT], env=env, capture_output=True, text=True,
                          timeout=900)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_the_plain_njit_fallback_gives_the_same_bits():
    """jit.py's tricks (no reference counting, libm's exp called directly) switched off, as
    where a feature check fails: a batch-world lifetime and the network give the same bits."""
    tricks, plain = _digest(False), _digest(True)
    assert tricks["nrt_option"] and tricks["direct_exp"], "this machine has both tricks: the comparison means something"
    assert not plain["nrt_option"] and not plain["direct_exp"]
    assert plain["digest"] == tricks["digest"]
