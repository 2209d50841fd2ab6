"""Running an evolved controller on a ROS 2 robot: pure-Python mapping, no rclpy here.

sensors: readings -> network inputs; frames: sensor quadrants from the heading and the
carrying robot's zone-pointing move frame; commands: outputs -> Twist/gripper/light; safety: the
timeout and staleness rules; config: the robot_controller parameters. The nodes
gacc_ros.nodes.robot_controller and gacc_ros.nodes.standin_robot use them (docs/deploy.md).
"""
