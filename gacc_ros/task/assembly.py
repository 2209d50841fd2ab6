"""The structure-assembly rule (section 3.2; interpretation I-3), one compiled kernel.

Structures live on an abstract grid inside the construction zone. World b holds
`cells (K, L, 3)` = (gx, gy, block type) of each structure's blocks, `sizes (K,)`, and the
structure count `n_structures`. A block of type N is placed in correct sequence when:
1. it attaches to a free face (side s) of a placed block X whose pair is allowed
   (`allowed[type X, s, N]`, gacc_ros.task.schema.allowed_table), or
2. substitution: no block of the other type N' is left unplaced in the world and N' would
   be allowed there (so that A-rich environments with B-rich schemas, e.g. environment 10,
   can still be completed, as Table 6 reports), or
3. it starts a new structure while fewer than K structures exist ("any block can be
   initially placed").
Structures grow to at most L blocks (the schema length). Candidates are tried in a fixed
order (structure, block, side E N W S) so the rule is deterministic.
"""

from __future__ import annotations

import numba
import numpy as np

_DX = (1, 0, -1, 0)
_DY = (0, 1, 0, -1)


@numba.njit(cache=True)
def _occupied(cells, size, gx, gy):
    for c in range(size):
        if cells[c, 0] == gx and cells[c, 1] == gy:
            return True
    return False


@numba.njit(cache=True)
def try_place(cells, sizes, n_structures, allowed, block_type, remaining, substitution):
    """Place one block of `block_type` if the rule allows; return its structure index or -1.

    cells (K, L, 3) int64, sizes (K,) int64, n_structures (1,) int64 are updated in place.
    remaining (2,) int64: blocks of each type not yet placed, this one included.
    """
    max_structs = cells.shape[0]
    max_size = cells.shape[1]
    other = 1 - block_type
    may_substitute = substitution and remaining[other] == 0
    for s in range(n_structures[0]):
        size = sizes[s]
        if size >= max_size:
            continue
        for c in range(size):
            t_here = cells[s, c, 2]
            for side in range(4):
                ok = allowed[t_here, side, block_type] or (may_substitute and allowed[t_here, side, other])
                if not ok:
                    continue
                gx = cells[s, c, 0] + _DX[side]
                gy = cells[s, c, 1] + _DY[side]
                if _occupied(cells[s], size, gx, gy):
                    continue
                cells[s, size, 0] = gx
                cells[s, size, 1] = gy
                cells[s, size, 2] = block_type
                sizes[s] = size + 1
                return s
    if n_structures[0] < max_structs:
        s = n_structures[0]
        cells[s, 0, 0] = 0
        cells[s, 0, 1] = 0
        cells[s, 0, 2] = block_type
        sizes[s] = 1
        n_structures[0] = s + 1
        return s
    return -1


class Structures:
    """A Python-side holder for one world's structures (tests, capacity, rendering)."""

    def __init__(self, allowed: np.ndarray, max_structures: int, max_size: int, counts=(0, 0), substitution=True):
        self.allowed = np.ascontiguousarray(allowed, dtype=np.bool_)
        self.cells = np.zeros((max_structures, max_size, 3), dtype=np.int64)
        self.sizes = np.zeros(max_structures, dtype=np.int64)
        self.n = np.zeros(1, dtype=np.int64)
        self.remaining = np.array(counts, dtype=np.int64)
        self.substitution = substitution

    def place(self, block_type: int) -> int:
        s = try_place(self.cells, self.sizes, self.n, self.allowed, block_type, self.remaining, self.substitution)
        if s >= 0:
            self.remaining[block_type] -= 1
        return int(s)

    def structure(self, s: int) -> list[tuple[int, int, int]]:
        return [tuple(int(v) for v in self.cells[s, c]) for c in range(self.sizes[s])]
