"""A gacc_msgs/WorldState as a Foxglove SceneUpdate: what the 3D panel draws (paper 3.1, 3.2).

Entities, all in frame `world` (metres, REP 103), replaced whole by every update:
`arena` (the wall outline), `zone` (the construction zone), `robot_<i>` (a disc of the robot's
radius with a heading arrow, red after a step without a valid command, with the block it
carries drawn above it), `blocks_a` / `blocks_b` (free blocks by type, the colours of
io/markers.py) and `structures` (placed blocks, to scale). Free and carried blocks are drawn
four times their side, as the markers do, or a 1 cm block would not be seen in a 10 m arena.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gacc_ros import params as P
from gacc_ros.core import layout
from gacc_ros.io import markers

FRAME = markers.FRAME
TYPE_A, TYPE_B = 1, 2  # BlockState.TYPE_*
SHOWN_BLOCK = 4.0  # free and carried blocks drawn this many times their side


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
        cfg = layout.make_cfg(full)
        return cls(float(cfg[layout.C_L]), float(cfg[layout.C_ZONE_LO]), float(cfg[layout.C_ZONE_HI]),
                   float(cfg[layout.C_R]), float(full["block_size"]))


def _fx():
    from foxglove import messages

    return messages


def _color(m, rgba) -> object:
    return m.Color(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=float(rgba[3]))


def _pose(m, x: float, y: float, z: float, yaw: float = 0.0):
    return m.Pose(position=m.Vector3(x=float(x), y=float(y), z=float(z)),
                  orientation=m.Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)))


def _cube(m, x, y, z, side, rgba):
    return m.CubePrimitive(pose=_pose(m, x, y, z), size=m.Vector3(x=side, y=side, z=side), color=_color(m, rgba))


def _block_color(block_type: int):
    return markers.COLOR_A if block_type == TYPE_A else markers.COLOR_B


def _timestamp(m, t_ns: int):
    return m.Timestamp(sec=int(t_ns // 1_000_000_000), nsec=int(t_ns % 1_000_000_000))


def _check_finite(state) -> None:
    """Every pose a number: a NaN or infinite one is no state the world gives (ValueError)."""
    import math

    for kind, items in (("robot", state.robots), ("block", state.blocks)):
        for k, item in enumerate(items):
            pose = item.pose
            if not all(math.isfinite(v) for v in (pose.x, pose.y, getattr(pose, "theta", 0.0))):
                raise ValueError(f"{kind} {k}'s pose ({pose.x}, {pose.y}) is not finite")


def scene_update(state, geometry: Geometry, t_ns: int):
    """The SceneUpdate of one decoded WorldState (any object with its field names) at t_ns."""
    m = _fx()
    stamp = _timestamp(m, t_ns)
    g = geometry
    _check_finite(state)

    def entity(eid: str, **primitives):
        return m.SceneEntity(timestamp=stamp, frame_id=FRAME, id=eid, **primitives)

    L = g.arena
    corners = [m.Point3(x=float(x), y=float(y), z=0.0) for x, y in ((0, 0), (L, 0), (L, L), (0, L))]
    arena = entity("arena", lines=[m.LinePrimitive(type=m.LinePrimitiveLineType.LineLoop, points=corners,
                                                   thickness=0.02, color=_color(m, (0.8, 0.8, 0.8, 1.0)))])
    side = g.zone_hi - g.zone_lo
    centre = (g.zone_lo + g.zone_hi) / 2
    zone = entity("zone", cubes=[m.CubePrimitive(pose=_pose(m, centre, centre, -0.001),
                                                 size=m.Vector3(x=side, y=side, z=0.001),
                                                 color=_color(m, (0.3, 0.8, 0.3, 0.35)))])
    types = {b.block_id: int(b.type) for b in state.blocks}
    shown = g.block_size * SHOWN_BLOCK
    free = {TYPE_A: [], TYPE_B: []}
    placed = []
    for b in state.blocks:
        if b.placed:
            placed.append(_cube(m, b.pose.x, b.pose.y, 2 * g.block_size, g.block_size, _block_color(b.type)))
        elif b.carried_by < 0:
            free.setdefault(int(b.type), []).append(_cube(m, b.pose.x, b.pose.y, 2 * g.block_size, shown,
                                                          _block_color(b.type)))
    entities = [arena, zone,
                entity("blocks_a", cubes=free[TYPE_A]), entity("blocks_b", cubes=free[TYPE_B]),
                entity("structures", cubes=placed)]
    R = g.robot_radius
    for r in state.robots:
        x, y, h = r.pose.x, r.pose.y, r.pose.theta
        body = m.CylinderPrimitive(pose=_pose(m, x, y, 0.005, h), size=m.Vector3(x=2 * R, y=2 * R, z=0.01),
                                   bottom_scale=1.0, top_scale=1.0,  # a disc: the defaults (0) draw nothing
                                   color=_color(m, markers.COLOR_FAULT if r.fault else markers.COLOR_ROBOT))
        heading = m.ArrowPrimitive(pose=_pose(m, x, y, 0.012, h), shaft_length=1.5 * R, shaft_diameter=0.2 * R,
                                   head_length=0.5 * R, head_diameter=0.5 * R, color=_color(m, (0, 0, 0, 1)))
        carried = ([_cube(m, x, y, 0.03, shown, _block_color(types.get(r.carried_block, TYPE_A)))]
                   if r.carried_block >= 0 else [])
        entities.append(entity(f"robot_{r.robot_id}", cylinders=[body], arrows=[heading], cubes=carried,
                               metadata=[m.KeyValuePair(key="carried_block", value=str(r.carried_block)),
                                         m.KeyValuePair(key="last_action", value=str(r.last_action))]))
    return m.SceneUpdate(entities=entities)

