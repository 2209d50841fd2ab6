"""ros2 launch gacc_ros gacc_graph.launch.py [params_file:=/path/to/graph.yaml]

Starts one process per section of the params file, exactly as `gacc graph` does
(gacc_ros/cli/graph.py): world* -> world_node, controller* -> controller_node,
evolution_manager* -> evolution_manager, node name = section name; `/**` is shared parameters.
When the evolution manager exits (its run is done, or it failed), the whole launch shuts down.
Default params file: share/gacc_ros/config/graph.yaml.
"""

import os

import yaml
from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, RegisterEventHandler, Shutdown
from launch.event_handlers import OnProcessExit
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

EXECUTABLES = (("world", "world_node"), ("controller", "controller_node"), ("evolution_manager", "evolution_manager"))


def _nodes(context):
    path = LaunchConfiguration("params_file").perform(context)
    with open(path) as fh:
        data = yaml.safe_load(fh)
    out = []
    for name in data:
        if name.startswith("/"):
            continue
        exe = next((e for prefix, e in EXECUTABLES if name.startswith(prefix)), None)
        if exe is None:
            raise RuntimeError(f"{path}: section '{name}' is not world*, controller* or evolution_manager*")
        node = Node(package="gacc_ros", executable=exe, name=name, parameters=[path], output="screen")
        out.append(node)
        if exe == "evolution_manager":  # world and controllers serve the manager only
            out.append(RegisterEventHandler(OnProcessExit(
                target_action=node, on_exit=[Shutdown(reason=f"{name} exited")])))
    return out


def generate_launch_description():
    default = os.path.join(get_package_share_directory("gacc_ros"), "config", "graph.yaml")
    return LaunchDescription([
        DeclareLaunchArgument("params_file", default_value=default, description="ROS 2 params file of the graph"),
        OpaqueFunction(function=_nodes),
    ])
