"""The world kernel's versions: which arithmetic and which sensing a run's worlds were computed by.

The parameter `kernel` (params.SPECS) selects one; every run records it with its parameters
(checkpoint, grid.json, done.json, bag metadata), and files written before versioning read as
version 1 (params.RECORDED_BEFORE). Versions 1 and 2 simulate the same model (sections 3.1-3.3.5)
and differ in the last bits of a reading; version 3 mends a sensing gap of both (it sees a few
robots they miss). A 1000-iteration epoch amplifies any difference, so
a run or a grid never resumes across versions (evolution/rundir.check_params,
experiment/grid._fingerprint_check).
"""

from __future__ import annotations

VERSIONS = {
    1: "the reference: the heading an angle, its cos and sin and every exponential from libm",
    2: "the heading a unit vector turned by each move (world/heading.py): no cos, sin or atan2 in a robot-step; "
       "the network's logistic from an exponential in SIMD lanes (jit.lane_exp, within an ulp of libm's)",
    3: "version 2, and the IR sees every robot whose rim is in range: versions 1 and 2 look for robots in the 3x3 "
       "grid cells around a robot, which miss one whose centre lies two cells over (at the default range, a centre "
       "0.5-0.5275 m away: a lost reading below 0.06; world/sensors._neighbours)",
}
DEFAULT = 1  # the version of every result committed before versioning
