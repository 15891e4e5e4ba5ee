// Rigid balls in 3D ('Bodies/Body k/Rigid' = true: six degrees of freedom,
// the translation and the rotation vector, Euler's equations with the
// inertia tensor of the points), h = R/5:
//  * a ball thrown under gravity and spinning about z at 157 rad/s for
//    10 ms (100 steps of 0.1 ms): the centre on x0 + v0 t + g t^2 / 2 and
//    its velocity exact (1e-12), the spin kept (1e-12) with no other
//    component, and every surface marker where the rigid motion puts it,
//    c(t) + R_z(omega t) (x0 - c0), to 1e-12 R;
//  * doc/step-4's incline (prm/rolling-3d.prm, 45 degrees, mu = 0.6) with
//    the ball rigid, 10 ms at 0.1 ms steps: s = x / (g t^2 sin theta)
//    within 1% of 5/14, omega R / v within 2% of 1 (t >= 2 ms), no lift
//    beyond 1e-3 R, the friction impulse equal to the weight's along the
//    slope less the momentum (1e-9); stopped after 50 steps with a
//    checkpoint and resumed (exact sums), the same bits as in one piece
//    (on two ranks: the checkpoint of two ranks resumed on two);
//  * two balls colliding obliquely (centres 0.4 R apart across the motion)
//    with mu = 0.5 at 1 m/s each: momentum conserved to 1e-12 of m v0, the
//    energy never above its start, the angular momentum about the origin,
//    sum m c x v + I omega with each ball's inertia tensor, kept to 1e-3 of
//    m v0 R (not to round-off: the trapezoidal rule takes a body's moments
//    about its centre at the step's start; 2.9e-4 measured, the same at
//    half the step), and each ball's spin against the tangential velocity
//    it gained, omega R / dv_t, within 5% of m R^2 / I_zz (5/2 for a solid
//    ball): the rigid balls stick in the contact.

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
  const double  R = 5e-4, h = 1e-4;
  const char   *axes = "xyz";

  // Body b's vector statistic @p name ("c", "v", "omega") in row @p r.
  Tensor<1, dim>
  vector_of(const mpmcd::Statistics &s,
            const unsigned int       b,
            const std::string       &name,
            const unsigned int       r)
  {
    Tensor<1, dim> t;
    for (unsigned int d = 0; d < dim; ++d)
      t[d] = s.get("body_" + std::to_string(b) + "_" + name +
                     (name == "omega" ? "_" : "") + std::string(1, axes[d]),
                   r);
    return t;
  }


  void
  test_free_flight()
  {
    deallog << "a rigid ball thrown and spinning about z" << std::endl;
    const double           omega = 157, t1 = 0.01;
    const std::string      scene = R"(
set Dimension = 3
subsection Time
  set End time  = 0.01
  set Time step = 1e-4
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = -1e-3, -1e-3, -2e-3
  set Upper corner = 3e-3, 1e-3, 3e-3
end
subsection Physics
  set Gravity = 0, 0, -10
end
subsection Bodies
  subsection Body 0
    set Center           = 0, 0, 0
    set Radius           = 5e-4
    set Velocity         = 0.1, 0, 0.2
    set Angular velocity = 157
    set Rigid            = true
  end
end
subsection Output
  set Interval = 0
end
)";
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(scene, prm, parameters, "run_free");
    mpmcd::Simulator<dim>         sim(parameters, prm, MPI_COMM_WORLD);
    const std::vector<Point<dim>> start = sim.get_outline(0).markers();
    sim.run();
    const mpmcd::Statistics &s    = sim.get_statistics();
    const unsigned int       last = s.n_rows() - 1;
    const Tensor<1, dim>     c0   = vector_of(s, 0, "c", 0);
    Tensor<1, dim>           v0, g;
    v0[0]       = 0.1;
    v0[2]       = 0.2;
    g[2]        = -10;
    double path = 0, speed = 0, spin = 0, other_spin = 0;
    for (unsigned int r = 0; r <= last; ++r)
      {
        const double t = s.get("time", r);
        path           = std::max(
          path, (vector_of(s, 0, "c", r) - c0 - v0 * t - g * t * t / 2).norm());
        speed = std::max(speed, (vector_of(s, 0, "v", r) - v0 - g * t).norm());
        const Tensor<1, dim> w = vector_of(s, 0, "omega", r);
        spin                   = std::max(spin, std::abs(w[2] - omega));
        other_spin             = std::max(other_spin, std::hypot(w[0], w[1]));
      }
    // Where the rigid motion puts each marker.
    const double         angle = omega * t1;
    const Tensor<1, dim> c1    = vector_of(s, 0, "c", last);
    double               off   = 0;
    const auto          &end   = sim.get_outline(0).markers();
    for (unsigned int i = 0; i < start.size(); ++i)
      {
        const Tensor<1, dim> r = start[i] - Point<dim>(c0);
        Tensor<1, dim>       turned;
        turned[0] = std::cos(angle) * r[0] - std::sin(angle) * r[1];
        turned[1] = std::sin(angle) * r[0] + std::cos(angle) * r[1];
        turned[2] = r[2];
        off       = std::max(off, (end[i] - Point<dim>(c1 + turned)).norm());
      }
    std::cerr << "free flight: path " << path / R << " R, velocity " << speed
              << " m/s, spin " << spin / omega << ", other spin "
              << other_spin / omega << ", markers off " << off / R << " R"
              << std::endl;
    mpmcd_tests::check("  centre on x0 + v0 t + g t^2/2 (1e-12 R)",
                       path < 1e-12 * R);
    mpmcd_tests::check("  velocity v0 + g t (1e-12 m/s)", speed < 1e-12);
    mpmcd_tests::check("  spin about z kept (1e-12)", spin < 1e-12 * omega);
    mpmcd_tests::check("  no spin about x or y (1e-11)",
                       other_spin < 1e-11 * omega);
    mpmcd_tests::check("  markers at c(t) + R_z(omega t) (x0 - c0) (1e-12 R)",
                       off < 1e-12 * R);
  }


  void
  test_rolling()
  {
    deallog << "a rigid ball rolling down 45 degrees, mu = 0.6 "
               "(prm/rolling-3d.prm)"
            << std::endl;
    const double g = 10, sin_theta = 1 / std::sqrt(2.), c = g * sin_theta;
    const mpmcd::Statistics s =
      mpmcd_tests::run_scene<dim>(SOURCE_DIR "/../../prm/rolling-3d.prm",
                                  {{"Grid/Cell size", "1e-4"},
                                   {"Time/Time step", "1e-4"},
                                   {"Time/End time", "0.01"},
                                   {"Bodies/Body 0/Rigid", "true"}});
    const double m = s.get("body_0_mass", 0);
    double num = 0, den = 0, ov = 0, vv = 0, lift = 0, fx = 0, balance = 0;
    for (unsigned int r = 1; r < s.n_rows(); ++r)
      {
        const double t   = s.get("time", r);
        const double tau = g * t * t * sin_theta;
        num += (s.get("body_0_cx", r) - s.get("body_0_cx", 0)) * tau;
        den += tau * tau;
        const double v = s.get("body_0_vx", r);
        if (t >= 2e-3)
          {
            ov += s.get("body_0_omega_y", r) * R * v;
            vv += v * v;
          }
        lift = std::max(lift, s.get("body_0_cz", r) - s.get("body_0_cz", 0));
        fx += s.get("wall_incline_fx", r) * s.get("dt", r);
        // The trapezoidal rule gives half a step's force to the next step's
        // velocity: compare where the ball is off the wall.
        if (s.get("wall_incline_fx", r) == 0)
          balance =
            std::max(balance,
                     std::abs(m * c * t - fx - m * s.get("body_0_vx", r)) /
                       (m * c * t));
      }
    std::cerr << "rolling: s " << num / den << " (5/14 = " << 5. / 14
              << "), omega R / v " << ov / vv << ", lift / R " << lift / R
              << ", momentum balance " << balance << std::endl;
    mpmcd_tests::check("  s within 1% of 5/14",
                       std::abs(num / den / (5. / 14) - 1) < 0.01);
    mpmcd_tests::check("  omega R / v within 2% of 1",
                       std::abs(ov / vv - 1) < 0.02);
    mpmcd_tests::check("  lift below 1e-3 R", lift < 1e-3 * R);
    mpmcd_tests::check("  off the wall: friction impulse = weight's along "
                       "the slope - momentum (1e-9)",
                       std::abs(balance) < 1e-9);
  }


  // The rigid rolling ball in one piece, and stopped after 50 steps with a
  // checkpoint and resumed, with exact sums.
  void
  test_restart()
  {
    deallog << "the rigid rolling ball, checkpoint after 50 steps and resumed"
            << std::endl;
    const auto read = [](const std::string      &directory,
                         const std::string      &interval,
                         ParameterHandler       &prm,
                         mpmcd::Parameters<dim> &parameters) {
      mpmcd::read_parameters<dim>(SOURCE_DIR "/../../prm/rolling-3d.prm",
                                  {{"Grid/Cell size", "1e-4"},
                                   {"Time/Time step", "1e-4"},
                                   {"Time/End time", "0.01"},
                                   {"Bodies/Body 0/Rigid", "true"},
                                   {"Solver/Reproducible sums", "true"},
                                   {"Checkpoint/Interval", interval},
                                   {"Output/Directory", directory},
                                   {"Output/Interval", "0"},
                                   {"Output/Progress", "false"},
                                   {"Output/Timer summary", "false"}},
                                  prm,
                                  parameters);
    };
    mpmcd::Statistics one;
    {
      ParameterHandler       prm;
      mpmcd::Parameters<dim> parameters;
      read("run_one", "0", prm, parameters);
      mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
      sim.run();
      one = sim.get_statistics();
    }
    {
      ParameterHandler       prm;
      mpmcd::Parameters<dim> parameters;
      read("run_two", "50", prm, parameters);
      mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
      sim.run_steps(50);
    }
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    read("run_two", "50", prm, parameters);
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    sim.resume("run_two");
    sim.run();
    const mpmcd::Statistics &two = sim.get_statistics();
    std::cerr << "restart: " << one.n_rows() << " and " << two.n_rows()
              << " rows" << std::endl;
    mpmcd_tests::check("  100 steps, the same bits as the run in one piece",
                       one.n_rows() == 101 &&
                         mpmcd_tests::identical_statistics(one, two));
  }


  void
  test_collision()
  {
    deallog << "two rigid balls colliding obliquely, mu = 0.5" << std::endl;
    const double           v0    = 1;
    const std::string      scene = R"(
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
  set Friction coefficient = 0.5
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Center   = 6e-4, 6e-4, 6e-4
    set Radius   = 5e-4
    set Velocity = 1, 0, 0
    set Rigid    = true
  end
  subsection Body 1
    set Center   = 1.8e-3, 8e-4, 6e-4
    set Radius   = 5e-4
    set Velocity = -1, 0, 0
    set Rigid    = true
  end
end
subsection Output
  set Interval = 0
end
)";
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    mpmcd_tests::read_scene<dim>(scene, prm, parameters, "run_collision");
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run();
    const mpmcd::Statistics &s    = sim.get_statistics();
    const unsigned int       last = s.n_rows() - 1;
    const double   m0 = s.get("body_0_mass", 0), m1 = s.get("body_1_mass", 0);
    const double   e0    = s.get("kinetic_energy", 0);
    double         drift = 0, excess = 0;
    Tensor<1, dim> normal;
    for (unsigned int r = 0; r <= last; ++r)
      {
        drift = std::max(
          drift,
          (m0 * vector_of(s, 0, "v", r) + m1 * vector_of(s, 1, "v", r)).norm());
        excess = std::max(excess, s.get("kinetic_energy", r) - e0);
        if (normal.norm() == 0 && s.get("contact_nodes", r) > 0)
          normal = vector_of(s, 1, "c", r) - vector_of(s, 0, "c", r);
      }
    Tensor<1, dim> L0, L1;
    for (unsigned int b = 0; b < 2; ++b)
      {
        const double m = (b == 0 ? m0 : m1);
        L0 += m * cross_product_3d(vector_of(s, b, "c", 0),
                                   vector_of(s, b, "v", 0));
        L1 += m * cross_product_3d(vector_of(s, b, "c", last),
                                   vector_of(s, b, "v", last)) +
              sim.get_bodies().body(b).rigid_state.inertia *
                vector_of(s, b, "omega", last);
      }
    // Ball 0's velocity along the contact's tangent in the plane of motion
    // (the line of the centres at the first contact turned about z).
    normal /= normal.norm();
    Tensor<1, dim> tangent;
    tangent[0] = -normal[1];
    tangent[1] = normal[0];
    const double lost =
      (vector_of(s, 0, "v", last) - vector_of(s, 0, "v", 0)) * tangent;
    const double I_zz  = sim.get_bodies().body(0).rigid_state.inertia[2][2];
    const double spin  = s.get("body_0_omega_z", last);
    const double spin1 = s.get("body_1_omega_z", last);
    const double ratio = spin * R / lost, rigid = m0 * R * R / I_zz;
    std::cerr << "collision: momentum " << drift / (m0 * v0)
              << " m v0, energy excess " << excess / e0 << ", angular momentum "
              << (L1 - L0).norm() / (m0 * v0 * R) << " m v0 R, velocity after "
              << vector_of(s, 0, "v", last) << ", tangential velocity gained "
              << lost / v0 << " v0, spin " << spin * R / v0 << " and "
              << spin1 * R / v0 << " v0 / R, omega R / dv_t " << ratio
              << " against m R^2 / I " << rigid << std::endl;
    mpmcd_tests::check("  momentum conserved (1e-12 m v0)",
                       drift < 1e-12 * m0 * v0);
    mpmcd_tests::check("  energy never above its start (1e-12)",
                       excess <= 1e-12 * e0);
    mpmcd_tests::check("  angular momentum about the origin kept (1e-3 m v0 "
                       "R)",
                       (L1 - L0).norm() < 1e-3 * m0 * v0 * R);
    mpmcd_tests::check("  the balls separate",
                       s.get("body_0_vx", last) < 0 &&
                         s.get("body_1_vx", last) > 0);
    mpmcd_tests::check("  both spin alike (1e-9)",
                       std::abs(spin - spin1) < 1e-9 * std::abs(spin));
    mpmcd_tests::check("  omega R / dv_t within 5% of m R^2 / I_zz",
                       std::abs(ratio / rigid - 1) < 0.05);
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  test_free_flight();
  test_rolling();
  test_restart();
  test_collision();
}
