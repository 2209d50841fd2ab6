"""The ROS interface of gacc_ros, written once: topic and service names and QoS profiles
(`topics`), message builders (`messages`) and node parameters (`parameters`, params.Spec).

The graph nodes (gacc_ros.nodes), the embedded-run recorder (gacc_ros.recording) and the bag
tools all use it, so live and recorded topics are the same by construction. Nothing here
starts ROS: message classes and QoS types are imported when a function needs them.
"""
