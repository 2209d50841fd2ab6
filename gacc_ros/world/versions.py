"""The world kernel's versions: which floating-point arithmetic a run's worlds were computed by.

The parameter `kernel` (params.SPECS) selects one; every run records it with its parameters
(checkpoint, grid.json, done.json, bag metadata), and files written before versioning read as
version 1 (params.RECORDED_BEFORE). Two versions simulate the same model (sections 3.1-3.3.5);
their results differ in the last bits of a reading, which a 1000-iteration epoch amplifies, so
a run or a grid never resumes across versions (evolution/rundir.check_params,
experiment/grid._fingerprint_check).
"""

from __future__ import annotations

VERSIONS = {
    1: "the reference: the heading an angle, its cos and sin and every exponential from libm",
    2: "the heading a unit vector turned by each move (world/heading.py): no cos, sin or atan2 in a robot-step; "
       "the network's logistic from an exponential in SIMD lanes (jit.lane_exp, within an ulp of libm's)",
}
DEFAULT = 1  # the version of every result committed before versioning
