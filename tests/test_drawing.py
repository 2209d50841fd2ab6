"""The world's two live drawings, the MarkerArray (io/markers.py) and the Foxglove scene
(view/scene.py), drawn from io/drawing.py: one world drawn both ways puts every robot, heading
and block at the same place, size and colour."""

from __future__ import annotations

import base64
import json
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


def test_the_parts_are_the_marker_namespaces_and_scene_entities_with_rviz_types(ros_workspace):
    from visualization_msgs.msg import Marker

    from gacc_ros import params as P
    from gacc_ros.core import layout as F
    from gacc_ros.interface import messages
    from gacc_ros.io import drawing as D
    from gacc_ros.io import markers
    from gacc_ros.view import scene

    params = P.defaults()
    g = D.Geometry.of(params)
    names = [p.name for p in D.parts(g)]
    assert (D.CUBE, D.LINE_STRIP, D.LINE_LIST, D.CUBE_LIST, D.SPHERE_LIST) == (
        Marker.CUBE, Marker.LINE_STRIP, Marker.LINE_LIST, Marker.CUBE_LIST, Marker.SPHERE_LIST)
    arrays, decoded = _world()
    drawn = markers.build(arrays, 0, F.make_cfg(params), messages.time(0.0), block_size=params["block_size"])
    assert [m.ns for m in drawn.markers] == names
    assert [m.type for m in drawn.markers] == [p.marker for p in D.parts(g)]
    update = scene.scene_update(decoded, g, 0)
    schema = update.get_schema()
    ids = [e.id for e in _protobuf_class(schema.name, base64.b64encode(schema.data).decode()).FromString(
        update.encode()).entities]
    per_robot = {"robots", "headings", "carried"}  # the scene draws them inside each robot's entity
    assert sorted(ids) == sorted([n for n in names if n not in per_robot] + ["robot_0", "robot_1"])


def test_one_world_drawn_by_hand(ros_workspace):
    """_world's robots, headings, free, carried and placed blocks where and as they should be."""
    from gacc_ros import params as P
    from gacc_ros.core import layout as F
    from gacc_ros.interface import messages
    from gacc_ros.io import drawing as D
    from gacc_ros.io import markers

    params = P.defaults()
    cfg, side = F.make_cfg(params), 0.02
    arrays, _ = _world()
    drawn = {m.ns: m for m in markers.build(arrays, 0, cfg, messages.time(0.0), faults=np.array([True, False]),
                                            block_size=side).markers}

    def xyz(m):
        return [(p.x, p.y, p.z) for p in m.points]

    def rgba(colors):
        return [pytest.approx(c) for c in colors]
    R = float(cfg[F.C_R])
    assert xyz(drawn["robots"]) == [(1.0, 2.0, D.ROBOT_Z), (4.0, 1.5, D.ROBOT_Z)]
    assert [(c.r, c.g, c.b, c.a) for c in drawn["robots"].colors] == rgba([D.COLOR_FAULT, D.COLOR_ROBOT])
    assert xyz(drawn["headings"])[3] == pytest.approx((4.0 + 1.5 * R * np.cos(-2.0), 1.5 + 1.5 * R * np.sin(-2.0),
                                                       D.HEADING_Z))
    assert xyz(drawn["blocks_a"]) == [(3.0, 3.0, 2 * side)] and xyz(drawn["blocks_b"]) == []
    assert drawn["blocks_a"].scale.x == pytest.approx(D.SHOWN_BLOCK * side)
    assert xyz(drawn["carried"]) == [(4.0, 1.5, D.CARRIED_Z)]  # robot 1 carries block 2, of type A
    assert [(c.r, c.g, c.b, c.a) for c in drawn["carried"].colors] == rgba([D.COLOR_A])
    assert xyz(drawn["structures"]) == [(5.0, 5.0, 2 * side)] and drawn["structures"].scale.z == pytest.approx(side)
    assert [(c.r, c.g, c.b, c.a) for c in drawn["structures"].colors] == rgba([D.COLOR_B])
    L = float(cfg[F.C_L])
    assert xyz(drawn["arena"]) == [(0, 0, 0), (L, 0, 0), (L, L, 0), (0, L, 0), (0, 0, 0)]


def test_a_batch_of_drawn_worlds_encodes_as_rclpy_serialises_each(ros_workspace):
    """markers.array_fields laid out by cdr.Layout: each row the bytes rclpy gives `build`'s
    message of that world (faults and a block size the recorder does not use included)."""
    from rclpy.serialization import serialize_message

    from gacc_ros import params as P
    from gacc_ros.core import layout as F
    from gacc_ros.interface import cdr, messages
    from gacc_ros.io import drawing as D
    from gacc_ros.io import markers

    rng = np.random.default_rng(5)
    cfg, side, G, n, Q = F.make_cfg(P.defaults()), 0.03, 6, 5, 7
    btype = np.array([0, 1, 1, 0, 0, 1, 0])
    pose = rng.uniform(0, 10, (G, n, 3))
    blocks = np.concatenate([rng.uniform(0, 10, (G, Q, 2)), np.zeros((G, Q, 1))], axis=2)
    blocks[:, :, 2] = [rng.permutation([F.FREE] * 3 + [F.CARRIED] * 2 + [F.PLACED] * 2) for _ in range(G)]
    carrying = np.full((G, n), -1)
    for t in range(G):  # the carried blocks, each by a robot of its own
        carrying[t, rng.permutation(n)[:2]] = np.flatnonzero(blocks[t, :, 2] == F.CARRIED)
    keys = D.counts(carrying, blocks[:, :, 2].astype(int), btype)
    same = (keys == keys[0]).all(axis=1)
    assert same.sum() > 1  # rows of one shape, their blocks in different places
    faults = rng.random((G, n)) < 0.5
    g = D.Geometry.of_cfg(cfg, side)
    rows = np.flatnonzero(same)
    sec, nsec = np.arange(len(rows)) + 7, np.arange(len(rows)) * 1000
    shape, values = markers.array_fields(g, D.draw(g, pose[rows], carrying[rows], blocks[rows], btype, faults[rows]),
                                         sec, nsec)
    layout = cdr.Layout("visualization_msgs/msg/MarkerArray", shape)
    for k, (t, row) in enumerate(zip(rows, layout.encode(values, len(rows)))):
        rf = np.zeros((1, n, F.RF))
        rf[0, :, [F.X, F.Y, F.HEADING]] = pose[t].T
        ri = np.zeros((1, n, F.RI), np.int64)
        ri[0, :, F.CARRY] = carrying[t]
        bi = np.zeros((1, Q, F.BI), np.int64)
        bi[0, :, F.BSTATE] = blocks[t, :, 2]
        state = NS(rf=rf, ri=ri, bf=blocks[None, t, :, :2], bi=bi, btype=btype)
        stamp = messages.time(0.0)
        stamp.sec, stamp.nanosec = int(sec[k]), int(nsec[k])
        ref = np.frombuffer(serialize_message(markers.build(state, 0, cfg, stamp, faults[t], side)), np.uint8)
        assert ref.size == layout.size and np.array_equal(row[layout.defined], ref[layout.defined])


def test_the_committed_sample_bag_markers_are_drawn_again_byte_for_byte(ros_workspace):
    """Each recorded lifetime of bags/sample re-simulated and its markers encoded again: the
    bytes of the bag's /world/markers, message for message."""
    from pathlib import Path

    from mcap.reader import make_reader
    from rclpy.serialization import deserialize_message

    from gacc_ros import params as P
    from gacc_ros.evaluation import make_evaluator
    from gacc_ros.interface import codec
    from gacc_ros.recording import batch_encode

    path = Path(__file__).resolve().parents[1] / "bags" / "sample" / "sample_0.mcap"
    wanted = ("/gacc/run", "/evolution/team", "/evolution/lifetime", "/world/markers")
    got = {topic: [] for topic in wanted}
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(topics=list(wanted)):
            data = message.data if channel.topic == "/world/markers" else \
                deserialize_message(message.data, codec.message_class(schema.name))
            got[channel.topic].append((message.log_time, data))
    params = P.recorded(json.loads(got["/gacc/run"][0][1].data)["lifetime_params"], "the sample bag")
    drawn = got["/world/markers"]
    assert len(got["/evolution/lifetime"]) == 2
    for _, life in got["/evolution/lifetime"]:
        team = np.stack([np.asarray(w.data).reshape(w.shape) for _, w in got["/evolution/team"]
                         if w.generation == life.generation])
        evaluator = make_evaluator(life.env, life.robots, params, kind="batch")
        recs = []
        evaluator.evaluate(team[None], np.array([life.seed]), on_epoch=lambda e, s, rec: recs.append(rec))
        for rec in recs:
            T = rec.pose.shape[1]
            seconds = np.array([t for t, _ in drawn[:T]]) / 1e9
            again = batch_encode.marker_arrays(rec, 0, evaluator.environment.block_types(), evaluator.cfg, seconds,
                                               params["block_size"])
            assert again == [data for _, data in drawn[:T]]
            drawn = drawn[T:]
    assert drawn == []
