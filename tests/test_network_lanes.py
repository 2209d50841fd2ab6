"""The batch world's fast paths give the same bits as the shared per-robot kernels.

The network run across robots (network.forward_robot_minor) against forward, robot by robot;
a whole batch-world epoch against the halves the pymunk world and the world node call
(step.before_contacts, contacts, after_contacts); the heading's cos and sin kept from the
sensing against cos and sin computed in the actions.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from gacc_ros.world import versions
from gacc_ros import params as P
from gacc_ros.control import network
from gacc_ros.control.policies import decide
from gacc_ros import jit as kernel
from gacc_ros.core import layout as F
from gacc_ros.task import environments
from gacc_ros.world import batch, contacts
from gacc_ros.world.state import Tally, new_epoch
from gacc_ros.world.step import R_CELL, R_HEAD, R_NEXT, WANTED, act_only, after_contacts, before_contacts, scratch_shape, sense_only

pytestmark = [pytest.mark.fast]


@numba.njit
def _exps(x, numba_exp, libm_exp):
    for i in range(x.shape[0]):
        numba_exp[i] = math.exp(x[i])
        libm_exp[i] = kernel.exp(x[i])


def test_libm_exp_is_math_exp_bit_for_bit():
    """The network's exp (jit.exp, libm's called directly) against numba's math.exp,
    over the sigmoid's working range, past overflow and underflow, and the special values."""
    rng = np.random.default_rng(0)
    special = [0.0, -0.0, np.inf, -np.inf, np.nan, 709.78, 709.79, -708.4, -745.13, -745.14, 1e-300, 5e-324]
    x = np.concatenate([rng.uniform(-50.0, 50.0, 500_000), rng.normal(0.0, 3.0, 500_000),
                        rng.uniform(-800.0, 800.0, 100_000), special])
    a, b = np.empty_like(x), np.empty_like(x)
    _exps(x, a, b)
    assert np.isinf(a).any() and (a == 0.0).any() and (a > 0.0).sum() > 1_000_000  # the ranges were reached
    np.testing.assert_array_equal(a.view(np.int64), b.view(np.int64))


@pytest.mark.parametrize("kernel", sorted(versions.VERSIONS))
@pytest.mark.parametrize("n", [1, 7, 20, 100])
def test_network_across_robots_is_forward_bit_for_bit(n, kernel):
    rng = np.random.default_rng(n)
    weights = rng.uniform(-1, 1, (n, 4, 24))
    weights[0, 0, :] = 1.0  # the largest sums the genes allow
    sensors = rng.uniform(0, 1, (n, 16))
    sensors[0] = 1.0
    hidden = rng.uniform(0, 1, (n, 4))
    outputs, new_hidden = network.step(weights, sensors, hidden, kernel)
    xin = np.vstack([sensors.T, hidden.T])
    hid, out = np.empty((4, n)), np.empty((4, n))
    network.forward_robot_minor(network.robot_minor(weights), xin, hid, out, kernel > 1)
    np.testing.assert_array_equal(out.T, outputs)
    np.testing.assert_array_equal(hid.T, new_hidden)
    one = np.empty(4), np.empty(4)  # the controller node's kernel, robot by robot
    for r in range(n):
        network.robot_step(np.ascontiguousarray(weights[r]), sensors[r].copy(), hidden[r].copy(), *one, kernel)
        np.testing.assert_array_equal(one[0], outputs[r])
        np.testing.assert_array_equal(one[1], new_hidden[r])


def _epoch_by_halves(state, cfg, rule, weights, iterations, passes, forget_trig=False):
    """The batch world's epoch as the shared halves step it, world 0 only; forget_trig makes
    the actions compute the heading's cos and sin themselves."""
    rf, ri, bf, bi = state.rf[0], state.ri[0], state.bf[0], state.bi[0]
    n, g = rf.shape[0], int(cfg[F.C_GRID])
    si = np.zeros(scratch_shape(cfg, n, bf.shape[0]), dtype=np.int64)
    sf, outputs, actions = np.zeros((n, 16)), np.zeros((n, 4)), np.zeros(n, dtype=np.int64)
    behaviour, switches, stats = np.zeros((n, 8), dtype=np.int64), np.zeros(n, dtype=np.int64), F.empty_stats()
    trace = []
    for t in range(iterations):
        if forget_trig:
            # before_contacts' three steps, with a NaN in HEADING_TRIG, which never matches a heading
            sense_only(rf, ri, bf, bi, state.btype, cfg, si, sf)
            decide(rf, ri, bf, bi, state.btype, cfg, weights[0], sf[:n, :16], state.keys[0], t, outputs, actions,
                   si[WANTED, :2])
            rf[:, F.HEADING_TRIG] = np.nan
            act_only(rf, ri, bf, bi, state.btype, cfg, si, outputs, actions, Tally(behaviour, switches, stats), t)
        else:
            before_contacts(rf, ri, bf, bi, state.btype, cfg, weights[0], state.keys[0], t, si, sf, outputs, actions,
                            Tally(behaviour, switches, stats), state.assembly(rule, 0))
        contacts.resolve(rf, cfg, passes, si[R_HEAD, : g * g], si[R_NEXT, :n], si[R_CELL, :n])
        after_contacts(rf, ri, bf, bi, state.btype, cfg, state.assembly(rule, 0), stats)
        trace.append(actions.copy())
    return np.array(trace), behaviour, switches, stats


def _start(n, seed, kernel=1):
    params = P.merge(P.defaults(), {"kernel": kernel})
    env = environments.get("10")
    cfg = F.make_cfg(params)
    state = new_epoch(env, n, cfg, [seed], 0, np.zeros((1, n), dtype=np.int64))
    weights = np.random.default_rng(seed).uniform(-1, 1, (1, n, 4, 24))
    return env, cfg, state, weights


@pytest.mark.parametrize("kernel", sorted(versions.VERSIONS))
@pytest.mark.parametrize("seed", [3, 12, 23])
def test_batch_epoch_is_the_shared_halves_bit_for_bit(seed, kernel):
    """Seeds 12 and 23 drop blocks: the batch world rebuilds its free-block grid only after a
    drop (step.sense_kept_blocks), the halves every iteration. Under kernel 2 the batch world
    writes the headings' angles only at the epoch's end (world/heading.py), the halves at every
    move."""
    env, cfg, state, weights = _start(20, seed, kernel)
    ref_state = state.copy()
    ref = _epoch_by_halves(ref_state, cfg, env.rule, weights, 150, 2)
    behaviour, switches = np.zeros((1, 20, 8), dtype=np.int64), np.zeros((1, 20), dtype=np.int64)
    stats, _ = batch.run_epoch(state, cfg, env.rule, weights, 150, 2, behaviour, switches)
    assert len(np.unique(ref[0])) > 1  # the robots really chose among actions
    assert (stats[0, F.ST_DROPS] > 0) == (seed != 3)  # the drops the docstring counts on happened
    np.testing.assert_array_equal(state.rf, ref_state.rf)
    np.testing.assert_array_equal(state.ri, ref_state.ri)
    np.testing.assert_array_equal(state.bf, ref_state.bf)
    np.testing.assert_array_equal(behaviour[0], ref[1])
    np.testing.assert_array_equal(switches[0], ref[2])
    np.testing.assert_array_equal(stats[0], ref[3])


def test_kept_heading_trig_is_the_computed_one():
    env, cfg, state, weights = _start(20, 5)
    kept, computed = state.copy(), state.copy()
    a = _epoch_by_halves(kept, cfg, env.rule, weights, 150, 2)
    b = _epoch_by_halves(computed, cfg, env.rule, weights, 150, 2, forget_trig=True)
    assert (a[0] <= 1).mean() > 0.2  # moves happened, so the kept values were used
    kept.rf[..., F.HEADING_TRIG] = computed.rf[..., F.HEADING_TRIG] = 0.0  # only this field differs by design
    np.testing.assert_array_equal(kept.rf, computed.rf)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[3], b[3])
