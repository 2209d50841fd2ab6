"""The specialization lesion study (section 6.2).

The constructor-specialised robots of a team (over its test phase: specialised, S < 0.5,
labelled type A or B constructor, i.e. CARRY_A / CARRY_B) are replaced by the heuristic
controller of 6.2 (controller kind layout.KIND_HEURISTIC: light and IR always on, straight to
the closest block, grip anything met, carry it to the zone, retry placing every iteration).
The team keeps its size and is re-run through the test phase on the same test seeds as the
unlesioned team, so the difference is paired lifetime by lifetime.

A team in which no constructor emerged has nothing to lesion: its lesioned test phase equals
the unlesioned one, and `n_lesioned` = 0 says so.
"""

from __future__ import annotations

import numpy as np

from gacc_ros.analysis.protocol.test_phase import PhaseResult, run_test_phase
from gacc_ros.core import layout


def lesion_kinds(base: PhaseResult) -> np.ndarray:
    """(n,) controller kinds: KIND_HEURISTIC for the constructors of `base`, else the robot's kind."""
    kinds = np.array(base.kinds, dtype=np.int64, copy=True)
    kinds[base.constructors()] = layout.KIND_HEURISTIC
    return kinds


def run_lesion(evaluator, team: np.ndarray, run_seed: int, base: PhaseResult, lifetimes: int | None = None,
               progress: bool = False) -> tuple[np.ndarray, PhaseResult]:
    """(lesioned mask (n,), the lesioned team's test phase); `base` is the unlesioned test phase."""
    kinds = lesion_kinds(base)
    mask = kinds != base.kinds
    if not mask.any():  # nothing to replace: identical to the unlesioned run
        return mask, base
    res = run_test_phase(evaluator, team, run_seed, lifetimes or base.lifetimes, kinds=kinds, progress=progress,
                         label="lesion test phase")
    return mask, res
