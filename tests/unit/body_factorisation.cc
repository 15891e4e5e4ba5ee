// The factorisation of a body's tangent that BodySystem chooses
// ('Solver/Linear solver = direct', source/body/tangent.cc), on the Hertz
// disk (R = 0.5 mm, GIMP, 2x2 points per cell) without a Simulator:
//  * at h = R/20 (2810 dofs, n (kd+1)^2 = 8.1e7 <= 4e8) a band Cholesky,
//    at h = R/35.7 (8576 dofs, 7.6e8 > 4e8) CHOLMOD's sparse Cholesky;
//  * either solves K x = f as UMFPACK ('Linear solver = umfpack') does, to
//    1e-10 relative;
//  * the contact compliance block h_i . K^{-1} h_j from the factor's
//    forward halves (compliance_block) equals the one from UMFPACK's solves
//    to 1e-10 of its largest entry.

#include <mpmcd/body/body_system.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "component_tests.h"

using namespace dealii;
using component_tests::check;

namespace
{
  constexpr int dim = 2;

  std::string
  scene(const double h, const std::string &solver)
  {
    std::ostringstream s;
    s << "subsection Time\n set Time step = 1e-7\n set End time = 1e-7\nend\n"
      << "subsection Grid\n set Cell size = " << h
      << "\n set Lower corner = 0, 0\n set Upper corner = 1.1e-3, 1.1e-3\n"
         " set Shape functions = gimp\nend\n"
      << "subsection Solver\n set Linear solver = " << solver << "\nend\n"
      << "subsection Physics\n set Gravity = 0, 0\nend\n"
         "subsection Bodies\n set Number of bodies = 1\n subsection Body 0\n"
         "  set Shape = disk\n  set Center = 5.5e-4, 5.5e-4\n"
         "  set Radius = 5e-4\n  set Velocity = 0, -0.025\n"
         "  set Density = 990\n  subsection Linear elastic\n"
         "   set Young's modulus = 1e7\n   set Poisson's ratio = 0.45\n"
         "   set Plane = stress\n  end\n end\nend\n"
         "subsection Output\n set Interval = 0\nend\n";
    return s.str();
  }

  /** A body's solution of K x = f and compliance block, by @p solver. */
  struct Solution
  {
    unsigned int        n_dofs = 0;
    bool                band = false, cholmod = false;
    Vector<double>      x;
    std::vector<double> block;
  };

  Solution
  solve(const double h, const std::string &solver)
  {
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    component_tests::read_scene<dim>(scene(h, solver), prm, parameters);
    mpmcd::BackgroundGrid<dim> grid(MPI_COMM_WORLD,
                                    parameters.grid.lower,
                                    parameters.grid.upper,
                                    parameters.grid.cell_size);
    mpmcd::TimeStepper         clock(
      mpmcd::TimeStepper::Settings::from(parameters.time));
    mpmcd::BodySystem<dim> bodies(parameters, grid, clock, MPI_COMM_WORLD);
    bodies.seed();
    bodies.initialize_rigid_bodies();
    clock.begin_step();
    clock.begin_attempt(parameters.time.time_step);
    bodies.transfer_to_grid();
    bodies.predict();
    bodies.select_tangents_to_renew(1);
    bodies.assemble_residual();
    bodies.assemble_and_factorise();

    const mpmcd::BodyField<dim> &field = bodies.body(0).field;
    Solution                     s;
    s.n_dofs  = field.dofs.n_dofs();
    s.band    = field.band != nullptr;
    s.cholmod = field.cholmod != nullptr;
    std::mt19937                           rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    Vector<double>                         f(s.n_dofs);
    for (auto &v : f)
      v = u(rng);
    bodies.solve_linear(0, f, s.x);
    // Three unit loads, as contact directions at three nodes.
    std::vector<Vector<double>> loads(3, Vector<double>(s.n_dofs));
    for (unsigned int j = 0; j < loads.size(); ++j)
      loads[j][(j + 1) * s.n_dofs / 4] = 1;
    s.block.resize(loads.size() * loads.size());
    bodies.compliance_block(0, loads, s.block.data());
    return s;
  }

  void
  compare(const double h, const bool expect_band)
  {
    const Solution direct  = solve(h, "direct");
    const Solution umfpack = solve(h, "umfpack");
    deallog << "h = " << h << ": " << direct.n_dofs << " dofs, "
            << (direct.band    ? "band Cholesky" :
                direct.cholmod ? "CHOLMOD" :
                                 "other")
            << std::endl;
    check(expect_band ? "a band Cholesky" : "CHOLMOD",
          expect_band ? direct.band : direct.cholmod);
    Vector<double> d = direct.x;
    d -= umfpack.x;
    check("K x = f as UMFPACK solves it (1e-10)",
          d.l2_norm() <= 1e-10 * umfpack.x.l2_norm());
    double largest = 0, difference = 0;
    for (unsigned int i = 0; i < direct.block.size(); ++i)
      {
        largest = std::max(largest, std::abs(umfpack.block[i]));
        difference =
          std::max(difference, std::abs(direct.block[i] - umfpack.block[i]));
      }
    check("compliance block as UMFPACK's (1e-10)",
          difference <= 1e-10 * largest);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  component_tests::Log             log;
  compare(2.5e-5, true);
  compare(1.4e-5, false);
}
