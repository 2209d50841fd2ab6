cmake_minimum_required(VERSION 3.16)
project(gacc_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

# Every .msg and .srv file here is an interface; docs/messages.md documents each field.
file(GLOB _msg_files RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS "msg/*.msg")
file(GLOB _srv_files RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS "srv/*.srv")
list(SORT _msg_files)
list(SORT _srv_files)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${_msg_files}
  ${_srv_files}
  DEPENDENCIES builtin_interfaces std_msgs
)

# Optional, for quicker builds (make setup turns it on): compile each typesupport library as
# one translation unit. The C generator's sources define the same static names, so it stays out.
option(GACC_MSGS_UNITY_BUILD "Unity-build the typesupport libraries" OFF)
if(GACC_MSGS_UNITY_BUILD)
  foreach(_suffix
      __rosidl_typesupport_fastrtps_c __rosidl_typesupport_introspection_c __rosidl_typesupport_c
      __rosidl_typesupport_fastrtps_cpp __rosidl_typesupport_cpp)
    if(TARGET ${PROJECT_NAME}${_suffix})
      set_target_properties(${PROJECT_NAME}${_suffix} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
    endif()
  endforeach()
endif()

ament_export_dependencies(rosidl_default_runtime)
ament_package()

# The pip wheels' exported include directories (see the file); a no-op on a regular install.
include("${CMAKE_CURRENT_LIST_DIR}/cmake/drop_missing_include_dirs.cmake")
