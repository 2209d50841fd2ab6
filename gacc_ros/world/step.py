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
from gacc_ros.jit import kernel
from gacc_ros.world import actuators, grid, sensors
from gacc_ros.core.layout import BSTATE, C_CELL, C_GRID, FREE, PLACED, X, Y


# scratch_i's rows (scratch_shape): the robots' grid lists (grid.build) and each robot's cell,
# kept for the contacts (contacts.resolve), the free blocks' grid lists, and the placed blocks
# sorted by type and cell (grid.build_by_type: its start and order)
R_HEAD, R_NEXT, B_HEAD, B_NEXT, R_CELL = range(5)
P_START, P_ORDER = 6, 7  # (row 5: WANTED)
WANTED = 5  # its first two entries: the types a block may be placed of now (actuators.wanted_types)


@numba.njit(cache=True)
def scratch_shape(cfg, n, Q):
    """The shape of sense_only's integer scratch for n robots and Q blocks."""
    g = int(cfg[C_GRID])
    return 8, max(2 * g * g + 1, n, Q, 2)


@kernel
def block_grid(bf, bi, btype, cfg, scratch_i):
    """The free blocks' grid lists and the placed blocks' table in scratch_i."""
    g = int(cfg[C_GRID])
    bhead = scratch_i[B_HEAD, : g * g]
    bnext = scratch_i[B_NEXT, : bf.shape[0]]
    grid.build_where(bf[:, 0], bf[:, 1], bi[:, BSTATE], FREE, cfg[C_CELL], g, bhead, bnext)
    grid.build_by_type(bf[:, 0], bf[:, 1], bi[:, BSTATE], PLACED, btype, cfg[C_CELL], g,
                       scratch_i[P_START, : 2 * g * g + 1], scratch_i[P_ORDER, : bf.shape[0]])


@kernel
def sense_kept_blocks(rf, ri, bf, bi, btype, cfg, scratch_i, scratch_f):
    """sense_only with the block grids scratch_i already holds (block_grid): they may list
    blocks gripped since, which the sensing and the actions skip, but must list every free and
    every placed block where it lies. In the batch world only a drop frees a block and only a
    placement places one, so the batch world rebuilds them only after either."""
    n = rf.shape[0]
    g = int(cfg[C_GRID])
    rhead, rnext, rcell = scratch_i[R_HEAD, : g * g], scratch_i[R_NEXT, :n], scratch_i[R_CELL, :n]
    bhead = scratch_i[B_HEAD, : g * g]
    bnext = scratch_i[B_NEXT, : bf.shape[0]]
    grid.build(rf[:, X], rf[:, Y], cfg[C_CELL], g, rhead, rnext, rcell)
    sensors.sense(rf, ri, bf, bi, btype, cfg, rhead, rnext, bhead, bnext, scratch_i[P_START, : 2 * g * g + 1],
                  scratch_i[P_ORDER, : bf.shape[0]], scratch_f[:n, :16])


@kernel
def sense_only(rf, ri, bf, bi, btype, cfg, scratch_i, scratch_f):
    """Build the robot and free-block grids in scratch_i (scratch_shape) and write the network
    inputs to scratch_f[:n, :16]."""
    block_grid(bf, bi, btype, cfg, scratch_i)
    sense_kept_blocks(rf, ri, bf, bi, btype, cfg, scratch_i, scratch_f)


@kernel
def act_only(rf, ri, bf, bi, btype, cfg, scratch_i, outputs, actions, tally, t, angles=True):
    """The actions, after sense_only (whose block grid scratch_i still holds), counted in
    tally (world.state.Tally); angles: actuators.act's."""
    g = int(cfg[C_GRID])
    bhead = scratch_i[B_HEAD, : g * g]
    bnext = scratch_i[B_NEXT, : bf.shape[0]]
    actuators.act(rf, ri, bf, bi, btype, cfg, outputs, actions, tally, t, bhead, bnext, angles)


@numba.njit(cache=True)
def before_contacts(rf, ri, bf, bi, btype, cfg, weights, key, t, scratch_i, scratch_f, outputs, actions, tally,
                    assembly):
    """One world's iteration up to the contacts; the structures (assembly, after_contacts'
    world.state.Assembly) tell the hand-written controllers which block types may be placed now."""
    sense_only(rf, ri, bf, bi, btype, cfg, scratch_i, scratch_f)
    wanted = scratch_i[WANTED, :2]
    actuators.wanted_types(assembly, cfg, wanted)
    decide(rf, ri, bf, bi, btype, cfg, weights, scratch_f[: rf.shape[0], :16], key, t, outputs, actions, wanted)
    act_only(rf, ri, bf, bi, btype, cfg, scratch_i, outputs, actions, tally, t)


after_contacts = actuators.settle
