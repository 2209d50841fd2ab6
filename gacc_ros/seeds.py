"""Sub-seeds: every seed derived from another (a shaping task's, a grid run's, the test
lifetimes', a recorded showcase lifetime's) comes from here, so streams never depend on how
the deriving code happens to be written.

A sub-seed of integer words (w0, w1, ...) is the first 64-bit word(s) of
numpy SeedSequence([w0, w1, ...]), shifted right by 2 into [0, 2**62): it fits int64 and
is a valid run or lifetime seed (gacc_ros.evolution.base.SEED_HIGH).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np


def sub_seeds(words: Sequence[int], count: int) -> np.ndarray:
    """(count,) int64 sub-seeds of `words`; the first k of them do not depend on count."""
    state = np.random.SeedSequence([int(w) for w in words]).generate_state(int(count), np.uint64)
    return (state >> np.uint64(2)).astype(np.int64)


def sub_seed(*words: int) -> int:
    """One sub-seed of the words, as a Python int."""
    return int(sub_seeds(words, 1)[0])
