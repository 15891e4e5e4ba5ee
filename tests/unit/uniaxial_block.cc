// A rectangular block squeezed slowly between two frictionless walls, the
// bottom one fixed, the top one moving down: with free sides the state is
// uniaxial stress, so the wall force per unit width over the strain
// (wall displacement over height) is E in plane stress and E / (1 - nu^2)
// in plane strain; the block expands sideways by nu (plane stress) or
// nu / (1 - nu) (plane strain) times the strain, and its interior carries a
// uniform sigma_yy with sigma_xx = sigma_xy = 0. The block and the walls
// start on grid lines; the moving wall then lies between them.
//
// The paper's linear shape functions (the default). uGIMP, whose domains
// the walls cut (issue 23; before, the block was 6-7% too soft with it), is
// asserted in unit/uniaxial_block_gimp.
//
// The steps are long (1 ms) against the block's wave transit time (10 us)
// so that the trapezoidal rule is in its quasi-static limit: inertia
// (rho H^2 / (E dt^2) ~ 1e-4) and the block's vibration are negligible.

#include <mpmcd/body/point_properties.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "../tests.h"

using namespace dealii;

namespace
{
  constexpr int dim = 2;
  using P           = mpmcd::PointProperty<dim>;

  const double       E = 1e7, nu = 0.3, h = 5e-5;
  const double       x0 = 2.5e-4, x1 = 7.5e-4, H = 1e-3, W = x1 - x0;
  const double       wall_speed = 1e-4;
  const unsigned int n_steps    = 10;

  std::string
  scene(const std::string &plane, const std::string &shape_functions)
  {
    return R"(
subsection Time
  set Time step = 1e-3
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = -2e-4, -2e-4
  set Upper corner = 1.2e-3, 1.2e-3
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
    set Lower corner = 2.5e-4, 0
    set Upper corner = 7.5e-4, 1e-3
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
    set Point  = 0, 0
    set Normal = 0, 1
  end
  subsection top
    set Point    = 0, 1e-3
    set Normal   = 0, -1
    set Velocity = 0, -1e-4
  end
end
subsection Output
  set Interval = 0
end
)";
  }


  void
  run(const std::string &plane, const std::string &shape_functions)
  {
    deallog << "plane " << plane << ", " << shape_functions
            << " shape functions" << std::endl;
    const bool   plane_stress = plane == "stress";
    const double modulus      = plane_stress ? E : E / (1 - nu * nu);
    const double lateral      = plane_stress ? nu : nu / (1 - nu);

    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(scene(plane, shape_functions),
                                 prm,
                                 parameters,
                                 "run_" + plane + "_" + shape_functions);
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run_steps(n_steps);
    const mpmcd::Statistics &stats = sim.get_statistics();

    // Stiffness from the wall forces: secant at the end and the increment
    // over the second half of the run.
    const auto strain = [&](const unsigned int row) {
      return wall_speed * stats.get("time", row) / H;
    };
    const auto stiffness =
      [&](const std::string &wall, const unsigned int a, const unsigned int b) {
        const double sign = wall == "bottom" ? -1 : 1;
        const double fa =
          a == 0 ? 0 : sign * stats.get("wall_" + wall + "_fy", a);
        const double fb = sign * stats.get("wall_" + wall + "_fy", b);
        return (fb - fa) / W / (strain(b) - strain(a)) / modulus;
      };
    const unsigned int last = n_steps, mid = n_steps / 2;
    double             worst = 0;
    for (const std::string wall : {"bottom", "top"})
      {
        const double secant      = stiffness(wall, 0, last);
        const double incremental = stiffness(wall, mid, last);
        std::cout << plane << ": " << wall << " wall: secant stiffness / "
                  << (plane_stress ? "E" : "E/(1-nu^2)") << " = " << secant
                  << ", incremental " << incremental << std::endl;
        worst =
          std::max({worst, std::abs(secant - 1), std::abs(incremental - 1)});
      }
    mpmcd_tests::check("wall force / width / strain = " +
                         std::string(plane_stress ? "E" : "E/(1-nu^2)") +
                         " at both walls, secant and incremental (0.5%)",
                       worst < 5e-3);
    const double f_bottom = -stats.get("wall_bottom_fy", last);
    const double f_top    = stats.get("wall_top_fy", last);
    std::cout << plane << ": |F_bottom - F_top| / F = "
              << std::abs(f_bottom - f_top) / f_bottom << std::endl;
    mpmcd_tests::check("quasi-static: bottom and top forces agree (1e-3)",
                       std::abs(f_bottom - f_top) < 1e-3 * f_bottom);

    // Every node column of the block carries an active contact on each
    // wall (the columns x0, x0 + h, ..., x1).
    const unsigned int columns =
      static_cast<unsigned int>(std::round(W / h)) + 1;
    std::vector<unsigned int>      active(2, 0);
    std::vector<std::vector<bool>> seen(2, std::vector<bool>(columns, false));
    const auto                    &contacts = sim.get_contacts();
    const auto                    &forces   = sim.get_contact_forces();
    for (unsigned int c = 0; c < contacts.size(); ++c)
      if (forces[2 * c] > 0)
        {
          const long column = std::lround((contacts[c].location[0] - x0) / h);
          if (column >= 0 && column < long(columns) &&
              !seen[contacts[c].wall][column])
            {
              seen[contacts[c].wall][column] = true;
              ++active[contacts[c].wall];
            }
        }
    std::cout << plane << ": active contacts per column: bottom " << active[0]
              << ", top " << active[1] << " of " << columns << std::endl;
    mpmcd_tests::check("each of the 11 node columns is in contact with "
                       "both walls",
                       active[0] == columns && active[1] == columns);

    // The interior points: at least one cell from the sides and two from
    // the walls (in the initial configuration, from F and the position).
    const double        eps = strain(last);
    double              n = 0, syy = 0, exx = 0, eyy = 0;
    std::vector<double> s_yy;
    double              max_sxx = 0, max_sxy = 0;
    for (const auto &particle : sim.get_particle_handler())
      {
        const auto       props = particle.get_properties();
        const Point<dim> x     = particle.get_location();
        if (x[0] < x0 + h || x[0] > x1 - h || x[1] < 2 * h ||
            x[1] > H * (1 - eps) - 2 * h)
          continue;
        SymmetricTensor<2, dim> sigma;
        for (unsigned int k = 0;
             k < SymmetricTensor<2, dim>::n_independent_components;
             ++k)
          sigma.access_raw_entry(k) = props[P::stress + k];
        s_yy.push_back(sigma[1][1]);
        syy += sigma[1][1];
        max_sxx = std::max(max_sxx, std::abs(sigma[0][0]));
        max_sxy = std::max(max_sxy, std::abs(sigma[0][1]));
        exx += props[P::deformation_gradient + 0] - 1;
        eyy += props[P::deformation_gradient + 3] - 1;
        n += 1;
      }
    syy /= n;
    exx /= n;
    eyy /= n;
    double spread = 0;
    for (const double s : s_yy)
      spread = std::max(spread, std::abs(s - syy));
    std::cout << plane << ": " << n
              << " interior points: -sigma_yy / (M eps) = "
              << -syy / (modulus * eps) << ", spread " << spread / -syy
              << ", |sigma_xx| " << max_sxx / -syy << ", |sigma_xy| "
              << max_sxy / -syy << ", -eps_yy / eps " << -eyy / eps
              << ", eps_xx / (nu' eps) " << exx / (lateral * eps) << std::endl;
    mpmcd_tests::check("interior sigma_yy = M eps (0.5%)",
                       std::abs(-syy / (modulus * eps) - 1) < 5e-3);
    mpmcd_tests::check("interior sigma_yy uniform (0.5%)",
                       spread < 5e-3 * -syy);
    mpmcd_tests::check("interior sigma_xx, sigma_xy = 0 (0.5% of sigma_yy)",
                       max_sxx < 5e-3 * -syy && max_sxy < 5e-3 * -syy);
    mpmcd_tests::check("interior eps_yy = -strain (0.5%)",
                       std::abs(-eyy / eps - 1) < 5e-3);
    mpmcd_tests::check(std::string("interior eps_xx = ") +
                         (plane_stress ? "nu" : "nu/(1-nu)") + " strain (1%)",
                       std::abs(exx / (lateral * eps) - 1) < 1e-2);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  for (const std::string shape_functions : {"linear"})
    for (const std::string plane : {"stress", "strain"})
      run(plane, shape_functions);
}
