"""The most blocks a perfect team can place in one epoch under the assembly rule (I-3).

A perfect team carries the blocks to the zone in the best order it can find. We search that
order greedily with the same kernel the worlds use (gacc_ros.task.assembly): at each turn it
places a block of the scarcer remaining type if the rule allows, else one of the other type.
Reaching every block proves the bound exact; where the greedy search stops short, its count
is a lower bound and the block count an upper one, and `max_placeable` says which.
"""

from __future__ import annotations

import functools

from gacc_ros.task import environments
from gacc_ros.task.assembly import Structures


@functools.lru_cache(maxsize=None)
def greedy_placeable(env_name: str, substitution: bool = True) -> int:
    env = environments.get(env_name)
    world = Structures(env.allowed, env.structures, env.structure_size, (env.blocks_a, env.blocks_b), substitution)
    placed = 0
    while True:
        types = sorted((t for t in (0, 1) if world.remaining[t] > 0), key=lambda t: world.remaining[t])
        if not any(world.place(t) >= 0 for t in types):
            return placed
        placed += 1


def max_placeable(env_name: str, substitution: bool = True) -> tuple[int, bool]:
    """(most blocks a perfect team places, whether that figure is exact)."""
    env = environments.get(env_name)
    found = greedy_placeable(env_name, substitution)
    return found, found == min(env.blocks, env.structures * env.structure_size)
