"""How the world is drawn, stated once: the scene description its three drawings derive from,
io/markers.py (a visualization_msgs/MarkerArray for RViz, one world state or a batch of them
as arrays for the recorder's batch encoder) and view/scene.py (a Foxglove SceneUpdate).
Frame `world`, metres, REP 103; heights are above the floor (z = 0).

The scene is its parts (`parts`, in the markers' order): each a marker namespace, which is also
the scene's entity id (the robots are one entity each there, `robot_<i>`, holding the disc,
its heading and the block it carries), how it is drawn, its size, height and colour, all from
the arena's geometry (Table 1). `draw` places the parts' elements for a batch of world states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gacc_ros import params as P
from gacc_ros.core import layout

FRAME = "world"
COLOR_A = (1.0, 0.55, 0.0, 1.0)  # type A blocks: dim orange
COLOR_B = (1.0, 0.95, 0.2, 1.0)  # type B blocks: bright yellow
COLOR_ROBOT = (0.2, 0.45, 0.9, 0.9)
COLOR_FAULT = (0.9, 0.1, 0.1, 0.9)  # a robot whose last step had no valid command
COLOR_ARENA = (0.8, 0.8, 0.8, 1.0)
COLOR_ZONE = (0.3, 0.8, 0.3, 0.35)
COLOR_HEADING = (0.0, 0.0, 0.0, 1.0)
NO_COLOR = (0.0, 0.0, 0.0, 0.0)  # a part coloured per element leaves its own colour unset

ARENA_LINE = 0.02  # the wall outline's width
ZONE_Z, ZONE_THICKNESS = -0.001, 0.001  # a thin slab just below the floor
ROBOT_Z, ROBOT_HEIGHT = 0.005, 0.01  # a disc of the robot's radius
HEADING_Z, HEADING_LINE = 0.012, 0.005
HEADING_LENGTH = 1.5  # robot radii
ARROW_SHAFT, ARROW_HEAD = 0.2, 0.5  # the scene's heading arrow: shaft diameter, head length and diameter [radii]
CARRIED_Z = 0.03  # a carried block, above its robot
SHOWN_BLOCK = 4.0  # free and carried blocks drawn this many times their side: 1 cm is not seen in a 10 m arena

# visualization_msgs/Marker types (tests/test_drawing.py checks them against the message's)
CUBE, LINE_STRIP, LINE_LIST, CUBE_LIST, SPHERE_LIST = 1, 4, 5, 6, 7


def block_z(block_size: float) -> float:
    """The height free and placed blocks are drawn at."""
    return block_size * 2


@dataclass(frozen=True)
class Geometry:
    """The fixed parts of the arena [m], from the run's parameters (Table 1)."""

    arena: float
    zone_lo: float
    zone_hi: float
    robot_radius: float
    block_size: float

    @classmethod
    def of(cls, params: dict | None) -> "Geometry":
        """From a run's parameters (a bag's /gacc/run, an evolve command); defaults where absent."""
        full = P.recorded(params or {}, "the run's parameters")
        return cls.of_cfg(layout.make_cfg(full), full["block_size"])

    @classmethod
    def of_cfg(cls, cfg, block_size: float) -> "Geometry":
        """From a world's configuration row (core.layout.make_cfg) and the blocks' side."""
        return cls(float(cfg[layout.C_L]), float(cfg[layout.C_ZONE_LO]), float(cfg[layout.C_ZONE_HI]),
                   float(cfg[layout.C_R]), float(block_size))


@dataclass(frozen=True)
class Part:
    """One thing drawn: name (marker namespace, scene entity id), marker (how RViz draws it: a
    Marker type), scale (the marker's x, y, z size [m]), colour (None: one per element), z (the
    height of its elements [m]) and position (where a part without elements sits: the zone)."""

    name: str
    marker: int
    scale: tuple
    color: tuple | None
    z: float
    position: tuple = (0.0, 0.0, 0.0)


def parts(g: Geometry) -> tuple[Part, ...]:
    """The scene's parts, in the markers' order."""
    shown, side, R = g.block_size * SHOWN_BLOCK, g.block_size, g.robot_radius
    zone, centre, bz = g.zone_hi - g.zone_lo, (g.zone_lo + g.zone_hi) / 2, block_z(g.block_size)
    return (Part("arena", LINE_STRIP, (ARENA_LINE, 0.0, 0.0), COLOR_ARENA, 0.0),
            Part("zone", CUBE, (zone, zone, ZONE_THICKNESS), COLOR_ZONE, ZONE_Z, (centre, centre, ZONE_Z)),
            Part("blocks_a", CUBE_LIST, (shown,) * 3, COLOR_A, bz),
            Part("blocks_b", CUBE_LIST, (shown,) * 3, COLOR_B, bz),
            Part("robots", SPHERE_LIST, (2 * R, 2 * R, ROBOT_HEIGHT), None, ROBOT_Z),
            Part("headings", LINE_LIST, (HEADING_LINE, 0.0, 0.0), COLOR_HEADING, HEADING_Z),
            Part("carried", CUBE_LIST, (shown,) * 3, None, CARRIED_Z),
            Part("structures", CUBE_LIST, (side,) * 3, None, bz))  # to scale: placed blocks sit face to face


def part(g: Geometry, name: str) -> Part:
    return next(p for p in parts(g) if p.name == name)


def arena_corners(side: float) -> list[tuple[float, float]]:
    """The wall outline's corners, counter-clockwise from the origin."""
    return [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side)]


def type_color(block_type) -> tuple:
    """The colour of a block of type 0 (A) or 1 (B)."""
    return COLOR_A if block_type == 0 else COLOR_B


def robot_color(fault: bool) -> tuple:
    return COLOR_FAULT if fault else COLOR_ROBOT


def _first(mask: np.ndarray, count: int) -> np.ndarray:
    """Per row of mask (G, m), the indices of its first `count` True entries, in order."""
    return np.argsort(~mask, axis=1, kind="stable")[:, :count]


def counts(carrying: np.ndarray, state: np.ndarray, btype: np.ndarray) -> np.ndarray:
    """(G, 4) elements per world state of the parts whose count varies: free A blocks, free B
    blocks, carried blocks, placed blocks. `draw` takes states of equal counts."""
    free = state == layout.FREE
    return np.stack([(free & (btype == 0)).sum(1), (free & (btype == 1)).sum(1), (carrying >= 0).sum(1),
                     (state == layout.PLACED).sum(1)], axis=1)


def draw(g: Geometry, pose: np.ndarray, carrying: np.ndarray, blocks: np.ndarray, btype: np.ndarray,
         faults: np.ndarray | None = None) -> dict:
    """The elements of each part (by name) in G world states of equal `counts`: (x (G, k), y (G, k),
    colours (G, k, 4) or None where the part has one colour), drawn at the part's z. pose (G, n,
    3) x, y, heading; carrying (G, n) the block each robot carries (-1: none); blocks (G, Q, 3)
    x, y, state (core.layout FREE, CARRIED, PLACED); btype (Q,) 0 or 1; faults (G, n) bool or None."""
    G, n = pose.shape[:2]
    state = blocks[:, :, 2].astype(np.int64)
    free_a, free_b, held, placed = counts(carrying, state, btype)[0].tolist() if G else (0, 0, 0, 0)
    rows = np.arange(G)[:, None]
    free = state == layout.FREE

    def blocks_of(mask, count):
        k = _first(mask, count)
        return blocks[rows, k, 0], blocks[rows, k, 1], k
    x, y = pose[:, :, 0], pose[:, :, 1]
    heading = pose[:, :, 2].ravel().tolist()  # math's, as the markers were always drawn
    cos = np.fromiter(map(math.cos, heading), float, len(heading)).reshape(G, n)
    sin = np.fromiter(map(math.sin, heading), float, len(heading)).reshape(G, n)
    lines = np.empty((2, G, n, 2))  # x, y of each robot's line: from its centre ahead
    lines[0, :, :, 0], lines[1, :, :, 0] = x, y
    lines[0, :, :, 1] = x + HEADING_LENGTH * g.robot_radius * cos
    lines[1, :, :, 1] = y + HEADING_LENGTH * g.robot_radius * sin
    carrier = _first(carrying >= 0, held)
    colors = np.array([COLOR_A, COLOR_B])
    sx, sy, ip = blocks_of(state == layout.PLACED, placed)
    corners = np.array(arena_corners(g.arena) + arena_corners(g.arena)[:1])
    fault = np.zeros((G, n), bool) if faults is None else np.broadcast_to(faults, (G, n))
    return {"arena": (np.broadcast_to(corners[:, 0], (G, 5)), np.broadcast_to(corners[:, 1], (G, 5)), None),
            "zone": (np.zeros((G, 0)), np.zeros((G, 0)), None),
            "blocks_a": blocks_of(free & (btype == 0), free_a)[:2] + (None,),
            "blocks_b": blocks_of(free & (btype == 1), free_b)[:2] + (None,),
            "robots": (x, y, np.where(fault[..., None], COLOR_FAULT, COLOR_ROBOT)),
            "headings": (lines[0].reshape(G, 2 * n), lines[1].reshape(G, 2 * n), None),
            "carried": (x[rows, carrier], y[rows, carrier],
                        colors[(btype[np.maximum(carrying[rows, carrier], 0)] != 0).astype(int)]),
            "structures": (sx, sy, colors[(btype[ip] != 0).astype(int)])}
