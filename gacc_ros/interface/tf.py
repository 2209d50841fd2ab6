"""Frames (REP 103, REP 105) and TF messages of gacc_ros's nodes.

- `world`: the arena's fixed frame, +x east along the arena's bottom edge, z up; every pose
  in WorldState is in it.
- `robot_<i>/odom`: robot i's odometry frame (REP 105). A simulated robot's odometry does not
  drift, so it coincides with `world` (an identity transform).
- `robot_<i>/base_link`: robot i's body, +x its heading. RobotSensors and MotorCommand carry it
  (the quadrants and the move are counted from its +x).
- The world node broadcasts, in one TFMessage per step on /tf, world -> robot_<i>/odom
  (identity) and robot_<i>/odom -> robot_<i>/base_link (the pose), all at the step's stamp.
- TF conventions (`tf_convention`, CONVENTIONS): "global" (the default), one /tf for the
  whole domain with frames prefixed by the namespace (`/teamA` -> `teamA/world`,
  `teamA/robot_0/odom`, ...) and a common root: `world -> teamA/world` (identity) in the same
  message, so several teams share one tree; "namespaced", the node's own tf topic
  (`/teamA/tf`) with plain frame names, one tree per namespace.
- The stand-in robot (deploy side, REP 105): `<prefix>odom -> <prefix>base_link` on /tf and
  `<prefix>base_link -> <prefix>ps<k>`, `<prefix>ls<k>` (its sensors) on /tf_static, with the
  same two conventions.

/tf and /tf_static carry tf2_msgs/msg/TFMessage: from ROS on a regular install, from
msg_defs/fallback/tf2_msgs (same definition, so the same type hash) where the ROS wheels have
none.
"""

from __future__ import annotations

import math

import numpy as np

WORLD = "world"
TF = "/tf"
TF_STATIC = "/tf_static"
TYPE = "tf2_msgs/msg/TFMessage"


CONVENTIONS = ("global", "namespaced")


def robot_frame(i: int) -> str:
    return f"robot_{i}/base_link"


def odom_frame(i: int) -> str:
    return f"robot_{i}/odom"


def prefix_of(namespace: str) -> str:
    """The frame prefix of a node's namespace: '/epuck1' -> 'epuck1/', '/' -> ''."""
    ns = namespace.strip("/")
    return f"{ns}/" if ns else ""


def default_prefix(convention: str, namespace: str) -> str:
    """Frames are prefixed by the namespace on the global /tf, plain on a namespaced one."""
    return prefix_of(namespace) if convention == "global" else ""


def topic(convention: str, name: str = TF) -> str:
    """/tf or /tf_static as the node publishes it: absolute (global) or in its namespace."""
    return name if convention == "global" else name.lstrip("/")


def robot_links(n: int, prefix: str = "", root: bool = False) -> list[tuple[str, str, int | None]]:
    """(parent, child, robot) of the world's TFMessage, in order: the common root
    world -> <prefix>world (only with root and a prefix), then world -> robot_i/odom for every
    robot, then robot_i/odom -> robot_i/base_link (robot i: the pose; None: identity)."""
    world = prefix + WORLD
    links = [(WORLD, world, None)] if root and prefix else []
    links += [(world, prefix + odom_frame(i), None) for i in range(n)]
    return links + [(prefix + odom_frame(i), prefix + robot_frame(i), i) for i in range(n)]


def transform(stamp, parent: str, child: str, x: float, y: float, yaw: float, z: float = 0.0):
    """geometry_msgs/TransformStamped of a planar pose (yaw about +z, counter-clockwise)."""
    from geometry_msgs.msg import TransformStamped

    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = float(x), float(y), float(z)
    (t.transform.rotation.z,), (t.transform.rotation.w,) = quaternions([yaw])
    return t


def quaternions(yaws) -> tuple[list, list]:
    """The z and w of the unit quaternions of rotations by yaws [rad] about +z."""
    halves = (np.asarray(yaws, np.float64) / 2.0).tolist()  # one C loop each; libm's sin and cos, as before
    return list(map(math.sin, halves)), list(map(math.cos, halves))


def message(transforms):
    from tf2_msgs.msg import TFMessage

    return TFMessage(transforms=list(transforms))


def robots(stamp, pose, prefix: str = "", root: bool = False) -> object:
    """The world's TFMessage (robot_links) for poses (n, 3) x, y, heading."""
    return message(transform(stamp, parent, child, *((0.0, 0.0, 0.0) if i is None else pose[i][:3]))
                   for parent, child, i in robot_links(len(pose), prefix, root))


def qos():
    """/tf as tf2's broadcasters offer it: reliable, keep-last 100, volatile."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def static_qos():
    """/tf_static as tf2's static broadcasters offer it: reliable, keep-last 1, transient-local."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)
