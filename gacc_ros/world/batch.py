"""The batch world: B independent worlds advanced together in one compiled loop.

Same sensors, controllers, actions and task rules as the pymunk world (world/step.py); only
contact resolution differs (world/contacts.py).
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numba
import numpy as np

from gacc_ros.control.network import robot_minor
from gacc_ros.control.policies import all_networks, decide_lanes, hidden_lanes
from gacc_ros.world import contacts, heading
from gacc_ros.core.layout import C_KERNEL, BSTATE, BSTRUCT, C_GRID, CARRY, SETTING, HEADING, ST_DROPS, ST_PLACED, X, Y, empty_stats
from gacc_ros.world.state import Assembly, Tally, WorldState
from gacc_ros.world.step import (R_CELL, R_HEAD, R_NEXT, act_only, after_contacts, before_contacts, block_grid,
                                 scratch_shape, sense_kept_blocks)


class Team(NamedTuple):
    """Each world's team of networks, in both layouts the controllers read."""

    weights: np.ndarray  # (B, n, 4, 24)
    weights_t: np.ndarray  # (B, 4, 24, n) control.network.robot_minor


class Epoch(NamedTuple):
    """What an epoch runs by: the world's constants (layout.make_cfg), its length, and the
    relaxation passes of the contacts."""

    cfg: np.ndarray
    iterations: int
    passes: int


@dataclasses.dataclass
class Recording:
    """Per-iteration trajectory of B worlds over I iterations of one epoch.

    pose (B, I+1, n, 3) x, y, heading; actions (B, I, n); outputs (B, I, n, 4);
    inputs (B, I, n, 16) the sensor readings each action was chosen from; setting (B, I+1, n)
    light setting; carrying (B, I+1, n); blocks (B, I+1, Q, 4) x, y, state, structure;
    placed (B, I+1).
    """

    pose: np.ndarray
    actions: np.ndarray
    outputs: np.ndarray
    inputs: np.ndarray
    setting: np.ndarray
    carrying: np.ndarray
    blocks: np.ndarray
    placed: np.ndarray
    final: "WorldState | None" = None  # the world after the epoch (set by the lifetime runner)

    @staticmethod
    def empty(B, I, n, Q, on: bool) -> "Recording":
        if not on:
            B = I = 0
            I1 = 0
        else:
            I1 = I + 1
        return Recording(np.zeros((B, I1, n, 3)), np.zeros((B, I, n), dtype=np.int64), np.zeros((B, I, n, 4)),
                         np.zeros((B, I, n, 16)), np.zeros((B, I1, n), dtype=np.int64),
                         np.zeros((B, I1, n), dtype=np.int64), np.zeros((B, I1, Q, 4)), np.zeros((B, I1), dtype=np.int64))

    def trajectory(self) -> "Trajectory":
        return Trajectory(*(getattr(self, name) for name in Trajectory._fields))


# A Recording's arrays, as the compiled loop writes them (B = 0: not recording)
Trajectory = NamedTuple("Trajectory", [(f.name, np.ndarray) for f in dataclasses.fields(Recording) if f.name != "final"])


@numba.njit(cache=True)
def _snapshot(track, b, t, rf, ri, bf, bi, placed):
    """World b's state after t iterations into the trajectory (Recording's layout)."""
    pose, setting, carrying, blocks = track.pose, track.setting, track.carrying, track.blocks
    for i in range(rf.shape[0]):
        pose[b, t, i, 0] = rf[i, X]
        pose[b, t, i, 1] = rf[i, Y]
        pose[b, t, i, 2] = rf[i, HEADING]
        setting[b, t, i] = ri[i, SETTING]
        carrying[b, t, i] = ri[i, CARRY]
    for k in range(bf.shape[0]):
        blocks[b, t, k, 0] = bf[k, 0]
        blocks[b, t, k, 1] = bf[k, 1]
        blocks[b, t, k, 2] = bi[k, BSTATE]
        blocks[b, t, k, 3] = bi[k, BSTRUCT]
    track.placed[b, t] = placed


@numba.njit(cache=True)
def _run_epoch(world, team, tally, track, epoch):
    """world: WorldState.arrays; team: Team; tally: Tally of the B worlds; track: Trajectory;
    epoch: Epoch."""
    rf, ri, bf, bi, btype, assembly, keys = world
    cfg, iterations, passes = epoch
    B, n = rf.shape[0], rf.shape[1]
    record = track.pose.shape[0] > 0
    lazy = cfg[C_KERNEL] > 1.0  # versions 2 and 3: their logistic, and the networks' moves leave the angles to heading.angles
    rec_actions, rec_outputs, rec_inputs = track.actions, track.outputs, track.inputs
    si = np.zeros(scratch_shape(cfg, n, bf.shape[1]), dtype=np.int64)
    sf = np.zeros((n, 16))
    outputs = np.zeros((n, 4))
    actions = np.zeros(n, dtype=np.int64)
    xin, hid, out = np.zeros((20, n)), np.zeros((4, n)), np.zeros((4, n))
    xin_t, out_t = xin.T, out.T  # (n, 20) and (n, 4) views: the inputs and outputs robot by robot
    # the robots' grid, for the contacts
    rhead, rnext, rcell = si[R_HEAD, : int(cfg[C_GRID]) ** 2], si[R_NEXT, :n], si[R_CELL, :n]
    for b in range(B):
        # each world's views once, not every iteration: a view costs an atomic reference count
        w_rf, w_ri, w_bf, w_bi = rf[b], ri[b], bf[b], bi[b]
        w_tally = Tally(tally.behaviour[b], tally.switches[b], tally.stats[b])
        w_stats = w_tally.stats
        w_assembly = Assembly(assembly.cells[b], assembly.sizes[b], assembly.n_structures[b], assembly.remaining[b],
                              assembly.rule)
        w_weights, w_weights_t = team.weights[b], team.weights_t[b]
        if record:
            _snapshot(track, b, 0, w_rf, w_ri, w_bf, w_bi, 0)
        networks = all_networks(w_ri)  # kinds are fixed for the epoch
        if networks:  # the hidden state lives in xin's rows for the epoch, and goes back to rf after it
            hidden_lanes(w_rf, xin, True)
        drops = placed = -1.0  # the drop and placement counts when the block grids were built (-1: not yet)
        for t in range(iterations):
            if networks:  # before_contacts with the network run across robots: the same bits, faster
                if w_stats[ST_DROPS] != drops or w_stats[ST_PLACED] != placed:  # (step.sense_kept_blocks)
                    block_grid(w_bf, w_bi, btype, cfg, si)
                    drops, placed = w_stats[ST_DROPS], w_stats[ST_PLACED]
                # in the network's layout throughout: the sensing writes xin's rows, the actions read out's
                sense_kept_blocks(w_rf, w_ri, w_bf, w_bi, btype, cfg, si, xin_t)
                decide_lanes(w_weights_t, xin, hid, out, actions, lazy)
                act_only(w_rf, w_ri, w_bf, w_bi, btype, cfg, si, out_t, actions, w_tally, t, not lazy)
            else:
                before_contacts(w_rf, w_ri, w_bf, w_bi, btype, cfg, w_weights, keys[b], t, si, sf, outputs, actions,
                                w_tally, w_assembly)
            contacts.resolve(w_rf, cfg, passes, rhead, rnext, rcell)
            after_contacts(w_rf, w_ri, w_bf, w_bi, btype, cfg, w_assembly, w_stats)
            if record:
                if networks and lazy:
                    heading.angles(w_rf)
                rec_actions[b, t] = actions
                rec_outputs[b, t] = out_t if networks else outputs
                rec_inputs[b, t] = xin_t[:, :16] if networks else sf
                _snapshot(track, b, t + 1, w_rf, w_ri, w_bf, w_bi, int(w_stats[ST_PLACED]))
        if networks:
            hidden_lanes(w_rf, xin, False)
            if lazy:
                heading.angles(w_rf)


def run_epoch(state: WorldState, cfg, rule, weights, iterations: int, passes: int,
              behaviour, switches, record: bool = False) -> tuple[np.ndarray, Recording]:
    """Advance every world of `state` through one epoch in place.

    weights (B, n, 4, 24); behaviour (B, n, 8) and switches (B, n) accumulate across epochs.
    Returns the epoch's statistics (B, NSTAT) and, if asked, the trajectory.
    """
    B, n, Q = state.shape
    stats = empty_stats(B)
    rec = Recording.empty(B, iterations, n, Q, record)
    weights = np.ascontiguousarray(weights, dtype=np.float64)
    _run_epoch(state.arrays(rule), Team(weights, robot_minor(weights)), Tally(behaviour, switches, stats),
               rec.trajectory(), Epoch(cfg, iterations, passes))
    return stats, rec
