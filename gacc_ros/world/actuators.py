"""Actions: moving, the gripper, the light setting, carrying and placing (3.3.3-3.3.5, 3.2).

One action per robot per iteration (3.3.5):
- MO-0 or MO-1 highest: move by dx = d_max (MO-0 - 0.5), dy = d_max (MO-1 - 0.5) in the world
  frame, the heading turning to the direction of motion (I-8); while carrying a block, the
  move's +x axis points at the zone (I-13).
- MO-2: the gripper at half width (MO-2 below the threshold, type A) or full width (type B)
  (Table 4, I-9). Not carrying: grip the closest free block of that type within reach.
  Carrying: the same width keeps the block, the other width releases it where the robot is.
  With `gripper_persistent` (I-9) the gripper stays at its last width, and at the start of an
  iteration a free robot grips the closest block of that type within reach, whatever its
  action: a robot can move and grip at once (5.2.1's constructors; 6.2's heuristic "gripped
  any block it encountered").
- MO-3: light sensors set for A (below the threshold; 0.1 in Table 4) or B (1.0).
A robot carrying a block inside the zone tries to place it every iteration (I-10); the
assembly rule decides.
`act` runs before contact resolution, `settle` after it, so the pymunk and batch worlds share
everything but contacts.
"""

from __future__ import annotations

import math

import numba

from gacc_ros.task.assembly import try_place
from gacc_ros.world.grid import cell_of
from gacc_ros.core.layout import (BSTATE, BSTRUCT, C_BODY_MOVES, C_CELL, C_DMAX, C_GRID, C_GRIP_THR, C_HOMING, C_IDLE_EPS, C_L, C_LIGHT_THR, C_REACH, C_SUBST,
                                   C_GRIP_PERSIST, C_ZONE_HI, C_ZONE_LO, CARRIED, CARRY, FREE, GRIP, GRIP_CLOSED, HEADING, LAST_ACTION, N_PLACED, PLACED,
                                   SETTING, SETTING_A, SETTING_B, ST_ATTEMPTS, ST_DROPS, ST_GRIPS_A, ST_LIGHT_A, ST_LIGHT_B, ST_MIN_DIST, ST_MOVED, ST_NEAR, ST_PLACED, ST_SET_A, ST_SET_B, IR, LIGHT, X, Y)

# Behaviour categories (gacc_ros.world.actions.Behaviour)
B_MOVE, B_CARRY_A, B_CARRY_B, B_GRIP_A, B_GRIP_B, B_DETECT_A, B_DETECT_B, B_IDLE = range(8)


@numba.njit(cache=True, inline="always")
def closest_free_block(x, y, block_type, reach, bf, bi, btype, cfg, bhead, bnext):
    """Index of the closest free block of a type (-1: any type) within reach, or -1."""
    grid = int(cfg[C_GRID])
    # only the cells the reach overlaps (usually one: the grip reach is far below a cell)
    x0, y0 = cell_of(x - reach, y - reach, cfg[C_CELL], grid)
    x1, y1 = cell_of(x + reach, y + reach, cfg[C_CELL], grid)
    best = -1
    best_d = reach
    for gx in range(x0, x1 + 1):
        for gy in range(y0, y1 + 1):
            k = bhead[gx * grid + gy]
            while k >= 0:
                if bi[k, BSTATE] == FREE and (block_type < 0 or btype[k] == block_type):
                    d = math.hypot(bf[k, 0] - x, bf[k, 1] - y)
                    if d < best_d or (d == best_d and (best < 0 or k < best)):
                        best, best_d = k, d
                k = bnext[k]
    return best


@numba.njit(cache=True, inline="always")
def _grip(i, width, rf, ri, bf, bi, btype, cfg, stats, bhead, bnext):
    """Robot i grips the closest free block of type `width` within reach; its index or -1."""
    best = closest_free_block(rf[i, X], rf[i, Y], width, cfg[C_REACH], bf, bi, btype, cfg, bhead, bnext)
    if best >= 0:
        bi[best, BSTATE] = CARRIED
        ri[i, CARRY] = best
        stats[ST_GRIPS_A + width] += 1
    return best


@numba.njit(cache=True)
def act(rf, ri, bf, bi, btype, cfg, outputs, actions, behaviour, switches, stats, t, bhead, bnext):
    """Apply each robot's action; moves are written to rf as proposed positions.

    bhead/bnext: the grid of free blocks (grid.build), so a grip looks at 3x3 cells only.
    """
    n = rf.shape[0]
    dmax = cfg[C_DMAX]
    for i in range(n):
        a = actions[i]
        cls = 0 if a <= 1 else a - 1  # move, gripper, light: the actions switched between (eq. 1)
        if t > 0 and cls != ri[i, LAST_ACTION]:
            switches[i] += 1
        ri[i, LAST_ACTION] = cls
        carried = ri[i, CARRY]
        if carried < 0 and cfg[C_GRIP_PERSIST] > 0.0 and ri[i, GRIP] != GRIP_CLOSED:
            carried = _grip(i, ri[i, GRIP] - 1, rf, ri, bf, bi, btype, cfg, stats, bhead, bnext)
        if a <= 1:
            dx = dmax * (outputs[i, 0] - 0.5)
            dy = dmax * (outputs[i, 1] - 0.5)
            if carried >= 0 and cfg[C_HOMING] > 0.0:
                # a priori zone knowledge (3, I-13): the carrying frame's +x points at the zone
                phi = math.atan2(0.5 * cfg[C_L] - rf[i, Y], 0.5 * cfg[C_L] - rf[i, X])
                c, s = math.cos(phi), math.sin(phi)
                dx, dy = c * dx - s * dy, s * dx + c * dy
            elif cfg[C_BODY_MOVES] > 0.0:  # the robot's own frame: +x is its heading (I-8)
                c, s = math.cos(rf[i, HEADING]), math.sin(rf[i, HEADING])
                dx, dy = c * dx - s * dy, s * dx + c * dy
            dist = math.sqrt(dx * dx + dy * dy)
            if dist < cfg[C_IDLE_EPS]:
                behaviour[i, B_IDLE] += 1
            else:
                rf[i, X] += dx
                rf[i, Y] += dy
                rf[i, HEADING] = math.atan2(dy, dx)
                stats[ST_MOVED] += dist
                if carried < 0:
                    behaviour[i, B_MOVE] += 1
                else:
                    behaviour[i, B_CARRY_A if btype[carried] == 0 else B_CARRY_B] += 1
        elif a == 2:
            width = 0 if outputs[i, 2] < cfg[C_GRIP_THR] else 1
            ri[i, GRIP] = width + 1
            behaviour[i, B_GRIP_A + width] += 1
            if carried >= 0 and btype[carried] == width:
                pass  # the gripper already holds this block at this width
            elif carried >= 0:
                # the other width releases the block (Table 4: each type needs its own setting)
                bi[carried, BSTATE] = FREE
                bf[carried, 0] = rf[i, X]
                bf[carried, 1] = rf[i, Y]
                ri[i, CARRY] = -1
                stats[ST_DROPS] += 1
            else:
                _grip(i, width, rf, ri, bf, bi, btype, cfg, stats, bhead, bnext)
        else:
            setting = SETTING_A if outputs[i, 3] < cfg[C_LIGHT_THR] else SETTING_B
            ri[i, SETTING] = setting
            behaviour[i, B_DETECT_A if setting == SETTING_A else B_DETECT_B] += 1


@numba.njit(cache=True)
def settle(rf, ri, bf, bi, btype, cfg, cells, sizes, n_structures, remaining, allowed, stats):
    """After contacts: carried blocks follow their robots, and carriers in the zone place."""
    n = rf.shape[0]
    lo = cfg[C_ZONE_LO]
    hi = cfg[C_ZONE_HI]
    shaping = bf.shape[0] <= 2  # the closest approach to a block only matters in shaping tasks
    for i in range(n):
        if shaping:
            for k in range(bf.shape[0]):
                if bi[k, BSTATE] == FREE:
                    d = math.hypot(bf[k, 0] - rf[i, X], bf[k, 1] - rf[i, Y])
                    if d < stats[ST_MIN_DIST]:
                        stats[ST_MIN_DIST] = d
        near = 0.0
        for q in range(8):
            if rf[i, IR + q] > near:
                near = rf[i, IR + q]
        if near >= 0.8:
            stats[ST_NEAR] += 1
        best_light = 0.0
        for q in range(8):
            if rf[i, LIGHT + q] > best_light:
                best_light = rf[i, LIGHT + q]
        if ri[i, SETTING] == SETTING_A:
            stats[ST_LIGHT_A] += best_light
            stats[ST_SET_A] += 1
        elif ri[i, SETTING] == SETTING_B:
            stats[ST_LIGHT_B] += best_light
            stats[ST_SET_B] += 1
        k = ri[i, CARRY]
        if k < 0:
            continue
        x = rf[i, X]
        y = rf[i, Y]
        bf[k, 0] = x
        bf[k, 1] = y
        if lo <= x <= hi and lo <= y <= hi:
            stats[ST_ATTEMPTS] += 1
            s = try_place(cells, sizes, n_structures, allowed, btype[k], remaining, cfg[C_SUBST] > 0.0)
            if s >= 0:
                remaining[btype[k]] -= 1
                bi[k, BSTATE] = PLACED
                bi[k, BSTRUCT] = s
                ri[i, CARRY] = -1
                ri[i, N_PLACED] += 1
                stats[ST_PLACED] += 1
