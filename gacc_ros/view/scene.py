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
from gacc_ros.io import drawing as D

FRAME = D.FRAME
TYPE_A, TYPE_B = 1, 2  # BlockState.TYPE_*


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
    return D.COLOR_A if block_type == TYPE_A else D.COLOR_B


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
                                                   thickness=D.ARENA_LINE, color=_color(m, D.COLOR_ARENA))])
    side = g.zone_hi - g.zone_lo
    centre = (g.zone_lo + g.zone_hi) / 2
    zone = entity("zone", cubes=[m.CubePrimitive(pose=_pose(m, centre, centre, D.ZONE_Z),
                                                 size=m.Vector3(x=side, y=side, z=D.ZONE_THICKNESS),
                                                 color=_color(m, D.COLOR_ZONE))])
    types = {b.block_id: int(b.type) for b in state.blocks}
    shown, block_z = g.block_size * D.SHOWN_BLOCK, D.block_z(g.block_size)
    free = {TYPE_A: [], TYPE_B: []}
    placed = []
    for b in state.blocks:
        if b.placed:
            placed.append(_cube(m, b.pose.x, b.pose.y, block_z, g.block_size, _block_color(b.type)))
        elif b.carried_by < 0:
            free.setdefault(int(b.type), []).append(_cube(m, b.pose.x, b.pose.y, block_z, shown,
                                                          _block_color(b.type)))
    entities = [arena, zone,
                entity("blocks_a", cubes=free[TYPE_A]), entity("blocks_b", cubes=free[TYPE_B]),
                entity("structures", cubes=placed)]
    R = g.robot_radius
    for r in state.robots:
        x, y, h = r.pose.x, r.pose.y, r.pose.theta
        body = m.CylinderPrimitive(pose=_pose(m, x, y, D.ROBOT_Z, h), size=m.Vector3(x=2 * R, y=2 * R, z=D.ROBOT_HEIGHT),
                                   bottom_scale=1.0, top_scale=1.0,  # a disc: the defaults (0) draw nothing
                                   color=_color(m, D.COLOR_FAULT if r.fault else D.COLOR_ROBOT))
        heading = m.ArrowPrimitive(pose=_pose(m, x, y, D.HEADING_Z, h), shaft_length=D.HEADING_LENGTH * R,
                                   shaft_diameter=0.2 * R,
                                   head_length=0.5 * R, head_diameter=0.5 * R, color=_color(m, D.COLOR_HEADING))
        carried = ([_cube(m, x, y, D.CARRIED_Z, shown, _block_color(types.get(r.carried_block, TYPE_A)))]
                   if r.carried_block >= 0 else [])
        entities.append(entity(f"robot_{r.robot_id}", cylinders=[body], arrows=[heading], cubes=carried,
                               metadata=[m.KeyValuePair(key="carried_block", value=str(r.carried_block)),
                                         m.KeyValuePair(key="last_action", value=str(r.last_action))]))
    return m.SceneUpdate(entities=entities)

