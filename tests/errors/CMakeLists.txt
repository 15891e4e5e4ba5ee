# The error tests run the mpmcd executable on bad input; they need its path
# and, so that a test never runs a stale or missing executable, are built
# after it.
add_compile_definitions(MPMCD_EXECUTABLE="$<TARGET_FILE:mpmcd>")
DEAL_II_PICKUP_TESTS()
get_property(_mpmcd_error_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
foreach(_target ${_mpmcd_error_targets})
  get_target_property(_type ${_target} TYPE)
  if(_type STREQUAL "EXECUTABLE")
    add_dependencies(${_target} mpmcd)
  endif()
endforeach()
mpmcd_setup_tests()
