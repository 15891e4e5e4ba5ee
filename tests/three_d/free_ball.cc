// A free ball in 3D ('Dimension = 3'), no contact.
//
// 1. Free fall: a linear elastic ball thrown up and sideways under gravity
//    (20 steps of 0.1 ms). Every point gets the same acceleration, so the
//    centre of mass follows x0 + v0 t + g t^2 / 2 and its velocity v0 + g t
//    to round-off (1e-12 of the radius, of |v0|), the ball stays stress free
//    (strain energy below 1e-9 of the kinetic), its mass and volume are
//    exact, and it does not turn (|omega| below 1e-6 rad/s).
// 2. Objectivity of the 3D neo-Hookean update, and of the linear elastic
//    one (the polar decomposition of each step): a ball spun at 157 rad/s
//    about z turns by about 90 degrees (400 steps of 25 us, the linear
//    elastic ball 200 of 50 us: twice the turn a step). A rigid rotation must
//    leave it stress free: the largest von Mises stress stays below 1e-4 E;
//    the points' volumes are det(F) times their initial volumes (1e-12), the
//    solid volume stays within 1e-4 of the start, the mass is exact, and the
//    spin stays about z (|omega_x|, |omega_y| below 1e-6 omega_z).

#include <mpmcd/body/point_properties.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <iostream>
#include <string>

#include "../tests.h"

using namespace dealii;

namespace
{
  constexpr int dim = 3;
  using P           = mpmcd::PointProperty<dim>;


  void
  free_fall()
  {
    deallog << "free fall" << std::endl;
    const std::string      scene = R"(
set Dimension = 3
subsection Time
  set End time  = 2e-3
  set Time step = 1e-4
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0, 0
  set Upper corner = 1.2e-3, 1.2e-3, 1.2e-3
end
subsection Physics
  set Gravity = 0, 0, -9.81
end
subsection Bodies
  subsection Body 0
    set Center   = 5e-4, 6e-4, 6e-4
    set Radius   = 4e-4
    set Velocity = 0.05, 0, 0.1
    set Density  = 1000
  end
end
subsection Output
  set Interval = 0
end
)";
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(scene, prm, parameters, "run_fall");
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run();
    const mpmcd::Statistics &s    = sim.get_statistics();
    const unsigned int       last = s.n_rows() - 1;
    const double             R = 4e-4, t = s.get("time", last);
    const double             x0[3] = {5e-4, 6e-4, 6e-4}, v0[3] = {0.05, 0, 0.1},
                 g[3]    = {0, 0, -9.81};
    const char *axes     = "xyz";
    double      position = 0, velocity = 0, spin = 0;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const std::string a = std::string(1, axes[d]);
        position            = std::max(position,
                            std::abs(s.get("body_0_c" + a, last) -
                                     (x0[d] + v0[d] * t + 0.5 * g[d] * t * t)));
        velocity =
          std::max(velocity,
                   std::abs(s.get("body_0_v" + a, last) - (v0[d] + g[d] * t)));
        for (unsigned int r = 0; r <= last; ++r)
          spin = std::max(spin, std::abs(s.get("body_0_omega_" + a, r)));
      }
    double strain = 0;
    for (unsigned int r = 0; r <= last; ++r)
      strain = std::max(strain,
                        s.get("strain_energy", r) / s.get("kinetic_energy", r));
    const double ball = 4. / 3 * M_PI * R * R * R;
    std::cerr << "fall: position error / R " << position / R
              << ", velocity error " << velocity << ", strain / kinetic "
              << strain << ", omega " << spin << ", volume / ball - 1 "
              << s.get("solid_volume", 0) / ball - 1 << std::endl;
    mpmcd_tests::check("centre follows x0 + v0 t + g t^2 / 2 (1e-12 R)",
                       position < 1e-12 * R);
    mpmcd_tests::check("velocity follows v0 + g t (1e-12 |v0|)",
                       velocity < 1e-12 * 0.1);
    mpmcd_tests::check("stress free (strain energy < 1e-9 kinetic)",
                       strain < 1e-9);
    mpmcd_tests::check("no rotation (|omega| < 1e-6 rad/s)", spin < 1e-6);
    mpmcd_tests::check(
      "mass and volume unchanged (1e-14)",
      std::abs(s.get("body_0_mass", last) / s.get("body_0_mass", 0) - 1) <
          1e-14 &&
        std::abs(s.get("solid_volume", last) / s.get("solid_volume", 0) - 1) <
          1e-14);
    // The seeds are sub-cells cut by the ball: their volume is the ball's
    // to the resolution of the sub-cells.
    mpmcd_tests::check("seeded volume = 4/3 pi R^3 within 1%",
                       std::abs(s.get("solid_volume", 0) / ball - 1) < 0.01);
  }



  void
  spinning_ball(const std::string &material,
                const std::string &subsection,
                const unsigned int n_steps)
  {
    deallog << "spinning ball, " << material << std::endl;
    const double      E     = 1e7;
    const std::string scene = R"(
set Dimension = 3
subsection Time
  set Time step = )" + mpmcd::format_number(1e-2 / n_steps) +
                              R"(
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0, 0
  set Upper corner = 1.4e-3, 1.4e-3, 1.4e-3
end
subsection Solver
  set Displacement tolerance = 1e-6
  set Energy tolerance       = 1e-12
end
subsection Bodies
  subsection Body 0
    set Center           = 7e-4, 7e-4, 7e-4
    set Radius           = 5e-4
    set Angular velocity = 157.07963267948966
    set Material         = )" +
                              material + R"(
    subsection )" + subsection +
                              R"(
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
    end
  end
end
subsection Output
  set Interval = 0
end
)";
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(scene,
                                 prm,
                                 parameters,
                                 "run_spin_" + subsection.substr(0, 3));
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    const auto            measure = [&](double &stress, double &identity) {
      stress = identity = 0;
      for (const auto &particle : sim.get_particle_handler())
        {
          const auto              props = particle.get_properties();
          SymmetricTensor<2, dim> s;
          Tensor<2, dim>          F;
          for (unsigned int k = 0; k < 6; ++k)
            s.access_raw_entry(k) = props[P::stress + k];
          for (unsigned int d = 0; d < dim; ++d)
            for (unsigned int e = 0; e < dim; ++e)
              F[d][e] = props[P::deformation_gradient + d * dim + e];
          stress =
            std::max(stress,
                     parameters.bodies[0].material->von_mises_stress(s, F));
          identity =
            std::max(identity,
                     std::abs(props[P::volume] /
                                (determinant(F) * props[P::initial_volume]) -
                              1));
        }
      stress   = Utilities::MPI::max(stress, MPI_COMM_WORLD);
      identity = Utilities::MPI::max(identity, MPI_COMM_WORLD);
    };
    double worst_stress = 0, worst_identity = 0;
    for (unsigned int i = 0; i < n_steps / 10; ++i)
      {
        sim.run_steps(10);
        double stress, identity;
        measure(stress, identity);
        worst_stress   = std::max(worst_stress, stress);
        worst_identity = std::max(worst_identity, identity);
      }
    const mpmcd::Statistics &stats        = sim.get_statistics();
    const unsigned int       last         = stats.n_rows() - 1;
    double                   worst_volume = 0, worst_axis = 0;
    for (unsigned int r = 0; r <= last; ++r)
      {
        worst_volume = std::max(worst_volume,
                                std::abs(stats.get("solid_volume", r) /
                                           stats.get("solid_volume", 0) -
                                         1));
        worst_axis   = std::max({worst_axis,
                                 std::abs(stats.get("body_0_omega_x", r) /
                                        stats.get("body_0_omega_z", r)),
                                 std::abs(stats.get("body_0_omega_y", r) /
                                        stats.get("body_0_omega_z", r))});
      }
    std::cerr << material
              << " spin: largest von Mises / E = " << worst_stress / E
              << ", |V / (J V0) - 1| <= " << worst_identity
              << ", volume change <= " << worst_volume
              << ", off-axis omega / omega_z <= " << worst_axis
              << ", omega_z at the end " << stats.get("body_0_omega_z", last)
              << " rad/s" << std::endl;
    mpmcd_tests::check("a rigid rotation by 90 degrees leaves no stress "
                       "(von Mises < 1e-4 E)",
                       worst_stress < 1e-4 * E);
    mpmcd_tests::check("point volume = det(F) V0 at every step (1e-12)",
                       worst_identity < 1e-12);
    mpmcd_tests::check("solid volume unchanged by the rotation (1e-4)",
                       worst_volume < 1e-4);
    mpmcd_tests::check("spin stays about z (1e-6)", worst_axis < 1e-6);
    mpmcd_tests::check("mass exact (1e-14)",
                       std::abs(stats.get("body_0_mass", last) /
                                  stats.get("body_0_mass", 0) -
                                1) < 1e-14);
    const double omega = stats.get("body_0_omega_z", last);
    deallog << "omega_z at the end / start, 2 digits: "
            << std::round(100 * omega / 157.07963267948966) / 100 << std::endl;
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  free_fall();
  spinning_ball("neo-Hookean", "Neo-Hookean", 400);
  spinning_ball("linear elastic", "Linear elastic", 200);
}
