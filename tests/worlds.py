"""Small hand-built worlds for rule tests: one world, robots and blocks where we put them."""

from __future__ import annotations

import numpy as np

from gacc_ros import params as P
from gacc_ros.task import environments
from gacc_ros.core import layout as F
from gacc_ros.world.state import new_epoch
from gacc_ros.world.state import Tally
from gacc_ros.world.step import after_contacts


class Bench:
    """One world with robots at `robots` (n, 2) and blocks at `blocks` (Q, 2) of `types`."""

    def __init__(self, robots, blocks=(), types=(), env="1", **overrides):
        # hand-built worlds start every robot on A unless a test says otherwise (I-7a's default is random)
        self.params = P.merge(P.defaults(), {"initial_light": 1, **overrides})
        self.cfg = F.make_cfg(self.params)
        base = environments.get(env)
        self.env = base
        robots = np.asarray(robots, dtype=float).reshape(-1, 2)
        n = len(robots)
        self.s = new_epoch(base, n, self.cfg, [0], 0, np.zeros((1, n), dtype=np.int64))
        Q = len(blocks)
        self.s.bf = np.asarray(blocks, dtype=float).reshape(1, Q, 2).copy()
        self.s.bi = np.zeros((1, Q, F.BI), dtype=np.int64)
        self.s.bi[0, :, F.BSTRUCT] = -1
        self.s.bi[0, :, F.BDROPPER] = -1
        self.s.btype = np.asarray(types, dtype=np.int64).reshape(Q)
        self.s.remaining[0] = [int((self.s.btype == 0).sum()), int((self.s.btype == 1).sum())]
        self.s.rf[0, :, F.X] = robots[:, 0]
        self.s.rf[0, :, F.Y] = robots[:, 1]
        self.s.rf[0, :, F.HEADING] = 0.0
        self.behaviour = np.zeros((n, 8), dtype=np.int64)
        self.switches = np.zeros(n, dtype=np.int64)
        self.stats = F.empty_stats()
        self.t = 0

    @property
    def rf(self):
        return self.s.rf[0]

    @property
    def ri(self):
        return self.s.ri[0]

    def step(self, outputs, settle=True):
        """Act on the given (n, 4) motor outputs (the controllers are bypassed), then settle."""
        from gacc_ros.world import actuators

        outputs = np.asarray(outputs, dtype=float).reshape(-1, 4)
        actions = outputs.argmax(axis=1).astype(np.int64)
        s = self.s
        _, _, bh, bn, _, _ = self._grids()
        actuators.act(s.rf[0], s.ri[0], s.bf[0], s.bi[0], s.btype, self.cfg, outputs, actions,
                      Tally(self.behaviour, self.switches, self.stats), self.t, bh, bn)
        if settle:
            after_contacts(s.rf[0], s.ri[0], s.bf[0], s.bi[0], s.btype, self.cfg, s.assembly(self.env.rule, 0),
                           self.stats)
        self.t += 1
        return actions

    def _grids(self):
        from gacc_ros.world import grid

        s, cfg = self.s, self.cfg
        n, Q = s.rf.shape[1], s.bf.shape[1]
        g = int(cfg[F.C_GRID])
        rh, rn = np.zeros(g * g, dtype=np.int64), np.zeros(n, dtype=np.int64)
        bh, bn = np.zeros(g * g, dtype=np.int64), np.zeros(max(Q, 1), dtype=np.int64)[:Q]
        ph, pn = np.zeros(2 * g * g + 1, dtype=np.int64), np.zeros(max(Q, 1), dtype=np.int64)[:Q]
        grid.build(s.rf[0, :, F.X], s.rf[0, :, F.Y], cfg[F.C_CELL], g, rh, rn, np.zeros(n, dtype=np.int64))
        grid.build_where(s.bf[0, :, 0], s.bf[0, :, 1], s.bi[0, :, F.BSTATE], F.FREE, cfg[F.C_CELL], g, bh, bn)
        grid.build_by_type(s.bf[0, :, 0], s.bf[0, :, 1], s.bi[0, :, F.BSTATE], F.PLACED, s.btype, cfg[F.C_CELL], g,
                           ph, pn)
        return rh, rn, bh, bn, ph, pn

    def sense(self):
        """Network inputs (n, 16) of the current state."""
        from gacc_ros.world import sensors

        s, cfg = self.s, self.cfg
        rh, rn, bh, bn, ph, pn = self._grids()
        inputs = np.zeros((s.rf.shape[1], 16))
        sensors.sense(s.rf[0], s.ri[0], s.bf[0], s.bi[0], s.btype, cfg, rh, rn, bh, bn, ph, pn, inputs)
        return inputs
