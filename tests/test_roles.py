"""The readings that let the paper's roles be expressed and found (I-7b, I-11, I-21, E-10b),
with hand-computed expectations; each names the old reading it differs from."""

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.core import layout as F
from gacc_ros.core import specialization as spec
from gacc_ros.core.actions import Behaviour
from gacc_ros.evolution.adaptation import Adaptation, gst_direction, initial_threshold
from gacc_ros.evolution.selection import quantile_thresholds, select_partners
from gacc_ros.task.fitness import lifetime_fitness
from tests.worlds import Bench

pytestmark = [pytest.mark.fast]

RANGE, DELTA = 0.5, 0.01


def _carrying_bench(**overrides):
    bench = Bench([(3.0, 3.0)], [(3.03, 3.0)], [0], **overrides)  # an A block within reach, sensors on A
    bench.step([[0.5, 0.5, 0.0, 0.0]])  # the open gripper takes it
    assert bench.ri[0, F.CARRY] == 0
    return bench


def test_a_held_block_lights_the_front_quadrant_at_its_types_intensity():
    light = _carrying_bench().sense()[0, 8:]
    assert light.tolist() == [0.5] + [0.0] * 7  # type A's intensity, at contact, where the gripper is
    assert not _carrying_bench(carry_light=0).sense()[0, 8:].any()  # the old reading: held blocks unseen
    assert _carrying_bench(carry_light=2).sense()[0, 8:].tolist() == [0.5] * 8


def test_a_held_block_of_the_type_the_setting_does_not_select_is_not_seen():
    bench = _carrying_bench()
    bench.ri[0, F.SETTING] = F.SETTING_B
    assert not bench.sense()[0, 8:].any()


def test_placed_blocks_keep_their_lights_near_the_zone():
    bench = Bench([(5.2, 5.0)], [(5.0, 5.0)], [0])
    bench.s.bi[0, 0, F.BSTATE] = F.PLACED
    light = bench.sense()[0, 8:]
    assert light[4] == pytest.approx(0.5 * (RANGE - 0.2) / (RANGE - DELTA), abs=1e-12)  # behind it, 180 degrees
    assert np.count_nonzero(light) == 1
    bench.params["placed_light"] = 0
    bench.cfg = F.make_cfg(bench.params)
    assert not bench.sense()[0, 8:].any()  # the old reading: placed blocks are dark


def test_per_robot_placements_refusals_drops_and_zone_grips_are_counted():
    """Environment 1 (schema A B B ...), one structure: the first A starts it, a second A is
    refused while a B is left; dropped in the zone and gripped there again."""
    bench = Bench([(5.0, 5.0)], [(5.01, 5.0), (5.02, 5.0), (1.0, 1.0)], [0, 0, 1])
    bench.step([[0.0, 0.0, 1.0, 0.0]])  # gripper action: grips the closest A, placed at once
    assert bench.ri[0, F.N_PLACED] == 1 and bench.ri[0, F.CARRY] == -1
    bench.step([[0.5, 0.5, 0.0, 0.0]])  # the open gripper takes the second A: refused (B wanted)
    assert bench.ri[0, F.CARRY] == 1 and bench.ri[0, F.N_REFUSED] == 1
    bench.step([[0.0, 0.0, 1.0, 0.0]])  # gripper action: drops it in the zone
    bench.step([[0.0, 0.0, 0.0, 0.1]])  # light action A: opens the gripper (closed since the drop)
    assert bench.ri[0, F.CARRY] == -1
    bench.step([[0.5, 0.5, 0.0, 0.0]])  # the open gripper takes it again: refused again
    counts = {name: int(bench.ri[0, field]) for name, field in F.ROBOT_COUNTS.items()}
    assert counts == {"placed": 1, "drops": 1, "zone_drops": 1, "zone_grips": 3, "refused": 2, "assists": 0}
    assert bench.stats[F.ST_ZONE_DROPS] == 1 and bench.stats[F.ST_ZONE_GRIPS] == 3


def _one_robot(carry_a=0, carry_b=0, move=0, idle=0, detect=0, **counts):
    b = np.zeros(8, dtype=np.int64)
    b[Behaviour.CARRY_A], b[Behaviour.CARRY_B], b[Behaviour.MOVE] = carry_a, carry_b, move
    b[Behaviour.IDLE], b[Behaviour.DETECT_A] = idle, detect
    c = {"placed": 0, "zone_drops": 0, "refused": 0, **counts}
    return b, {k: np.asarray(v) for k, v in c.items()}


@pytest.mark.parametrize("robot,role", [
    (_one_robot(carry_a=60, move=40, placed=3), int(Behaviour.CARRY_A)),
    (_one_robot(carry_b=60, move=40, placed=3, zone_drops=2), spec.CONSTRUCTOR_DROPPING_B),
    (_one_robot(carry_a=45, idle=30, move=25, placed=1), spec.CONSTRUCTOR_IDLE_A),
    (_one_robot(carry_a=86, move=14, placed=2, refused=70), spec.STUCK_CARRIER),
    (_one_robot(carry_a=60, move=40), spec.CARRIER),
    (_one_robot(carry_a=30, move=70, placed=5), int(Behaviour.MOVE)),
    (_one_robot(idle=80, move=20), int(Behaviour.IDLE)),
])
def test_roles_by_hand(robot, role):
    behaviour, counts = robot
    assert spec.roles(behaviour, counts, np.float64(0.1)) == role
    assert spec.roles(behaviour, counts, np.float64(0.6)) == spec.NON_SPECIALISED


def test_a_carrier_stuck_in_the_zone_is_no_constructor():
    behaviour, counts = _one_robot(carry_a=86, move=14, placed=2, refused=70)
    assert spec.labels(behaviour, np.float64(0.1)) == int(Behaviour.CARRY_A)  # the old reading: a constructor
    assert spec.roles(behaviour, counts, np.float64(0.1)) == spec.STUCK_CARRIER


def test_idle_is_a_move_shorter_than_a_twentieth_of_d_max():
    bench = Bench([(3.0, 3.0)])
    bench.step([[0.53, 0.5, 0.1, 0.1]])  # 3 mm: idle now, a move under the old 1 mm reading
    assert bench.rf[0, F.X] == 3.0 and bench.behaviour[0, Behaviour.IDLE] == 1
    bench.step([[0.56, 0.5, 0.1, 0.1]])  # 6 mm moves
    assert bench.rf[0, F.X] == pytest.approx(3.006) and bench.behaviour[0, Behaviour.MOVE] == 1


def test_quantile_thresholds_by_hand():
    diffs = np.zeros((3, 3, 1))
    diffs[0, 1] = diffs[1, 0] = 0.1
    diffs[0, 2] = diffs[2, 0] = 0.2
    diffs[1, 2] = diffs[2, 1] = 0.4
    s = np.array([0.0, 0.1, 0.4])  # |dS|: 0.1, 0.4, 0.3
    gst, sst = quantile_thresholds(diffs, s, 0.5, 0.5)
    assert gst == pytest.approx(0.2) and sst == pytest.approx(0.3)


def test_quantile_gst_passes_its_share_of_pairs_whatever_the_distances_scale():
    rng = np.random.default_rng(3)
    lab = np.zeros(8, dtype=np.int64)
    s = np.linspace(0.0, 0.1, 8)
    for scale in (0.01, 1.0):  # the shaped start's tiny distances and random genes' large ones
        elites = scale * rng.uniform(-1, 1, (8, 2, 3, 24))
        _, q = select_partners(elites, s, lab, 0.3, 0.9, True, True, rng, quantiles=True)
        _, a = select_partners(elites, s, lab, 0.3, 0.9, True, True, rng, quantiles=False)
        assert 0.2 < q["gdm_similar"] < 0.4
        assert a["gdm_similar"] == (1.0 if scale == 0.01 else 0.0)  # the old reading: all or nothing


def test_gst_at_the_recombination_ceiling_is_decremented():
    assert gst_direction([8000] * 6, 5, ceiling=8000) == -1
    assert gst_direction([8000] * 6, 5) == 1  # the old reading: the ratchet
    assert gst_direction([10, 12, 12, 14, 15, 10], 5, ceiling=8000) == 1


def test_quantile_thresholds_start_and_stay_in_the_central_band():
    assert initial_threshold(0.0, True) == 0.1 and initial_threshold(1.0, True) == 0.9
    assert initial_threshold(0.25, False) == 0.25
    params = P.load(stagnation_v=1, stagnation_w=1, delta_gst=0.3, delta_sst=0.3, threshold_scale=1)
    ad = Adaptation(0.2, 0.8, params, gdm=True, sdm=True)
    ad.update(1.0, np.array([5]), np.array([[0.5]]))
    ad.update(1.0, np.array([5, 9]), np.array([[0.5], [0.2]]))  # GST -0.3, SST +0.3
    assert (ad.gst, ad.sst) == (0.1, 0.9)


def test_transport_fitness_rewards_bringing_the_block_home_and_placing_it():
    cfg = F.make_cfg(P.defaults())
    half_diagonal = 0.5 * np.sqrt(2.0) * 10.0
    s = F.empty_stats(1, 2)
    s[..., F.ST_GRIPS_A] = 1
    s[..., F.ST_MIN_DIST] = 0.0
    s[0, 0, F.ST_HOME_DIST] = half_diagonal / 2  # halfway home
    s[0, 1, F.ST_HOME_DIST] = 0.3
    s[0, 1, F.ST_PLACED] = 1
    detect_grip = 0.0 + 1.5  # no detection, a grip at distance 0
    expected = np.mean([detect_grip + 0.5, detect_grip + (1 - 0.3 / half_diagonal) + 2.0])
    assert lifetime_fitness("transport_a", s, 1, 10, cfg)[0] == pytest.approx(expected)
    assert lifetime_fitness("transport_a", F.empty_stats(1, 1), 1, 10, cfg)[0] == pytest.approx(0.0)


def test_task_8_pays_the_transport_of_either_type():
    """I-11b: one robot set for B for 6 of 10 iterations (best reading 0.5 each) grips a B and
    places it; transport_ab pays what transport_b pays, transport_a only the approach."""
    cfg = F.make_cfg(P.defaults())
    s = F.empty_stats(1, 1)
    s[..., F.ST_SET_B], s[..., F.ST_LIGHT_B], s[..., F.ST_GRIPS_B] = 6, 3.0, 1
    s[..., F.ST_MIN_DIST], s[..., F.ST_HOME_DIST], s[..., F.ST_PLACED] = 0.0, 0.0, 1
    detect = (0.2 * 6 + 0.8 * 3.0) / 10
    assert lifetime_fitness("transport_ab", s, 1, 10, cfg)[0] == pytest.approx(0.5 * detect + 1.5 + 1.0 + 2.0)
    assert lifetime_fitness("transport_b", s, 1, 10, cfg)[0] == pytest.approx(0.5 * detect + 1.5 + 1.0 + 2.0)
    assert lifetime_fitness("transport_a", s, 1, 10, cfg)[0] == pytest.approx(0.5 + 1.0 + 2.0)
    from gacc_ros.evolution.shaping import TASKS, shaping_params
    from gacc_ros.task import environments

    env = environments.get("shape-8")
    assert (env.robots, env.blocks_a, env.blocks_b, env.structures, env.light, env.fitness) == (1, 22, 18, 4, None, "transport_ab")
    assert shaping_params(P.defaults(), "shape-8")["initial_light"] == 3 and TASKS[7] == "shape-8"


def test_shaping_tasks_6_and_7_forage_for_the_type_their_robot_is_set_for():
    from gacc_ros.evolution.shaping import shaping_params
    from gacc_ros.task import environments

    for task, light, fitness in (("shape-6", F.SETTING_A, "transport_a"), ("shape-7", F.SETTING_B, "transport_b")):
        env = environments.get(task)
        assert (env.robots, env.blocks, env.spawn_box, env.fitness) == (1, 20, None, fitness)
        p = shaping_params(P.defaults(), task)
        assert p["initial_light"] == light and p["epochs"] == 4
    assert shaping_params(P.defaults(), "shape-1")["initial_light"] == P.defaults()["initial_light"]


def test_the_world_keeps_a_move_within_d_max_whatever_the_outputs():
    bench = Bench([(3.0, 3.0)])
    bench.step([[1e308, 0.5, 0.0, 0.0]])  # an absurd MO-0 moves as MO-0 = 1: d_max / 2 ahead
    assert bench.rf[0, F.X] == pytest.approx(3.05) and bench.rf[0, F.Y] == pytest.approx(3.0)
    bench.step([[0.0, float("nan"), -1e308, -1e308]])  # NaN reads 0: a move of d_max / 2 to the right
    assert np.hypot(bench.rf[0, F.X] - 3.05, bench.rf[0, F.Y] - 3.0) == pytest.approx(0.05 * np.sqrt(2))
