// The Hertz scene of prm/hertz.prm run at a given resolution and time step,
// with F(d) compared against Johnson's law (method.md Sec. 5.1).
#include "../tests.h"

namespace hertz
{
  constexpr double R = 5e-4, E = 1e7, nu = 0.45;

  /**
   * F at d = fraction * R: the mean of the two plates' forces, averaged over
   * the samples with d within 0.001 R of the target. The scheme does not
   * damp the disk's elastic oscillations (started by contact nodes joining
   * the patch and by points crossing grid rows), so the quasi-static force
   * that Johnson's law describes is the time average. The window's edges
   * fall on samples (d = n 5e-5 R at dt = 1 us): they are left out, by a
   * margin far above round-off, so that round-off does not decide whether
   * they count (it moved F at d = 0.005 R by up to 0.6%).
   */
  inline double
  force_at(const mpmcd::Statistics &s, const double fraction)
  {
    double       sum = 0;
    unsigned int n   = 0;
    for (unsigned int r = 0; r < s.n_rows(); ++r)
      {
        const double d = 0.5 * s.get("wall_top_position", r) / R;
        if (std::abs(d - fraction) < 0.001 * (1 - 1e-6))
          {
            sum += 0.5 * (s.get("wall_top_fy", r) - s.get("wall_bottom_fy", r));
            ++n;
          }
      }
    return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
  }

  inline mpmcd::Statistics
  run(const std::string &plane,
      const double       xi,
      const double       dt,
      const double       d_max_fraction)
  {
    const std::string h = mpmcd::format_number(2 * xi * R);
    return mpmcd_tests::run_scene(
      SOURCE_DIR "/../../prm/hertz.prm",
      {{"Grid/Cell size", h},
       {"Time/Time step", mpmcd::format_number(dt)},
       {"Time/End time",
        mpmcd::format_number(2 * d_max_fraction * R / 0.05 + 1e-3 * dt)},
       {"Bodies/Body 0/Linear elastic/Plane", plane}});
  }

  inline double
  e_star(const std::string &plane)
  {
    return plane == "strain" ? E / (1 - nu * nu) : E;
  }
} // namespace hertz
