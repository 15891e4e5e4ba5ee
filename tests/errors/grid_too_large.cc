// A grid of too many cells is refused at once (not with a bare
// std::bad_alloc after seconds), naming 'Grid/Cell size' and the count.

#include <chrono>

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  for (const std::string cell : {"1e-9", "3e-7", "1e-300"})
    {
      deallog << "cell size " << cell << " m on a grid of 1.2e-3 m"
              << std::endl;
      write_file("large.prm",
                 replace(base_scene,
                         "set Cell size    = 1e-4",
                         "set Cell size    = " + cell));
      const auto   start = std::chrono::steady_clock::now();
      const Result r     = run("large.prm");
      const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
      check_failure(r,
                    {"Parameter 'Grid/Cell size' = " + cell + " gives ",
                     "cells between 'Grid/Lower corner' and 'Grid/Upper "
                     "corner', more than the 1e+07",
                     "use a larger cell or a smaller grid"},
                    {"gives ", " cells"});
      mpmcd_tests::check("refused within 5 s", seconds < 5);
      mpmcd_tests::check("output directory untouched",
                         marked_directory_intact("out"));
    }
}
