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
