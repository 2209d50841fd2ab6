"""Uniform-grid neighbour lists (cells no smaller than the sensor range), so sensing and
contacts look at 3x3 cells instead of all pairs."""

from __future__ import annotations

import numba


@numba.njit(cache=True, inline="always")
def cell_of(x, y, cell, grid):
    cx = int(x / cell)
    cy = int(y / cell)
    cx = 0 if cx < 0 else (grid - 1 if cx >= grid else cx)
    cy = 0 if cy < 0 else (grid - 1 if cy >= grid else cy)
    return cx, cy


@numba.njit(cache=True)
def build(xs, ys, include, cell, grid, head, nxt):
    """Linked lists per cell: head (grid*grid,) first index or -1, nxt (N,) next index or -1.

    Indices are pushed in reverse so each list runs in increasing index order (deterministic).
    """
    head[:] = -1
    for i in range(xs.shape[0] - 1, -1, -1):
        if not include[i]:
            nxt[i] = -1
            continue
        cx, cy = cell_of(xs[i], ys[i], cell, grid)
        c = cx * grid + cy
        nxt[i] = head[c]
        head[c] = i
