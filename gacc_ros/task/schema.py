"""Construction schemas (Table 2): parsing, and the tables the assembly rule reads (3.2).

`rule_table` gives the kernel (gacc_ros.task.assembly) the schema in order; `allowed_table`
is the LOCAL reading's pair table (I-3): entry k = T_k(sides) followed by T_{k+1} lets a
T_{k+1} block attach on a listed side of a T_k block, and the predecessor the other way round.
"""

from __future__ import annotations

import re

import numpy as np

from gacc_ros.errors import ConfigError

TYPES = "AB"  # block type index: 0 = A (low-intensity light), 1 = B (high)
SIDES = "ENWS"  # side index: 0 = East (+x), 1 = North (+y), 2 = West, 3 = South (REP 103: x east, y north)
SIDE_VECTORS = np.array([(1, 0), (0, 1), (-1, 0), (0, -1)], dtype=np.int64)
_SIDE_NAMES = {"E": 0, "East": 0, "N": 1, "North": 1, "W": 2, "West": 2, "S": 3, "South": 3}
_ENTRY = re.compile(r"^([AB])\(([^)]*)\)$")


def opposite(side: int) -> int:
    return (side + 2) % 4


def parse(text: str, name: str = "schema") -> list[tuple[int, tuple[int, ...]]]:
    """'A(E) B(N,S,E) A(End)' -> [(0, (0,)), (1, (1, 3, 0)), (0, ())]."""
    entries = []
    leftover = re.sub(r"[AB]\s*\([^)]*\)", " ", text).replace(",", " ").replace(";", " ").split()
    if leftover:
        raise ConfigError(f"{name}: cannot read schema entry {leftover[0]!r} (expected e.g. A(E) or B(N,S) or A(End))")
    for token in re.findall(r"[AB]\s*\([^)]*\)", text):
        match = _ENTRY.match(token.replace(" ", ""))
        if not match:
            raise ConfigError(f"{name}: cannot read schema entry {token!r}")
        sides = tuple(s.strip() for s in match.group(2).split(",") if s.strip())
        if sides == ("End",):
            entries.append((TYPES.index(match.group(1)), ()))
            continue
        try:
            entries.append((TYPES.index(match.group(1)), tuple(_SIDE_NAMES[s] for s in sides)))
        except KeyError:
            raise ConfigError(f"{name}: unknown side in {token!r} (use N, S, E, W or End)") from None
    if len(entries) < 2:
        raise ConfigError(f"{name}: a schema needs at least two entries")
    if entries[-1][1]:
        raise ConfigError(f"{name}: the last entry must be End")
    return entries


def allowed_table(entries: list[tuple[int, tuple[int, ...]]]) -> np.ndarray:
    """allowed[placed_type, side, new_type]: may a new block attach on that side of a placed one?"""
    allowed = np.zeros((2, 4, 2), dtype=np.bool_)
    for (t_here, sides), (t_next, _) in zip(entries, entries[1:]):
        for side in sides:
            allowed[t_here, side, t_next] = True  # successor on the placed block's side
            allowed[t_next, opposite(side), t_here] = True  # predecessor: its side faces the placed block
    return allowed


def rule_table(entries: list[tuple[int, tuple[int, ...]]]) -> np.ndarray:
    """The schema as the assembly kernel reads it: (L, 6) int64 rows of
    (type, E, N, W, S side flags, first listed side or -1 for End)."""
    table = np.zeros((len(entries), 6), dtype=np.int64)
    for k, (t, sides) in enumerate(entries):
        table[k, 0] = t
        for side in sides:
            table[k, 1 + side] = 1
        table[k, 5] = sides[0] if sides else -1
    return table


def block_counts(entries) -> tuple[int, int]:
    """Type A and B blocks in one full copy of the schema."""
    a = sum(1 for t, _ in entries if t == 0)
    return a, len(entries) - a
