# mpmcd: implicit Material Point Method with nodal Contact Dynamics on deal.II.
cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4.0 QUIET
  HINTS ${deal.II_DIR} ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT ${deal.II_FOUND})
  message(FATAL_ERROR "\n*** mpmcd needs deal.II 9.4 (Debian 12: libdeal.ii-dev). "
    "Run scripts/setup, or pass -DDEAL_II_DIR=/path/to/deal.II. ***\n")
endif()

foreach(_feature MPI P4EST TRILINOS)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR "\n*** mpmcd needs deal.II configured with "
      "DEAL_II_WITH_${_feature}=ON; the deal.II found at ${DEAL_II_PATH} "
      "has it OFF. ***\n")
  endif()
endforeach()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Release or Debug" FORCE)
endif()

deal_ii_initialize_cached_variables()
project(mpmcd CXX)

file(GLOB_RECURSE MPMCD_SOURCES "${CMAKE_SOURCE_DIR}/source/*.cc")
list(REMOVE_ITEM MPMCD_SOURCES "${CMAKE_SOURCE_DIR}/source/main.cc")

# The deal.II headers that mpmcd's own headers include, precompiled once for
# the library and once for the tests (it halves the compile time of a test).
set(MPMCD_PRECOMPILED_HEADERS
  <deal.II/base/conditional_ostream.h> <deal.II/base/data_out_base.h>
  <deal.II/base/exceptions.h> <deal.II/base/index_set.h>
  <deal.II/base/logstream.h> <deal.II/base/mpi.h> <deal.II/base/numbers.h>
  <deal.II/base/parameter_handler.h> <deal.II/base/point.h>
  <deal.II/base/symmetric_tensor.h> <deal.II/base/tensor.h>
  <deal.II/base/timer.h> <deal.II/base/types.h> <deal.II/base/utilities.h>
  <deal.II/distributed/tria.h> <deal.II/fe/fe_q.h>
  <deal.II/fe/mapping_cartesian.h> <deal.II/lac/dynamic_sparsity_pattern.h>
  <deal.II/lac/full_matrix.h> <deal.II/lac/sparse_direct.h>
  <deal.II/lac/sparse_matrix.h> <deal.II/lac/sparsity_pattern.h>
  <deal.II/lac/trilinos_precondition.h>
  <deal.II/lac/trilinos_sparse_matrix.h> <deal.II/lac/vector.h>
  <deal.II/particles/particle_handler.h> <deal.II/particles/property_pool.h>)

add_library(mpmcd_library SHARED ${MPMCD_SOURCES})
set_target_properties(mpmcd_library PROPERTIES OUTPUT_NAME mpmcd)
target_include_directories(mpmcd_library PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_options(mpmcd_library PRIVATE -Wall -Wextra)
deal_ii_setup_target(mpmcd_library)
target_precompile_headers(mpmcd_library PRIVATE ${MPMCD_PRECOMPILED_HEADERS})
# overlap.cc configures Boost.Geometry (BOOST_GEOMETRY_NO_ROBUSTNESS) before
# its first Boost include; deal.II's headers include Boost.Geometry too, so
# the precompiled ones would come first and undo it.
set_source_files_properties(${CMAKE_SOURCE_DIR}/source/geometry/overlap.cc
                            PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# The band Cholesky calls LAPACK's dpbtrf, which deal.II has no wrapper for:
# the LAPACK that Debian's alternatives select (OpenBLAS after scripts/setup).
find_package(LAPACK REQUIRED)
target_link_libraries(mpmcd_library ${LAPACK_LIBRARIES})
# SuiteSparse's CHOLMOD (SparseCholesky), which deal.II 9.4 does not wrap;
# Debian's deal.II brings SuiteSparse.
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_link_libraries(mpmcd_library ${CHOLMOD_LIBRARY})

add_executable(mpmcd ${CMAKE_SOURCE_DIR}/source/main.cc)
target_compile_options(mpmcd PRIVATE -Wall -Wextra)
deal_ii_setup_target(mpmcd)
target_link_libraries(mpmcd mpmcd_library)

# The benchmark of the factorisations of a body's tangent (built on demand by
# tests/performance/bench_factorisation.py).
add_executable(mpmcd_bench_factorisation EXCLUDE_FROM_ALL
               ${CMAKE_SOURCE_DIR}/tests/performance/factorisation.cc)
deal_ii_setup_target(mpmcd_bench_factorisation)
target_link_libraries(mpmcd_bench_factorisation mpmcd_library)

# The test suite, in deal.II's style: tests/<category>/<name>.cc or .prm with
# a <name>.output (and .mpirun=2.output variants), compared by numdiff.
enable_testing()
set(TEST_LIBRARIES mpmcd_library)
set(TEST_TARGET mpmcd)
# The tests' precompiled headers, built with the library (every test reuses
# them: tests/CMakeLists.txt).
if(NOT EXISTS ${CMAKE_BINARY_DIR}/test_headers.cc)
  file(WRITE ${CMAKE_BINARY_DIR}/test_headers.cc "")
endif()
add_library(mpmcd_test_headers OBJECT ${CMAKE_BINARY_DIR}/test_headers.cc)
deal_ii_setup_target(mpmcd_test_headers)
target_precompile_headers(mpmcd_test_headers PRIVATE
                          ${MPMCD_PRECOMPILED_HEADERS})
add_subdirectory(tests)
