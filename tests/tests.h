#ifndef mpmcd_tests_tests_h
#define mpmcd_tests_tests_h

// Shared set-up of mpmcd's tests, in the manner of deal.II's own tests.h:
// every test writes what it checks to deallog, which goes to the file
// "output" that the test suite compares with <name>.output by numdiff.

#include <mpmcd/scene/parameters.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "tests_base.h"

namespace mpmcd_tests
{
  /**
   * Read a scene for a test from the text @p prm_text, with every output
   * silenced and written below the test's run directory.
   */
  template <int dim>
  void
  read_scene(const std::string      &prm_text,
             ParameterHandler       &prm,
             mpmcd::Parameters<dim> &parameters,
             const std::string      &output_directory = "run")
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


namespace mpmcd_tests
{
  /**
   * Johnson's force per unit length F of an elastic cylinder of radius R
   * pressed between two rigid plates, for the displacement d of its centre
   * relative to one plate: 2d = (4F/(pi E*)) (ln(4R/a) - 1/2), a^2 = 4FR/(pi
   * E*). Solved by bisection on ln F.
   */
  inline double
  johnson_force(const double d, const double R, const double E_star)
  {
    const auto displacement = [&](const double F) {
      const double a = std::sqrt(4 * F * R / (M_PI * E_star));
      return 2 * F / (M_PI * E_star) * (std::log(4 * R / a) - 0.5);
    };
    double lo = std::log(1e-12 * E_star * R), hi = std::log(0.5 * E_star * R);
    for (unsigned int i = 0; i < 200; ++i)
      {
        const double mid                            = 0.5 * (lo + hi);
        (displacement(std::exp(mid)) < d ? lo : hi) = mid;
      }
    return std::exp(0.5 * (lo + hi));
  }

  /**
   * Run the scene file @p filename with @p overrides (plus silenced output
   * into "run") to its end and return its statistics; @p dim must be the
   * scene's 'Dimension'.
   */
  template <int dim = 2>
  inline mpmcd::Statistics
  run_scene(const std::string                               &filename,
            std::vector<std::pair<std::string, std::string>> overrides)
  {
    overrides.emplace_back("Output/Directory", "run");
    overrides.emplace_back("Output/Progress", "false");
    overrides.emplace_back("Output/Timer summary", "false");
    overrides.emplace_back("Output/Interval", "0");
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd::read_parameters<dim>(filename, overrides, prm, parameters);
    mpmcd::Simulator<dim> simulator(parameters, prm, MPI_COMM_WORLD);
    simulator.run();
    return simulator.get_statistics();
  }

  /**
   * Linear interpolation of column @p y at the first crossing of column
   * value @p x0 in column @p x (which grows).
   */
  inline double
  value_at(const mpmcd::Statistics &s,
           const std::string       &x,
           const double             x0,
           const std::string       &y,
           const double             x_scale = 1,
           const double             y_scale = 1)
  {
    for (unsigned int r = 1; r < s.n_rows(); ++r)
      {
        const double xa = x_scale * s.get(x, r - 1), xb = x_scale * s.get(x, r);
        if (xb >= x0 && xa < x0)
          {
            const double t = (x0 - xa) / (xb - xa);
            return y_scale * ((1 - t) * s.get(y, r - 1) + t * s.get(y, r));
          }
      }
    return std::numeric_limits<double>::quiet_NaN();
  }

  /**
   * The largest relative difference between the statistics @p a and
   * @p b over every column of every row (columns ending in "_omega", round-off
   * in symmetric scenes, count only above an absolute 1e-6 rad/s; others
   * above 1e-14; energy_excess, already a fraction of the energy exchanged
   * and 0 to round-off in a conservative step, by its absolute difference),
   * naming the column and row in @p worst; whether the Newton iterations
   * agree in every row in @p same_newton.
   */
  inline double
  compare_statistics(const mpmcd::Statistics &a,
                     const mpmcd::Statistics &b,
                     std::string             &worst,
                     bool                    &same_newton)
  {
    double max_difference = 0;
    same_newton           = true;
    for (unsigned int r = 0; r < std::min(a.n_rows(), b.n_rows()); ++r)
      {
        for (const auto &name : a.column_names())
          {
            const double x = a.get(name, r), y = b.get(name, r);
            const double scale =
              name == "energy_excess" ? 1. : std::max(std::abs(x), 1e-30);
            const double floor =
              name.find("_omega") != std::string::npos ? 1e-6 : 1e-14;
            if ((std::abs(x) > floor || std::abs(y) > floor) &&
                std::abs(x - y) / scale > max_difference)
              {
                max_difference = std::abs(x - y) / scale;
                worst          = name + " in row " + std::to_string(r);
              }
          }
        same_newton = same_newton && a.get("newton_iterations", r) ==
                                       b.get("newton_iterations", r);
      }
    return max_difference;
  }

  /**
   * Whether @p a and @p b have the same rows and columns and the same value
   * (the same bits: no tolerance, no floor) in every one of them.
   */
  inline bool
  identical_statistics(const mpmcd::Statistics &a, const mpmcd::Statistics &b)
  {
    if (a.n_rows() != b.n_rows() || a.column_names() != b.column_names())
      return false;
    for (unsigned int r = 0; r < a.n_rows(); ++r)
      for (const auto &name : a.column_names())
        if (a.get(name, r) != b.get(name, r))
          return false;
    return true;
  }
} // namespace mpmcd_tests

using namespace dealii;

#endif
