"""Uniform-grid neighbour lists (cells no smaller than the sensor range), so sensing and
contacts look at 3x3 cells instead of all pairs."""

from __future__ import annotations

import numba

from gacc_ros.jit import kernel


@numba.njit(cache=True, inline="always")
def cell_of(x, y, cell, grid):
    cx = int(x / cell)
    cy = int(y / cell)
    cx = 0 if cx < 0 else (grid - 1 if cx >= grid else cx)
    cy = 0 if cy < 0 else (grid - 1 if cy >= grid else cy)
    return cx, cy


@numba.njit(cache=True, inline="always")
def _link(i, x, y, cell, grid, head, nxt):
    """Put item i at the front of its cell's list; its cell."""
    cx, cy = cell_of(x, y, cell, grid)
    c = cx * grid + cy
    nxt[i] = head[c]
    head[c] = i
    return c


@kernel
def build(xs, ys, cell, grid, head, nxt, cells):
    """Linked lists per cell of every item: head (grid*grid,) first index or -1, nxt (N,) next
    index or -1; cells (N,) each item's cell cx * grid + cy (the contacts start from it).

    Indices are pushed in reverse so each list runs in increasing index order (deterministic).
    """
    head[:] = -1
    for i in range(xs.shape[0] - 1, -1, -1):
        cells[i] = _link(i, xs[i], ys[i], cell, grid, head, nxt)


@kernel
def build_where(xs, ys, states, wanted, cell, grid, head, nxt):
    """build() of only the items whose state is `wanted` (the others get nxt -1)."""
    head[:] = -1
    for i in range(xs.shape[0] - 1, -1, -1):
        if states[i] == wanted:
            _link(i, xs[i], ys[i], cell, grid, head, nxt)
        else:
            nxt[i] = -1


@kernel
def build_by_type(xs, ys, states, wanted, types, cell, grid, start, order):
    """The items whose state is `wanted`, sorted by type, then cell, then index: type T's items
    in cell c are order[start[T * G + c] : start[T * G + c + 1]] (G = grid * grid), so that a
    row of adjacent cells is one run of order. start (2 G + 1,), order (N,); types 0 or 1."""
    G = grid * grid
    start[: 2 * G + 1] = 0
    for i in range(xs.shape[0]):
        if states[i] == wanted:
            cx, cy = cell_of(xs[i], ys[i], cell, grid)
            start[types[i] * G + cx * grid + cy + 1] += 1
    for c in range(2 * G):
        start[c + 1] += start[c]
    for i in range(xs.shape[0]):  # start[key] is key's next free place while the items go in
        if states[i] == wanted:
            cx, cy = cell_of(xs[i], ys[i], cell, grid)
            key = types[i] * G + cx * grid + cy
            order[start[key]] = i
            start[key] += 1
    for key in range(2 * G, 0, -1):  # each key's start back from its end
        start[key] = start[key - 1]
    start[0] = 0
