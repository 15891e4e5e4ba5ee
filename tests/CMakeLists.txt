# Each category is a folder with <name>.cc or <name>.prm tests and their
# <name>.output files, picked up by deal.II's DEAL_II_PICKUP_TESTS(); its
# CMakeLists.txt then calls mpmcd_setup_tests().

# Call in a category's directory, after DEAL_II_PICKUP_TESTS().
# - Every test executable is compiled with the precompiled deal.II headers of
#   mpmcd_test_headers (the top CMakeLists.txt), not deal.II's empty
#   interrupt_guard.cc.
# - The variants of one test (<name>.release, <name>.mpirun=2.release) build
#   the same executable: never run them at the same time, or two builds of
#   one object file race under ctest -j. A variant on N ranks counts as N
#   processors for ctest -j.
# - Every test runs on one thread per rank unless it asks for more
#   (<name>[.mpirun=N].threads=T.output).
function(mpmcd_setup_tests)
  get_property(_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
  foreach(_target ${_targets})
    get_target_property(_type ${_target} TYPE)
    if(_type STREQUAL "EXECUTABLE")
      target_precompile_headers(${_target} REUSE_FROM mpmcd_test_headers)
      get_target_property(_sources ${_target} SOURCES)
      foreach(_source ${_sources})
        if(_source MATCHES "interrupt_guard\\.cc$")
          set_source_files_properties(${_source} PROPERTIES
                                      SKIP_PRECOMPILE_HEADERS ON)
        endif()
      endforeach()
    endif()
  endforeach()

  get_property(_tests DIRECTORY PROPERTY TESTS)
  foreach(_test ${_tests})
    string(REGEX REPLACE
           "\\.(mpirun=[0-9]+\\.)?(threads=[0-9]+\\.)?(release|debug)$" ""
           _base "${_test}")
    set_tests_properties(${_test} PROPERTIES RESOURCE_LOCK "${_base}")
    # A test on N ranks takes N of ctest's -j slots: ranks that share a core
    # with another test wait for each other at every collective operation.
    set(_ranks 1)
    if("${_test}" MATCHES "\\.mpirun=([0-9]+)\\.")
      set(_ranks ${CMAKE_MATCH_1})
    endif()
    # One thread per rank (mpmcd, and a test's own MPI_InitFinalize, would
    # otherwise take the node's cores), unless the test asks for more with
    # <name>[.mpirun=N].threads=T.output: then T, and ranks x T slots.
    set(_threads 1)
    if("${_test}" MATCHES "\\.threads=([0-9]+)\\.")
      set(_threads ${CMAKE_MATCH_1})
    endif()
    math(EXPR _slots "${_ranks} * ${_threads}")
    set_tests_properties(${_test} PROPERTIES
      ENVIRONMENT "DEAL_II_NUM_THREADS=${_threads}")
    if(_slots GREATER 1)
      set_tests_properties(${_test} PROPERTIES PROCESSORS ${_slots})
    endif()
  endforeach()
endfunction()

file(GLOB _categories RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_category ${_categories})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_category}
     AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_category}/CMakeLists.txt)
    add_subdirectory(${_category})
  endif()
endforeach()
