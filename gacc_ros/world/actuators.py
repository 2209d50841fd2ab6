"""Actions: moving, the gripper, the light setting, carrying and placing (3.3.3-3.3.5, 3.2).

One action per robot per iteration (3.3.5):
- MO-0 or MO-1 highest: move by dx = d_max (MO-0 - 0.5), dy = d_max (MO-1 - 0.5) in the robot's
  own frame (move_world_frame 0, the default: +x its heading, so a move with dy != 0 turns it)
  or the world's axes (1) (I-8); while carrying a block, the move's +x axis points at the zone
  (I-13).
- MO-3: a light action. With one type choice (type_choice 1, I-9a) it sets the robot's type:
  light sensors for A (MO-3 below the threshold; 0.1 in Table 4) or B (1.0) and the gripper to
  the matching width. With type_choice 0 it sets the light sensors only.
- MO-2: a gripper action. With one type choice it drops the block the robot held, else opens
  at the type's width and grips the closest free block of that type within reach. After a drop
  the gripper closes (drop_reading 0) or stays open with the released block barred to that robot
  for regrip_delay iterations (drop_reading 1, I-9b). With type_choice 0 the gripper goes to half width (MO-2 below its threshold,
  type A) or full width (B): not carrying, it grips; carrying, the same width keeps the block
  and the other width releases it.
- The gripper keeps its width (`gripper_persistent`, I-9): at the start of an iteration a free
  robot with an open gripper grips the closest block of that type within reach, whatever its
  action, so a robot can move and grip at once (5.2.1's constructors; 6.2's heuristic
  "gripped any block it encountered").
A robot carrying a block inside the zone tries to place it every iteration (I-10); the
assembly rule decides.
`act` runs before contact resolution, `settle` after it, so the pymunk and batch worlds share
everything but contacts.
"""

from __future__ import annotations

import math

import numba

from gacc_ros.control.policies import in_zone
from gacc_ros.jit import kernel
from gacc_ros.task.assembly import try_place
from gacc_ros.world import heading
from gacc_ros.world.grid import cell_of
from gacc_ros.core.layout import (C_KERNEL, BDROPPER, C_DROP_READING, C_REGRIP_DELAY, N_ASSISTS, RELEASED, RELEASED_AT, BSTATE, BSTRUCT, C_BLOCK, C_PERIOD, C_RULE, C_SWITCH_KIND, C_TYPE_CHOICE, N_SWITCH_CATEGORIES, PERIOD_COUNTS, PERIOD_LAST, C_MOVE_WORLD_FRAME, C_CELL, C_DMAX, C_GRID, C_GRIP_THR, C_HOMING, C_IDLE_EPS, C_L, C_LIGHT_THR, C_REACH, C_SUBST,
                                   C_GRIP_PERSIST, HEADING_COS, HEADING_SIN, HEADING_TRIG, C_ZONE_HI, C_ZONE_LO, CARRIED, CARRY, FREE, GRIP, GRIP_A, GRIP_B, GRIP_CLOSED, HEADING, LAST_ACTION, N_PLACED, PLACED,
                                   N_DROPS, N_REFUSED, N_ZONE_DROPS, N_ZONE_GRIPS, ST_HOME_DIST, ST_ZONE_DROPS, ST_ZONE_GRIPS, SETTING, SETTING_A, SETTING_B, ST_ATTEMPTS, ST_DROPS, ST_GRIPS_A, ST_LIGHT_A, ST_LIGHT_B, ST_MIN_DIST, ST_MOVED, ST_NEAR, ST_PLACED, ST_SET_A, ST_SET_B, IR, LIGHT, X, Y)

# Behaviour categories (gacc_ros.core.actions.Behaviour)
B_MOVE, B_CARRY_A, B_CARRY_B, B_GRIP_A, B_GRIP_B, B_DETECT_A, B_DETECT_B, B_IDLE = range(8)
# behaviour category -> what S switches between with switch_categories 1 (I-17):
# move, carry, grip, detect, idle (the two types of each count as one)
_SWITCH_GROUP = (0, 1, 1, 2, 2, 3, 3, 4)


@numba.njit(cache=True, inline="always")
def _unit(v):
    """A motor output within its documented range [0, 1] (NaN reads 0): whatever a caller
    hands the world, a move stays within d_max / 2 per axis."""
    if not v >= 0.0:
        return 0.0
    return 1.0 if v > 1.0 else v


@numba.njit(cache=True, inline="always")
def closest_free_block(x, y, block_type, reach, bf, bi, btype, cfg, bhead, bnext, barred=-1):
    """Index of the closest free block of a type (-1: any type) within reach, or -1 (the lowest
    index among the closest, so the grid may list blocks that are no longer free); block
    `barred` is never chosen."""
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
                if bi[k, BSTATE] == FREE and k != barred and (block_type < 0 or btype[k] == block_type):
                    d = math.hypot(bf[k, 0] - x, bf[k, 1] - y)
                    if d < best_d or (d == best_d and (best < 0 or k < best)):
                        best, best_d = k, d
                k = bnext[k]
    return best


@numba.njit(cache=True, inline="always")
def barred_block(i, ri, cfg, t):
    """The block robot i may not grip at iteration t, or -1 (I-9b): under drop_reading 1 the
    block it released, for regrip_delay iterations, so that an open gripper leaves it instead
    of taking it straight back; under drop_reading 0 the closed gripper does that."""
    if cfg[C_DROP_READING] > 0.0 and t - ri[i, RELEASED_AT] < cfg[C_REGRIP_DELAY]:
        return ri[i, RELEASED]
    return -1


@numba.njit(cache=True, inline="always")
def _grip(i, width, rf, ri, bf, bi, btype, cfg, stats, bhead, bnext, t):
    """Robot i grips the closest free block of type `width` within reach; its index or -1."""
    best = closest_free_block(rf[i, X], rf[i, Y], width, cfg[C_REACH], bf, bi, btype, cfg, bhead, bnext,
                              barred_block(i, ri, cfg, t))
    if best >= 0:
        bi[best, BSTATE] = CARRIED
        ri[i, CARRY] = best
        stats[ST_GRIPS_A + width] += 1
        if in_zone(rf[i, X], rf[i, Y], cfg):
            ri[i, N_ZONE_GRIPS] += 1
            stats[ST_ZONE_GRIPS] += 1
    return best


@numba.njit(cache=True, inline="always")
def heading_cos_sin(rf, i):
    """cos and sin of robot i's heading: the sensing's (rf HEADING_COS, HEADING_SIN) if they
    are of this heading, else computed. A zero heading is always computed, so that -0.0 and
    0.0, which compare equal, keep the signs of their sines."""
    h = rf[i, HEADING]
    if h != 0.0 and rf[i, HEADING_TRIG] == h:
        return rf[i, HEADING_COS], rf[i, HEADING_SIN]
    return math.cos(h), math.sin(h)


@numba.njit(cache=True, inline="always")
def _count_period(i, ri, cfg, behaviour_index, cls, switches, period_end):
    """Equation 1's switches over activity periods (I-17): every `specialization_period`
    iterations (period_end: this iteration ends one) the period's dominant category (lowest
    index on ties) is compared with the previous period's; a different one is a switch."""
    cat = cls if cfg[C_SWITCH_KIND] == 0.0 else _SWITCH_GROUP[behaviour_index]
    ri[i, PERIOD_COUNTS + cat] += 1
    if not period_end:
        return
    dom = 0
    for c in range(1, N_SWITCH_CATEGORIES):
        if ri[i, PERIOD_COUNTS + c] > ri[i, PERIOD_COUNTS + dom]:
            dom = c
    if ri[i, PERIOD_LAST] >= 0 and dom != ri[i, PERIOD_LAST]:
        switches[i] += 1
    ri[i, PERIOD_LAST] = dom
    for c in range(N_SWITCH_CATEGORIES):
        ri[i, PERIOD_COUNTS + c] = 0


@numba.njit(cache=True, inline="always")
def _release(i, carried, rf, ri, bf, bi, cfg, stats, t):
    """Drop the carried block where the robot stands; remember it (I-9b) and, inside the zone,
    who dropped it there (E-17)."""
    bi[carried, BSTATE] = FREE
    bf[carried, 0] = rf[i, X]
    bf[carried, 1] = rf[i, Y]
    ri[i, CARRY] = -1
    ri[i, N_DROPS] += 1
    ri[i, RELEASED] = carried
    ri[i, RELEASED_AT] = t
    stats[ST_DROPS] += 1
    bi[carried, BDROPPER] = -1
    if in_zone(rf[i, X], rf[i, Y], cfg):
        ri[i, N_ZONE_DROPS] += 1
        stats[ST_ZONE_DROPS] += 1
        bi[carried, BDROPPER] = i


@numba.njit(cache=True, inline="always")
def _move(i, carried, rf, btype, cfg, outputs, stats, vector, angles):
    """Robot i's move (MO-0, MO-1; I-8, I-13) written to rf as its proposed position; its
    behaviour category. vector: kernel 2's heading (world/heading.py)."""
    dmax = cfg[C_DMAX]
    dx = dmax * (_unit(outputs[i, 0]) - 0.5)
    dy = dmax * (_unit(outputs[i, 1]) - 0.5)
    if carried >= 0 and cfg[C_HOMING] > 0.0:
        # a priori zone knowledge (3, I-13): the carrying frame's +x points at the zone
        if vector:
            c, s = heading.towards(0.5 * cfg[C_L] - rf[i, X], 0.5 * cfg[C_L] - rf[i, Y])
        else:
            phi = math.atan2(0.5 * cfg[C_L] - rf[i, Y], 0.5 * cfg[C_L] - rf[i, X])
            c, s = math.cos(phi), math.sin(phi)
        dx, dy = c * dx - s * dy, s * dx + c * dy
    elif cfg[C_MOVE_WORLD_FRAME] == 0.0:  # the robot's own frame: +x is its heading (I-8)
        c, s = heading.vector(rf, i) if vector else heading_cos_sin(rf, i)
        dx, dy = c * dx - s * dy, s * dx + c * dy
    dist = math.sqrt(dx * dx + dy * dy)
    if dist < cfg[C_IDLE_EPS]:
        return B_IDLE
    rf[i, X] += dx
    rf[i, Y] += dy
    if vector:
        heading.turn(rf, i, dx, dy, dist, angles)
    else:
        rf[i, HEADING] = math.atan2(dy, dx)
    stats[ST_MOVED] += dist
    if carried < 0:
        return B_MOVE
    return B_CARRY_A if btype[carried] == 0 else B_CARRY_B


@kernel
def act(rf, ri, bf, bi, btype, cfg, outputs, actions, tally, t, bhead, bnext, angles=True):
    """Apply each robot's action; moves are written to rf as proposed positions, and the
    behaviour, switches and statistics counted in tally (world.state.Tally).

    bhead/bnext: the grid of free blocks (grid.build), so a grip looks at 3x3 cells only.
    angles: whether a kernel-2 move writes the heading's angle too (world/heading.py; version
    1 always does).
    """
    behaviour, switches, stats = tally
    n = rf.shape[0]
    one_type = cfg[C_TYPE_CHOICE] > 0.0
    period_end = (t + 1) % int(cfg[C_PERIOD]) == 0  # once per iteration, not per robot
    vector = cfg[C_KERNEL] > 1.0
    for i in range(n):
        a = actions[i]
        cls = 0 if a <= 1 else a - 1  # move, gripper, light: the actions of equation 1 (switch_categories 0)
        held = carried = ri[i, CARRY]
        if carried < 0 and cfg[C_GRIP_PERSIST] > 0.0 and ri[i, GRIP] != GRIP_CLOSED:
            carried = _grip(i, ri[i, GRIP] - 1, rf, ri, bf, bi, btype, cfg, stats, bhead, bnext, t)
        if a <= 1:
            beh = _move(i, carried, rf, btype, cfg, outputs, stats, vector, angles)
        elif a == 2 and one_type:
            # I-9a: the gripper works at the type's width; it drops what it holds, else grips
            width = GRIP_A - 1 if ri[i, SETTING] != SETTING_B else GRIP_B - 1
            beh = B_GRIP_A + width
            if held >= 0:
                _release(i, held, rf, ri, bf, bi, cfg, stats, t)
                # it leaves the block instead of re-gripping it: a closed gripper, or (I-9b) an
                # open one to which that block is barred for a while
                ri[i, GRIP] = GRIP_CLOSED if cfg[C_DROP_READING] == 0.0 else width + 1
            elif carried < 0:  # (a block the open gripper took this iteration stays held)
                ri[i, GRIP] = width + 1
                _grip(i, width, rf, ri, bf, bi, btype, cfg, stats, bhead, bnext, t)
        elif a == 2:
            width = 0 if outputs[i, 2] < cfg[C_GRIP_THR] else 1
            ri[i, GRIP] = width + 1
            beh = B_GRIP_A + width
            if carried >= 0 and btype[carried] == width:
                pass  # the gripper already holds this block at this width
            elif carried >= 0:
                # the other width releases the block (Table 4: each type needs its own setting)
                _release(i, carried, rf, ri, bf, bi, cfg, stats, t)
            else:
                _grip(i, width, rf, ri, bf, bi, btype, cfg, stats, bhead, bnext, t)
        else:
            setting = SETTING_A if outputs[i, 3] < cfg[C_LIGHT_THR] else SETTING_B
            ri[i, SETTING] = setting
            if one_type:  # I-9a: Table 4's pairs, light setting and gripper width, as one choice
                ri[i, GRIP] = GRIP_A if setting == SETTING_A else GRIP_B
            beh = B_DETECT_A if setting == SETTING_A else B_DETECT_B
        behaviour[i, beh] += 1
        ri[i, LAST_ACTION] = cls
        _count_period(i, ri, cfg, beh, cls, switches, period_end)


@numba.njit(cache=True)
def structure_anchor(s, n_slots, cfg):
    """Centre [m] of structure s's site: the zone is split into a near-square grid of n_slots
    sites, one per concurrent structure, so the structures never overlap (I-10)."""
    cols = 1
    while cols * cols < n_slots:
        cols += 1
    rows = (n_slots + cols - 1) // cols
    lo, hi = cfg[C_ZONE_LO], cfg[C_ZONE_HI]
    return lo + (s % cols + 0.5) * (hi - lo) / cols, lo + (s // cols + 0.5) * (hi - lo) / rows


@kernel
def settle(rf, ri, bf, bi, btype, cfg, assembly, stats):
    """After contacts: carried blocks follow their robots, and carriers in the zone place
    (assembly: the world's structures, world.state.Assembly)."""
    cells, sizes, n_structures, remaining, rule = assembly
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
        home = math.hypot(x - 0.5 * cfg[C_L], y - 0.5 * cfg[C_L])
        if home < stats[ST_HOME_DIST]:
            stats[ST_HOME_DIST] = home
        if lo <= x <= hi and lo <= y <= hi:
            stats[ST_ATTEMPTS] += 1
            s = try_place(cells, sizes, n_structures, rule, btype[k], remaining, cfg[C_SUBST] > 0.0, int(cfg[C_RULE]))
            if s >= 0:
                remaining[btype[k]] -= 1
                bi[k, BSTATE] = PLACED
                bi[k, BSTRUCT] = s
                # the block takes its cell of the structure's grid, joined face to face (3.2)
                ax, ay = structure_anchor(s, cells.shape[0], cfg)
                c = sizes[s] - 1
                bf[k, 0] = ax + cells[s, c, 0] * cfg[C_BLOCK]
                bf[k, 1] = ay + cells[s, c, 1] * cfg[C_BLOCK]
                ri[i, CARRY] = -1
                ri[i, N_PLACED] += 1
                stats[ST_PLACED] += 1
                helper = bi[k, BDROPPER]
                if helper >= 0 and helper != i:  # dropped in the zone by another robot (E-17)
                    ri[helper, N_ASSISTS] += 1
            else:
                ri[i, N_REFUSED] += 1



@numba.njit(cache=True)
def wanted_types(assembly, cfg, wanted):
    """wanted[T] = 1 if try_place would accept a block of type T now, else 0 (tried on copies of
    the structures): what the reference strategies' zone robots fetch (control/policies.py).
    Only hand-written teams need it, so only the world's general path (step.before_contacts)
    computes it; it allocates, so it is no kernel."""
    cells, sizes, n_structures, remaining, rule = assembly
    for T in range(2):
        c, s, k = cells.copy(), sizes.copy(), n_structures.copy()
        wanted[T] = 1 if try_place(c, s, k, rule, T, remaining, cfg[C_SUBST] > 0.0, int(cfg[C_RULE])) >= 0 else 0
