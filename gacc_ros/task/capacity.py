"""The most blocks a perfect team can place in one epoch under the assembly rule (I-3, I-3b).

A perfect team carries the blocks to the zone in the best order it can find; where a block
goes is the rule's business (gacc_ros.task.assembly), so a team only chooses which type comes
next. `greedy_placeable` tries the scarcer remaining type first; `search_placeable` searches
every order of types, depth first with memoised states, on the same kernel the worlds use, and
is exact unless it runs out of its state budget. Reaching min(blocks, K x L) proves a figure
exact; otherwise `max_placeable` says whether the search completed.
"""

from __future__ import annotations

import functools

from gacc_ros.task import environments
from gacc_ros.task.assembly import SEQUENCE, Structures


@functools.lru_cache(maxsize=None)
def greedy_placeable(env_name: str, substitution: bool = True, mode: int = SEQUENCE) -> int:
    env = environments.get(env_name)
    world = Structures(env.rule, env.structures, env.structure_size, (env.blocks_a, env.blocks_b), substitution, mode)
    placed = 0
    while True:
        types = sorted((t for t in (0, 1) if world.remaining[t] > 0), key=lambda t: world.remaining[t])
        if not any(world.place(t) >= 0 for t in types):
            return placed
        placed += 1


@functools.lru_cache(maxsize=None)
def search_placeable(env_name: str, substitution: bool = True, mode: int = SEQUENCE,
                     budget: int = 200_000) -> tuple[int, bool]:
    """(most blocks over every order of types, whether the search finished within budget)."""
    env = environments.get(env_name)
    bound = min(env.blocks, env.structures * env.structure_size)
    start = Structures(env.rule, env.structures, env.structure_size, (env.blocks_a, env.blocks_b), substitution, mode)
    seen: dict[bytes, int] = {}
    best = 0
    complete = True

    def key(w: Structures) -> bytes:
        return w.remaining.tobytes() + w.n.tobytes() + w.sizes.tobytes() + w.cells.tobytes()

    def visit(w: Structures, placed: int) -> int:
        nonlocal best, complete
        best = max(best, placed)
        if best >= bound:
            return placed
        k = key(w)
        if k in seen:
            return seen[k]
        if len(seen) >= budget:
            complete = False
            return placed
        most = placed
        for t in (0, 1):
            if w.remaining[t] <= 0:
                continue
            nxt = Structures(w.rule, w.cells.shape[0], w.cells.shape[1], (0, 0), w.substitution, w.mode)
            nxt.cells[:], nxt.sizes[:], nxt.n[:], nxt.remaining[:] = w.cells, w.sizes, w.n, w.remaining
            if nxt.place(t) >= 0:
                most = max(most, visit(nxt, placed + 1))
            if best >= bound:
                break
        seen[k] = most
        return most

    visit(start, 0)
    return best, complete or best >= bound


def max_placeable(env_name: str, substitution: bool = True, mode: int = SEQUENCE) -> tuple[int, bool]:
    """(most blocks a perfect team places, whether that figure is exact)."""
    env = environments.get(env_name)
    found = greedy_placeable(env_name, substitution, mode)
    if found == min(env.blocks, env.structures * env.structure_size):
        return found, True
    return search_placeable(env_name, substitution, mode)
