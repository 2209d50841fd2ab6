"""Counter-based random numbers for compiled controllers: the value depends only on
(key, counter), never on how worlds are batched or split across processes."""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, inline="always")
def uniform(key, counter):
    """splitmix64(key + counter) mapped to [0, 1)."""
    z = np.uint64(key) + np.uint64(counter) * np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)
