// A disk resting on a wall under gravity, at dt = 1 us, 10 us and 100 us
// (up to 200 times the elastic limit h/c), over 4 ms or 400 steps: the wall
// force averaged over the second half of the run equals the weight within 0.5%,
// and the centre does not sink (drift below 1e-3 h over the run). A contact
// that behaved like a dashpot at large steps would let the disk sink.

#include "../tests.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);

  const double R = 5e-4, h = 5e-5, rho = 990, g = 10;
  const double weight = rho * M_PI * R * R * g;
  for (const double dt : {1e-6, 1e-5, 1e-4})
    {
      const std::string prm = R"(
subsection Time
  set End time  = )" + mpmcd::format_number(std::max(4e-3, 400 * dt)) +
                              R"(
  set Time step = )" + mpmcd::format_number(dt) +
                              R"(
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 1.1e-3, 1.1e-3
end
subsection Physics
  set Gravity = 0, -10
end
subsection Bodies
  subsection Body 0
    set Center = 5.5e-4, 5e-4
    set Radius = 5e-4
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
    end
  end
end
subsection Walls
  set Names = floor
  subsection floor
    set Point  = 0, 0
    set Normal = 0, 1
  end
end
)";
      dealii::ParameterHandler prm_handler;
      mpmcd::Parameters<2>     parameters;
      mpmcd_tests::read_scene<2>(prm, prm_handler, parameters);
      mpmcd::Simulator<2> simulator(parameters, prm_handler, MPI_COMM_WORLD);
      simulator.run();
      const mpmcd::Statistics &s = simulator.get_statistics();

      // Average over the second half of the run (the trapezoidal rule does
      // not damp the elastic oscillation of the disk, which starts
      // stress-free and sags onto the wall).
      const unsigned int n     = s.n_rows();
      double             force = 0, drift = 0;
      unsigned int       count = 0;
      for (unsigned int r = n / 2; r < n; ++r, ++count)
        force += s.get("wall_floor_fy", r);
      force /= count;
      for (unsigned int r = 0; r < n; ++r)
        drift =
          std::max(drift,
                   std::abs(s.get("body_0_cy", r) - s.get("body_0_cy", 0)));
      std::cerr << dt << " force/weight - 1 = " << -force / weight - 1
                << ", drift/h = " << drift / h << std::endl;
      deallog << "dt = " << dt << std::endl;
      mpmcd_tests::check("  wall force = weight within 0.5%",
                         std::abs(-force / weight - 1) < 0.005);
      mpmcd_tests::check("  centre drift below 1e-3 h", drift < 1e-3 * h);
    }
}
