# colcon's defaults for a workspace that holds this repository as src/gacc_ros (docs/graph.md,
# "On a ROS 2 install"). colcon reads colcon_defaults.yaml from the directory it runs in
# (the colcon-defaults extension, part of colcon-common-extensions), so link it there once:
#
#     cd ws && ln -s src/gacc_ros/workspace/colcon_defaults.yaml .
#
# Why: colcon stops descending at the first package it finds, and this repository's top level
# is the gacc_ros package, so the interface package gacc_msgs (msg_defs/gacc_msgs) is found
# only when msg_defs is a base path of its own. With this file a plain `colcon list`,
# `colcon build` or `colcon test` finds both. A workspace with other packages in src/ keeps
# them: src stays a base path. msg_defs/fallback holds a COLCON_IGNORE.
list:
  base-paths: [src, src/gacc_ros/msg_defs]
build:
  base-paths: [src, src/gacc_ros/msg_defs]
test:
  base-paths: [src, src/gacc_ros/msg_defs]
info:
  base-paths: [src, src/gacc_ros/msg_defs]
graph:
  base-paths: [src, src/gacc_ros/msg_defs]
