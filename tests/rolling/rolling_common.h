// The rolling disk of prm/rolling.prm (the paper's Sec. 5.2) and the
// measurements the tests make on it: the along-slope travel, the spin and the
// motion of the centre normal to the incline.
#include "../tests.h"

namespace rolling
{
  constexpr double R = 5e-4, g = 10;

  /**
   * What one run measured.
   */
  struct Result
  {
    /** s = (x_cm - x_0) / (g t^2 sin(theta)) at the end of the run. */
    double s;
    /** omega R / v, least squares over t >= 2 ms (the end if shorter). */
    double spin;
    /** Largest rise of the centre normal to the incline, over R. */
    double lift;
    /** Largest fall of the centre normal to the incline, over R. */
    double sink;
    /** Mean Newton iterations and Gauss-Seidel sweeps per step. */
    double newton, sweeps;
  };

  /**
   * The unit vectors down the slope and normal to it, on the grid, for the
   * incline method @p method and angle @p theta.
   */
  inline void
  directions(const std::string &method,
             const double       theta,
             Tensor<1, 2>      &down,
             Tensor<1, 2>      &normal)
  {
    down   = Tensor<1, 2>();
    normal = Tensor<1, 2>();
    if (method == "rotate geometry")
      {
        down[0]   = -std::cos(theta);
        down[1]   = -std::sin(theta);
        normal[0] = -std::sin(theta);
        normal[1] = std::cos(theta);
      }
    else
      {
        down[0]   = -1;
        normal[1] = 1;
      }
  }

  /**
   * Run prm/rolling.prm at resolution @p xi with the incline method
   * @p method, friction coefficient @p mu and end time @p end_time, and
   * measure it.
   */
  inline Result
  run(const double       xi,
      const std::string &method,
      const double       mu,
      const double       end_time,
      const double       angle_degrees = 45)
  {
    const mpmcd::Statistics s = mpmcd_tests::run_scene(
      SOURCE_DIR "/../../prm/rolling.prm",
      {{"Grid/Cell size", mpmcd::format_number(2 * xi * R)},
       {"Time/End time", mpmcd::format_number(end_time)},
       {"Physics/Incline method", method},
       {"Physics/Incline angle", mpmcd::format_number(angle_degrees)},
       {"Walls/incline/Friction coefficient", mpmcd::format_number(mu)}});

    const double theta = angle_degrees * M_PI / 180;
    Tensor<1, 2> down, normal;
    directions(method, theta, down, normal);
    const auto centre = [&](const unsigned int r) {
      Tensor<1, 2> c;
      c[0] = s.get("body_0_cx", r);
      c[1] = s.get("body_0_cy", r);
      return c;
    };

    Result             result{0, 0, 0, 0, 0, 0};
    const unsigned int last = s.n_rows() - 1;
    const double       t    = s.get("time", last);
    result.s =
      (centre(last) - centre(0)) * down / (g * t * t * std::sin(theta));
    Tensor<1, 2> v;
    v[0] = s.get("body_0_vx", last);
    v[1] = s.get("body_0_vy", last);
    // omega R / v by least squares over t >= 2 ms, sum(omega R v) /
    // sum(v^2), as doc/step-2 measures it: the value of one row carries the
    // disk's undamped elastic vibration, a few per cent that round-off
    // shifts in phase from one build to the next.
    double spin_num = 0, spin_den = 0;
    for (unsigned int r = 0; r <= last; ++r)
      if (s.get("time", r) >= 2e-3)
        {
          Tensor<1, 2> vr;
          vr[0] = s.get("body_0_vx", r);
          vr[1] = s.get("body_0_vy", r);
          spin_num += s.get("body_0_omega", r) * R * (vr * down);
          spin_den += (vr * down) * (vr * down);
        }
    result.spin = spin_den > 0 ? spin_num / spin_den :
                                 s.get("body_0_omega", last) * R / (v * down);
    for (unsigned int r = 0; r <= last; ++r)
      {
        const double off = (centre(r) - centre(0)) * normal / R;
        result.lift      = std::max(result.lift, off);
        result.sink      = std::max(result.sink, -off);
        if (r > 0)
          {
            result.newton += s.get("newton_iterations", r) / last;
            result.sweeps += s.get("nlgs_sweeps", r) / last;
          }
      }
    std::cerr << method << " xi = " << xi << " mu = " << mu
              << ": s = " << result.s << ", omega R / v = " << result.spin
              << ", lift = " << result.lift << " R, sink = " << result.sink
              << " R, Newton " << result.newton << ", sweeps " << result.sweeps
              << std::endl;
    return result;
  }

  /**
   * The rolling tests for one incline method: over 0.01 s (1000 steps of
   * 10 us), s within 5% of 1/3 at xi = 0.05 and within 2% at xi = 0.025,
   * closer to 1/3 as xi decreases from 0.1; omega R / v within 5% of 1 and
   * the centre within 1e-3 R of its start normal to the incline, at
   * xi = 0.05 and 0.025.
   */
  inline void
  check_rolling(const std::string &method)
  {
    std::vector<Result> results;
    for (const double xi : {0.1, 0.05, 0.025})
      results.push_back(run(xi, method, 0.6, 0.01));
    deallog << method << ", mu = 0.6 (rolling without slip):" << std::endl;
    const double third = 1. / 3;
    mpmcd_tests::check("  s within 5% of 1/3 at xi = 0.05",
                       std::abs(results[1].s / third - 1) < 0.05);
    mpmcd_tests::check("  s within 2% of 1/3 at xi = 0.025",
                       std::abs(results[2].s / third - 1) < 0.02);
    mpmcd_tests::check("  |s - 1/3| decreases with xi (0.1, 0.05, 0.025)",
                       std::abs(results[0].s - third) >
                           std::abs(results[1].s - third) &&
                         std::abs(results[1].s - third) >
                           std::abs(results[2].s - third));
    for (unsigned int i = 1; i < 3; ++i)
      {
        deallog << "  xi = " << (i == 1 ? "0.05" : "0.025") << ':' << std::endl;
        mpmcd_tests::check("    omega R / v within 5% of 1",
                           std::abs(results[i].spin - 1) < 0.05);
        mpmcd_tests::check("    centre neither lifts off nor sinks by 1e-3 R",
                           results[i].lift < 1e-3 && results[i].sink < 1e-3);
      }
  }
} // namespace rolling
