"""What the bag and render tests share: the repository root, the gacc CLI as a child-process
command, and gacc_msgs when this process can load it (None only when no install/ exists)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GACC_CLI = "import sys; from gacc_ros.cli import main; sys.exit(main())"

try:
    import gacc_msgs.msg as gm
except ImportError:
    gm = None
    assert not (ROOT / "install").is_dir(), "install/ exists: source install/setup.sh before pytest"


def sensors_msg(step, robot, inputs, light_setting, gripper_setting, carried_block, carried_type, seconds=0.0):
    """rclpy's RobotSensors of these values, each field set by name (no encoder of gacc_ros
    fills it): the oracle the codec's bytes are checked against. Robot `robot`'s frame,
    stamped `seconds`."""
    from gacc_ros.interface import messages, tf

    inputs = [float(v) for v in inputs]
    return gm.RobotSensors(header=messages.header(seconds, tf.robot_frame(robot)), step=int(step),
                           robot_id=int(robot), ir=inputs[:8], light=inputs[8:16],
                           light_setting=int(light_setting), gripper_setting=int(gripper_setting),
                           carried_type=int(carried_type), carried_block=int(carried_block))


def command_msg(step, robot, outputs, action, answers=None, seconds=0.0):
    """rclpy's MotorCommand of these values (as `sensors_msg`), with the header of the
    RobotSensors it answers, else robot's frame at `seconds`."""
    from gacc_ros.interface import messages, tf

    header = answers.header if answers is not None else messages.header(seconds, tf.robot_frame(robot))
    return gm.MotorCommand(header=header, step=int(step), robot_id=int(robot),
                           outputs=[float(v) for v in outputs], action=int(action))
