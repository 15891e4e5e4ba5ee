#ifndef mpmcd_tests_tests_base_h
#define mpmcd_tests_tests_base_h

// The part of mpmcd's test set-up that needs no simulator (deallog to the
// file "output", check(), relative_difference()): tests of leaf libraries
// and of the executable include only this, and compile fast.

#include <deal.II/base/logstream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace mpmcd_tests
{
  using namespace dealii;

  /**
   * Open "output" on rank 0 (or "output" per rank for MPI tests when
   * @p all_ranks) and attach deallog to it, with a fixed precision.
   */
  class Log
  {
  public:
    explicit Log(const bool all_ranks = false, const unsigned int digits = 6)
    {
      const unsigned int rank =
        Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
      if (rank == 0 || all_ranks)
        {
          file.open(rank == 0 ? "output" :
                                "output_rank" + std::to_string(rank));
          deallog.attach(file, false);
        }
      deallog << std::setprecision(digits);
      deallog.depth_console(0);
    }

    ~Log()
    {
      deallog.detach();
    }

  private:
    std::ofstream file;
  };

  /**
   * Log whether @p condition holds, with @p what and the measured value;
   * the test fails (the output differs) when a check fails.
   */
  inline void
  check(const std::string &what, const bool condition)
  {
    deallog << what << ": " << (condition ? "OK" : "FAILED") << std::endl;
  }

  /**
   * Relative difference of @p a and @p b.
   */
  inline double
  relative_difference(const double a, const double b)
  {
    return std::abs(a - b) / std::max(std::abs(b), 1e-300);
  }

} // namespace mpmcd_tests

using namespace dealii;

#endif
