"""Kernel version 2 (world/versions.py, world/heading.py): the heading kept as a unit vector,
the network's logistic from an exponential in SIMD lanes (jit.lane_exp).

It simulates the worlds version 1 does up to rounding, keeps its vector the vector of the
angle it writes, and gives the same bits recorded or not (the batch world writes the angles
only when something reads them). Same seed, any batch, any worker count: test_contracts.py and
test_network_lanes.py run over both versions.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from gacc_ros import jit, params as P
from gacc_ros.control import network
from gacc_ros.core import layout as F
from gacc_ros.task import environments
from gacc_ros.world import batch, heading
from gacc_ros.world.state import new_epoch

pytestmark = [pytest.mark.fast]


def _epoch(kernel, iterations, record=False, env_name="10", n=20, worlds=3, **params):
    params = P.merge(P.defaults(), {"kernel": kernel, **params})
    env = environments.get(env_name)
    cfg = F.make_cfg(params)
    weights = np.random.default_rng(1).uniform(-1, 1, (worlds, n, 4, 24))
    state = new_epoch(env, n, cfg, np.arange(worlds) + 7, 0, np.zeros((worlds, n), dtype=np.int64))
    behaviour, switches = np.zeros((worlds, n, 8), dtype=np.int64), np.zeros((worlds, n), dtype=np.int64)
    stats, rec = batch.run_epoch(state, cfg, env.rule, weights, iterations, 2, behaviour, switches, record=record)
    return state, stats, rec, behaviour


def test_version_2_is_version_1_up_to_rounding():
    one, stats1, _, beh1 = _epoch(1, 100)
    two, stats2, _, beh2 = _epoch(2, 100)
    assert stats1[:, F.ST_MOVED].min() > 0.0
    assert not np.array_equal(one.rf, two.rf)  # other bits ...
    np.testing.assert_allclose(two.rf[..., :2], one.rf[..., :2], rtol=0, atol=1e-9)  # ... the same worlds
    np.testing.assert_array_equal(beh1, beh2)


@pytest.mark.parametrize("homing", [0, 1])
def test_the_kept_vector_is_the_angles_and_recording_changes_no_bit(homing):
    plain, stats, _, _ = _epoch(2, 300, n=50, carry_homing=homing)
    recorded, stats_r, rec, _ = _epoch(2, 300, record=True, n=50, carry_homing=homing)
    assert ((rec.carrying[:, :-1] >= 0) & (rec.actions <= 1)).sum() > 20  # carriers moved (the homing frame)
    np.testing.assert_array_equal(plain.rf, recorded.rf)
    np.testing.assert_array_equal(stats, stats_r)
    rf = plain.rf
    h, c, s = rf[..., F.HEADING], rf[..., F.HEADING_COS], rf[..., F.HEADING_SIN]
    np.testing.assert_array_equal(rf[..., F.HEADING_TRIG], h)
    np.testing.assert_allclose(c * c + s * s, 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.cos(h), c, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.sin(h), s, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(rec.pose[:, -1, :, 2], h)  # the recorded angles are the world's
    turned = np.diff(rec.pose[:, :, :, 2], axis=1) != 0.0
    assert turned.mean() > 0.2  # headings changed along the way, and were recorded as they did


def test_towards_is_the_direction_atan2_gives():
    rng = np.random.default_rng(0)
    for ux, uy in rng.normal(size=(200, 2)) * rng.choice([1e-6, 1.0, 10.0], size=(200, 1)):
        c, s = heading.towards(ux, uy)
        phi = math.atan2(uy, ux)
        assert abs(c - math.cos(phi)) <= 1e-15 and abs(s - math.sin(phi)) <= 1e-15
    assert heading.towards(0.0, 0.0) == (1.0, 0.0)  # as atan2(0, 0) = 0


def test_a_heading_set_from_outside_is_turned_into_its_vector():
    rf = np.zeros((3, F.RF))
    rf[:, F.HEADING] = [0.0, 1.0, -2.5]
    for i in range(3):
        c, s = heading.vector(rf, i)
        assert (c, s) == (math.cos(rf[i, F.HEADING]), math.sin(rf[i, F.HEADING]))
    rf[1, F.HEADING] = 0.5  # changed: the kept vector is not of it any more
    assert heading.vector(rf, 1) == (math.cos(0.5), math.sin(0.5))


@numba.njit
def _lane_exps(x, out):
    for i in range(x.shape[0]):
        out[i] = jit.lane_exp(x[i])


def test_kernel_2s_exponential_is_within_an_ulp_of_libms():
    """jit.lane_exp, the exponential of kernel 2's logistic, over the logistic's working range
    and out to the clamps."""
    rng = np.random.default_rng(2)
    x = np.concatenate([rng.uniform(-50.0, 50.0, 300_000), rng.uniform(-708.0, 709.0, 300_000),
                        [0.0, -0.0, 1e-300, -1e-300, 709.0, -708.0, 0.5 * math.log(2.0)]])
    got = np.empty_like(x)
    _lane_exps(x, got)
    np.testing.assert_allclose(got, np.exp(x), rtol=2.3e-16, atol=0)  # 1.04 ulp at worst
    clamped = np.empty(4)
    _lane_exps(np.array([800.0, -800.0, 709.0, -708.0]), clamped)
    assert clamped[0] == clamped[2] and clamped[1] == clamped[3] and np.isfinite(clamped).all()


def test_kernel_2s_logistic_is_kernel_1s_up_to_rounding():
    x = np.random.default_rng(3).uniform(-40.0, 40.0, 20_000)
    one, two = np.empty_like(x), np.empty_like(x)
    for i, v in enumerate(x):
        one[i], two[i] = network.sigmoid(v, False), network.sigmoid(v, True)
    assert not np.array_equal(one, two)
    np.testing.assert_allclose(two, one, rtol=1e-15, atol=0)  # a few ulp: both round twice
    assert network.sigmoid(800.0, True) == 1.0 and 0.0 <= network.sigmoid(-800.0, True) < 1e-300
