// Two linear elastic balls colliding in 3D, head-on and obliquely (the
// centres offset by 0.4 R across the line of motion), without friction and
// with mu = 0.5 (Coulomb's cone), h = R/5, dt = 2 us, 100 steps, every node
// kept. Over every step: the total momentum is conserved to round-off
// (1e-12 of m v0), the energy never exceeds its start, and no surface marker
// of one ball lies inside the other by more than 0.05 h (along the line to
// the other ball's centre of mass). After the collision the balls have
// separated with equal and opposite momenta and rebound. With friction the
// oblique collision slows the balls' motion along the contact's tangent and
// spins them counterclockwise about z, both the same (they are images of
// each other under a half turn about z), by (5/2) times the tangential
// velocity lost over R as for rigid balls (within 25%; measured 12.5%
// short); head-on, friction has nothing to do. (The frictionless oblique
// collision already leaves a spin of -0.12 v0 / R: the line of the
// discrete normal forces misses the centres by about 0.025 R.)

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
  constexpr int dim = 3;

  void
  collide(const std::string &name,
          const double       offset,
          const double       mu,
          double            &vx_after,
          double            &vy_after,
          double            &spin)
  {
    deallog << name << std::endl;
    const double      R = 5e-4, h = 1e-4, v0 = 1;
    const std::string scene = R"(
set Dimension = 3
subsection Time
  set End time  = 3e-4
  set Time step = 2e-6
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0, 0
  set Upper corner = 2.4e-3, 1.6e-3, 1.2e-3
end
subsection Contact
  set Tolerance            = 1e-8
  set Max sweeps           = 100000
  set Friction coefficient = )" +
                              mpmcd::format_number(mu) +
                              R"(
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Center   = 6e-4, 6e-4, 6e-4
    set Radius   = 5e-4
    set Velocity = 1, 0, 0
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.3
    end
  end
  subsection Body 1
    set Center   = 1.8e-3, )" +
                              mpmcd::format_number(6e-4 + offset) +
                              R"(, 6e-4
    set Radius   = 5e-4
    set Velocity = -1, 0, 0
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.3
    end
  end
end
subsection Output
  set Interval = 0
end
)";
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(scene, prm, parameters, "run_" + name);
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    const char           *axes          = "xyz";
    double                penetration   = 0;
    unsigned int          contact_steps = 0;
    for (unsigned int step = 0; step < 100; ++step)
      {
        sim.run_steps(1);
        const mpmcd::Statistics &s = sim.get_statistics();
        const unsigned int       r = s.n_rows() - 1;
        contact_steps += s.get("contact_nodes", r) > 0;
        for (unsigned int a = 0; a < 2; ++a)
          {
            const unsigned int b = 1 - a;
            Point<dim>         centre;
            for (unsigned int d = 0; d < dim; ++d)
              centre[d] = s.get("body_" + std::to_string(b) + "_c" +
                                  std::string(1, axes[d]),
                                r);
            const mpmcd::Outline<dim> &other = sim.get_bodies().body(b).outline;
            const mpmcd::OutlineSearch<dim> search(other, h);
            std::vector<unsigned int>       near;
            for (const Point<dim> &x :
                 sim.get_bodies().body(a).outline.markers())
              {
                if (x.distance(centre) > 1.2 * R)
                  continue;
                const Tensor<1, dim> towards =
                  (centre - x) / (centre - x).norm();
                search.segments_near(x, 2 * h, near);
                const double t =
                  search.nearest_crossing(x, towards, near, 2 * h);
                // Outside the other ball the line enters it ahead (t > 0);
                // a marker inside, near its surface, has it behind.
                if (std::isfinite(t) && t < 0)
                  penetration = std::max(penetration, -t);
              }
          }
      }
    const mpmcd::Statistics &s     = sim.get_statistics();
    const unsigned int       last  = s.n_rows() - 1;
    const double             m0    = s.get("body_0_mass", 0);
    const double             m1    = s.get("body_1_mass", 0);
    double                   drift = 0, excess = 0;
    const double e0 = s.get("kinetic_energy", 0) + s.get("strain_energy", 0);
    for (unsigned int r = 0; r <= last; ++r)
      {
        for (unsigned int d = 0; d < dim; ++d)
          {
            const std::string a = std::string(1, axes[d]);
            drift               = std::max(drift,
                             std::abs(m0 * s.get("body_0_v" + a, r) +
                                      m1 * s.get("body_1_v" + a, r)));
          }
        excess = std::max(
          excess,
          (s.get("kinetic_energy", r) + s.get("strain_energy", r)) / e0 - 1);
      }
    const double v0x = s.get("body_0_vx", last), v1x = s.get("body_1_vx", last);
    std::cerr << name << ": momentum drift / (m v0) " << drift / (m0 * v0)
              << ", energy excess " << excess << ", penetration / h "
              << penetration / h << ", steps in contact " << contact_steps
              << ", v_x after " << v0x << ' ' << v1x << ", v_y after "
              << s.get("body_0_vy", last) << ' ' << s.get("body_1_vy", last)
              << std::endl;
    mpmcd_tests::check("  momentum conserved (1e-12 m v0)",
                       drift < 1e-12 * m0 * v0);
    mpmcd_tests::check("  energy never above its start", excess <= 1e-12);
    mpmcd_tests::check("  no marker inside the other ball beyond 0.05 h",
                       penetration < 0.05 * h);
    mpmcd_tests::check("  the balls touched, then separated",
                       contact_steps > 0 && s.get("contact_nodes", last) == 0);
    mpmcd_tests::check("  they rebound with opposite momenta",
                       v0x < 0 && v1x > 0 &&
                         std::abs(m0 * v0x + m1 * v1x) < 1e-12 * m0 * v0);
    vx_after            = s.get("body_0_vx", last);
    vy_after            = s.get("body_0_vy", last);
    spin                = s.get("body_0_omega_z", last);
    const double spin_1 = s.get("body_1_omega_z", last);
    std::cerr << name << ": omega_z R / v0 " << spin * R / v0 << ' '
              << spin_1 * R / v0 << std::endl;
    if (mu > 0 && offset > 0)
      mpmcd_tests::check("  both balls spin the same way about z (5%)",
                         std::abs(spin) > 0 &&
                           std::abs(spin_1 - spin) < 0.05 * std::abs(spin));
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  double                           vx[4], vy[4], spin[4];
  collide("head-on", 0, 0, vx[0], vy[0], spin[0]);
  collide("oblique", 2e-4, 0, vx[1], vy[1], spin[1]);
  collide("head-on, mu = 0.5", 0, 0.5, vx[2], vy[2], spin[2]);
  collide("oblique, mu = 0.5", 2e-4, 0.5, vx[3], vy[3], spin[3]);
  const double R = 5e-4, v0 = 1;
  mpmcd_tests::check("head-on, friction changes nothing (1e-9 v0)",
                     std::abs(vy[2] - vy[0]) < 1e-9 * v0 &&
                       std::abs(spin[2] - spin[0]) * R < 1e-9 * v0);
  // Ball 0 after the oblique collisions: the change friction made along
  // the tangent t = (-sin a, cos a) of the contact (sin a = 0.2) and in
  // its spin.
  const double sin_a = 0.2, cos_a = std::sqrt(1 - sin_a * sin_a);
  const double dv_t   = -sin_a * (vx[3] - vx[1]) + cos_a * (vy[3] - vy[1]);
  const double d_spin = (spin[3] - spin[1]) * R;
  std::cerr << "oblique: friction's change of v_t " << dv_t << ", of omega R "
            << d_spin << ", ratio " << d_spin / dv_t << std::endl;
  mpmcd_tests::check("oblique, friction slows the motion along the tangent "
                     "and spins the balls counterclockwise",
                     std::abs(vy[3]) < std::abs(vy[1]) && dv_t > 0 &&
                       d_spin > 0);
  mpmcd_tests::check("oblique, spin gained = (5/2) tangential velocity "
                     "lost / R (25%)",
                     std::abs(d_spin / dv_t / 2.5 - 1) < 0.25);
}
