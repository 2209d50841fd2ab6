"""Sensor, actuator, gripper, light-setting and placement rules with hand-computed values."""

import math

import numpy as np
import pytest

from gacc_ros.core import layout as F
from gacc_ros.world import sensors, versions
from tests.worlds import Bench

pytestmark = [pytest.mark.fast]

RANGE, DELTA = 0.5, 0.01  # 0.05 x 10 m; equation 2's bound


def at(origin, dist, deg):
    return (origin[0] + dist * math.cos(math.radians(deg)), origin[1] + dist * math.sin(math.radians(deg)))


def test_type_b_block_at_100_degrees_lights_quadrant_2_only_with_setting_b():
    robot = (3.0, 3.0)
    bench = Bench([robot], [at(robot, 0.20, 100)], [1])
    bench.ri[0, F.SETTING] = F.SETTING_B
    light = bench.sense()[0, 8:]
    expected = (RANGE - 0.20) / (RANGE - DELTA) * 1.0  # B intensity 1.0
    assert light[2] == pytest.approx(expected, abs=1e-12)
    assert np.count_nonzero(light) == 1
    bench.ri[0, F.SETTING] = F.SETTING_A
    assert not bench.sense()[0, 8:].any()


def test_type_a_block_reads_its_lower_intensity_and_nothing_beyond_range():
    robot = (3.0, 3.0)
    bench = Bench([robot], [at(robot, 0.30, 10), at(robot, 0.51, 200)], [0, 0])
    bench.ri[0, F.SETTING] = F.SETTING_A
    light = bench.sense()[0, 8:]
    assert light[0] == pytest.approx(0.5 * (RANGE - 0.30) / (RANGE - DELTA), abs=1e-12)
    assert light[4] == 0.0  # 0.51 m is out of range


def test_light_sensors_are_off_until_activated_when_initial_light_is_off():
    robot = (3.0, 3.0)
    bench = Bench([robot], [at(robot, 0.1, 45)], [0], initial_light=0)
    assert bench.ri[0, F.SETTING] == F.SETTING_OFF
    assert not bench.sense()[0, 8:].any()


def test_epochs_start_with_light_sensors_set_for_a_or_b():
    from gacc_ros import params as P
    from gacc_ros.task import environments
    from gacc_ros.world.state import new_epoch

    env, kinds = environments.get("4"), np.zeros((2, 50), dtype=np.int64)
    s = new_epoch(env, 50, F.make_cfg(P.merge(P.defaults(), {"initial_light": 1})), [1, 2], 0, kinds)
    assert (s.ri[:, :, F.SETTING] == F.SETTING_A).all()  # Table 4's first setting
    s = new_epoch(env, 50, F.make_cfg(P.defaults()), [1, 2], 0, kinds)  # default: A or B at random (I-7a)
    share_b = float((s.ri[:, :, F.SETTING] == F.SETTING_B).mean())
    assert set(np.unique(s.ri[:, :, F.SETTING])) == {F.SETTING_A, F.SETTING_B} and 0.35 < share_b < 0.65


def test_ir_reads_robots_rim_and_walls_and_keeps_random_values_until_first_obstacle():
    bench = Bench([(3.0, 3.0), (7.0, 7.0)])
    start = bench.rf[:, F.IR:F.IR + 8].copy()
    ir = bench.sense()[:, :8]
    np.testing.assert_array_equal(ir, start)  # nothing in range: the random start values stay
    bench.rf[1, [F.X, F.Y]] = at((3.0, 3.0), 0.3, 300)  # robot 1 at 300 degrees, rim 0.2725 m away
    ir = bench.sense()[:, :8]
    assert ir[0, 6] == pytest.approx((RANGE - (0.3 - 0.0275)) / (RANGE - DELTA), abs=1e-12)
    assert np.count_nonzero(ir[0]) == 1
    bench.rf[1, [F.X, F.Y]] = (9.8, 5.0)  # robot 1 next to the east wall, 0.2 m away
    ir = bench.sense()[:, :8]
    assert not ir[0].any()  # robot 0 has met an obstacle before: nothing in range now reads 0
    assert ir[1, 0] == pytest.approx((RANGE - 0.2) / (RANGE - DELTA), abs=1e-12)


@pytest.mark.parametrize("kernel", sorted(versions.VERSIONS))
def test_ir_reads_a_rim_in_range_two_grid_cells_away_from_kernel_3(kernel):
    # the same rim gap, 0.4975 m (in range): once one cell apart, once two (cells are 0.5 m)
    for x0, cells_apart in ((1.01, 1), (0.99, 2)):
        bench = Bench([(x0, 5.0), (x0 + 0.525, 5.0)], kernel=kernel)
        assert int((x0 + 0.525) / bench.cfg[F.C_CELL]) - int(x0 / bench.cfg[F.C_CELL]) == cells_apart
        bench.rf[:, F.IR:F.IR + 8] = 0.0
        ir = bench.sense()[:, :8]
        expected = (RANGE - (0.525 - 0.0275)) / (RANGE - DELTA)
        missed = cells_apart == 2 and kernel < 3  # versions 1 and 2 look at 3x3 cells only (world/versions.py)
        assert ir[0, 0] == (0.0 if missed else pytest.approx(expected, abs=1e-12))
        assert ir[1, 4] == (0.0 if missed else pytest.approx(expected, abs=1e-12))


def test_kernel_3_ir_is_the_largest_reading_of_every_rim_and_wall_in_range():
    """Kernel 3's IR reading of each quadrant is the largest over every other robot's rim and
    every wall in range, computed pair by pair (I-5), where for some robots the largest is a
    robot two grid cells away (which the 3x3 cells of kernels 1 and 2 miss)."""
    R, L = 0.0275, 10.0
    rng = np.random.default_rng(3)
    # a random crowd, and 40 pairs planted along an axis across two cell sides, rims in range
    pairs = []
    for k in range(40):
        a = np.array([rng.integers(2, 18) * 0.5 + rng.uniform(0.49, 0.499), rng.uniform(1.0, 9.0)])
        b = a + [rng.uniform(0.505, 0.525), rng.uniform(-0.02, 0.02)]
        pairs += [a, b] if k % 2 else [a[::-1], b[::-1]]
    robots = np.vstack([rng.uniform(0.2, 9.8, (300, 2)), pairs])
    n = len(robots)
    bench = Bench(robots, kernel=3)
    bench.rf[:, F.HEADING] = rng.uniform(-math.pi, math.pi, n)
    bench.rf[:, F.IR:F.IR + 8] = 0.0
    ir = bench.sense()[:, :8]
    xy = bench.rf[:, [F.X, F.Y]]
    cells = (xy / bench.cfg[F.C_CELL]).astype(int)
    differ = 0  # robots whose readings the 3x3 cells would get wrong
    for i in range(n):
        c, s = math.cos(bench.rf[i, F.HEADING]), math.sin(bench.rf[i, F.HEADING])
        x, y = xy[i]
        want, near = np.zeros(8), np.zeros(8)
        obstacles = [(L - x, 1.0, 0.0, True), (L - y, 0.0, 1.0, True), (x, -1.0, 0.0, True), (y, 0.0, -1.0, True)]
        for j in np.flatnonzero(((xy - xy[i]) ** 2).sum(axis=1) <= (RANGE + R) ** 2):
            dx, dy = xy[j, 0] - x, xy[j, 1] - y
            if j != i:
                in_3x3 = np.abs(cells[j] - cells[i]).max() <= 1
                obstacles.append((math.sqrt(dx * dx + dy * dy) - R, dx, dy, in_3x3))
        for d, dx, dy, in_3x3 in obstacles:
            if d <= RANGE:
                q = sensors._octant.py_func(c * dx + s * dy, c * dy - s * dx)
                v = (RANGE - max(d, DELTA)) / (RANGE - DELTA)
                want[q] = max(want[q], v)
                near[q] = max(near[q], v) if in_3x3 else near[q]
        np.testing.assert_array_equal(ir[i], want, err_msg=f"robot {i}")
        differ += not np.array_equal(want, near)
    assert differ >= 10


def test_distances_below_delta_read_as_delta():
    bench = Bench([(3.0, 3.0)], [(3.005, 3.0)], [1])
    bench.ri[0, F.SETTING] = F.SETTING_B
    assert bench.sense()[0, 8] == 1.0


def test_move_uses_equation_dx_dy_and_turns_heading():
    bench = Bench([(3.0, 3.0)])
    bench.step([[0.9, 0.3, 0.1, 0.1]])
    assert bench.rf[0, F.X] == pytest.approx(3.0 + 0.1 * 0.4)
    assert bench.rf[0, F.Y] == pytest.approx(3.0 - 0.1 * 0.2)
    assert bench.rf[0, F.HEADING] == pytest.approx(math.atan2(-0.02, 0.04))
    assert bench.behaviour[0, 0] == 1  # MOVE


def test_tiny_move_is_idle():
    bench = Bench([(3.0, 3.0)])
    bench.step([[0.505, 0.5, 0.1, 0.1]])  # 0.5 mm < idle_epsilon
    assert bench.rf[0, F.X] == 3.0 and bench.behaviour[0, 7] == 1


@pytest.mark.parametrize("value,setting", [(0.54, F.SETTING_A), (0.56, F.SETTING_B), (0.1, F.SETTING_A), (1.0, F.SETTING_B)])
def test_light_setting_thresholds(value, setting):
    bench = Bench([(3.0, 3.0)])
    bench.step([[0.0, 0.0, 0.0, value]])
    assert bench.ri[0, F.SETTING] == setting


def test_gripper_width_must_match_block_type():
    robot = (3.0, 3.0)
    bench = Bench([robot], [(3.03, 3.0), (3.0, 3.04)], [0, 1], initial_gripper=0, type_choice=0)
    bench.step([[0, 0, 0.9, 0]])  # full width: grips the B block, not the nearer A
    assert bench.ri[0, F.CARRY] == 1 and bench.s.bi[0, 1, F.BSTATE] == F.CARRIED
    assert bench.behaviour[0, 4] == 1  # GRIP_B


def test_persistent_gripper_grips_what_it_meets_while_moving():
    # starts at half width (A): passes the B block within reach, grips the A block it reaches
    bench = Bench([(3.0, 3.0)], [(3.08, 3.0), (3.0, 3.03)], [0, 1])
    assert bench.ri[0, F.GRIP] == F.GRIP_A
    bench.step([[0.9, 0.5, 0.1, 0.1]])  # move 4 cm east; the A block is then 4 cm away
    assert bench.ri[0, F.CARRY] == -1 and bench.rf[0, F.X] == pytest.approx(3.04)
    bench.step([[0.9, 0.5, 0.1, 0.1]])  # a move again: the gripper takes the A block first
    assert bench.ri[0, F.CARRY] == 0 and bench.s.bi[0, 1, F.BSTATE] == F.FREE
    assert bench.stats[F.ST_GRIPS_A] == 1 and bench.behaviour[0, 1] == 1  # the move counted as CARRY_A


@pytest.mark.parametrize("persistent", [1, 0])
def test_gripper_keeps_the_width_of_its_last_action_only_when_persistent(persistent):
    bench = Bench([(3.0, 3.0)], [(3.08, 3.0)], [1], initial_gripper=0, gripper_persistent=persistent, type_choice=0)
    bench.step([[0, 0, 0.9, 0]])  # full width, nothing within reach
    assert bench.ri[0, F.GRIP] == F.GRIP_B and bench.ri[0, F.CARRY] == -1
    bench.step([[0.9, 0.5, 0.1, 0.1]])
    bench.step([[0.9, 0.5, 0.1, 0.1]])
    assert bench.ri[0, F.CARRY] == (0 if persistent else -1)


def test_epochs_start_with_the_gripper_at_half_width_under_separate_settings():
    from gacc_ros import params as P
    from gacc_ros.task import environments
    from gacc_ros.world.state import new_epoch

    env, kinds = environments.get("4"), np.zeros((2, 50), dtype=np.int64)
    s = new_epoch(env, 50, F.make_cfg(P.merge(P.defaults(), {"type_choice": 0})), [1, 2], 0, kinds)
    assert (s.ri[:, :, F.GRIP] == F.GRIP_A).all()
    s = new_epoch(env, 50, F.make_cfg(P.merge(P.defaults(), {"initial_gripper": 3, "type_choice": 0})), [1, 2], 0, kinds)
    assert set(np.unique(s.ri[:, :, F.GRIP])) == {F.GRIP_A, F.GRIP_B}


def test_gripper_cannot_reach_beyond_grip_reach():
    bench = Bench([(3.0, 3.0)], [(3.06, 3.0)], [0])
    bench.step([[0, 0, 0.5, 0]])
    assert bench.ri[0, F.CARRY] == -1


def test_carried_block_follows_then_is_dropped_where_the_robot_stands():
    bench = Bench([(3.0, 3.0)], [(3.01, 3.0)], [0], initial_gripper=0, type_choice=0)
    bench.step([[0, 0, 0.5, 0]])
    bench.step([[1.0, 0.5, 0, 0]])  # carrying: +x points at the zone centre (5, 5)
    d = 0.05 / math.sqrt(2)
    np.testing.assert_allclose(bench.rf[0, :2], [3.0 + d, 3.0 + d], atol=1e-12)
    np.testing.assert_allclose(bench.s.bf[0, 0], bench.rf[0, :2])
    assert bench.behaviour[0, 1] == 1  # CARRY_A
    bench.step([[0, 0, 0.5, 0]])  # the same width again keeps the A block
    assert bench.ri[0, F.CARRY] == 0
    bench.step([[0, 0, 0.9, 0]])  # full width releases it
    assert bench.ri[0, F.CARRY] == -1 and bench.s.bi[0, 0, F.BSTATE] == F.FREE
    np.testing.assert_allclose(bench.s.bf[0, 0], bench.rf[0, :2])


def test_carrier_inside_the_zone_places_its_block():
    bench = Bench([(5.0, 5.0)], [(5.01, 5.0)], [1], type_choice=0)
    bench.step([[0, 0, 0.9, 0]])
    assert bench.s.bi[0, 0, F.BSTATE] == F.PLACED
    assert bench.stats[F.ST_PLACED] == 1 and bench.s.sizes[0, 0] == 1


def test_carrier_outside_the_zone_keeps_its_block():
    bench = Bench([(4.4, 5.0)], [(4.41, 5.0)], [1], type_choice=0)
    bench.step([[0, 0, 0.9, 0]])
    assert bench.s.bi[0, 0, F.BSTATE] == F.CARRIED and bench.stats[F.ST_PLACED] == 0


def test_action_switches_count_changes_between_move_gripper_light():
    bench = Bench([(3.0, 3.0)], switch_categories=0, specialization_period=1)  # the earlier reading
    for out in ([0.9, 0, 0, 0], [0, 0.9, 0, 0], [0, 0, 0.9, 0], [0, 0, 0, 0.9], [0, 0, 0, 0.9]):
        bench.step([out])
    assert bench.switches[0] == 2  # move, move, gripper, light, light


def test_world_frame_quadrants_ignore_heading_and_robot_frame_ones_turn_with_it():
    robot = (3.0, 3.0)
    bench = Bench([robot], [at(robot, 0.2, 100)], [1], sensor_world_frame=1)
    bench.ri[0, F.SETTING] = F.SETTING_B
    bench.rf[0, F.HEADING] = math.radians(90)
    assert np.flatnonzero(bench.sense()[0, 8:]).tolist() == [2]  # world frame: heading ignored
    robot_frame = Bench([robot], [at(robot, 0.2, 100)], [1])  # the default (I-5)
    robot_frame.ri[0, F.SETTING] = F.SETTING_B
    robot_frame.rf[0, F.HEADING] = math.radians(90)
    assert np.flatnonzero(robot_frame.sense()[0, 8:]).tolist() == [0]  # 100 - 90 = 10 degrees


def test_moves_are_in_the_robots_frame_and_turn_it():
    bench = Bench([(3.0, 3.0)])
    bench.rf[0, F.HEADING] = math.radians(90)
    bench.step([[0.9, 0.6, 0.1, 0.1]])  # forward 4 cm, left 1 cm of a robot facing +y (I-8)
    assert bench.rf[0, [F.X, F.Y]] == pytest.approx([3.0 - 0.01, 3.0 + 0.04])
    assert bench.rf[0, F.HEADING] == pytest.approx(math.radians(90) + math.atan2(0.01, 0.04))
    world = Bench([(3.0, 3.0)], move_world_frame=1)
    world.rf[0, F.HEADING] = math.radians(90)
    world.step([[0.9, 0.6, 0.1, 0.1]])
    assert world.rf[0, [F.X, F.Y]] == pytest.approx([3.04, 3.01])


def test_without_homing_a_carrier_moves_in_its_own_frame():
    bench = Bench([(3.0, 3.0)], [(3.01, 3.0)], [0], carry_homing=0)
    bench.step([[0, 0, 0.5, 0]])
    bench.step([[1.0, 0.5, 0, 0]])
    np.testing.assert_allclose(bench.rf[0, :2], [3.05, 3.0], atol=1e-12)


def test_epochs_start_with_robots_and_blocks_outside_the_zone():
    from gacc_ros import params as P
    from gacc_ros.task import environments
    from gacc_ros.world.state import new_epoch

    cfg = F.make_cfg(P.defaults())
    s = new_epoch(environments.get("10"), 100, cfg, [1, 2], 3, np.zeros((2, 100), dtype=np.int64))
    for xy in (s.rf[:, :, [F.X, F.Y]], s.bf):
        inside = ((xy > 4.5) & (xy < 5.5)).all(axis=-1)
        assert not inside.any() and (xy > 0).all() and (xy < 10).all()
    assert ((s.rf[:, :, F.IR:F.IR + 8] > 0) & (s.rf[:, :, F.IR:F.IR + 8] < 1)).all()  # 3.3.2: random IR start


def test_shaping_tasks_start_robots_and_blocks_in_one_box():
    from gacc_ros import params as P
    from gacc_ros.task import environments
    from gacc_ros.world.state import new_epoch

    cfg = F.make_cfg(P.defaults())
    env = environments.get("shape-4")
    for seed in range(20):
        s = new_epoch(env, 1, cfg, [seed], 0, np.zeros((1, 1), dtype=np.int64))
        gap = np.abs(s.rf[0, 0, [F.X, F.Y]] - s.bf[0, 0])
        assert (gap <= env.spawn_box).all()


# --- I-9a: one type choice; I-17: S over activity periods; I-10: placed blocks on their grid ---

@pytest.mark.parametrize("type_choice", [1, 0])
def test_a_light_action_chooses_the_type_for_the_gripper_too(type_choice):
    """One light action to B is enough to grip a B block (I-9a); under the old reading the
    gripper stays at half width, so the robot passes the B block by."""
    bench = Bench([(3.0, 3.0)], [(3.03, 3.0)], [1], type_choice=type_choice)
    bench.step([[0, 0, 0, 0.9]])  # light action, B
    assert bench.ri[0, F.SETTING] == F.SETTING_B
    bench.step([[0.5, 0.5, 0, 0.1]])  # a zero move: only the open gripper can act
    assert bench.ri[0, F.CARRY] == (0 if type_choice else -1)


def test_epochs_start_with_the_gripper_at_the_light_settings_width_under_one_type_choice():
    from gacc_ros import params as P
    from gacc_ros.task import environments
    from gacc_ros.world.state import new_epoch

    cfg = F.make_cfg(P.merge(P.defaults(), {"initial_light": 3, "initial_gripper": 1}))
    s = new_epoch(environments.get("4"), 50, cfg, [1, 2], 0, np.zeros((2, 50), dtype=np.int64))
    np.testing.assert_array_equal(s.ri[:, :, F.GRIP], s.ri[:, :, F.SETTING])
    assert set(np.unique(s.ri[:, :, F.GRIP])) == {F.GRIP_A, F.GRIP_B}


def test_the_gripper_action_grips_then_drops_and_closes_until_the_next_type_choice():
    bench = Bench([(3.0, 3.0)], [(3.03, 3.0)], [0])
    bench.step([[0, 0, 0.1, 0]])  # gripper action, whatever MO-2's value: A, the light setting
    assert bench.ri[0, F.CARRY] == 0 and bench.behaviour[0, 3] == 1  # GRIP_A
    bench.step([[0, 0, 0.9, 0]])  # holding: the gripper action drops it where the robot stands
    assert bench.ri[0, F.CARRY] == -1 and bench.ri[0, F.GRIP] == F.GRIP_CLOSED
    assert bench.stats[F.ST_DROPS] == 1 and bench.s.bi[0, 0, F.BSTATE] == F.FREE
    bench.step([[0.5, 0.5, 0, 0]])  # closed: it does not take the block again
    assert bench.ri[0, F.CARRY] == -1
    bench.step([[0, 0, 0, 0.1]])  # a light action (A) opens it at A's width
    bench.step([[0.5, 0.5, 0, 0]])
    assert bench.ri[0, F.CARRY] == 0


def test_a_gripper_action_in_the_iteration_the_open_gripper_grips_keeps_the_block():
    bench = Bench([(3.0, 3.0)], [(3.03, 3.0)], [0])
    bench.step([[0, 0, 0.9, 0]])  # the open gripper takes the A first; the action must not drop it
    assert bench.ri[0, F.CARRY] == 0 and bench.stats[F.ST_DROPS] == 0


def test_switches_are_counted_between_the_dominant_categories_of_activity_periods():
    """Periods of 2 iterations: (move, move) (detect, detect) (detect, move) -> move, detect,
    move (a tie goes to the lower category) -> 2 switches of N = 3 - 1 = 2 possible."""
    from gacc_ros.core.specialization import possible_switches

    bench = Bench([(3.0, 3.0)], specialization_period=2, switch_categories=1)
    for out in ([0.9, 0.5, 0, 0], [0.9, 0.5, 0, 0], [0, 0, 0, 0.9], [0, 0, 0, 0.9], [0, 0, 0, 0.9], [0.9, 0.5, 0, 0]):
        bench.step([out])
    assert bench.switches[0] == 2
    assert possible_switches(1, 6, 2) == 2
    assert possible_switches(10, 1000, 50) == 190


def test_carry_and_move_are_one_category_apart_when_s_counts_behaviours():
    """A grip turns move into carry: a switch with switch_categories 1, none with actions (0)."""
    counts = {}
    for kind in (0, 1):
        bench = Bench([(3.0, 3.0)], [(3.08, 3.0)], [0], specialization_period=1, switch_categories=kind)
        for _ in range(4):
            bench.step([[0.9, 0.5, 0, 0]])  # 4 cm a step: grips the A block on the third
        counts[kind] = int(bench.switches[0])
    assert counts == {0: 0, 1: 1}


def test_placed_blocks_take_their_cells_of_the_structure_face_to_face():
    """Environment 1, one structure at the zone's centre: an A starts it at position 0, the B
    joins its east face one block size (1 cm) away."""
    bench = Bench([(5.0, 5.0), (5.2, 5.0)], [(5.02, 5.0), (5.23, 5.0)], [0, 1])
    bench.step([[0, 0, 0.9, 0], [0, 0, 0, 0.9]])  # robot 0 grips the A (placed at once); robot 1 chooses B
    bench.step([[0.5, 0.5, 0, 0], [0.5, 0.5, 0, 0]])  # robot 1's open gripper takes the B, which is placed
    assert bench.stats[F.ST_PLACED] == 2
    np.testing.assert_allclose(bench.s.bf[0, 0], [5.0, 5.0])
    np.testing.assert_allclose(bench.s.bf[0, 1], [5.01, 5.0])
    assert bench.s.cells[0, 0, :2].tolist() == [[0, 0, 0, 0], [1, 0, 1, 1]]


def test_the_old_move_frame_key_is_read_with_its_old_polarity():
    """The older key move_frame (1 = the robot's frame) reads as move_world_frame (1 = world axes)."""
    from gacc_ros import params as P

    assert P.merge(P.defaults(), {"move_frame": 1})["move_world_frame"] == 0
    assert P.merge(P.defaults(), {"move_frame": 0})["move_world_frame"] == 1
    assert "move_frame" not in P.merge(P.defaults(), {"move_frame": 0})


def test_light_through_the_block_grids_is_every_block_seen_from_every_robot():
    """The light sensors read the free and placed blocks through their grid lists
    (step.block_grid): for an evolved team gathered at the zone (57 blocks placed), every
    reading equals the maximum over every block of the rule in sensors.py, computed here
    block by block for each robot (I-7b)."""
    from pathlib import Path

    from gacc_ros import params as P
    from gacc_ros.io import weights as weights_io
    from gacc_ros.task import environments
    from gacc_ros.world import batch, sensors
    from gacc_ros.world.state import new_epoch
    from gacc_ros.world.step import scratch_shape, sense_only

    team = weights_io.load(Path(__file__).resolve().parents[1] / "docs/results/team50/runs/cone/env9/team50/run00/best_team.json")[0]
    cfg = F.make_cfg(P.defaults())
    env = environments.get("9")
    st = new_epoch(env, 50, cfg, np.arange(1), 0, np.zeros((1, 50), dtype=np.int64))
    batch.run_epoch(st, cfg, env.rule, team[None], 500, 2, np.zeros((1, 50, 8), dtype=np.int64),
                    np.zeros((1, 50), dtype=np.int64))
    rf, ri, bf, bi, btype = st.rf[0], st.ri[0], st.bf[0], st.bi[0], st.btype
    assert (bi[:, F.BSTATE] == F.PLACED).sum() > 40
    inputs = np.zeros((50, 16))
    sense_only(rf, ri, bf, bi, btype, cfg, np.zeros(scratch_shape(cfg, 50, bf.shape[0]), dtype=np.int64), inputs)
    rng, delta, lo, hi = cfg[F.C_RANGE], cfg[F.C_DELTA], cfg[F.C_ZONE_LO], cfg[F.C_ZONE_HI]
    near = 0
    for i in range(50):
        x, y, setting = rf[i, F.X], rf[i, F.Y], ri[i, F.SETTING]
        c, s = math.cos(rf[i, F.HEADING]), math.sin(rf[i, F.HEADING])
        intensity = cfg[F.C_INT_A] if setting == F.SETTING_A else cfg[F.C_INT_B]
        at_zone = lo - rng <= x <= hi + rng and lo - rng <= y <= hi + rng
        near += at_zone
        want = np.zeros(8)
        for k in range(bf.shape[0]):
            state = bi[k, F.BSTATE]
            if setting == F.SETTING_OFF or btype[k] != setting - 1 or not (state == F.FREE or state == F.PLACED and at_zone):
                continue
            dx, dy = bf[k, 0] - x, bf[k, 1] - y
            d2 = dx * dx + dy * dy
            if d2 <= rng * rng:
                q = sensors._octant.py_func(c * dx + s * dy, c * dy - s * dx)  # the quadrant rule (tested above)
                want[q] = max(want[q], (rng - max(math.sqrt(d2), delta)) / (rng - delta) * intensity)
        held = ri[i, F.CARRY]
        if held >= 0 and btype[held] == setting - 1:
            want[0] = intensity  # carry_light 1: at contact, in the front quadrant
        np.testing.assert_array_equal(inputs[i, 8:], want, err_msg=f"robot {i}")
    assert near >= 10  # robots at the zone, where the placed blocks' lights count
