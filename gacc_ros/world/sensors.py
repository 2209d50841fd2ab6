"""IR proximity and light sensors (sections 3.3.1, 3.3.2; interpretations I-4 to I-7).

Each robot has 8 quadrants of 45 degrees, quadrant q covering bearings [q, q+1) * 45 degrees
counter-clockwise from the robot's heading (sensor_world_frame 0, the default, I-5), or from
the world's +x axis when it is 1. A sensor reads the closest object in its quadrant within
range r: value = (r - max(d, delta)) / (r - delta), in [0, 1], where the floor delta is
equation 2's bound (read as a lower bound on distance, which is what prevents singularities).
Distances are from the robot's centre: to another robot's rim, to a wall, to a block's centre.
Light quadrants see the free and placed blocks of the type the light setting selects, times
that type's intensity (placed_light 1; 0: free blocks only); the block a robot holds reads as
at contact in the front quadrant (carry_light 1; 2: in all eight; 0: not seen), so that a robot
can sense what it holds and, by the structures' lights, that it is at the zone (I-7b). IR readings start random and are recomputed whenever an obstacle is in range; once
a robot has met an obstacle, a reading with nothing in range is 0.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from gacc_ros.jit import kernel
from gacc_ros.world import heading
from gacc_ros.world.grid import cell_of
from gacc_ros.core.layout import (C_CARRY_LIGHT, C_KERNEL, C_PLACED_LIGHT, C_ZONE_HI, C_ZONE_LO, CARRY, C_CELL, C_DELTA, C_GRID, C_INT_A, C_INT_B, C_L, C_R, C_RANGE, C_SENSOR_WORLD_FRAME, FREE, HEADING,
                                   HEADING_COS, HEADING_SIN, HEADING_TRIG, IR, IR_SEEN, LIGHT, NEAREST2, SETTING, SETTING_OFF, X, Y, BSTATE)

TWO_PI = 2.0 * math.pi
QUADRANT = math.pi / 4.0


@numba.njit(cache=True, inline="always")
def reading(d, rng, delta):
    """Normalised proximity in [0, 1]; 0 beyond range."""
    if d > rng:
        return 0.0
    if d < delta:
        d = delta
    return (rng - d) / (rng - delta)


@numba.njit(cache=True, inline="always")
def _octant(dx, dy):
    """floor(atan2(dy, dx) mod 2 pi / 45 deg) by comparisons alone."""
    if dy > 0.0 or (dy == 0.0 and dx >= 0.0):
        if dx > 0.0:
            return 0 if dy < dx else 1
        return 2 if dy > -dx else 3
    if dx < 0.0:
        return 4 if -dy < -dx else 5
    return 6 if -dy > dx else 7


@numba.njit(cache=True, inline="always")
def _rel_octant(dx, dy, c, s):
    """The octant of (dx, dy) seen from a heading with cosine c and sine s (I-5)."""
    return _octant(c * dx + s * dy, c * dy - s * dx)


@numba.njit(cache=True, inline="always")
def quadrant(dx, dy, heading):
    """Sensor quadrant (0..7) of the world vector (dx, dy) for a robot at `heading` [rad]:
    bearings [45q, 45q + 45) degrees counter-clockwise from the heading."""
    if heading == 0.0:
        return _octant(dx, dy)
    return _rel_octant(dx, dy, math.cos(heading), math.sin(heading))


@numba.njit(cache=True, inline="always")
def _see(ir, d, dx, dy, hc, hs, rng, delta):
    """An obstacle at distance d in direction (dx, dy): raise its quadrant's IR reading; True
    if it is in range."""
    if d > rng:
        return False
    q = _rel_octant(dx, dy, hc, hs)
    v = reading(d, rng, delta)
    if v > ir[q]:
        ir[q] = v
    return True


@numba.njit(cache=True, inline="always")
def near_zone(x, y, rng, cfg):
    """Whether (x, y) lies within sensor range of the construction zone (where placed blocks are)."""
    lo, hi = cfg[C_ZONE_LO] - rng, cfg[C_ZONE_HI] + rng
    return lo <= x <= hi and lo <= y <= hi


@numba.njit(cache=True, inline="always")
def _walls(ir, x, y, L, hc, hs, rng, delta):
    """The four walls: the perpendicular foot on each, at bearings 0, pi/2, pi, -pi/2; True if
    one is in range."""
    seen = False
    for w in range(4):
        if w == 0:
            d, wx, wy = L - x, 1.0, 0.0
        elif w == 1:
            d, wx, wy = L - y, 0.0, 1.0
        elif w == 2:
            d, wx, wy = x, -1.0, 0.0
        else:
            d, wx, wy = y, 0.0, -1.0
        seen |= _see(ir, d, wx, wy, hc, hs, rng, delta)
    return seen


@numba.njit(cache=True, inline="always")
def _block_light(light2, k, bf, x, y, hc, hs, rng):
    """Block k, if within range of (x, y): lower its quadrant's squared distance light2[q]
    (_lights turns each quadrant's into its light)."""
    dx = bf[k, 0] - x
    dy = bf[k, 1] - y
    d2 = dx * dx + dy * dy
    if d2 <= rng * rng:
        q = _rel_octant(dx, dy, hc, hs)
        if d2 < light2[q]:
            light2[q] = d2


@numba.njit(cache=True, inline="always")
def _light(light2, k, state, bf, bi, btype, setting, x, y, hc, hs, rng):
    """Block k, if it is in `state` and of the light setting's type: _block_light."""
    if bi[k, BSTATE] == state and btype[k] == setting - 1:
        _block_light(light2, k, bf, x, y, hc, hs, rng)


@numba.njit(cache=True, inline="always")
def _lights(light, rng, delta, intensity):
    """Each quadrant's light from its closest block's squared distance (inf: none). A reading
    only falls with distance, so the closest block's is the largest: the same bits as the
    largest of every block's reading, with one square root a quadrant instead of one a block."""
    for q in range(8):
        d2 = light[q]
        light[q] = reading(math.sqrt(d2), rng, delta) * intensity if d2 <= rng * rng else 0.0


@numba.njit(cache=True, inline="always")
def _robots(c, i, rf, rhead, rnext, ir, hc, hs, cfg, seen, nearest2):
    """The robots of cell c in robot i's IR (3.3.2: their rims); whether one is in range, and
    the squared distance to the closest robot, each updated from the values passed in."""
    rng, delta, R = cfg[C_RANGE], cfg[C_DELTA], cfg[C_R]
    reach_r2 = (rng + R) * (rng + R)
    x, y = rf[i, X], rf[i, Y]
    j = rhead[c]
    while j >= 0:
        if j != i:
            dx = rf[j, X] - x
            dy = rf[j, Y] - y
            d2 = dx * dx + dy * dy
            if d2 < nearest2:
                nearest2 = d2
            if d2 <= reach_r2:  # the square root only in reach (a NaN is not)
                seen |= _see(ir, math.sqrt(d2) - R, dx, dy, hc, hs, rng, delta)
        j = rnext[j]
    return seen, nearest2


@numba.njit(cache=True, inline="always")
def _far_rims(i, cx, cy, rf, cfg, rhead, rnext, ir, hc, hs, seen, nearest2):
    """Kernel 3 (world/versions.py): the robots two cells over whose rims may be in range. A
    cell is no narrower than the range, but a rim reaches R farther: where robot i is within
    ext of its cell's side, the strip of cells two over on that side, in the rows (columns) a
    rim in range can lie in, |dy| <= h (corners only where h reaches a row over). (cx, cy):
    robot i's cell."""
    rng, R = cfg[C_RANGE], cfg[C_R]
    cell, grid = cfg[C_CELL], int(cfg[C_GRID])
    margin = 1e-9  # the tests below err towards looking at a cell more (rounding)
    ext = rng + R - cell + margin
    x, y = rf[i, X], rf[i, Y]
    fx, fy = x - cx * cell, y - cy * cell  # where in its cell the robot is
    if not (fx < ext or fx > cell - ext or fy < ext or fy > cell - ext):
        return seen, nearest2  # most robots: no side near enough (and none when ext <= 0)
    h = math.sqrt(max((rng + R) ** 2 - cell * cell, 0.0)) + margin
    c0, r0 = cell_of(x - h, y - h, cell, grid)
    c1, r1 = cell_of(x + h, y + h, cell, grid)
    for side in range(4):
        if side == 0:
            far, gx, gy = fx < ext and cx >= 2, cx - 2, -1
        elif side == 1:
            far, gx, gy = fx > cell - ext and cx + 2 < grid, cx + 2, -1
        elif side == 2:
            far, gx, gy = fy < ext and cy >= 2, -1, cy - 2
        else:
            far, gx, gy = fy > cell - ext and cy + 2 < grid, -1, cy + 2
        if far:
            for k in range(r0, r1 + 1) if gy < 0 else range(c0, c1 + 1):
                c = gx * grid + k if gy < 0 else k * grid + gy
                seen, nearest2 = _robots(c, i, rf, rhead, rnext, ir, hc, hs, cfg, seen, nearest2)
    return seen, nearest2


@numba.njit(cache=True, inline="always")
def _neighbours(i, rf, bf, bi, btype, cfg, rhead, rnext, bhead, bnext, ir, light, setting, hc, hs, rim):
    """The robots (IR) and free blocks of the light setting's type (light) in robot i's 3x3
    cells, and with rim (kernel 3) the robots two cells over whose rims may be in range
    (_far_rims); whether a robot is in IR range, and the squared distance to the closest robot
    looked at."""
    rng = cfg[C_RANGE]
    grid = int(cfg[C_GRID])
    x, y = rf[i, X], rf[i, Y]
    seen = False
    nearest2 = np.inf
    cx, cy = cell_of(x, y, cfg[C_CELL], grid)
    for gx in range(max(cx - 1, 0), min(cx + 2, grid)):
        for gy in range(max(cy - 1, 0), min(cy + 2, grid)):
            seen, nearest2 = _robots(gx * grid + gy, i, rf, rhead, rnext, ir, hc, hs, cfg, seen, nearest2)
            if setting != SETTING_OFF:
                k = bhead[gx * grid + gy]
                while k >= 0:
                    _light(light, k, FREE, bf, bi, btype, setting, x, y, hc, hs, rng)
                    k = bnext[k]
    if rim:
        seen, nearest2 = _far_rims(i, cx, cy, rf, cfg, rhead, rnext, ir, hc, hs, seen, nearest2)
    return seen, nearest2


@numba.njit(cache=True, inline="always")
def _held_and_placed_light(i, rf, ri, bf, bi, btype, cfg, pstart, porder, light, setting, intensity, hc, hs):
    """The structures' lights near the zone and the held block's light (I-7b). pstart/porder:
    the placed blocks by type and cell (grid.build_by_type), so a robot at the zone looks only at
    the blocks of its setting's type in its 3x3 cells, a row of cells at a time (a light is a
    maximum: the order it is seen in does not matter; a placed block stays placed). light holds
    each quadrant's closest block's squared distance (sense) until _lights turns it into light."""
    rng, delta = cfg[C_RANGE], cfg[C_DELTA]
    x, y = rf[i, X], rf[i, Y]
    if setting != SETTING_OFF and cfg[C_PLACED_LIGHT] > 0.0 and near_zone(x, y, rng, cfg):
        # placed blocks keep their lights: a robot in or near the zone sees the structures
        grid = int(cfg[C_GRID])
        cx, cy = cell_of(x, y, cfg[C_CELL], grid)
        y0, y1 = max(cy - 1, 0), min(cy + 1, grid - 1)
        for gx in range(max(cx - 1, 0), min(cx + 2, grid)):
            row = (setting - 1) * grid * grid + gx * grid
            for p in range(pstart[row + y0], pstart[row + y1 + 1]):
                _block_light(light, porder[p], bf, x, y, hc, hs, rng)
    _lights(light, rng, delta, intensity)
    carried = ri[i, CARRY]
    if carried >= 0 and btype[carried] == setting - 1 and cfg[C_CARRY_LIGHT] > 0.0:
        # the held block's light, at contact: in the front quadrant, where the gripper holds
        # it (carry_light 1), or over every sensor (2): a robot senses what it holds
        for q in range(8 if cfg[C_CARRY_LIGHT] > 1.0 else 1):
            light[q] = intensity


@numba.njit(cache=True, inline="always")
def _keep(i, rf, ir, light, seen):
    """The readings into rf; SI-0..7 are the IR readings the robot holds (3.3.5; I-2): with
    nothing in range now, the last ones once it has met an obstacle."""
    if seen or rf[i, IR_SEEN] > 0.0:
        for q in range(8):
            rf[i, IR + q] = ir[q]
    else:
        for q in range(8):
            ir[q] = rf[i, IR + q]
    if seen:
        rf[i, IR_SEEN] = 1.0
    for q in range(8):
        rf[i, LIGHT + q] = light[q]


@kernel
def sense(rf, ri, bf, bi, btype, cfg, rhead, rnext, bhead, bnext, pstart, porder, inputs):
    """Update rf's IR/light fields of one world and write network inputs (n, 16).

    rhead/rnext and bhead/bnext are grid lists of robots and of free blocks (grid.build), and
    pstart/porder the placed blocks by type and cell (grid.build_by_type); the readings are
    maxima and NEAREST2 a minimum, so the order of a list does not matter, and a listed free
    block no longer free is skipped.
    """
    vector = cfg[C_KERNEL] > 1.0  # versions 2 and 3: the heading is kept as its vector (world/heading.py)
    rim = cfg[C_KERNEL] > 2.0  # version 3: every robot whose rim is in range (_far_rims)
    for i in range(rf.shape[0]):
        if vector:
            hc, hs = (1.0, 0.0) if cfg[C_SENSOR_WORLD_FRAME] > 0.0 else heading.vector(rf, i)
        else:
            h = 0.0 if cfg[C_SENSOR_WORLD_FRAME] > 0.0 else rf[i, HEADING]
            hc, hs = math.cos(h), math.sin(h)  # once per robot: every reading below is turned by it
            if h != 0.0:  # the robot's own heading: keep its cos and sin for the move (actuators.act)
                rf[i, HEADING_TRIG], rf[i, HEADING_COS], rf[i, HEADING_SIN] = h, hc, hs
        ir = inputs[i, :8]  # the readings are gathered in the robot's input row (SI-0..7, SI-8..15)
        light = inputs[i, 8:16]
        ir[:] = 0.0
        light[:] = np.inf  # each quadrant's closest block's squared distance, until _lights
        seen = _walls(ir, rf[i, X], rf[i, Y], cfg[C_L], hc, hs, cfg[C_RANGE], cfg[C_DELTA])
        setting = ri[i, SETTING]
        intensity = cfg[C_INT_A] if setting == 1 else cfg[C_INT_B]
        near_seen, nearest2 = _neighbours(i, rf, bf, bi, btype, cfg, rhead, rnext, bhead, bnext, ir, light, setting, hc,
                                          hs, rim)
        seen |= near_seen
        _held_and_placed_light(i, rf, ri, bf, bi, btype, cfg, pstart, porder, light, setting, intensity, hc, hs)
        rf[i, NEAREST2] = nearest2
        _keep(i, rf, ir, light, seen)
