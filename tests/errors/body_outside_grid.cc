// A body that does not start inside the background grid is rejected before
// anything is written, naming the body and the grid's parameters.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  deallog << "disk across the right edge" << std::endl;
  write_file("outside.prm",
             replace(base_scene,
                     "set Center = 6e-4, 6e-4",
                     "set Center = 1e-3, 6e-4"));
  check_failure(run("outside.prm"),
                {"Body 0",
                 "Bodies/Body 0",
                 "inside the grid",
                 "Grid/Lower corner",
                 "Grid/Upper corner"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "rectangle below the grid" << std::endl;
  write_file("below.prm",
             replace(replace(base_scene,
                             "set Shape  = disk",
                             "set Shape  = rectangle\n"
                             "    set Lower corner = 2e-4, -1e-4\n"
                             "    set Upper corner = 6e-4, 4e-4"),
                     "set Point  = 0, 1e-4",
                     "set Point  = 0, -2e-4"));
  check_failure(run("below.prm"),
                {"Body 0", "inside the grid", "Grid/Lower corner"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));
}
