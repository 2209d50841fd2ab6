"""One iteration of one world, split around contact resolution.

`before_contacts` = `sense_only` (3.3.1-2) -> controllers (3.3.5) -> `act_only` (3.3.3-4).
`after_contacts`: carried blocks follow, placement (3.2).
The batch world and the pymunk world call exactly these; only the contacts in between differ
(world/contacts.py vs pymunk). The world node calls the halves itself, with the controllers'
commands arriving over ROS in between.
"""

from __future__ import annotations

import numba

from gacc_ros.control.policies import decide
from gacc_ros.core.kernel import kernel
from gacc_ros.world import actuators, grid, sensors
from gacc_ros.core.layout import BSTATE, C_CELL, C_GRID, FREE, X, Y


@kernel
def sense_only(rf, ri, bf, bi, btype, cfg, scratch_i, scratch_f):
    """Build the robot and free-block grids in scratch_i and write the network inputs to
    scratch_f[:n, :16]."""
    n = rf.shape[0]
    Q = bf.shape[0]
    g = int(cfg[C_GRID])
    cell = cfg[C_CELL]
    rhead = scratch_i[0, : g * g]
    rnext = scratch_i[1, :n]
    bhead = scratch_i[2, : g * g]
    bnext = scratch_i[3, :Q]
    grid.build(rf[:, X], rf[:, Y], cell, g, rhead, rnext)
    grid.build_where(bf[:, 0], bf[:, 1], bi[:, BSTATE], FREE, cell, g, bhead, bnext)
    sensors.sense(rf, ri, bf, bi, btype, cfg, rhead, rnext, bhead, bnext, scratch_f[:n, :16])


@kernel
def act_only(rf, ri, bf, bi, btype, cfg, scratch_i, outputs, actions, behaviour, switches, stats, t):
    """The actions, after sense_only (whose block grid scratch_i still holds)."""
    g = int(cfg[C_GRID])
    bhead = scratch_i[2, : g * g]
    bnext = scratch_i[3, : bf.shape[0]]
    actuators.act(rf, ri, bf, bi, btype, cfg, outputs, actions, behaviour, switches, stats, t, bhead, bnext)


@numba.njit(cache=True)
def before_contacts(rf, ri, bf, bi, btype, cfg, weights, key, t, scratch_i, scratch_f, behaviour, switches, stats,
                    outputs, actions):
    sense_only(rf, ri, bf, bi, btype, cfg, scratch_i, scratch_f)
    decide(rf, ri, bf, bi, btype, cfg, weights, scratch_f[: rf.shape[0], :16], key, t, outputs, actions)
    act_only(rf, ri, bf, bi, btype, cfg, scratch_i, outputs, actions, behaviour, switches, stats, t)


after_contacts = actuators.settle
