// A ball resting on a frictionless wall under gravity in 3D: the wall's
// contacts where its plane crosses the grid lines along z ('Wall contacts =
// grid lines' on planes). At dt = 10 us and 100 us, over 4 ms or 400 steps,
// h = R/5. The ball starts stress free and bounces on the wall undamped (the
// wall force swings between 0.2 and 1.9 times the weight at 10 us), so the
// wall force is checked by the momentum balance over the second half of the
// run: its impulse equals the weight's plus the change of the ball's
// momentum, within 0.5% of the weight's. The centre does not sink (drift
// below 1e-3 h), the ball does not slide (its centre within 1e-9 h of the
// start in x and y), and no tangential force appears.

#include "../tests.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);

  const double R = 5e-4, h = 1e-4, rho = 990, g = 10;
  for (const double dt : {1e-5, 1e-4})
    {
      const std::string prm = R"(
set Dimension = 3
subsection Time
  set End time  = )" + mpmcd::format_number(std::max(4e-3, 400 * dt)) +
                              R"(
  set Time step = )" + mpmcd::format_number(dt) +
                              R"(
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0, 0
  set Upper corner = 1.2e-3, 1.2e-3, 1.2e-3
end
subsection Physics
  set Gravity = 0, 0, -10
end
subsection Bodies
  subsection Body 0
    set Center = 6e-4, 6e-4, 5e-4
    set Radius = 5e-4
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.3
    end
  end
end
subsection Walls
  set Names = floor
  subsection floor
    set Point  = 0, 0, 0
    set Normal = 0, 0, 1
  end
end
)";
      dealii::ParameterHandler prm_handler;
      mpmcd::Parameters<3>     parameters;
      mpmcd_tests::read_scene<3>(prm, prm_handler, parameters);
      mpmcd::Simulator<3> simulator(parameters, prm_handler, MPI_COMM_WORLD);
      simulator.run();
      const mpmcd::Statistics &s = simulator.get_statistics();
      // The weight of the seeded volume (the ball's to the sub-cells).
      const double weight = rho * s.get("solid_volume", 0) * g;

      const unsigned int n = s.n_rows(), first = n / 2;
      double             impulse = 0, drift = 0, slide = 0, tangential = 0;
      for (unsigned int r = first + 1; r < n; ++r)
        impulse -= s.get("wall_floor_fz", r) * s.get("dt", r);
      const double duration = s.get("time", n - 1) - s.get("time", first);
      const double momentum =
        s.get("body_0_mass", n - 1) *
        (s.get("body_0_vz", n - 1) - s.get("body_0_vz", first));
      const double balance =
        (impulse - weight * duration - momentum) / (weight * duration);
      for (unsigned int r = 0; r < n; ++r)
        {
          drift =
            std::max(drift,
                     std::abs(s.get("body_0_cz", r) - s.get("body_0_cz", 0)));
          slide      = std::max({slide,
                                 std::abs(s.get("body_0_cx", r) - 6e-4),
                                 std::abs(s.get("body_0_cy", r) - 6e-4)});
          tangential = std::max({tangential,
                                 std::abs(s.get("wall_floor_fx", r)),
                                 std::abs(s.get("wall_floor_fy", r))});
        }
      std::cerr << dt << " mean force/weight - 1 = "
                << impulse / duration / weight - 1
                << ", momentum balance / weight impulse = " << balance
                << ", drift/h = " << drift / h << ", slide/h = " << slide / h
                << ", tangential/weight = " << tangential / weight << std::endl;
      deallog << "dt = " << dt << std::endl;
      mpmcd_tests::check("  wall impulse = weight's + momentum change "
                         "within 0.5%",
                         std::abs(balance) < 0.005);
      mpmcd_tests::check("  centre drift below 1e-3 h", drift < 1e-3 * h);
      mpmcd_tests::check("  no sliding (1e-9 h)", slide < 1e-9 * h);
      mpmcd_tests::check("  no tangential force (1e-9 weight)",
                         tangential < 1e-9 * weight);
    }
}
