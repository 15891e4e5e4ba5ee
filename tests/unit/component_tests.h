#ifndef mpmcd_tests_unit_component_tests_h
#define mpmcd_tests_unit_component_tests_h

// Shared set-up of the unit tests of single components (TimeStepper,
// BodySystem, Walls, Postprocessor), which build the components themselves,
// without a Simulator: deliberately independent of tests/tests.h, which
// includes simulator.h. Every test writes what it checks to deallog, which
// goes to the file "output" that the test suite compares with
// <name>.output by numdiff.

#include <mpmcd/body/point_properties.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/logstream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/utilities.h>

#include <deal.II/particles/particle_handler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <string>
#include <vector>

namespace component_tests
{
  using namespace dealii;

  /**
   * Open "output" on rank 0 and attach deallog to it, with a fixed
   * precision.
   */
  class Log
  {
  public:
    explicit Log(const unsigned int digits = 6)
    {
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        {
          file.open("output");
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
   * Log whether @p condition holds: "what: OK" or "what: FAILED".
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
   * Read a scene from the text @p prm_text (written to "scene.prm" by rank
   * 0), with progress and timers silenced and the output directory
   * @p output_directory below the test's run directory.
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

  /**
   * Sums over the material points of one body (all ranks): mass, momentum,
   * first moment sum m x, and the kinetic energy sum 1/2 m v^2.
   */
  template <int dim>
  struct PointSums
  {
    double         mass = 0;
    Tensor<1, dim> momentum;
    Tensor<1, dim> first_moment;
    double         kinetic_energy = 0;

    /** The centre of mass. */
    Tensor<1, dim>
    center() const
    {
      return first_moment / mass;
    }

    /** The velocity of the centre of mass. */
    Tensor<1, dim>
    velocity() const
    {
      return momentum / mass;
    }
  };

  /**
   * The sums of the points of @p handler that belong to body @p body (all
   * bodies for numbers::invalid_unsigned_int), over all ranks.
   */
  template <int dim>
  PointSums<dim>
  point_sums(const Particles::ParticleHandler<dim> &handler,
             const unsigned int body = numbers::invalid_unsigned_int)
  {
    using P = mpmcd::PointProperty<dim>;
    std::vector<double> s(2 + 2 * dim, 0.);
    for (const auto &particle : handler)
      {
        const auto props = particle.get_properties();
        if (body != numbers::invalid_unsigned_int &&
            static_cast<unsigned int>(props[P::body_id]) != body)
          continue;
        const double m = props[P::mass];
        s[0] += m;
        for (unsigned int d = 0; d < dim; ++d)
          {
            s[1 + d] += m * props[P::velocity + d];
            s[1 + dim + d] += m * particle.get_location()[d];
            s[1 + 2 * dim] +=
              0.5 * m * props[P::velocity + d] * props[P::velocity + d];
          }
      }
    Utilities::MPI::sum(ArrayView<const double>(s.data(), s.size()),
                        MPI_COMM_WORLD,
                        ArrayView<double>(s.data(), s.size()));
    PointSums<dim> r;
    r.mass = s[0];
    for (unsigned int d = 0; d < dim; ++d)
      {
        r.momentum[d]     = s[1 + d];
        r.first_moment[d] = s[1 + dim + d];
      }
    r.kinetic_energy = s[1 + 2 * dim];
    return r;
  }
} // namespace component_tests

#endif
