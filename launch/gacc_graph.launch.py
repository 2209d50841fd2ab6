"""ros2 launch gacc_ros gacc_graph.launch.py [params_file:=FILE] [namespace:=/teamA] [use_sim_time:=true]

Starts one process per section of the params file, exactly as `gacc graph` does (both read
the sections with gacc_ros.nodes.graph_plan): world* -> world_node, controller* ->
controller_node, evolution_manager* -> evolution_manager (also under `/**/`), node name = the
section's name, every node in `namespace`; `/**` holds the shared parameters.
use_sim_time puts every node on the world's clock (in a namespace, the namespace's /clock).
When any of them exits, the whole launch shuts down, as `gacc graph` stops the rest: the
manager when its run is done or failed, the world or a controller when it died (the graph
cannot go on without it).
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

from gacc_ros.nodes.graph_plan import namespace, processes


def _nodes(context):
    path = LaunchConfiguration("params_file").perform(context)
    ns = namespace(LaunchConfiguration("namespace").perform(context))
    sim = LaunchConfiguration("use_sim_time").perform(context).strip().lower() in ("true", "1", "yes")
    with open(path) as fh:
        data = yaml.safe_load(fh)
    out = []
    for name, exe in processes(data):
        # after the file, so it wins over the file's sections (docs/graph.md, "Parameters")
        params = [path, {"use_sim_time": True}] if sim else [path]
        remaps = [("/clock", f"{ns}/clock")] if sim and ns else []
        node = Node(package="gacc_ros", executable=exe, name=name, parameters=params, remappings=remaps,
                    output="screen", **({"namespace": ns} if ns else {}))
        out.append(node)
        out.append(RegisterEventHandler(OnProcessExit(target_action=node, on_exit=[Shutdown(reason=f"{name} exited")])))
    return out


def generate_launch_description():
    default = os.path.join(get_package_share_directory("gacc_ros"), "config", "graph.yaml")
    return LaunchDescription([
        DeclareLaunchArgument("params_file", default_value=default, description="ROS 2 params file of the graph"),
        DeclareLaunchArgument("namespace", default_value="", description="namespace of every node, e.g. /teamA"),
        DeclareLaunchArgument("use_sim_time", default_value="false", description="every node on the world's /clock"),
        OpaqueFunction(function=_nodes),
    ])
