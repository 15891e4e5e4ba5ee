// The block of unit/uniaxial_block (E = 1e7, nu = 0.3, 0.5 mm x 1 mm,
// squeezed by 1e-3 between two frictionless walls in 10 quasi-static steps)
// with the shape functions of the Hertz scene, uGIMP, at three resolutions
// (10, 20 and 40 cells over the height), the sides on grid lines, and with
// the walls on grid lines and 0.3 h off them: the wall force per width over the
// strain is E in plane stress and E / (1 - nu^2) in plane strain, within 0.5%
// at both walls. Issue 23: nodes that a GIMP point reaches across a wall, with
// no contact of their own, take a sliver of mass and stiffness, move freely and
// relax the stress of every point that reaches them.

#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <iostream>
#include <string>

#include "../tests.h"

using namespace dealii;

namespace
{
  constexpr int dim = 2;

  const double       E = 1e7, nu = 0.3, H = 1e-3, W = 5e-4;
  const double       wall_speed = 1e-4;
  const unsigned int n_steps    = 10;

  std::string
  scene(const std::string &plane,
        const std::string &shape_functions,
        const double       h,
        const double       y0)
  {
    const auto s = [](const double x) { return mpmcd::format_number(x); };
    return R"(
subsection Time
  set Time step = 1e-3
end
subsection Grid
  set Cell size    = )" +
           s(h) + R"(
  set Lower corner = -2.5e-4, -2e-4
  set Upper corner = 1.25e-3, 1.4e-3
  set Shape functions = )" +
           shape_functions + R"(
end
subsection Solver
  set Displacement tolerance = 1e-8
  set Energy tolerance       = 1e-14
  set Max Newton iterations  = 50
end
subsection Contact
  set Tolerance  = 1e-11
  set Max sweeps = 1000000
end
subsection Bodies
  subsection Body 0
    set Shape        = rectangle
    set Lower corner = 2.5e-4, )" +
           s(y0) + R"(
    set Upper corner = 7.5e-4, )" +
           s(y0 + H) + R"(
    set Density      = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.3
      set Plane           = )" +
           plane + R"(
    end
  end
end
subsection Walls
  set Names = bottom, top
  subsection bottom
    set Point  = 0, )" +
           s(y0) + R"(
    set Normal = 0, 1
  end
  subsection top
    set Point    = 0, )" +
           s(y0 + H) + R"(
    set Normal   = 0, -1
    set Velocity = 0, -1e-4
  end
end
subsection Output
  set Interval = 0
end
)";
  }


  /** The worst |stiffness / modulus - 1| over both walls, secant and over
   * the second half. */
  double
  run(const std::string &plane,
      const std::string &shape_functions,
      const double       h,
      const double       offset)
  {
    const bool             plane_stress = plane == "stress";
    const double           modulus      = plane_stress ? E : E / (1 - nu * nu);
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(scene(plane, shape_functions, h, offset * h),
                                 prm,
                                 parameters,
                                 "run");
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run_steps(n_steps);
    const mpmcd::Statistics &stats  = sim.get_statistics();
    const auto               strain = [&](const unsigned int row) {
      return wall_speed * stats.get("time", row) / H;
    };
    double worst = 0;
    for (const std::string wall : {"bottom", "top"})
      for (const unsigned int a : {0u, n_steps / 2})
        {
          const double sign = wall == "bottom" ? -1 : 1;
          const double fa =
            a == 0 ? 0 : sign * stats.get("wall_" + wall + "_fy", a);
          const double fb = sign * stats.get("wall_" + wall + "_fy", n_steps);
          const double k =
            (fb - fa) / W / (strain(n_steps) - strain(a)) / modulus;
          std::cerr << plane << ' ' << shape_functions << " h = " << h
                    << " offset " << offset << " h: " << wall
                    << (a == 0 ? " secant " : " incremental ") << k - 1
                    << std::endl;
          worst = std::max(worst, std::abs(k - 1));
        }
    return worst;
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  for (const std::string plane : {"stress", "strain"})
    for (const double h : {1e-4, 5e-5, 2.5e-5})
      for (const double offset : {0., 0.3})
        {
          const double worst = run(plane, "gimp", h, offset);
          mpmcd_tests::check("plane " + plane +
                               ", gimp, h = " + mpmcd::format_number(h) +
                               ", walls " + (offset == 0 ? "on" : "off") +
                               " grid lines: wall force / width / strain = " +
                               (plane == "stress" ? "E" : "E/(1-nu^2)") +
                               " (0.5%)",
                             worst < 5e-3);
        }
}
