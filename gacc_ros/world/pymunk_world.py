"""The reference world: the same sensors, controllers, actions and rules as the batch world
(world/step.py), with pymunk resolving robot-robot, robot-wall and robot-block contacts.

Robots are massive discs that do not rotate (their heading is set by the action, I-8); free
blocks are light boxes a robot can push; carried and placed blocks leave the physics. Each
iteration a moving robot gets the velocity that covers its move in one iteration_dt, pymunk
steps once, and velocities are zeroed again (3.3.3: "move a given distance, and then stop").
"""

from __future__ import annotations

import numpy as np
import pymunk

from gacc_ros.core import layout
from gacc_ros.world.batch import Recording
from gacc_ros.world.state import Tally, WorldState
from gacc_ros.world.step import act_only, after_contacts, before_contacts, scratch_shape, sense_only

BLOCK_MASS = 0.01  # kg; a Khepera is about 0.08 kg, a 1 cm block much lighter
ROBOT_MASS = 0.08


class PymunkWorld:
    """One world (B = 1 slice of a WorldState) stepped through pymunk."""

    def __init__(self, state: WorldState, b: int, cfg: np.ndarray, rule: np.ndarray, params: dict,
                 weights: np.ndarray):
        self.s = state
        self.b = b
        self.cfg = cfg
        self.rule = rule
        self.dt = params["iteration_dt"]
        self.weights = np.ascontiguousarray(weights, dtype=np.float64)
        n, Q = state.rf.shape[1], state.bf.shape[1]
        self.si = np.zeros(scratch_shape(cfg, n, Q), dtype=np.int64)
        self.sf = np.zeros((n, 16))
        self.outputs = np.zeros((n, 4))
        self.actions = np.zeros(n, dtype=np.int64)
        self.space = pymunk.Space()
        self.space.damping = 1.0
        # Chipmunk integrates positions before it solves contacts, and corrects overlap through
        # a bias velocity in the following step; a tiny slop and bias make that correction
        # nearly complete in one extra step (see step()).
        self.space.collision_slop = 1e-4
        self.space.collision_bias = 1e-30
        L = cfg[layout.C_L]
        walls = [((0, 0), (L, 0)), ((L, 0), (L, L)), ((L, L), (0, L)), ((0, L), (0, 0))]
        for a, c in walls:
            seg = pymunk.Segment(self.space.static_body, a, c, 0.0)
            seg.elasticity, seg.friction = 0.0, 0.0
            self.space.add(seg)
        self.robots = []
        for i in range(n):
            body = pymunk.Body(ROBOT_MASS, float("inf"))
            body.position = (float(state.rf[b, i, layout.X]), float(state.rf[b, i, layout.Y]))
            shape = pymunk.Circle(body, cfg[layout.C_R])
            shape.elasticity, shape.friction = 0.0, 0.0
            self.space.add(body, shape)
            self.robots.append(body)
        self.blocks: list[pymunk.Body | None] = [None] * Q
        self._sync_blocks()

    def _sync_blocks(self):
        """Free blocks are in the physics, carried and placed ones are not."""
        bf, bi = self.s.bf[self.b], self.s.bi[self.b]
        size = 0.01
        for k in range(bf.shape[0]):
            free = bi[k, layout.BSTATE] == layout.FREE
            body = self.blocks[k]
            if free and body is None:
                body = pymunk.Body(BLOCK_MASS, float("inf"))
                body.position = (float(bf[k, 0]), float(bf[k, 1]))
                shape = pymunk.Poly.create_box(body, (size, size))
                shape.elasticity, shape.friction = 0.0, 0.0
                self.space.add(body, shape)
                self.blocks[k] = body
            elif not free and body is not None:
                self.space.remove(body, *body.shapes)
                self.blocks[k] = None

    def _stop(self):
        for body in self.robots:
            body.velocity = (0.0, 0.0)
        for body in self.blocks:
            if body is not None:
                body.velocity = (0.0, 0.0)

    def step(self, t: int, behaviour, switches, stats):
        s, b = self.s, self.b
        rf = s.rf[b]
        old = rf[:, [layout.X, layout.Y]].copy()
        before_contacts(rf, s.ri[b], s.bf[b], s.bi[b], s.btype, self.cfg, self.weights, s.keys[b], t, self.si,
                        self.sf, self.outputs, self.actions, Tally(behaviour, switches, stats), s.assembly(self.rule, b))
        self._contacts_and_settle(old, stats)

    # -- the iteration in halves, for controllers that run elsewhere (gacc_ros.nodes.world_node) --
    def sense(self, t: int) -> np.ndarray:
        """The sensing part of step(t): the network inputs (n, 16), 8 IR then 8 light (a view)."""
        s, b = self.s, self.b
        sense_only(s.rf[b], s.ri[b], s.bf[b], s.bi[b], s.btype, self.cfg, self.si, self.sf)
        return self.sf[: s.rf.shape[1], :16]

    def apply(self, t: int, outputs: np.ndarray, actions: np.ndarray, behaviour, switches, stats,
              skip: np.ndarray | None = None) -> None:
        """The rest of step(t) after sense(t), with the controllers' outputs (n, 4) and actions (n,).

        sense(t) + apply(t, ...) with the outputs decide() would give is exactly step(t).
        skip (n,) bool: robots without a command this step; they do nothing (their pose,
        heading, last action, switch and behaviour counts are left as they were), though
        contacts may still push them.
        """
        s, b = self.s, self.b
        rf, ri = s.rf[b], s.ri[b]
        self.outputs[:] = outputs
        self.actions[:] = actions
        old = rf[:, [layout.X, layout.Y]].copy()
        saved = None
        if skip is not None and skip.any():
            idx = np.flatnonzero(skip)
            saved = (idx, rf[idx].copy(), ri[idx].copy(), behaviour[idx].copy(), switches[idx].copy())
            self.outputs[idx] = (0.5, 0.5, 0.0, 0.0)  # a zero move: touches no block, no setting
            self.actions[idx] = 0
        act_only(rf, ri, s.bf[b], s.bi[b], s.btype, self.cfg, self.si, self.outputs, self.actions,
                 Tally(behaviour, switches, stats), t)
        if saved is not None:
            idx, rf_i, ri_i, beh_i, sw_i = saved
            rf[idx], ri[idx], behaviour[idx], switches[idx] = rf_i, ri_i, beh_i, sw_i
        self._contacts_and_settle(old, stats)

    def _contacts_and_settle(self, old: np.ndarray, stats) -> None:
        s, b = self.s, self.b
        rf = s.rf[b]
        self._sync_blocks()
        for i, body in enumerate(self.robots):
            body.velocity = ((rf[i, layout.X] - old[i, 0]) / self.dt, (rf[i, layout.Y] - old[i, 1]) / self.dt)
        self.space.step(self.dt)  # the move
        self._stop()
        self.space.step(self.dt)  # pushes overlaps apart; moves nothing when there is no contact
        self._stop()
        for i, body in enumerate(self.robots):
            rf[i, layout.X], rf[i, layout.Y] = body.position
        for k, body in enumerate(self.blocks):
            if body is not None:
                s.bf[b, k] = body.position
        after_contacts(rf, s.ri[b], s.bf[b], s.bi[b], s.btype, self.cfg, s.assembly(self.rule, b), stats)
        self._sync_blocks()


def run_epoch(state: WorldState, cfg, rule, params, weights, iterations: int, behaviour, switches,
              record: bool = False) -> tuple[np.ndarray, Recording]:
    """The pymunk counterpart of world.batch.run_epoch, with the same outputs. It takes the
    parameter dict (pymunk builds bodies from it) where the batch world takes its number of
    contact passes."""
    B, n, Q = state.shape
    stats = layout.empty_stats(B)
    rec = Recording.empty(B, iterations, n, Q, record)
    for b in range(B):
        world = PymunkWorld(state, b, cfg, rule, params, weights[b])
        if record:
            _snapshot(rec, b, 0, state, 0)
        for t in range(iterations):
            world.step(t, behaviour[b], switches[b], stats[b])
            if record:
                rec.actions[b, t] = world.actions
                rec.outputs[b, t] = world.outputs
                rec.inputs[b, t] = world.sf
                _snapshot(rec, b, t + 1, state, int(stats[b, layout.ST_PLACED]))
    return stats, rec


def _snapshot(rec: Recording, b: int, t: int, s: WorldState, placed: int):
    rec.pose[b, t] = s.rf[b][:, [layout.X, layout.Y, layout.HEADING]]
    rec.setting[b, t] = s.ri[b, :, layout.SETTING]
    rec.carrying[b, t] = s.ri[b, :, layout.CARRY]
    rec.blocks[b, t, :, :2] = s.bf[b]
    rec.blocks[b, t, :, 2] = s.bi[b, :, layout.BSTATE]
    rec.blocks[b, t, :, 3] = s.bi[b, :, layout.BSTRUCT]
    rec.placed[b, t] = placed
