"""The structure-assembly rule (section 3.2; interpretations I-3 and I-3b), one compiled kernel.

Structures live on an abstract grid inside the construction zone. World b holds
`cells (K, L, 4)` = (gx, gy, block type, schema position) of each structure's blocks,
`sizes (K,)`, and the structure count `n_structures`. The schema comes as a rule table
(`gacc_ros.task.schema.rule_table`, (L, 6): type, four side flags E N W S, first listed side).

`mode` selects the reading (`assembly_rule`):
- SEQUENCE (1, the default, I-3b): a structure is one copy of the schema built in its order.
  A block of type T may start a new structure (while fewer than K exist) at the first schema
  position it may take ("any block can be initially placed"): the first of type T, or
  position 0 under substitution; after that a structure only
  grows at its end: the next block must be of the type of the next schema position and joins
  the last block on the side that the last entry lists ("the block side to which the next
  block type in a sequence is to be connected"). So each structure wants one type at a time.
- EITHER_END (2): the same positions, grown at either end (the predecessor's listed side
  faces the first block), so each structure wants up to two types.
- LOCAL (0, I-3, the earlier default): every schema pair is a local attachment rule
  in either direction, on any free face of any placed block.
Substitution (all modes): once no block of the wanted type is left unplaced in the world,
a block of the other type may take its place, so that A-rich environments with B-rich schemas
(e.g. environment 10) can still be completed, as Table 6 reports. Structures hold at most L
blocks. Candidates are tried in a fixed order (structure, then end or block, then side E N W S),
so the rule is deterministic.
"""

from __future__ import annotations

import numba
import numpy as np

from gacc_ros.jit import counted

LOCAL, SEQUENCE, EITHER_END = 0, 1, 2
RULE_NAMES = {LOCAL: "local pairs", SEQUENCE: "sequence", EITHER_END: "sequence, either end"}

_DX = (1, 0, -1, 0)
_DY = (0, 1, 0, -1)


@numba.njit(cache=True)
def _occupied(cells, size, gx, gy):
    for c in range(size):
        if cells[c, 0] == gx and cells[c, 1] == gy:
            return True
    return False


@numba.njit(cache=True, inline="always")
def _fits(want, block_type, remaining, substitution):
    """Is a block of block_type acceptable where the schema wants `want`?"""
    return want == block_type or (substitution and remaining[want] == 0)


@numba.njit(cache=True)
def _put(cells, sizes, s, gx, gy, block_type, pos):
    size = sizes[s]
    cells[s, size, 0] = gx
    cells[s, size, 1] = gy
    cells[s, size, 2] = block_type
    cells[s, size, 3] = pos
    sizes[s] = size + 1


@numba.njit(cache=True)
def _extend_sequence(cells, sizes, s, rule, block_type, remaining, substitution, either_end):
    """Grow structure s at its end (and its start if either_end); True if placed."""
    L = rule.shape[0]
    size = sizes[s]
    first, last, c_first, c_last = L, -1, 0, 0
    for c in range(size):
        p = cells[s, c, 3]
        if p < first:
            first, c_first = p, c
        if p > last:
            last, c_last = p, c
    if last + 1 < L and _fits(rule[last + 1, 0], block_type, remaining, substitution):
        for side in range(4):
            if rule[last, 1 + side] == 0:
                continue
            gx = cells[s, c_last, 0] + _DX[side]
            gy = cells[s, c_last, 1] + _DY[side]
            if not _occupied(cells[s], size, gx, gy):
                _put(cells, sizes, s, gx, gy, block_type, last + 1)
                return True
    if either_end and first - 1 >= 0 and _fits(rule[first - 1, 0], block_type, remaining, substitution):
        for side in range(4):
            if rule[first - 1, 1 + side] == 0:
                continue
            gx = cells[s, c_first, 0] - _DX[side]  # the new block's listed side faces the first block
            gy = cells[s, c_first, 1] - _DY[side]
            if not _occupied(cells[s], size, gx, gy):
                _put(cells, sizes, s, gx, gy, block_type, first - 1)
                return True
    return False


@numba.njit(cache=True)
def _local_allowed(rule):
    """allowed[placed type, side, new type] of the LOCAL reading (I-3), from the rule table."""
    allowed = np.zeros((2, 4, 2), dtype=np.bool_)
    for k in range(rule.shape[0] - 1):
        for side in range(4):
            if rule[k, 1 + side]:
                allowed[rule[k, 0], side, rule[k + 1, 0]] = True  # successor on the placed block's side
                allowed[rule[k + 1, 0], (side + 2) % 4, rule[k, 0]] = True  # predecessor faces it
    return allowed


@numba.njit(cache=True)
def _extend_local(cells, sizes, s, allowed, block_type, remaining, substitution):
    size = sizes[s]
    other = 1 - block_type
    may_substitute = substitution and remaining[other] == 0
    for c in range(size):
        t_here = cells[s, c, 2]
        for side in range(4):
            if not (allowed[t_here, side, block_type] or (may_substitute and allowed[t_here, side, other])):
                continue
            gx = cells[s, c, 0] + _DX[side]
            gy = cells[s, c, 1] + _DY[side]
            if not _occupied(cells[s], size, gx, gy):
                _put(cells, sizes, s, gx, gy, block_type, -1)
                return True
    return False


@counted  # it allocates; the batch world's settle (a kernel) calls it
def try_place(cells, sizes, n_structures, rule, block_type, remaining, substitution, mode):
    """Place one block of `block_type` if the rule allows; return its structure index or -1.

    cells (K, L, 4) int64, sizes (K,) int64, n_structures (1,) int64 are updated in place.
    rule (L, 6) int64 (schema.rule_table); remaining (2,) int64: blocks of each type not yet
    placed, this one included; mode: LOCAL, SEQUENCE or EITHER_END.
    """
    max_structs = cells.shape[0]
    max_size = cells.shape[1]
    allowed = _local_allowed(rule) if mode == LOCAL else np.zeros((2, 4, 2), dtype=np.bool_)
    for s in range(n_structures[0]):
        if sizes[s] >= max_size:
            continue
        if mode == LOCAL:
            if _extend_local(cells, sizes, s, allowed, block_type, remaining, substitution):
                return s
        elif _extend_sequence(cells, sizes, s, rule, block_type, remaining, substitution, mode == EITHER_END):
            return s
    if n_structures[0] >= max_structs:
        return -1
    start = -1
    if mode != LOCAL:  # the first position the block may take (substitution included)
        for k in range(rule.shape[0]):
            if _fits(rule[k, 0], block_type, remaining, substitution):
                start = k
                break
        if start < 0:
            return -1
    s = n_structures[0]
    sizes[s] = 0
    _put(cells, sizes, s, 0, 0, block_type, start)
    n_structures[0] = s + 1
    return s


class Structures:
    """A Python-side holder for one world's structures (tests, capacity, rendering)."""

    def __init__(self, rule: np.ndarray, max_structures: int, max_size: int, counts=(0, 0), substitution=True,
                 mode: int = SEQUENCE):
        self.rule = np.ascontiguousarray(rule, dtype=np.int64)
        self.cells = np.zeros((max_structures, max_size, 4), dtype=np.int64)
        self.sizes = np.zeros(max_structures, dtype=np.int64)
        self.n = np.zeros(1, dtype=np.int64)
        self.remaining = np.array(counts, dtype=np.int64)
        self.substitution = substitution
        self.mode = int(mode)

    def place(self, block_type: int) -> int:
        s = try_place(self.cells, self.sizes, self.n, self.rule, block_type, self.remaining, self.substitution,
                      self.mode)
        if s >= 0:
            self.remaining[block_type] -= 1
        return int(s)

    def structure(self, s: int) -> list[tuple[int, int, int]]:
        """(gx, gy, type) of structure s's blocks in placement order."""
        return [tuple(int(v) for v in self.cells[s, c, :3]) for c in range(self.sizes[s])]

    def positions(self, s: int) -> list[int]:
        """The schema position each block of structure s took (-1 under the LOCAL rule)."""
        return [int(self.cells[s, c, 3]) for c in range(self.sizes[s])]
