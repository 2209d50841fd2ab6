"""Contact resolution of the batch world (the one place it differs from the pymunk world).

Robots are discs of radius R. After the proposed moves, overlapping pairs are pushed apart
along their centre line, each by half the overlap, for a few relaxation passes; then robots
are kept inside the walls. Blocks are not pushed (in pymunk, free blocks are light bodies a
robot can nudge). See docs/interpretations.md, I-12.
"""

from __future__ import annotations

import math

import numba

from gacc_ros.jit import kernel
from gacc_ros.core.layout import C_DMAX, C_GRID, C_L, C_R, NEAREST2, X, Y


@kernel
def resolve(rf, cfg, passes, head, nxt, cells):
    """head/nxt/cells: the robots' grid from before the moves (grid.build). Moves and pushes
    are far shorter than a cell, so every overlapping pair is still within each other's 3x3
    cells. A robot whose closest neighbour (rf NEAREST2, from the sensing) was farther than two
    moves and two radii of pushing cannot touch anyone this iteration and is skipped."""
    n = rf.shape[0]
    R = cfg[C_R]
    L = cfg[C_L]
    grid = int(cfg[C_GRID])
    two_r = 2.0 * R
    reach = 2.0 * two_r + 2.0 * math.sqrt(2.0) * 0.5 * cfg[C_DMAX]
    reach2 = reach * reach
    anyone = False  # most iterations of a sparse team have no robot near another: skip the passes
    for i in range(n):
        if not rf[i, NEAREST2] > reach2:  # the same test as the pass below (a NaN counts as near)
            anyone = True
            break
    if anyone:
        _push_apart(rf, n, grid, two_r, reach2, passes, head, nxt, cells)
    for i in range(n):
        rf[i, X] = min(max(rf[i, X], R), L - R)
        rf[i, Y] = min(max(rf[i, Y], R), L - R)


@numba.njit(cache=True, inline="always")
def _push_apart(rf, n, grid, two_r, reach2, passes, head, nxt, cells):
    """The relaxation passes over the pairs of robots that may touch. Each push moves the pair
    it is made for, so the pairs are visited in a fixed order: robot i, then its cells (cx-1..cx+1,
    and in each row cy-1..cy+1), each cell's robots in index order (the grid's lists)."""
    for _ in range(passes):
        moved = False
        for i in range(n):
            if rf[i, NEAREST2] > reach2:
                continue
            cx, cy = cells[i] // grid, cells[i] % grid
            for gx in range(max(cx - 1, 0), min(cx + 2, grid)):
                for gy in range(max(cy - 1, 0), min(cy + 2, grid)):
                    j = head[gx * grid + gy]
                    while j >= 0:
                        if j > i:
                            dx = rf[j, X] - rf[i, X]
                            dy = rf[j, Y] - rf[i, Y]
                            d2 = dx * dx + dy * dy
                            if d2 < two_r * two_r:
                                d = math.sqrt(d2)
                                if d < 1e-12:
                                    dx, dy, d = 1.0, 0.0, 1.0  # coincident: separate along x
                                push = 0.5 * (two_r - d) / d
                                rf[i, X] -= dx * push
                                rf[i, Y] -= dy * push
                                rf[j, X] += dx * push
                                rf[j, Y] += dy * push
                                moved = True
                        j = nxt[j]
        if not moved:
            break
