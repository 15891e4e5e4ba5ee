#ifndef mpmcd_tests_unit_contact_tests_h
#define mpmcd_tests_unit_contact_tests_h

// Shared set-up of the unit tests of the contact components (contact_set,
// contact_detector, compliance): a scene's bodies, grid, clock and walls
// built from a prm text without a Simulator, brought to the state after
// the transfer to the grid of the first step; and the logging of
// tests/tests.h (which is not included: it includes the simulator).

#include <mpmcd/body/body_system.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/geometry/outline.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/logstream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace contact_tests
{
  using namespace dealii;

  constexpr int dim = 2;

  /**
   * deallog into the file "output" on rank 0, with a fixed precision.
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
   * Log "what: OK" or "what: FAILED".
   */
  inline void
  check(const std::string &what, const bool condition)
  {
    deallog << what << ": " << (condition ? "OK" : "FAILED") << std::endl;
  }

  /**
   * @p x with @p digits significant digits, for the output.
   */
  inline std::string
  rounded(const double x, const unsigned int digits = 3)
  {
    std::ostringstream s;
    s << std::setprecision(digits) << x;
    return s.str();
  }

  /**
   * A scene without a simulator: the parameters of the prm text (with
   * @p overrides and every output silenced), the grid, the clock, the
   * bodies (seeded, rigid bodies initialised, the first step's attempt
   * begun and the bodies transferred to the grid) and the walls.
   */
  struct Scene
  {
    Scene(
      const std::string                                      &prm_text,
      const std::vector<std::pair<std::string, std::string>> &overrides = {})
    {
      const std::string filename = "scene.prm";
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        {
          std::ofstream out(filename);
          out << prm_text;
        }
      MPI_Barrier(MPI_COMM_WORLD);
      std::vector<std::pair<std::string, std::string>> all = {
        {"Output/Directory", "run"},
        {"Output/Progress", "false"},
        {"Output/Timer summary", "false"},
        {"Output/Interval", "0"}};
      all.insert(all.end(), overrides.begin(), overrides.end());
      mpmcd::read_parameters<dim>(filename, all, prm, parameters);

      grid =
        std::make_unique<mpmcd::BackgroundGrid<dim>>(MPI_COMM_WORLD,
                                                     parameters.grid.lower,
                                                     parameters.grid.upper,
                                                     parameters.grid.cell_size);
      clock = std::make_unique<mpmcd::TimeStepper>(
        mpmcd::TimeStepper::Settings::from(parameters.time));
      bodies = std::make_unique<mpmcd::BodySystem<dim>>(parameters,
                                                        *grid,
                                                        *clock,
                                                        MPI_COMM_WORLD);
      walls  = std::make_unique<mpmcd::Walls<dim>>(parameters);
      bodies->seed();
      bodies->initialize_rigid_bodies();
      clock->begin_step();
      clock->begin_attempt(parameters.time.time_step);
      bodies->transfer_to_grid();
    }

    /** The step size. */
    double
    dt() const
    {
      return clock->step_size();
    }

    /** The cell size. */
    double
    h() const
    {
      return parameters.grid.cell_size;
    }

    /** The bodies' nodal start velocities. */
    std::vector<Vector<double>>
    velocities() const
    {
      std::vector<Vector<double>> v(bodies->n_bodies());
      for (unsigned int b = 0; b < v.size(); ++b)
        v[b] = bodies->body(b).field.velocity;
      return v;
    }

    /** Zero nodal vectors, one per body. */
    std::vector<Vector<double>>
    zero_nodal() const
    {
      std::vector<Vector<double>> v(bodies->n_bodies());
      for (unsigned int b = 0; b < v.size(); ++b)
        v[b].reinit(bodies->body(b).field.dofs.n_dofs());
      return v;
    }

    ParameterHandler                            prm;
    mpmcd::Parameters<dim>                      parameters;
    std::unique_ptr<mpmcd::BackgroundGrid<dim>> grid;
    std::unique_ptr<mpmcd::TimeStepper>         clock;
    std::unique_ptr<mpmcd::BodySystem<dim>>     bodies;
    std::unique_ptr<mpmcd::Walls<dim>>          walls;
  };

  /**
   * The crossing origin + t direction of the closed polyline @p markers
   * with the smallest |t| (infinity if none), by brute force over all
   * segments: an independent check of the detector's gap queries.
   */
  inline double
  brute_force_crossing(const std::vector<Point<dim>> &markers,
                       const Point<dim>              &origin,
                       const Tensor<1, dim>          &direction)
  {
    double             best = std::numeric_limits<double>::infinity();
    const unsigned int n    = markers.size();
    for (unsigned int i = 0; i < n; ++i)
      {
        const Point<dim> &p = markers[i], &q = markers[(i + 1) % n];
        // origin + t d = p + s (q - p): solve the 2x2 system.
        const Tensor<1, dim> e = q - p, r = p - origin;
        const double         det = -direction[0] * e[1] + direction[1] * e[0];
        if (std::abs(det) < 1e-300)
          continue;
        const double t = (-r[0] * e[1] + r[1] * e[0]) / det;
        const double s = (direction[0] * r[1] - direction[1] * r[0]) / det;
        if (s >= 0 && s <= 1 && std::abs(t) < std::abs(best))
          best = t;
      }
    return best;
  }
} // namespace contact_tests

#endif
