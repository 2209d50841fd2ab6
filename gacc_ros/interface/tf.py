"""Frames (REP 103, REP 105) and TF messages of gacc_ros's nodes.

- `world`: the arena's fixed frame, +x east along the arena's bottom edge, z up; every pose
  in WorldState is in it.
- `robot_<i>/base_link`: robot i's body, +x its heading. RobotSensors and MotorCommand carry it
  (the quadrants and the move are counted from its +x). The world node broadcasts
  world -> robot_<i>/base_link on /tf at every step.
- The stand-in robot (deploy side, REP 105): `<prefix>odom -> <prefix>base_link` on /tf and
  `<prefix>base_link -> <prefix>ps<k>`, `<prefix>ls<k>` (its sensors) on /tf_static, the prefix
  taken from its namespace so that several robots' trees do not collide.

/tf and /tf_static carry tf2_msgs/msg/TFMessage: from ROS on a regular install, from
msg_defs/fallback/tf2_msgs (same definition, so the same type hash) where the ROS wheels have
none.
"""

from __future__ import annotations

import math

WORLD = "world"
TF = "/tf"
TF_STATIC = "/tf_static"
TYPE = "tf2_msgs/msg/TFMessage"


def robot_frame(i: int) -> str:
    return f"robot_{i}/base_link"


def prefix_of(namespace: str) -> str:
    """The frame prefix of a node's namespace: '/epuck1' -> 'epuck1/', '/' -> ''."""
    ns = namespace.strip("/")
    return f"{ns}/" if ns else ""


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
    return [math.sin(float(y) / 2.0) for y in yaws], [math.cos(float(y) / 2.0) for y in yaws]


def message(transforms):
    from tf2_msgs.msg import TFMessage

    return TFMessage(transforms=list(transforms))


def robots(stamp, pose) -> object:
    """TFMessage world -> robot_<i>/base_link for poses (n, 3) x, y, heading."""
    return message(transform(stamp, WORLD, robot_frame(i), p[0], p[1], p[2]) for i, p in enumerate(pose))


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
