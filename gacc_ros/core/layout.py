"""Field layout of the batch-first world arrays and the compiled constants (cfg) array.

World state for B worlds of n robots and Q blocks (docs/architecture.md):
  rf (B, n, RF) float64   robot floats: x, y [m], heading [rad], hidden[4], ir[8], light[8], ...
  ri (B, n, RI) int64     robot ints: light setting (0 off, 1 A, 2 B), carried block (-1 none),
                          gripper width (0 closed, 1 A, 2 B), blocks placed this epoch, ...
  bf (B, Q, 2) float64    block positions [m]
  bi (B, Q, BI) int64     block ints: state (0 free, 1 carried, 2 placed), structure index
Numba reads module-level ints as compile-time constants, so these names cost nothing.
"""

from __future__ import annotations

import math

import numpy as np

# robot float fields
X, Y, HEADING = 0, 1, 2
HIDDEN = 3  # 4 values
IR = 7  # 8 values
LIGHT = 15  # 8 values
IR_SEEN = 23  # 1.0 once an obstacle has been in IR range (3.3.2)
WANDER = 24  # heuristic controller's wander direction [rad]
NEAREST2 = 25  # squared centre distance to the closest robot in sensor range (contacts skip the rest)
# cos and sin of the heading HEADING_TRIG held when the sensing computed them, so that the
# actions reuse them instead of calling cos and sin again (the same values, bit for bit)
HEADING_TRIG, HEADING_COS, HEADING_SIN = 26, 27, 28
RF = 29

# robot int fields
SETTING, CARRY, LAST_ACTION, KIND, GRIP, N_PLACED = 0, 1, 2, 3, 4, 5  # N_PLACED: blocks this robot placed this epoch
# this epoch's blocks the robot dropped (anywhere, and in the zone), blocks it gripped in the
# zone, and its refused placement attempts (iterations it ended in the zone still holding its
# block): the per-robot counts the labels of 5.2 need (I-21)
N_DROPS, N_ZONE_DROPS, N_ZONE_GRIPS, N_REFUSED = 6, 7, 8, 9
# equation 1's activity periods (I-17): the last period's dominant category (-1: none yet), then
# this period's count of each switch category
PERIOD_LAST = 10
PERIOD_COUNTS = 11  # N_SWITCH_CATEGORIES values
N_SWITCH_CATEGORIES = 5
# the block the robot last released (-1: none) and the iteration it did (drop_reading 1, I-9b);
# blocks it dropped in the zone that another robot then placed (credit 'provenance', E-17)
RELEASED, RELEASED_AT, N_ASSISTS = 16, 17, 18
RI = 19
# the per-robot counts a lifetime returns (EvalResult.robot_counts), by name
ROBOT_COUNTS = {"placed": N_PLACED, "drops": N_DROPS, "zone_drops": N_ZONE_DROPS, "zone_grips": N_ZONE_GRIPS,
                "refused": N_REFUSED, "assists": N_ASSISTS}
GRIP_CLOSED, GRIP_A, GRIP_B = 0, 1, 2  # gripper width: closed, half (type A), full (type B)
SETTING_OFF, SETTING_A, SETTING_B = 0, 1, 2
KIND_NETWORK, KIND_HEURISTIC, KIND_RANDOM, KIND_SENSED = 0, 1, 2, 3
# the hand-written controllers by name (gacc simulate --controller, the sim2sim checks)
CONTROLLER_KINDS = {"heuristic": KIND_HEURISTIC, "random": KIND_RANDOM, "sensed": KIND_SENSED}
# the reference strategies (5.1, 6.1): drop a refused block and leave; that, and fetch placeable
# blocks in the zone; wait in the zone and fetch (control/policies.py)
KIND_DROPPER, KIND_FETCHER, KIND_WAITER = 4, 5, 6
CONTROLLER_KINDS.update({"dropper": KIND_DROPPER, "fetcher": KIND_FETCHER, "waiter": KIND_WAITER})
# the evolved network with the dropper's (the fetcher's) zone behaviour written in: probes of what
# dropping (and fetching) would pay an evolved team (scripts/measure_tiled_teams.py), so they
# have weights and no name to pick them by
KIND_NETWORK_DROPPER, KIND_NETWORK_FETCHER = 7, 8

# block int fields: state, structure, the robot that last dropped it inside the zone (-1: none
# since it was last dropped outside it; credit 'provenance', E-17)
BSTATE, BSTRUCT, BDROPPER = 0, 1, 2
BI = 3
FREE, CARRIED, PLACED = 0, 1, 2

# per-epoch statistics (stats (B, NSTAT) float64)
ST_PLACED, ST_MOVED, ST_NEAR, ST_LIGHT_A, ST_LIGHT_B, ST_GRIPS_A, ST_GRIPS_B, ST_DROPS, ST_MIN_DIST, ST_ATTEMPTS = range(10)
ST_SET_A, ST_SET_B = 10, 11  # robot-iterations with the light sensors set for A / for B
# drops inside the zone, and grips there (a block picked up in the zone was dropped there: 5.1, 6.1);
# the closest a carried block came to the zone centre [m] (the shaping tasks' transport, I-11)
ST_ZONE_DROPS, ST_ZONE_GRIPS, ST_HOME_DIST = 12, 13, 14
NSTAT = 15
STAT_NAMES = ("placed", "moved", "near_obstacle", "light_a", "light_b", "grips_a", "grips_b", "drops", "min_block_dist",
              "place_attempts", "set_a", "set_b", "zone_drops", "zone_grips", "home_dist")



def empty_stats(*shape: int) -> np.ndarray:
    """Per-epoch statistics (*shape, NSTAT) before the first iteration: sums at 0, minima at inf."""
    stats = np.zeros(shape + (NSTAT,))
    stats[..., ST_MIN_DIST] = np.inf
    stats[..., ST_HOME_DIST] = np.inf
    return stats


# cfg (float64 array) indices
C_L, C_ZONE_LO, C_ZONE_HI, C_R, C_RANGE, C_DMAX, C_DELTA, C_REACH = range(8)
C_INT_A, C_INT_B, C_LIGHT_THR, C_GRIP_THR, C_IDLE_EPS, C_CELL, C_GRID, C_SUBST = range(8, 16)
C_SENSOR_WORLD_FRAME, C_HOMING, C_INITIAL_LIGHT, C_GRIP_PERSIST, C_INITIAL_GRIP, C_MOVE_WORLD_FRAME = 16, 17, 18, 19, 20, 21
C_RULE, C_TYPE_CHOICE, C_PERIOD, C_SWITCH_KIND, C_BLOCK, C_CARRY_LIGHT, C_PLACED_LIGHT = 22, 23, 24, 25, 26, 27, 28
C_DROP_READING, C_REGRIP_DELAY, C_KERNEL = 29, 30, 31
NCFG = 32


# cfg entries that are a Table 1 parameter as it is
_COPIED = ((C_R, "robot_radius"), (C_REACH, "grip_reach"), (C_INT_A, "light_intensity_a"),
           (C_INT_B, "light_intensity_b"), (C_LIGHT_THR, "light_threshold"), (C_GRIP_THR, "gripper_threshold"),
           (C_IDLE_EPS, "idle_epsilon"), (C_SENSOR_WORLD_FRAME, "sensor_world_frame"), (C_HOMING, "carry_homing"),
           (C_INITIAL_LIGHT, "initial_light"), (C_GRIP_PERSIST, "gripper_persistent"),
           (C_INITIAL_GRIP, "initial_gripper"), (C_MOVE_WORLD_FRAME, "move_world_frame"), (C_RULE, "assembly_rule"),
           (C_TYPE_CHOICE, "type_choice"), (C_PERIOD, "specialization_period"),
           (C_SWITCH_KIND, "switch_categories"), (C_BLOCK, "block_size"), (C_CARRY_LIGHT, "carry_light"), (C_PLACED_LIGHT, "placed_light"),
           (C_DROP_READING, "drop_reading"), (C_REGRIP_DELAY, "regrip_delay"), (C_KERNEL, "kernel"))


def make_cfg(params: dict, substitution: bool = True) -> np.ndarray:
    """Constants of the world, in SI units, derived from the Table 1 parameters."""
    L = params["arena_size"]
    rng = params["sensor_range_frac"] * L
    cfg = np.zeros(NCFG)
    for index, name in _COPIED:
        cfg[index] = float(params[name])
    cfg[C_L] = L
    cfg[C_ZONE_LO] = (L - params["zone_size"]) / 2
    cfg[C_ZONE_HI] = (L + params["zone_size"]) / 2
    cfg[C_RANGE] = rng
    cfg[C_DMAX] = params["move_range_frac"] * L
    cfg[C_DELTA] = min(params["distance_bound"], 0.5 * rng)
    # grid cells no smaller than the sensor range, so a 3x3 neighbourhood covers it
    grid = max(1, int(math.floor(L / max(rng, 2 * cfg[C_R], cfg[C_REACH]))))
    cfg[C_GRID] = grid
    cfg[C_CELL] = L / grid
    cfg[C_SUBST] = 1.0 if substitution else 0.0
    return cfg
