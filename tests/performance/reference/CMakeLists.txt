# Standalone boundary-fitted FEM reference for the disk-between-plates
# benchmark (not part of the mpmcd build). Build with
#   cmake -S tests/performance/reference -B <build dir> -DCMAKE_BUILD_TYPE=Release
#   make -C <build dir> -j2
# and see plates_fem.cc for how to run it.

CMAKE_MINIMUM_REQUIRED(VERSION 3.13.4)

FIND_PACKAGE(deal.II 9.4 REQUIRED
  HINTS ${deal.II_DIR} ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II
  )
DEAL_II_INITIALIZE_CACHED_VARIABLES()

PROJECT(plates_fem CXX)

ADD_EXECUTABLE(plates_fem plates_fem.cc)
DEAL_II_SETUP_TARGET(plates_fem)
