"""A hostile controller process: answers every RobotSensors of robots 0..n-1 at once, with
finite but absurd MotorCommands (tests/test_hostile_controller.py).

    python tests/hostile_controller.py N

Robot 0 gets outputs far outside the sigmoid's [0, 1] (1e308, -1e308, 1.5, -0.5, in turn),
robot 1 outputs in [0, 1] with an action that is not their argmax, every other robot a
command a real controller could send (so the world is seen to obey those).
"""

from __future__ import annotations

import sys

import rclpy
from rclpy.executors import ExternalShutdownException

from gacc_ros.interface import topics

ABSURD = ([1e308, -1e308, 0.0, 0.0], [-1e308, 1e308, 0.0, 0.0], [1.5, 1.5, 0.2, 0.1], [-0.5, 0.3, 0.2, 0.1])


def answer(robot: int, step: int) -> tuple[list[float], int]:
    """(outputs, action) robot `robot` is sent for `step`."""
    if robot == 0:
        return ABSURD[step % len(ABSURD)], 0
    if robot == 1:
        return [0.2, 0.9, 0.1, 0.1], 0  # argmax is 1
    return [0.9, 0.8, 0.1, 0.1], 0  # a forward move


def main(n: int) -> None:
    from gacc_msgs.msg import MotorCommand, RobotSensors

    rclpy.init()
    node = rclpy.create_node("hostile_controller")
    pubs = [node.create_publisher(MotorCommand, topics.command_topic(i), topics.commands_qos()) for i in range(n)]

    def on_sensors(msg, i):
        outputs, action = answer(i, msg.step)
        pubs[i].publish(MotorCommand(header=msg.header, step=msg.step, robot_id=i, outputs=outputs, action=action))

    for i in range(n):
        node.create_subscription(RobotSensors, topics.sensors_topic(i), lambda m, i=i: on_sensors(m, i),
                                 topics.sensors_qos())
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


if __name__ == "__main__":
    main(int(sys.argv[1]))
