"""One iteration of one world, split around contact resolution.

`before_contacts`: sense (3.3.1-2) -> controllers (3.3.5) -> actions (3.3.3-4).
`after_contacts`: carried blocks follow, placement (3.2).
Both the batch world and the pymunk world call exactly these; only the contacts in between
differ (world/contacts.py vs pymunk).
"""

from __future__ import annotations

import numba
import numpy as np

from gacc_ros.control.policies import decide
from gacc_ros.world import actuators, grid, sensors
from gacc_ros.world.layout import BSTATE, C_CELL, C_GRID, FREE, X, Y


@numba.njit(cache=True)
def before_contacts(rf, ri, bf, bi, btype, cfg, weights, key, t, scratch_i, scratch_f, behaviour, switches, stats,
                    outputs, actions):
    n = rf.shape[0]
    Q = bf.shape[0]
    g = int(cfg[C_GRID])
    cell = cfg[C_CELL]
    rhead = scratch_i[0, : g * g]
    rnext = scratch_i[1, :n]
    bhead = scratch_i[2, : g * g]
    bnext = scratch_i[3, :Q]
    include_r = np.ones(n, dtype=np.bool_)
    grid.build(rf[:, X], rf[:, Y], include_r, cell, g, rhead, rnext)
    include_b = np.empty(Q, dtype=np.bool_)
    for k in range(Q):
        include_b[k] = bi[k, BSTATE] == FREE
    grid.build(bf[:, 0], bf[:, 1], include_b, cell, g, bhead, bnext)
    inputs = scratch_f[:n, :16]
    sensors.sense(rf, ri, bf, bi, btype, cfg, rhead, rnext, bhead, bnext, inputs)
    decide(rf, ri, bf, bi, btype, cfg, weights, inputs, key, t, outputs, actions)
    actuators.act(rf, ri, bf, bi, btype, cfg, outputs, actions, behaviour, switches, stats, t, bhead, bnext)


after_contacts = actuators.settle


# -- the same iteration in halves, for a world whose controllers run elsewhere (ROS nodes) ------
# sense_only + (controllers) + act_only is before_contacts with decide() done by someone else;
# before_contacts itself is left as it is, so the embedded worlds are untouched.

@numba.njit(cache=True)
def sense_only(rf, ri, bf, bi, btype, cfg, scratch_i, scratch_f):
    """The sensing part of before_contacts: fills scratch_f[:n, :16] with the network inputs."""
    n = rf.shape[0]
    Q = bf.shape[0]
    g = int(cfg[C_GRID])
    cell = cfg[C_CELL]
    rhead = scratch_i[0, : g * g]
    rnext = scratch_i[1, :n]
    bhead = scratch_i[2, : g * g]
    bnext = scratch_i[3, :Q]
    include_r = np.ones(n, dtype=np.bool_)
    grid.build(rf[:, X], rf[:, Y], include_r, cell, g, rhead, rnext)
    include_b = np.empty(Q, dtype=np.bool_)
    for k in range(Q):
        include_b[k] = bi[k, BSTATE] == FREE
    grid.build(bf[:, 0], bf[:, 1], include_b, cell, g, bhead, bnext)
    inputs = scratch_f[:n, :16]
    sensors.sense(rf, ri, bf, bi, btype, cfg, rhead, rnext, bhead, bnext, inputs)


@numba.njit(cache=True)
def act_only(rf, ri, bf, bi, btype, cfg, scratch_i, outputs, actions, behaviour, switches, stats, t):
    """The acting part of before_contacts, after sense_only (whose grids scratch_i still holds)."""
    g = int(cfg[C_GRID])
    bhead = scratch_i[2, : g * g]
    bnext = scratch_i[3, : bf.shape[0]]
    actuators.act(rf, ri, bf, bi, btype, cfg, outputs, actions, behaviour, switches, stats, t, bhead, bnext)
