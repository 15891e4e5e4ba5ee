// A linear elastic ball on a wall with Coulomb friction in 3D ('Wall
// contacts = outline', h = R/5, dt = 10 us; the friction in the contact
// frame's two tangents, Coulomb's cone in the Gauss-Seidel):
//  * doc/step-4's scene, prm/rolling-3d.prm, at h = R/5 for 10 ms: rolling
//    down a 45 degree incline (gravity tilted, mu = 0.6),
//    s = x / (g t^2 sin theta) (least-squares fit over the run) within 3.5%
//    of the rigid ball's 5/14 (the figures at h = R/10 are in doc/step-4),
//    omega R / v within 5% of 1 (fit over t >= 2 ms), lift of the centre
//    below 5e-3 R, the wall's friction impulse equal to the weight's
//    along the slope less the ball's momentum (to 1e-5 of the weight's), and
//    no drift across the slope beyond 1e-3 h (the geodesic surface is not
//    mirror symmetric in y, so neither are its contacts);
//  * the same without friction for 2 ms: sliding, s within 1% of 1/2 and
//    no spin (omega R / v below 1e-6);
//  * launched along the floor at 30 degrees to x without spin (mu = 0.3,
//    gravity normal to the floor) for 3 ms, while it slides: the friction
//    impulse is mu times the normal one (1%), it points against the
//    launch direction (1e-3 rad), the velocity keeps its direction (1e-3
//    rad) and it falls at mu g (2%): the cone has no preferred direction
//    in the tangent plane.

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
  const double  R = 5e-4, h = 1e-4, g = 10;

  // The scene: a ball of radius R touching the floor z = 0 at the origin.
  std::string
  scene(const std::string &end_time,
        const std::string &gravity,
        const std::string &velocity,
        const std::string &mu)
  {
    return R"(
set Dimension = 3
subsection Time
  set End time  = )" +
           end_time + R"(
  set Time step = 1e-5
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = -6e-4, -6e-4, -1e-4
  set Upper corner = 1.4e-3, 6e-4, 1.1e-3
end
subsection Solver
  set Displacement tolerance = 0.1
  set Energy tolerance       = 1e-3
  set Max Newton iterations  = 30
end
subsection Contact
  set Tolerance     = 1e-8
  set Max sweeps    = 100000
  set Wall contacts = outline
end
subsection Physics
  set Gravity = )" +
           gravity + R"(
end
subsection Bodies
  subsection Body 0
    set Center   = 0, 0, 5e-4
    set Radius   = 5e-4
    set Velocity = )" +
           velocity + R"(
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.3
    end
  end
end
subsection Walls
  set Names = floor
  subsection floor
    set Point                = 0, 0, 0
    set Normal               = 0, 0, 1
    set Friction coefficient = )" +
           mu + R"(
  end
end
subsection Output
  set Interval = 0
end
)";
  }


  // doc/step-4's scene at h = R/5 for 10 ms.
  mpmcd::Statistics
  run_step_4()
  {
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd::read_parameters<dim>(SOURCE_DIR "/../../prm/rolling-3d.prm",
                                {{"Grid/Cell size", "1e-4"},
                                 {"Time/End time", "0.01"},
                                 {"Output/Directory", "run_rolling"},
                                 {"Output/Interval", "0"},
                                 {"Output/Progress", "false"},
                                 {"Output/Timer summary", "false"}},
                                prm,
                                parameters);
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run();
    return sim.get_statistics();
  }


  mpmcd::Statistics
  run(const std::string &name, const std::string &prm_text)
  {
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(prm_text, prm, parameters, "run_" + name);
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run();
    return sim.get_statistics();
  }


  // s of the least-squares fit x - x0 = s g t^2 sin(theta).
  double
  fit_s(const mpmcd::Statistics &s, const double sin_theta)
  {
    double num = 0, den = 0;
    for (unsigned int r = 1; r < s.n_rows(); ++r)
      {
        const double t   = s.get("time", r);
        const double tau = g * t * t * sin_theta;
        num += (s.get("body_0_cx", r) - s.get("body_0_cx", 0)) * tau;
        den += tau * tau;
      }
    return num / den;
  }


  void
  test_rolling()
  {
    deallog << "rolling down 45 degrees, mu = 0.6 (prm/rolling-3d.prm)"
            << std::endl;
    const double            c     = g / std::sqrt(2.);
    const mpmcd::Statistics s     = run_step_4();
    const double            s_fit = fit_s(s, 1 / std::sqrt(2.));
    double ov = 0, vv = 0, lift = 0, across = 0, fx = 0, fz = 0;
    for (unsigned int r = 1; r < s.n_rows(); ++r)
      {
        const double v = s.get("body_0_vx", r);
        if (s.get("time", r) >= 2e-3)
          {
            ov += s.get("body_0_omega_y", r) * R * v;
            vv += v * v;
          }
        lift   = std::max(lift, s.get("body_0_cz", r) - s.get("body_0_cz", 0));
        across = std::max(across, std::abs(s.get("body_0_cy", r)));
        fx += s.get("wall_incline_fx", r) * s.get("dt", r);
        fz += s.get("wall_incline_fz", r) * s.get("dt", r);
      }
    const double       ratio = std::abs(fx / fz);
    const unsigned int last  = s.n_rows() - 1;
    const double       m     = s.get("body_0_mass", last);
    const double       t1    = s.get("time", last);
    // The wall's force is the reaction: its x impulse is the friction's on
    // the ball with the sign changed.
    const double balance =
      (m * c * t1 - fx - m * s.get("body_0_vx", last)) / (m * c * t1);
    std::cerr << "rolling: s " << s_fit << " (5/14 = " << 5. / 14
              << "), omega R / v " << ov / vv << ", lift / R " << lift / R
              << ", across / h " << across / h << ", friction / normal "
              << ratio << " (2/7 = " << 2. / 7 << "), momentum balance "
              << balance << std::endl;
    mpmcd_tests::check("  s within 3.5% of 5/14",
                       std::abs(s_fit / (5. / 14) - 1) < 0.035);
    mpmcd_tests::check("  omega R / v within 5% of 1",
                       std::abs(ov / vv - 1) < 0.05);
    mpmcd_tests::check("  lift below 5e-3 R", lift < 5e-3 * R);
    mpmcd_tests::check("  friction impulse = weight's along the slope - "
                       "momentum (1e-5)",
                       std::abs(balance) < 1e-5);
    mpmcd_tests::check("  no drift across the slope beyond 1e-3 h",
                       across < 1e-3 * h);
  }


  void
  test_frictionless()
  {
    deallog << "sliding down 45 degrees, mu = 0" << std::endl;
    const double      c = g / std::sqrt(2.);
    const std::string gravity =
      mpmcd::format_number(c) + ", 0, " + mpmcd::format_number(-c);
    const mpmcd::Statistics s =
      run("frictionless", scene("0.002", gravity, "0, 0, 0", "0"));
    const unsigned int last  = s.n_rows() - 1;
    const double       s_fit = fit_s(s, 1 / std::sqrt(2.));
    const double       spin =
      std::abs(s.get("body_0_omega_y", last) * R / s.get("body_0_vx", last));
    std::cerr << "frictionless: s " << s_fit << ", omega R / v " << spin
              << std::endl;
    mpmcd_tests::check("  s within 1% of 1/2",
                       std::abs(s_fit / 0.5 - 1) < 0.01);
    mpmcd_tests::check("  no spin (omega R / v below 1e-6)", spin < 1e-6);
  }


  void
  test_sliding()
  {
    deallog << "sliding along the floor at 30 degrees, mu = 0.3" << std::endl;
    const double      mu = 0.3, v0 = 0.05, phi = numbers::PI / 6;
    const std::string velocity =
      mpmcd::format_number(v0 * std::cos(phi)) + ", " +
      mpmcd::format_number(v0 * std::sin(phi)) + ", 0";
    const mpmcd::Statistics s =
      run("sliding", scene("0.003", "0, 0, -10", velocity, "0.3"));
    // The slip lasts 2 v0 / (7 mu g) = 4.8 ms for a rigid ball.
    double       fx = 0, fy = 0, fz = 0, turn = 0, against = 0;
    const double t1 = s.get("time", s.n_rows() - 1);
    for (unsigned int r = 1; r < s.n_rows(); ++r)
      {
        const double dt = s.get("dt", r);
        const double wx = s.get("wall_floor_fx", r),
                     wy = s.get("wall_floor_fy", r);
        fx += wx * dt;
        fy += wy * dt;
        fz += s.get("wall_floor_fz", r) * dt;
        const double vx = s.get("body_0_vx", r), vy = s.get("body_0_vy", r);
        turn = std::max(turn, std::abs(std::atan2(vy, vx) - phi));
        // The force on the wall is the friction's reaction: along v.
        if (std::hypot(wx, wy) > 0)
          against = std::max(against,
                             std::abs(std::atan2(wy, wx) - std::atan2(vy, vx)));
      }
    const double ratio        = std::hypot(fx, fy) / std::abs(fz);
    const double direction    = std::abs(std::atan2(fy, fx) - phi);
    const double speed        = std::hypot(s.get("body_0_vx", s.n_rows() - 1),
                                    s.get("body_0_vy", s.n_rows() - 1));
    const double deceleration = (v0 - speed) / t1;
    std::cerr << "sliding: friction / normal " << ratio
              << ", impulse direction - launch " << direction
              << ", largest angle to v in a step " << against << ", turn of v "
              << turn << ", deceleration / (mu g) " << deceleration / (mu * g)
              << std::endl;
    mpmcd_tests::check("  friction impulse = mu normal impulse (1%)",
                       std::abs(ratio / mu - 1) < 0.01);
    mpmcd_tests::check("  friction impulse against the launch direction "
                       "(1e-3 rad)",
                       direction < 1e-3);
    mpmcd_tests::check("  the velocity keeps its direction (1e-3 rad)",
                       turn < 1e-3);
    mpmcd_tests::check("  deceleration mu g (2%)",
                       std::abs(deceleration / (mu * g) - 1) < 0.02);
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  test_rolling();
  test_frictionless();
  test_sliding();
}
