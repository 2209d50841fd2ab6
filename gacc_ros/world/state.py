"""World state of B worlds as batch-first arrays, and the random start of an epoch (3.1)."""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from gacc_ros.core import layout


# Named groups of arrays the compiled world takes (numba reads a NamedTuple's fields by name at
# no cost), each either one world's arrays or B worlds' batch-first.
class Assembly(NamedTuple):
    """The structures under construction and the rule they are built by (3.2, task/assembly.py)."""

    cells: np.ndarray  # (K, S, 4) gx, gy, type, schema position
    sizes: np.ndarray  # (K,) blocks placed in each structure
    n_structures: np.ndarray  # (1,) structures started
    remaining: np.ndarray  # (2,) blocks of each type not yet placed
    rule: np.ndarray  # the environment's assembly rule table (shared by every world)


class Tally(NamedTuple):
    """What a lifetime counts as it goes, one world's or B worlds' (leading axis)."""

    behaviour: np.ndarray  # (n, 8) iterations in each behaviour category (actuators.B_*)
    switches: np.ndarray  # (n,) switches between activity periods (equation 1)
    stats: np.ndarray  # (NSTAT,) this epoch's statistics (layout.ST_*)


class Arrays(NamedTuple):
    """A WorldState's arrays as the compiled batch world takes them (B worlds)."""

    rf: np.ndarray
    ri: np.ndarray
    bf: np.ndarray
    bi: np.ndarray
    btype: np.ndarray
    assembly: Assembly  # batch-first, but for the shared rule
    keys: np.ndarray


@dataclasses.dataclass
class WorldState:
    """B worlds, n robots, Q blocks, K structures of at most S blocks (see core/layout.py)."""

    rf: np.ndarray  # (B, n, RF)
    ri: np.ndarray  # (B, n, RI)
    bf: np.ndarray  # (B, Q, 2)
    bi: np.ndarray  # (B, Q, BI)
    btype: np.ndarray  # (Q,)
    cells: np.ndarray  # (B, K, S, 4) gx, gy, type, schema position (task/assembly.py)
    sizes: np.ndarray  # (B, K)
    n_structures: np.ndarray  # (B, 1)
    remaining: np.ndarray  # (B, 2) blocks of each type not yet placed
    keys: np.ndarray  # (B,) uint64 random keys of the compiled controllers

    @property
    def shape(self) -> tuple[int, int, int]:
        return self.rf.shape[0], self.rf.shape[1], self.bf.shape[1]

    def assembly(self, rule: np.ndarray, b: int | None = None) -> Assembly:
        """World b's structures (all B worlds' with b None) and the environment's rule."""
        if b is None:
            return Assembly(self.cells, self.sizes, self.n_structures, self.remaining, rule)
        return Assembly(self.cells[b], self.sizes[b], self.n_structures[b], self.remaining[b], rule)

    def arrays(self, rule: np.ndarray) -> Arrays:
        return Arrays(self.rf, self.ri, self.bf, self.bi, self.btype, self.assembly(rule), self.keys)

    def copy(self) -> "WorldState":
        return WorldState(*(np.copy(getattr(self, f.name)) for f in dataclasses.fields(self)))

    def world(self, b: int, cfg: np.ndarray | None = None) -> dict:
        """A plain snapshot of world b (positions in metres) for rendering and messages; with the
        world's cfg, each structure as its blocks' world positions, else its abstract grid."""
        n_st = int(self.n_structures[b, 0])
        if cfg is None:
            structures = [self.cells[b, s, : self.sizes[b, s], :3].tolist() for s in range(n_st)]
        else:
            structures = [{"xy": self.structure_xy(b, s, cfg)} for s in range(n_st)]
        return {
            "robot_xy": self.rf[b, :, [layout.X, layout.Y]].T.copy(),
            "robot_heading": self.rf[b, :, layout.HEADING].copy(),
            "carrying": self.ri[b, :, layout.CARRY].copy(),
            "light_setting": self.ri[b, :, layout.SETTING].copy(),
            "block_xy": self.bf[b].copy(),
            "block_type": self.btype.copy(),
            "block_state": self.bi[b, :, layout.BSTATE].copy(),
            "structures": structures,
        }

    def structure_xy(self, b: int, s: int, cfg: np.ndarray) -> np.ndarray:
        """(k, 3) world x, y [m] and type of structure s's blocks in world b, in placement order:
        its site's centre plus its grid cells times the block size (world/actuators.settle)."""
        from gacc_ros.world.actuators import structure_anchor

        ax, ay = structure_anchor(s, self.cells.shape[1], cfg)
        c = self.cells[b, s, : self.sizes[b, s]]
        return np.column_stack([ax + c[:, 0] * cfg[layout.C_BLOCK], ay + c[:, 1] * cfg[layout.C_BLOCK], c[:, 2]]).astype(float)


def _spawn_box(rng, cfg, box):
    """Lower-left corner of a box of side `box` placed at random clear of the zone and walls."""
    L, lo, hi, margin = cfg[layout.C_L], cfg[layout.C_ZONE_LO], cfg[layout.C_ZONE_HI], cfg[layout.C_R]
    while True:
        c = rng.uniform(margin, L - margin - box, size=2)
        if c[0] + box < lo - margin or c[0] > hi + margin or c[1] + box < lo - margin or c[1] > hi + margin:
            return c


def _outside_zone(rng, count, cfg, margin, box):
    """Uniform positions outside the construction zone (3.1), or inside a spawn box
    (corner, side) that robots and blocks share (shaping tasks, I-11)."""
    L, lo, hi = cfg[layout.C_L], cfg[layout.C_ZONE_LO], cfg[layout.C_ZONE_HI]
    if box is not None:
        corner, side = box
        return corner + rng.uniform(0.0, side, size=(count, 2))
    out = np.empty((count, 2))
    filled = 0
    while filled < count:
        p = rng.uniform(margin, L - margin, size=(2 * (count - filled) + 4, 2))
        inside = (p[:, 0] > lo - margin) & (p[:, 0] < hi + margin) & (p[:, 1] > lo - margin) & (p[:, 1] < hi + margin)
        p = p[~inside][: count - filled]
        out[filled: filled + len(p)] = p
        filled += len(p)
    return out


def new_epoch(env, n: int, cfg: np.ndarray, seeds, epoch: int, kinds: np.ndarray) -> WorldState:
    """The start of epoch `epoch` for each seed: random robots, headings, IR values and blocks.

    World b depends only on (seeds[b], epoch), whatever else is in the batch (determinism).
    kinds (B, n): each robot's controller kind (layout.KIND_*).
    """
    B = len(seeds)
    Q = env.blocks
    rf = np.zeros((B, n, layout.RF))
    ri = np.zeros((B, n, layout.RI), dtype=np.int64)
    bf = np.zeros((B, max(Q, 1), 2))[:, :Q]
    bi = np.zeros((B, Q, layout.BI), dtype=np.int64)
    keys = np.zeros(B, dtype=np.uint64)
    R = cfg[layout.C_R]
    for b, seed in enumerate(seeds):
        rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(epoch)]))
        box = None if env.spawn_box is None else (_spawn_box(rng, cfg, env.spawn_box), env.spawn_box)
        rf[b, :, [layout.X, layout.Y]] = _outside_zone(rng, n, cfg, R, box).T
        rf[b, :, layout.HEADING] = rng.uniform(-np.pi, np.pi, n)
        rf[b, :, layout.IR:layout.IR + 8] = rng.uniform(0.0, 1.0, (n, 8))  # 3.3.2: IR starts random
        rf[b, :, layout.WANDER] = rng.uniform(-np.pi, np.pi, n)
        if Q:
            bf[b] = _outside_zone(rng, Q, cfg, cfg[layout.C_DELTA], box)
        keys[b] = rng.integers(0, 2**63, dtype=np.uint64)
        light = int(cfg[layout.C_INITIAL_LIGHT])
        ri[b, :, layout.SETTING] = rng.integers(layout.SETTING_A, layout.SETTING_B + 1, n) if light == 3 else light
        grip = int(cfg[layout.C_INITIAL_GRIP])
        ri[b, :, layout.GRIP] = rng.integers(layout.GRIP_A, layout.GRIP_B + 1, n) if grip == 3 else grip
    if cfg[layout.C_TYPE_CHOICE] > 0:  # one type choice (I-9a): the gripper starts at the light setting's width
        ri[:, :, layout.GRIP] = ri[:, :, layout.SETTING]
    ri[:, :, layout.CARRY] = -1
    ri[:, :, layout.PERIOD_LAST] = -1
    ri[:, :, layout.RELEASED] = -1
    ri[:, :, layout.KIND] = kinds
    bi[:, :, layout.BSTRUCT] = -1
    bi[:, :, layout.BDROPPER] = -1
    K, S = env.structures, env.structure_size
    remaining = np.tile(np.array([env.blocks_a, env.blocks_b], dtype=np.int64), (B, 1))
    return WorldState(rf, ri, np.ascontiguousarray(bf), bi, env.block_types(), np.zeros((B, K, S, 4), dtype=np.int64),
                      np.zeros((B, K), dtype=np.int64), np.zeros((B, 1), dtype=np.int64), remaining, keys)
