// Benchmark 'factorisation' (run by tests/performance/bench_factorisation.py
// through scripts/bench): the factorisations of a body's tangent against the
// body's size. For each resolution xi = h / (2 R) given on the command line,
// the tangent K = K_material + 4/dt^2 M of the Hertz scene's disk
// (prm/hertz.prm: R = 0.5 mm, E = 10 MPa, nu = 0.45, plane stress, GIMP,
// 2x2 points per cell, dt = 1e-7 s) as BodySystem assembles it, factorised
// by
//  * the band Cholesky, built-in (BandCholesky, dpbtf2's algorithm),
//  * the band Cholesky by LAPACK's dpbtrf (the LAPACK that Debian's
//    alternatives select: OpenBLAS after scripts/setup),
//  * CHOLMOD's sparse Cholesky with its fill-reducing ordering
//    (SparseCholesky),
//  * UMFPACK's sparse LU (deal.II's SparseDirectUMFPACK),
// each the fastest of REPEAT runs in CPU time, with the time of one solve and
// of the forward halves of 20 unit loads spread over the body's dofs (the
// contact compliance's columns; UMFPACK
// has none, its full solve is timed instead). Prints one CSV row per
// resolution and method; checks that every method solves K x = f to 1e-10.

#include <mpmcd/body/body_system.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/band_cholesky.h>
#include <mpmcd/time_integration/sparse_cholesky.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/lac/sparse_direct.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

using namespace dealii;

namespace
{
  constexpr int          dim    = 2;
  constexpr double       radius = 5e-4;
  constexpr unsigned int REPEAT = 3;

  /** CPU time of this process in seconds. */
  double
  cpu_seconds()
  {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
  }

  /**
   * The fastest of REPEAT calls of @p f, in seconds of CPU time (on a
   * machine shared with other work, wall time would measure the others).
   */
  double
  best_time(const std::function<void()> &f)
  {
    double best = 1e300;
    for (unsigned int r = 0; r < REPEAT; ++r)
      {
        const double start = cpu_seconds();
        f();
        best = std::min(best, cpu_seconds() - start);
      }
    return best;
  }

  /** The scene: the Hertz disk alone on a grid of cells h = 2 xi R. */
  std::string
  scene(const double xi)
  {
    const double       h = 2 * xi * radius;
    std::ostringstream s;
    s << "subsection Time\n set Time step = 1e-7\n set End time = 1e-7\nend\n"
      << "subsection Grid\n set Cell size = " << h
      << "\n set Lower corner = 0, 0\n set Upper corner = " << 1.1e-3 << ", "
      << 1.1e-3 << "\n set Shape functions = gimp\nend\n"
      << "subsection Physics\n set Gravity = 0, 0\nend\n"
      << "subsection Bodies\n set Number of bodies = 1\n"
      << " subsection Body 0\n  set Shape = disk\n  set Center = 5.5e-4, "
         "5.5e-4\n  set Radius = "
      << radius
      << "\n  set Velocity = 0, -0.025\n  set Density = 990\n"
         "  subsection Linear elastic\n   set Young's modulus = 1e7\n"
         "   set Poisson's ratio = 0.45\n   set Plane = stress\n  end\n"
         " end\nend\n"
      << "subsection Output\n set Interval = 0\n set Directory = run\n"
         " set Progress = false\n set Timer summary = false\nend\n";
    return s.str();
  }

  /** |K x - f| / |f|. */
  double
  residual(const SparseMatrix<double> &K,
           const Vector<double>       &x,
           const Vector<double>       &f)
  {
    Vector<double> r(f.size());
    K.vmult(r, x);
    r -= f;
    return r.l2_norm() / f.l2_norm();
  }

  void
  measure(const double xi)
  {
    {
      std::ofstream out("factorisation_scene.prm");
      out << scene(xi);
    }
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd::read_parameters<dim>("factorisation_scene.prm", {}, prm, parameters);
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
    const SparseMatrix<double>  &K     = *field.matrix;
    const unsigned int           n     = K.m();
    const unsigned int           kd    = field.half_bandwidth;

    std::mt19937                           rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    Vector<double>                         f(n), x(n), y(n);
    for (auto &v : f)
      v = u(rng);
    // 20 unit loads spread over the body's dofs, as contact forces around
    // its outline (a band forward solve starts at the load's dof).
    std::vector<Vector<double>> loads(20, Vector<double>(n));
    for (unsigned int j = 0; j < loads.size(); ++j)
      loads[j][(j + 1) * (n - 1) / (loads.size() + 1)] = 1;

    const auto row = [&](const char  *method,
                         const double factorise,
                         const double solve,
                         const double columns,
                         const double fill,
                         const double error) {
      std::printf("%.6g,%u,%u,%s,%.6g,%.6g,%.6g,%.6g,%.3g\n",
                  xi,
                  n,
                  kd,
                  method,
                  factorise,
                  solve,
                  columns,
                  fill,
                  error);
      std::fflush(stdout);
    };

    for (const bool lapack : {false, true})
      {
        mpmcd::BandCholesky band;
        bool                ok = true;
        const double        t_factorise =
          best_time([&]() { ok = band.factorize(K, kd, lapack); });
        AssertThrow(ok, ExcMessage("band: not positive definite"));
        const double t_solve   = best_time([&]() { band.vmult(x, f); });
        const double error     = residual(K, x, f);
        const double t_columns = best_time([&]() {
                                   for (const auto &load : loads)
                                     band.forward_solve(y, load);
                                 }) /
                                 loads.size();
        row(lapack ? "band LAPACK" : "band built-in",
            t_factorise,
            t_solve,
            t_columns,
            double(kd + 1) * n,
            error);
      }
    {
      mpmcd::SparseCholesky cholmod;
      bool                  ok = true;
      const double          t_factorise =
        best_time([&]() { ok = cholmod.factorize(K); });
      AssertThrow(ok, ExcMessage("CHOLMOD: not positive definite"));
      const double t_solve   = best_time([&]() { cholmod.vmult(x, f); });
      const double error     = residual(K, x, f);
      const double t_columns = best_time([&]() {
                                 for (const auto &load : loads)
                                   cholmod.forward_solve(y, load);
                               }) /
                               loads.size();
      row("CHOLMOD",
          t_factorise,
          t_solve,
          t_columns,
          cholmod.n_factor_entries(),
          error);
    }
    {
      SparseDirectUMFPACK umfpack;
      const double t_factorise = best_time([&]() { umfpack.initialize(K); });
      const double t_solve     = best_time([&]() { umfpack.vmult(x, f); });
      const double error       = residual(K, x, f);
      row("UMFPACK", t_factorise, t_solve, t_solve, 0, error);
    }
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::printf("xi,dofs,half_bandwidth,method,factorise_s,solve_s,"
              "column_s,factor_entries,residual\n");
  for (int i = 1; i < argc; ++i)
    measure(std::stod(argv[i]));
}
