// The compressible neo-Hookean law in the simulator.
//
// 1. Objectivity: a free disk spun at 157 rad/s turns by 90 degrees in 400
//    steps (89 degrees: the transfers damp omega by 3%). A rigid rotation
//    must leave it stress free: the largest von
//    Mises stress stays below 1e-4 E (the centrifugal stress is 6e-10 E;
//    what remains is the time discretisation, the stretch (omega dt)^2 / 2
//    of a step's straight-line displacement, 8e-6). The points' volumes are
//    det(F) times their initial volumes at every step (to 1e-12) and
//    their area stays within 1e-4 of the start; the mass is exact.
// 2. A disk squeezed between two frictionless plates (the Hertz set-up,
//    coarse: xi = 0.05) to d = 0.01 R: at this small strain the force
//    agrees with the linear law's within 1%; Newton's increments fall
//    quadratically in the last step (C1_{k+1} <= 10 C1_k^2 once C1 < 1e-2,
//    and one iteration from below 1e-4 to below 1e-9, where the contact
//    solve's round-off, ~1e-10, stops it), the ratios printed.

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
  const double E    = 1e7;

  const std::string material = R"(
    set Material = neo-Hookean
    subsection Neo-Hookean
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
)";


  void
  spinning_disk()
  {
    deallog << "spinning disk" << std::endl;
    const std::string      scene = R"(
subsection Time
  set Time step = 2.5e-5
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0
  set Upper corner = 2e-3, 2e-3
end
subsection Solver
  set Displacement tolerance = 1e-6
  set Energy tolerance       = 1e-12
end
subsection Bodies
  subsection Body 0
    set Center           = 1e-3, 1e-3
    set Radius           = 5e-4
    set Angular velocity = 157.07963267948966
)" + material + R"(
  end
end
subsection Output
  set Interval = 0
end
)";
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(scene, prm, parameters, "run_spin");
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    const auto            measure = [&](double &stress, double &identity) {
      stress = identity = 0;
      for (const auto &particle : sim.get_particle_handler())
        {
          const auto              props = particle.get_properties();
          SymmetricTensor<2, dim> s;
          Tensor<2, dim>          F;
          for (unsigned int k = 0; k < 3; ++k)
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
    for (unsigned int i = 0; i < 40; ++i)
      {
        sim.run_steps(10);
        double stress, identity;
        measure(stress, identity);
        worst_stress   = std::max(worst_stress, stress);
        worst_identity = std::max(worst_identity, identity);
      }
    const mpmcd::Statistics &stats      = sim.get_statistics();
    const unsigned int       last       = stats.n_rows() - 1;
    double                   worst_area = 0;
    for (unsigned int r = 0; r <= last; ++r)
      worst_area = std::max(worst_area,
                            std::abs(stats.get("solid_volume", r) /
                                       stats.get("solid_volume", 0) -
                                     1));
    std::cout << "spin: largest von Mises / E = " << worst_stress / E
              << ", |V / (J V0) - 1| <= " << worst_identity
              << ", area change <= " << worst_area << ", omega at the end "
              << stats.get("body_0_omega", last) << " rad/s" << std::endl;
    mpmcd_tests::check("a rigid rotation by 90 degrees leaves no stress "
                       "(von Mises < 1e-4 E)",
                       worst_stress < 1e-4 * E);
    mpmcd_tests::check("point volume = det(F) V0 at every step (1e-12)",
                       worst_identity < 1e-12);
    mpmcd_tests::check("solid area unchanged by the rotation (1e-4)",
                       worst_area < 1e-4);
    mpmcd_tests::check("mass exact (1e-14)",
                       std::abs(stats.get("body_0_mass", last) /
                                  stats.get("body_0_mass", 0) -
                                1) < 1e-14);
  }


  mpmcd::Statistics
  squeezed_disk(const std::string   &material_text,
                const std::string   &name,
                std::vector<double> &c1)
  {
    const std::string      scene = R"(
subsection Time
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 1.1e-3, 1.05e-3
end
subsection Solver
  set Displacement tolerance = 1e-9
  set Energy tolerance       = 1e-18
  set Max Newton iterations  = 50
end
subsection Contact
  set Tolerance     = 1e-13
  set Max sweeps    = 1000000
  set Wall contacts = grid lines
end
subsection Bodies
  subsection Body 0
    set Center   = 5.5e-4, 5e-4
    set Radius   = 5e-4
    set Velocity = 0, -0.025
)" + material_text + R"(
  end
end
subsection Walls
  set Names = bottom, top
  subsection bottom
    set Point    = 0, 0
    set Normal   = 0, 1
  end
  subsection top
    set Point    = 0, 1e-3
    set Normal   = 0, -1
    set Velocity = 0, -0.05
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
    sim.run_steps(200);
    c1 = sim.get_newton_monitor().c1_history();
    return sim.get_statistics();
  }


  void
  squeezed()
  {
    deallog << "disk between plates to d = 0.01 R" << std::endl;
    std::vector<double> c1, c1_linear;
    const auto          nh   = squeezed_disk(material, "neo_hookean", c1);
    const auto          le   = squeezed_disk(R"(
    set Material = linear elastic
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
)",
                                  "linear",
                                  c1_linear);
    const unsigned int  last = nh.n_rows() - 1;
    const double        f_nh = nh.get("wall_top_fy", last);
    const double        f_le = le.get("wall_top_fy", last);
    std::cout << "squeeze: F neo-Hookean " << f_nh << " N/m, linear " << f_le
              << ", ratio " << f_nh / f_le << std::endl;
    mpmcd_tests::check("small strain: neo-Hookean force = linear law's (1%)",
                       std::abs(f_nh / f_le - 1) < 1e-2);

    std::cout << "squeeze: last step, " << c1.size() << " iterations, C1:";
    for (const double c : c1)
      std::cout << ' ' << c;
    std::cout << std::endl << "squeeze: C1_{k+1} / C1_k^2:";
    double max_ratio = 0;
    bool   fast      = false;
    for (unsigned int k = 1; k < c1.size(); ++k)
      {
        const double ratio = c1[k] / (c1[k - 1] * c1[k - 1]);
        std::cout << ' ' << ratio;
        // Above the round-off floor of the contact solve (~1e-10).
        if (c1[k - 1] < 1e-2 && c1[k] > 1e-9)
          max_ratio = std::max(max_ratio, ratio);
        fast = fast || (c1[k - 1] < 1e-4 && c1[k] < 1e-9);
      }
    std::cout << std::endl;
    mpmcd_tests::check("Newton converges quadratically (C1_{k+1} <= 10 "
                       "C1_k^2 below 1e-2; one iteration from < 1e-4 to "
                       "< 1e-9)",
                       max_ratio <= 10 && fast);
  }
} // namespace


int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  spinning_disk();
  squeezed();
}
