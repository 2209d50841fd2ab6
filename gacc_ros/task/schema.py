"""Construction schemas (Table 2) and the assembly rule (section 3.2).

Interpretation I-3 (docs/interpretations.md): a schema is read as a set of local attachment
rules. Entry k = T_k(sides) followed by entry k+1 = T_{k+1} says "a T_{k+1} block may be
attached to any listed side of a T_k block". A placement is in correct sequence when the new
block attaches to a free face of a placed block and that pair is allowed in either direction:
as successor (the placed block's side leads to it) or as predecessor (the new block's own
allowed side faces the placed block), the two cases of the worked example in 3.2. Any block
may start a structure, at most `structures` structures exist (Table 3), and a structure holds
at most as many blocks as the schema has entries.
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


def block_counts(entries) -> tuple[int, int]:
    """Type A and B blocks in one full copy of the schema."""
    a = sum(1 for t, _ in entries if t == 0)
    return a, len(entries) - a
