"""A gacc_msgs/WorldState as a Foxglove SceneUpdate: what the 3D panel draws (paper 3.1, 3.2).

Drawn from the scene description (io/drawing.py), as the markers are: an entity per part,
all in frame `world` (metres, REP 103), replaced whole by every update: `arena`, `zone`,
`blocks_a` / `blocks_b` (free blocks by type) and `structures` (placed blocks), and one
entity `robot_<i>` per robot: a disc of its radius with a heading arrow, red after a step
without a valid command, with the block it carries drawn above it.
"""

from __future__ import annotations

import math

from gacc_ros.io import drawing as D
from gacc_ros.io.drawing import Geometry

__all__ = ["FRAME", "Geometry", "scene_update"]

FRAME = D.FRAME
TYPE_A, TYPE_B = 1, 2  # BlockState.TYPE_*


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
    return D.type_color(0 if block_type == TYPE_A else 1)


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
    look = {p.name: p for p in D.parts(g)}
    _check_finite(state)

    def entity(eid: str, **primitives):
        return m.SceneEntity(timestamp=stamp, frame_id=FRAME, id=eid, **primitives)

    wall = look["arena"]
    corners = [m.Point3(x=float(x), y=float(y), z=wall.z) for x, y in D.arena_corners(g.arena)]
    arena = entity("arena", lines=[m.LinePrimitive(type=m.LinePrimitiveLineType.LineLoop, points=corners,
                                                   thickness=wall.scale[0], color=_color(m, wall.color))])
    zone = look["zone"]
    zone = entity("zone", cubes=[m.CubePrimitive(pose=_pose(m, *zone.position),
                                                 size=m.Vector3(x=zone.scale[0], y=zone.scale[1], z=zone.scale[2]),
                                                 color=_color(m, zone.color))])
    free = {TYPE_A: [], TYPE_B: []}
    placed = []
    for b in state.blocks:
        if b.placed:
            p = look["structures"]
            placed.append(_cube(m, b.pose.x, b.pose.y, p.z, p.scale[0], _block_color(b.type)))
        elif b.carried_by < 0:
            p = look["blocks_a" if b.type == TYPE_A else "blocks_b"]
            free.setdefault(int(b.type), []).append(_cube(m, b.pose.x, b.pose.y, p.z, p.scale[0],
                                                          _block_color(b.type)))
    entities = [arena, zone, entity("blocks_a", cubes=free[TYPE_A]), entity("blocks_b", cubes=free[TYPE_B]),
                entity("structures", cubes=placed)]
    types = {b.block_id: int(b.type) for b in state.blocks}
    for r in state.robots:
        entities.append(entity(f"robot_{r.robot_id}", **_robot(m, r, g, look, types)))
    return m.SceneUpdate(entities=entities)


def _robot(m, r, g: Geometry, look: dict, types: dict) -> dict:
    """A robot's primitives (its disc, heading arrow and carried block) and metadata."""
    x, y, h = r.pose.x, r.pose.y, r.pose.theta
    R, disc, line, held = g.robot_radius, look["robots"], look["headings"], look["carried"]
    body = m.CylinderPrimitive(pose=_pose(m, x, y, disc.z, h), size=m.Vector3(x=disc.scale[0], y=disc.scale[1],
                                                                               z=disc.scale[2]),
                               bottom_scale=1.0, top_scale=1.0,  # a disc: the defaults (0) draw nothing
                               color=_color(m, D.robot_color(r.fault)))
    heading = m.ArrowPrimitive(pose=_pose(m, x, y, line.z, h), shaft_length=D.HEADING_LENGTH * R,
                               shaft_diameter=D.ARROW_SHAFT * R, head_length=D.ARROW_HEAD * R,
                               head_diameter=D.ARROW_HEAD * R, color=_color(m, line.color))
    carried = ([_cube(m, x, y, held.z, held.scale[0], _block_color(types.get(r.carried_block, TYPE_A)))]
               if r.carried_block >= 0 else [])
    return {"cylinders": [body], "arrows": [heading], "cubes": carried,
            "metadata": [m.KeyValuePair(key="carried_block", value=str(r.carried_block)),
                         m.KeyValuePair(key="last_action", value=str(r.last_action))]}
