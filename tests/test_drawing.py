"""The world's two live drawings, the MarkerArray (io/markers.py) and the Foxglove scene
(view/scene.py), drawn from io/drawing.py: one world drawn both ways puts every robot, heading
and block at the same place, size and colour."""

from __future__ import annotations

import base64
from types import SimpleNamespace as NS

import numpy as np
import pytest

from tests.foxglove_client import _protobuf_class

pytestmark = [pytest.mark.fast, pytest.mark.ros]  # ros: rclpy message classes (no node)


def _world():
    """Two robots (robot 1 carries block 2), a free type-A block and a placed type-B block."""
    from gacc_ros.core import layout as F

    pose = np.array([[1.0, 2.0, 0.3], [4.0, 1.5, -2.0]])
    carry = np.array([-1, 2])
    btype = np.array([0, 1, 0])
    blocks = np.array([[3.0, 3.0, F.FREE], [5.0, 5.0, F.PLACED], [4.0, 1.5, F.CARRIED]])
    rf = np.zeros((1, 2, F.RF))
    rf[0, :, [F.X, F.Y, F.HEADING]] = pose.T
    ri = np.zeros((1, 2, F.RI), np.int64)
    ri[0, :, F.CARRY] = carry
    bi = np.zeros((1, 3, F.BI), np.int64)
    bi[0, :, F.BSTATE] = blocks[:, 2]
    arrays = NS(rf=rf, ri=ri, bf=blocks[None, :, :2], bi=bi, btype=btype)
    decoded = NS(robots=[NS(robot_id=i, pose=NS(x=p[0], y=p[1], theta=p[2]), fault=False, carried_block=int(c),
                            last_action=0) for i, (p, c) in enumerate(zip(pose, carry))],
                 blocks=[NS(block_id=k, type=int(t) + 1, placed=s == F.PLACED, carried_by=1 if s == F.CARRIED else -1,
                            pose=NS(x=b[0], y=b[1])) for k, (t, b, s) in enumerate(zip(btype, blocks, blocks[:, 2]))])
    return arrays, decoded


def test_the_markers_and_the_scene_draw_one_world_alike(ros_workspace):
    from gacc_ros import params as P
    from gacc_ros.core import layout as F
    from gacc_ros.interface import messages
    from gacc_ros.io import markers
    from gacc_ros.view import scene

    params = P.defaults()
    cfg = F.make_cfg(params)
    arrays, decoded = _world()
    drawn = {m.ns: m for m in markers.build(arrays, 0, cfg, messages.time(0.0), block_size=params["block_size"]).markers}
    update = scene.scene_update(decoded, scene.Geometry.of(params), 0)
    schema = update.get_schema()  # read back by protobuf, from the schema the SDK advertises
    read = _protobuf_class(schema.name, base64.b64encode(schema.data).decode()).FromString(update.encode())
    seen = {e.id: e for e in read.entities}

    def rgba(c):
        return pytest.approx((c.r, c.g, c.b, c.a))

    R = float(cfg[F.C_R])
    for i, robot in enumerate(decoded.robots):
        body, arrow = seen[f"robot_{i}"].cylinders[0], seen[f"robot_{i}"].arrows[0]
        disc = drawn["robots"].points[i]
        assert (body.pose.position.x, body.pose.position.y, body.pose.position.z) == pytest.approx((disc.x, disc.y, disc.z))
        assert (body.size.x, body.size.z) == pytest.approx((drawn["robots"].scale.x, drawn["robots"].scale.z))
        assert rgba(body.color) == (lambda c: (c.r, c.g, c.b, c.a))(drawn["robots"].colors[i])
        start, end = drawn["headings"].points[2 * i:2 * i + 2]
        assert arrow.pose.position.z == pytest.approx(start.z)
        assert arrow.shaft_length == pytest.approx(np.hypot(end.x - start.x, end.y - start.y)) == pytest.approx(1.5 * R)
    carried, = seen["robot_1"].cubes
    assert (carried.pose.position.z, carried.size.x) == pytest.approx((drawn["carried"].points[0].z, drawn["carried"].scale.x))
    assert rgba(carried.color) == (lambda c: (c.r, c.g, c.b, c.a))(drawn["carried"].colors[0])
    for ns, cube in (("blocks_a", seen["blocks_a"].cubes[0]), ("structures", seen["structures"].cubes[0])):
        point = drawn[ns].points[0]
        assert (cube.pose.position.x, cube.pose.position.y, cube.pose.position.z) == pytest.approx((point.x, point.y, point.z))
        assert cube.size.x == pytest.approx(drawn[ns].scale.x)
    assert seen["arena"].lines[0].thickness == pytest.approx(drawn["arena"].scale.x)
    zone = seen["zone"].cubes[0]
    assert (zone.pose.position.z, zone.size.z) == pytest.approx((drawn["zone"].pose.position.z, drawn["zone"].scale.z))
    assert rgba(zone.color) == (lambda c: (c.r, c.g, c.b, c.a))(drawn["zone"].color)
