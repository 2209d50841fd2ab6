"""The world as a visualization_msgs/MarkerArray for RViz and Foxglove (frame `world`, metres).

Namespaces: arena (wall outline), zone (construction zone), blocks_a / blocks_b (free blocks by
type: A dim orange, B bright yellow), robots (discs, red when the last step was a fault),
headings (a line per robot), carried (blocks in grippers, drawn above their robot) and
structures (placed blocks in the zone, coloured by type).
"""

from __future__ import annotations

import math

import numpy as np

from gacc_ros.core import layout
from gacc_ros.io import drawing as D


def _color(rgba):
    from std_msgs.msg import ColorRGBA

    return ColorRGBA(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=float(rgba[3]))


def _point(x, y, z=0.0):
    from geometry_msgs.msg import Point

    return Point(x=float(x), y=float(y), z=float(z))


def build(state, b: int, cfg: np.ndarray, stamp, faults: np.ndarray | None = None, block_size: float = 0.01):
    """MarkerArray of world b of a WorldState at time `stamp` (builtin_interfaces/Time)."""
    from visualization_msgs.msg import Marker, MarkerArray

    L, lo, hi, R = cfg[layout.C_L], cfg[layout.C_ZONE_LO], cfg[layout.C_ZONE_HI], cfg[layout.C_R]
    arr = MarkerArray()

    def marker(ns, kind, mid=0):
        m = Marker(ns=ns, id=mid, type=kind, action=Marker.ADD)
        m.header.frame_id = D.FRAME
        m.header.stamp = stamp
        m.pose.orientation.w = 1.0
        return m

    m = marker("arena", Marker.LINE_STRIP)
    m.scale.x = D.ARENA_LINE
    m.points = [_point(0, 0), _point(L, 0), _point(L, L), _point(0, L), _point(0, 0)]
    m.color = _color(D.COLOR_ARENA)
    arr.markers.append(m)

    m = marker("zone", Marker.CUBE)
    m.pose.position = _point((lo + hi) / 2, (lo + hi) / 2, D.ZONE_Z)
    m.scale.x = m.scale.y = float(hi - lo)
    m.scale.z = D.ZONE_THICKNESS
    m.color = _color(D.COLOR_ZONE)
    arr.markers.append(m)

    bf, bi, btype = state.bf[b], state.bi[b], state.btype
    for ns, t, col in (("blocks_a", 0, D.COLOR_A), ("blocks_b", 1, D.COLOR_B)):
        m = marker(ns, Marker.CUBE_LIST)
        m.scale.x = m.scale.y = m.scale.z = float(block_size) * D.SHOWN_BLOCK
        m.color = _color(col)
        m.points = [_point(bf[k, 0], bf[k, 1], D.block_z(block_size)) for k in range(len(btype))
                    if btype[k] == t and bi[k, layout.BSTATE] == layout.FREE]
        arr.markers.append(m)

    rf, ri = state.rf[b], state.ri[b]
    n = rf.shape[0]
    m = marker("robots", Marker.SPHERE_LIST)
    m.scale.x = m.scale.y = 2 * float(R)
    m.scale.z = D.ROBOT_HEIGHT
    m.points = [_point(rf[i, layout.X], rf[i, layout.Y], D.ROBOT_Z) for i in range(n)]
    m.colors = [_color(D.COLOR_FAULT if faults is not None and faults[i] else D.COLOR_ROBOT) for i in range(n)]
    arr.markers.append(m)

    m = marker("headings", Marker.LINE_LIST)
    m.scale.x = D.HEADING_LINE
    m.color = _color(D.COLOR_HEADING)
    for i in range(n):
        x, y, h = rf[i, layout.X], rf[i, layout.Y], rf[i, layout.HEADING]
        m.points += [_point(x, y, D.HEADING_Z), _point(x + D.HEADING_LENGTH * R * math.cos(h),
                                                       y + D.HEADING_LENGTH * R * math.sin(h), D.HEADING_Z)]
    arr.markers.append(m)

    m = marker("carried", Marker.CUBE_LIST)
    m.scale.x = m.scale.y = m.scale.z = float(block_size) * D.SHOWN_BLOCK
    for i in range(n):
        k = ri[i, layout.CARRY]
        if k >= 0:
            m.points.append(_point(rf[i, layout.X], rf[i, layout.Y], D.CARRIED_Z))
            m.colors.append(_color(D.COLOR_A if btype[k] == 0 else D.COLOR_B))
    arr.markers.append(m)

    m = marker("structures", Marker.CUBE_LIST)
    m.scale.x = m.scale.y = m.scale.z = float(block_size)  # to scale: placed blocks sit on their grid, face to face
    for k in range(len(btype)):
        if bi[k, layout.BSTATE] == layout.PLACED:
            m.points.append(_point(bf[k, 0], bf[k, 1], D.block_z(block_size)))
            m.colors.append(_color(D.COLOR_A if btype[k] == 0 else D.COLOR_B))
    arr.markers.append(m)
    return arr


def state_at(rec, b: int, t: int, btype: np.ndarray):
    """World b of a Recording (gacc_ros.world.batch) after t iterations, shaped like a WorldState
    for `build` (only the fields it reads)."""
    from types import SimpleNamespace

    n, Q = rec.pose.shape[2], rec.blocks.shape[2]
    rf = np.zeros((1, n, layout.RF))
    rf[0, :, [layout.X, layout.Y, layout.HEADING]] = rec.pose[b, t].T
    ri = np.zeros((1, n, layout.RI), dtype=np.int64)
    ri[0, :, layout.CARRY] = rec.carrying[b, t]
    bi = np.zeros((1, Q, layout.BI), dtype=np.int64)
    bi[0, :, layout.BSTATE] = rec.blocks[b, t, :, 2]
    return SimpleNamespace(rf=rf, ri=ri, bf=rec.blocks[b, t, None, :, :2], bi=bi, btype=btype)
