// Two soft disks colliding (prm/two-disks.prm, xi = 0.05, dt = 1 us), step
// by step:
//  * head-on and symmetric (+1 and -1 m/s), frictionless: the collision
//    stays mirror-symmetric (centres and velocities to 1e-9);
//  * head-on with unequal speeds (+1 and -0.5 m/s), frictionless, and
//    oblique (impact parameter R/2) with friction 0.5: the total momentum
//    is conserved to 1e-10 of its initial magnitude at every step; the
//    disks part again;
//  * the head-on case with unequal speeds with disk 1 rigid ('Bodies/Body
//    1/Rigid': three degrees of freedom, in the same contact solve as the
//    soft disk), and the oblique case with friction against the rigid disk:
//    the same checks (with the gap at the node only, 'Contact/Gap patch =
//    0', the oblique one gained 3.1% of energy while they touched);
//  * in every case no material point of one disk ever lies inside the other
//    disk's outline polygon (crossing-number test against the moved
//    outline, every step), and the kinetic plus strain energy never exceeds
//    its initial value by more than 1%.

#include "../tests.h"

namespace
{
  // Whether @p p lies inside the closed polygon @p poly (crossing number).
  bool
  inside(const Point<2> &p, const std::vector<Point<2>> &poly)
  {
    bool               in = false;
    const unsigned int n  = poly.size();
    for (unsigned int i = 0, j = n - 1; i < n; j = i++)
      if ((poly[i][1] > p[1]) != (poly[j][1] > p[1]) &&
          p[0] < (poly[j][0] - poly[i][0]) * (p[1] - poly[i][1]) /
                     (poly[j][1] - poly[i][1]) +
                   poly[i][0])
        in = !in;
    return in;
  }

  struct Run
  {
    double max_momentum_error = 0, max_energy_growth = 0,
           max_symmetry_error  = 0;
    unsigned int points_inside = 0;
    bool         parted        = false;
  };

  Run
  run(const std::string &v0,
      const std::string &v1,
      const std::string &center1,
      const std::string &mu,
      const std::string &name,
      const std::string &rigid)
  {
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    mpmcd::read_parameters<2>(SOURCE_DIR "/../../prm/two-disks.prm",
                              {{"Bodies/Body 0/Velocity", v0},
                               {"Bodies/Body 1/Velocity", v1},
                               {"Bodies/Body 1/Center", center1},
                               {"Contact/Friction coefficient", mu},
                               {"Bodies/Body 1/Rigid", rigid},
                               {"Output/Directory", "run_" + name},
                               {"Output/Interval", "0"},
                               {"Output/Progress", "false"},
                               {"Output/Timer summary", "false"}},
                              prm,
                              parameters);
    mpmcd::Simulator<2>      sim(parameters, prm, MPI_COMM_WORLD);
    const mpmcd::Statistics &s = sim.get_statistics();
    Run                      result;
    const unsigned int       n_steps = 300;
    double                   p0x = 0, p0y = 0, e0 = 0, scale = 0;
    for (unsigned int k = 0; k <= n_steps; ++k)
      {
        if (k > 0)
          sim.run_steps(1);
        else
          sim.run_steps(0);
        const unsigned int r = s.n_rows() - 1;
        const double m0 = s.get("body_0_mass", r), m1 = s.get("body_1_mass", r);
        const double px =
          m0 * s.get("body_0_vx", r) + m1 * s.get("body_1_vx", r);
        const double py =
          m0 * s.get("body_0_vy", r) + m1 * s.get("body_1_vy", r);
        const double e = s.get("kinetic_energy", r) + s.get("strain_energy", r);
        if (k == 0)
          {
            p0x   = px;
            p0y   = py;
            e0    = e;
            scale = m0 * std::abs(s.get("body_0_vx", r)) +
                    m1 * std::abs(s.get("body_1_vx", r));
          }
        result.max_momentum_error =
          std::max(result.max_momentum_error,
                   std::hypot(px - p0x, py - p0y) / scale);
        result.max_energy_growth =
          std::max(result.max_energy_growth, e / e0 - 1);
        result.max_symmetry_error = std::max(
          {result.max_symmetry_error,
           std::abs(s.get("body_0_cx", r) + s.get("body_1_cx", r) - 2.4e-3) /
             5e-4,
           std::abs(s.get("body_0_cy", r) - s.get("body_1_cy", r)) / 5e-4,
           std::abs(s.get("body_0_vx", r) + s.get("body_1_vx", r))});

        // Points inside the other body's outline.
        for (const auto &particle : sim.get_particle_handler())
          {
            const unsigned int b = static_cast<unsigned int>(
              particle.get_properties()[mpmcd::PointProperty<2>::body_id]);
            if (inside(particle.get_location(),
                       sim.get_outline(1 - b).markers()))
              ++result.points_inside;
          }
        if (k == n_steps)
          result.parted = s.get("contact_nodes", r) == 0 &&
                          s.get("body_1_vx", r) > s.get("body_0_vx", r);
      }
    result.points_inside =
      Utilities::MPI::sum(result.points_inside, MPI_COMM_WORLD);
    std::cerr << name << ": momentum " << result.max_momentum_error
              << ", energy growth " << result.max_energy_growth << ", symmetry "
              << result.max_symmetry_error << ", points inside "
              << result.points_inside << std::endl;
    return result;
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);

  struct Case
  {
    const char *title, *v1, *center1, *mu, *name;
    bool        symmetric;
    const char *rigid = "false";
  };
  for (const Case &c : {Case{"head-on, symmetric, frictionless",
                             "-1, 0",
                             "1.8e-3, 6e-4",
                             "0",
                             "symmetric",
                             true},
                        Case{"head-on, +1 and -0.5 m/s, frictionless",
                             "-0.5, 0",
                             "1.8e-3, 6e-4",
                             "0",
                             "unequal",
                             false},
                        Case{"oblique (b = R/2), friction 0.5",
                             "-1, 0",
                             "1.8e-3, 8.5e-4",
                             "0.5",
                             "oblique",
                             false},
                        Case{"soft against rigid, head-on, +1 and -0.5 m/s, "
                             "frictionless",
                             "-0.5, 0",
                             "1.8e-3, 6e-4",
                             "0",
                             "rigid_unequal",
                             false,
                             "true"},
                        Case{"soft against rigid, oblique (b = R/2), friction "
                             "0.5",
                             "-1, 0",
                             "1.8e-3, 8.5e-4",
                             "0.5",
                             "rigid_oblique",
                             false,
                             "true"}})
    {
      const Run r = run("1, 0", c.v1, c.center1, c.mu, c.name, c.rigid);
      deallog << c.title << ':' << std::endl;
      if (c.symmetric)
        mpmcd_tests::check("  stays mirror-symmetric (1e-9)",
                           r.max_symmetry_error < 1e-9);
      else
        mpmcd_tests::check("  momentum conserved (1e-10)",
                           r.max_momentum_error < 1e-10);
      mpmcd_tests::check("  no point inside the other disk",
                         r.points_inside == 0);
      mpmcd_tests::check("  energy never grows by 1%",
                         r.max_energy_growth < 0.01);
      mpmcd_tests::check("  the disks part again", r.parted);
    }
}
