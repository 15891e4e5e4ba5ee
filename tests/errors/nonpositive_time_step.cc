// A zero or negative time step is rejected, naming the parameter and its
// value.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  for (const std::string value : {"0", "-1e-7"})
    {
      deallog << "Time step = " << value << std::endl;
      write_file("dt.prm",
                 replace(base_scene,
                         "set Time step = 1e-7",
                         "set Time step = " + value));
      check_failure(run("dt.prm"),
                    {"'Time/Time step'", "must be positive", "is " + value});
      mpmcd_tests::check("output directory untouched",
                         marked_directory_intact("out"));
    }
}
