"""The deploy path's frame rules (gacc_ros.deploy.frames) against the simulation's own kernels.

- Sensor quadrants: for random robot poses and sensor bearings, a reading at world bearing
  alpha = bearing + heading lands in the quadrant gacc_ros.world.sensors.quadrant gives an
  object at alpha (world frame: heading 0; robot frame: the robot's heading).
- Carry homing: the move robot_controller drives equals the displacement
  gacc_ros.world.actuators.act gives a carrying robot at the same pose (zone at the arena
  centre), and the plain move when it does not carry or carry_homing is 0.
No ROS here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.deploy import commands, frames, sensors
from gacc_ros.deploy import config as deploy_config
from gacc_ros.errors import ConfigError
from gacc_ros.core import layout as F
from gacc_ros.world.sensors import quadrant as sim_quadrant
from tests.worlds import Bench

pytestmark = [pytest.mark.fast]

QUARTER = math.pi / 4


def _near_boundary(angle, eps=1e-9):
    r = (angle % QUARTER)
    return r < eps or QUARTER - r < eps


def test_world_frame_quadrant_matches_the_simulation_for_random_poses():
    rng = np.random.default_rng(0)
    checked = 0
    for _ in range(20000):
        bearing, heading = rng.uniform(-2 * math.pi, 2 * math.pi, 2)
        alpha = bearing + heading
        if _near_boundary(alpha):
            continue
        want = sim_quadrant(math.cos(alpha), math.sin(alpha), 0.0)  # the world-frame rule (I-5)
        assert frames.sensor_quadrant(bearing, heading, world_frame=True) == want, (bearing, heading)
        checked += 1
    assert checked > 19000


def test_robot_frame_quadrant_matches_the_simulation_for_random_poses():
    rng = np.random.default_rng(1)
    for _ in range(20000):
        bearing, heading = rng.uniform(-2 * math.pi, 2 * math.pi, 2)
        if _near_boundary(bearing) or heading == 0.0:
            continue
        alpha = bearing + heading
        want = sim_quadrant(math.cos(alpha), math.sin(alpha), heading)  # sensor_world_frame = 0
        assert frames.sensor_quadrant(bearing, heading, world_frame=False) == want, (bearing, heading)


def test_quadrants_of_a_sensor_ring_follow_the_heading():
    bearings = deploy_config.EPUCK_BEARINGS
    assert frames.sensor_quadrants(bearings, 0.0) == [7, 6, 6, 4, 3, 2, 1, 0]
    assert frames.sensor_quadrants(bearings, math.pi / 2 + 0.01) == [1, 0, 0, 6, 5, 4, 3, 2]
    assert frames.sensor_quadrants(bearings, -math.pi) == [3, 2, 2, 0, 7, 6, 5, 4]
    # robot frame: the heading does not matter
    for heading in (0.0, 1.0, -2.5):
        assert frames.sensor_quadrants(bearings, heading, world_frame=False) == [7, 6, 6, 4, 3, 2, 1, 0]
    # edge of the wrap: a bearing just below 0 is quadrant 7, never 8
    assert frames.sensor_quadrant(-1e-300, 0.0) == 7 and frames.sensor_quadrant(2 * math.pi, 0.0) == 0


def test_a_reading_reaches_the_input_of_the_world_quadrant_it_faces():
    """A ring of sensors turned by the heading: the obstacle at world bearing alpha is seen on
    the simulation's quadrant of alpha, whatever the heading."""
    rng = np.random.default_rng(2)
    bearings = [q * QUARTER + 0.1 for q in range(8)]  # one sensor per robot-frame octant
    for _ in range(500):
        heading = rng.uniform(-math.pi, math.pi)
        k = int(rng.integers(8))
        alpha = bearings[k] + heading
        if _near_boundary(alpha):
            continue
        readings = [0.0] * 8
        readings[k] = 0.7
        inputs = sensors.assemble(readings, [0.0] * 8, frames.sensor_quadrants(bearings, heading), [0] * 8)
        assert inputs[sim_quadrant(math.cos(alpha), math.sin(alpha), 0.0)] == 0.7
        assert np.count_nonzero(inputs[:8]) == 1


# ---------------------------------------------------------------- carry homing

def sim_move(x, y, outputs, carrying, homing=1, arena=10.0, heading=0.0, body=1):
    """The displacement the simulation's actuators give one robot at (x, y, heading) for these outputs."""
    bench = Bench([(x, y)], blocks=[(x, y)], types=[0], carry_homing=homing, arena_size=arena, move_world_frame=1 - body,
                  initial_gripper=0, type_choice=0)  # a closed gripper: the block under it is only gripped when asked
    bench.rf[0, F.HEADING] = heading
    if carrying:
        bench.ri[0, F.CARRY] = 0
        bench.s.bi[0, 0, F.BSTATE] = F.CARRIED
    bench.step(np.asarray(outputs, dtype=float)[None], settle=False)
    return bench.rf[0, F.X] - x, bench.rf[0, F.Y] - y


def _deploy_move(x, y, heading, outputs, carrying, homing, body, arena):
    d_max = P.defaults()["move_range_frac"] * arena
    d = commands.decide(np.asarray(outputs), d_max, 0.75, 0.55, P.defaults()["idle_epsilon"])
    return frames.world_move(d.dx, d.dy, x, y, heading, carrying, homing, not body, arena / 2, arena / 2)


@pytest.mark.parametrize("body", [1, 0])
@pytest.mark.parametrize("carrying", [True, False])
@pytest.mark.parametrize("homing", [1, 0])
def test_move_equals_the_simulations_for_random_poses(carrying, homing, body):
    rng = np.random.default_rng(3)
    arena = 10.0
    for _ in range(200):
        x, y = rng.uniform(0.5, arena - 0.5, 2)
        heading = rng.uniform(-math.pi, math.pi)
        outputs = rng.uniform(0, 1, 4)
        outputs[rng.integers(2)] = 0.99  # a move action (MO-0 or MO-1 largest)
        got = _deploy_move(x, y, heading, outputs, carrying, homing, body, arena)
        want = sim_move(x, y, outputs, carrying, homing, arena, heading, body)
        assert got == pytest.approx(want, abs=1e-12)


def test_homing_points_the_move_frame_at_the_zone():
    # +x of the carrying frame points from the robot at the zone centre
    dx, dy = frames.homing_move(0.1, 0.0, 1.0, 1.0, 1.0, 3.0)
    assert (dx, dy) == (pytest.approx(0.0, abs=1e-15), pytest.approx(0.1))
    dx, dy = frames.homing_move(0.0, 0.1, 1.0, 1.0, 3.0, 1.0)  # +y stays 90 deg left of the zone
    assert (dx, dy) == (pytest.approx(0.0), pytest.approx(0.1))
    assert frames.homing_move(0.03, -0.02, 2.0, 2.0, 2.0, 2.0) == (0.03, -0.02)  # at the centre: phi = 0
    assert frames.world_move(0.03, -0.02, 0.0, 0.0, 1.0, False, True, True, 5.0, 5.0) == (0.03, -0.02)
    assert frames.world_move(0.03, -0.02, 0.0, 0.0, 1.0, True, False, True, 5.0, 5.0) == (0.03, -0.02)
    # the robot's frame: +x is the heading, here +y of the world
    assert frames.world_move(0.03, -0.02, 0.0, 0.0, math.pi / 2, False, True, False, 5.0, 5.0) == \
        (pytest.approx(0.02), pytest.approx(0.03))


# ---------------------------------------------------------------- parameters

def _values(**changes):
    values = {k: spec.default for k, spec in deploy_config.SPECS.items()}
    values["weights_file"] = "w.json"
    values.update(changes)
    return values


def test_config_defaults_follow_the_simulation():
    cfg = deploy_config.check(_values())
    assert cfg.sensor_world_frame == P.defaults()["sensor_world_frame"] == 0
    assert cfg.move_world_frame == P.defaults()["move_world_frame"] == 0
    assert cfg.carry_homing == P.defaults()["carry_homing"] == 1
    assert len(cfg.ir_bearings) == len(cfg.light_bearings) == 8


@pytest.mark.parametrize("changes, message", [
    ({"ir_bearings": [0.0] * 7}, "parameter 'ir_bearings' needs 8 entries, got 7"),
    ({"light_bearings": [-17.0, -46.0, -90.0, -151.0, 151.0, 90.0, 46.0, 17.0]},
     "parameter 'light_bearings' has bearing -17.0 outside [-2 pi, 2 pi] rad (give radians, not degrees)"),
    ({"carrying_type": "int32"}, "parameter 'carrying_type' = 'int32' is not one of bool, uint8"),
])
def test_config_rejects_bad_frame_parameters(changes, message):
    with pytest.raises(ConfigError) as err:
        deploy_config.check(_values(**changes))
    assert str(err.value) == message


def test_a_move_shorter_than_idle_epsilon_is_no_move_on_the_robot_as_in_the_simulation():
    outputs = [0.52, 0.51, 0.1, 0.1]  # 2.2 mm: idle under the 5 mm reading (I-8)
    assert _deploy_move(3.0, 4.0, 0.3, outputs, False, 1, 1, 10.0) == pytest.approx((0.0, 0.0))
    assert sim_move(3.0, 4.0, outputs, False, heading=0.3) == pytest.approx((0.0, 0.0))
    longer = [0.56, 0.5, 0.1, 0.1]  # 6 mm moves in both
    assert _deploy_move(3.0, 4.0, 0.0, longer, False, 1, 1, 10.0) == pytest.approx(sim_move(3.0, 4.0, longer, False))
