// A disk resting on a block resting on a floor under gravity (ramped up over
// 1 ms), xi = 0.05, dt = 10 us, 10 ms: the floor carries the weight of both
// bodies (its force averaged over the last 5 ms within 0.5% of the total
// weight) through the body-body contact, the disk neither sinks into the
// block nor leaves it (its centre moves by less than h/10), and at rest
// the outermost material points of the two bodies stay apart by a positive
// distance below one cell (the apparent gap, printed against h).

#include "../tests.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);
  const double R = 5e-4, h = 5e-5, rho = 990, g = 10;
  const double block  = 1e-3 * 4e-4;
  const double weight = rho * (M_PI * R * R + block) * g;

  const std::string        scene = R"(
subsection Time
  set End time  = 0.01
  set Time step = 1e-5
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, -1e-4
  set Upper corner = 1.2e-3, 1.5e-3
end
subsection Physics
  set Gravity           = 0, -10
  set Gravity ramp time = 1e-3
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Shape        = rectangle
    set Lower corner = 1e-4, 0
    set Upper corner = 1.1e-3, 4e-4
  end
  subsection Body 1
    set Shape  = disk
    set Center = 6e-4, 9e-4
    set Radius = 5e-4
  end
end
subsection Walls
  set Names = floor
  subsection floor
    set Point  = 0, 0
    set Normal = 0, 1
  end
end
subsection Output
  set Interval = 0
end
)";
  dealii::ParameterHandler prm;
  mpmcd::Parameters<2>     parameters;
  mpmcd_tests::read_scene<2>(scene, prm, parameters);
  mpmcd::Simulator<2> sim(parameters, prm, MPI_COMM_WORLD);
  sim.run();
  const mpmcd::Statistics &s = sim.get_statistics();

  double       force = 0, drift = 0;
  unsigned int n = 0;
  for (unsigned int r = 0; r < s.n_rows(); ++r)
    {
      if (s.get("time", r) > 5e-3 + 1e-12)
        {
          force -= s.get("wall_floor_fy", r);
          ++n;
        }
      drift =
        std::max(drift,
                 std::hypot(s.get("body_1_cx", r) - s.get("body_1_cx", 0),
                            s.get("body_1_cy", r) - s.get("body_1_cy", 0)));
    }
  force /= n;

  // The apparent gap: the least distance between points of the two bodies.
  std::vector<Point<2>> points[2];
  for (const auto &particle : sim.get_particle_handler())
    points[static_cast<unsigned int>(
             particle.get_properties()[mpmcd::PointProperty<2>::body_id])]
      .push_back(particle.get_location());
  double gap = 1;
  for (const auto &p : points[0])
    for (const auto &q : points[1])
      gap = std::min(gap, p.distance(q));

  std::cerr << "floor force / weight - 1 = " << force / weight - 1
            << ", disk drift / h = " << drift / h
            << ", apparent gap / h = " << gap / h << std::endl;
  mpmcd_tests::check("floor force = total weight within 0.5%",
                     std::abs(force / weight - 1) < 0.005);
  mpmcd_tests::check("the disk stays on the block (drift below h/10)",
                     drift < 0.1 * h);
  mpmcd_tests::check("apparent gap between the bodies' points in (0, h)",
                     gap > 0 && gap < h);
}
