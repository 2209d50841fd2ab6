cmake_minimum_required(VERSION 3.16)
project(tf2_msgs)

# Only where ROS 2's own tf2_msgs is missing (README.md beside this folder).
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

include("${CMAKE_CURRENT_LIST_DIR}/../../gacc_msgs/cmake/drop_missing_include_dirs.cmake")
