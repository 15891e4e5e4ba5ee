// A zero or negative cell size is rejected, naming the parameter and its
// value, before a grid is built.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  for (const std::string value : {"0", "-1e-4"})
    {
      deallog << "Cell size = " << value << std::endl;
      write_file("h.prm",
                 replace(base_scene,
                         "set Cell size    = 1e-4",
                         "set Cell size    = " + value));
      check_failure(run("h.prm"),
                    {"'Grid/Cell size'", "must be positive", "is " + value});
      mpmcd_tests::check("output directory untouched",
                         marked_directory_intact("out"));
    }
}
