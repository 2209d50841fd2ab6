cmake_minimum_required(VERSION 3.16)
project(gacc_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)

# Every .msg and .srv file here is an interface; docs/messages.md documents each field.
file(GLOB _msg_files RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS "msg/*.msg")
file(GLOB _srv_files RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS "srv/*.srv")
list(SORT _msg_files)
list(SORT _srv_files)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${_msg_files}
  ${_srv_files}
  DEPENDENCIES builtin_interfaces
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

# The pip wheels of ROS 2 export their Python targets with the include directories of the
# machine that built them (/opt/python/cp311-cp311/...), which do not exist here, and CMake
# refuses to generate. Drop include directories that do not exist; this package's own
# Python extension gets the right Python and NumPy headers from rosidl_generator_py.
get_property(_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_target IN LISTS _imported)
  get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT _dirs)
    continue()
  endif()
  set(_kept "")
  foreach(_dir IN LISTS _dirs)
    if(EXISTS "${_dir}" OR _dir MATCHES "^\\$<")
      list(APPEND _kept "${_dir}")
    endif()
  endforeach()
  set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
endforeach()
