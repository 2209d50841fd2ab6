"""The world as a visualization_msgs/MarkerArray for RViz and Foxglove (frame `world`, metres),
drawn from the scene description (io/drawing.py): one marker per part, its namespace the part's
name: arena (wall outline), zone (construction zone), blocks_a / blocks_b (free blocks by
type), robots (discs, red when the last step was a fault), headings (a line per robot), carried
(blocks in grippers, drawn above their robot) and structures (placed blocks in the zone).

`build` makes the rclpy message of one world state; `array_fields` states the same messages
for a batch of world states as a cdr.Layout shape and its values, which the recorder encodes
without a Python message (recording/batch_encode.py).
"""

from __future__ import annotations

import numpy as np

from gacc_ros.core import layout
from gacc_ros.io import drawing as D


def _color(rgba):
    from std_msgs.msg import ColorRGBA

    return ColorRGBA(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=float(rgba[3]))


def _world(state, b: int) -> tuple:
    """(pose (1, n, 3), carrying (1, n), blocks (1, Q, 3)) of world b of a WorldState, as D.draw takes them."""
    rf, bf = state.rf[b], state.bf[b]
    pose = rf[None, :, [layout.X, layout.Y, layout.HEADING]]
    blocks = np.concatenate([bf[None, :, :2], state.bi[b][None, :, layout.BSTATE, None]], axis=2)
    return pose, state.ri[b][None, :, layout.CARRY], blocks


def build(state, b: int, cfg: np.ndarray, stamp, faults: np.ndarray | None = None, block_size: float = 0.01):
    """MarkerArray of world b of a WorldState at time `stamp` (builtin_interfaces/Time)."""
    from geometry_msgs.msg import Point
    from visualization_msgs.msg import Marker, MarkerArray

    g = D.Geometry.of_cfg(cfg, block_size)
    pose, carrying, blocks = _world(state, b)
    drawn = D.draw(g, pose, carrying, blocks, state.btype, None if faults is None else np.asarray(faults)[None])
    arr = MarkerArray()
    for part in D.parts(g):
        x, y, colors = drawn[part.name]
        m = Marker(ns=part.name, id=0, type=part.marker, action=Marker.ADD)
        m.header.frame_id = D.FRAME
        m.header.stamp = stamp
        m.pose.position.x, m.pose.position.y, m.pose.position.z = part.position
        m.pose.orientation.w = 1.0
        m.scale.x, m.scale.y, m.scale.z = part.scale
        if part.color is not None:
            m.color = _color(part.color)
        m.points = [Point(x=px, y=py, z=part.z) for px, py in zip(x[0].tolist(), y[0].tolist())]
        if colors is not None:
            m.colors = [_color(c) for c in colors[0].tolist()]
        arr.markers.append(m)
    return arr


def array_fields(g: D.Geometry, drawn: dict, sec: np.ndarray, nanosec: np.ndarray) -> tuple[dict, dict]:
    """The MarkerArrays `build` makes of G world states drawn by D.draw (one `counts`), stamped
    sec, nanosec (G,): (their shape, {leaf path: values}) as interface.cdr.Layout takes them."""
    look = D.parts(g)
    elements = [drawn[p.name] for p in look]
    shape = {"markers": [{"header": {"frame_id": len(D.FRAME)}, "ns": len(p.name), "points": x.shape[1],
                          "colors": 0 if c is None else c.shape[1]} for p, (x, _, c) in zip(look, elements)]}
    values = {"markers.header.stamp.sec": sec[:, None], "markers.header.stamp.nanosec": nanosec[:, None],
              "markers.header.frame_id": D.FRAME * len(look), "markers.ns": "".join(p.name for p in look),
              "markers.type": [p.marker for p in look], "markers.pose.orientation.w": 1.0,
              "markers.points.x": np.concatenate([x for x, _, _ in elements], axis=1),
              "markers.points.y": np.concatenate([y for _, y, _ in elements], axis=1),
              "markers.points.z": np.repeat([p.z for p in look], [x.shape[1] for x, _, _ in elements])}
    for k, axis in enumerate("xyz"):
        values[f"markers.pose.position.{axis}"] = [p.position[k] for p in look]
        values[f"markers.scale.{axis}"] = [p.scale[k] for p in look]
    colored = np.concatenate([c for _, _, c in elements if c is not None], axis=1)
    for k, channel in enumerate("rgba"):
        values[f"markers.color.{channel}"] = [(p.color or D.NO_COLOR)[k] for p in look]
        values[f"markers.colors.{channel}"] = colored[..., k]
    return shape, values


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
