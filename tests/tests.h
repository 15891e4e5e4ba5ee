#ifndef mpmcd_tests_tests_h
#define mpmcd_tests_tests_h

// Shared set-up of mpmcd's tests, in the manner of deal.II's own tests.h:
// every test writes what it checks to deallog, which goes to the file
// "output" that the test suite compares with <name>.output by numdiff.

#include <deal.II/base/logstream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <mpmcd/scene/parameters.h>
#include <mpmcd/simulator.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <string>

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

  /**
   * Read a scene for a test from the text @p prm_text, with every output
   * silenced and written below the test's run directory.
   */
  template <int dim>
  void
  read_scene(const std::string &   prm_text,
             ParameterHandler &    prm,
             mpmcd::Parameters<dim> &parameters,
             const std::string &   output_directory = "run")
  {
    const std::string filename = "scene.prm";
    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      {
        std::ofstream out(filename);
        out << prm_text;
      }
    MPI_Barrier(MPI_COMM_WORLD);
    mpmcd::read_parameters<dim>(filename,
                                {{"Output/Directory", output_directory},
                                 {"Output/Progress", "false"},
                                 {"Output/Timer summary", "false"}},
                                prm,
                                parameters);
  }
} // namespace mpmcd_tests

#endif
