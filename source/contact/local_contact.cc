#include <mpmcd/contact/local_contact.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/tensor.h>

#include <cmath>

namespace mpmcd
{
  using namespace dealii;

  void
  solve_local_contact(const double g[3],
                      const double w_n,
                      const double w_t,
                      const double lower_bound,
                      const double friction,
                      double       f[2])
  {
    f[0] = f[1] = 0;
    // Open: the free velocity already satisfies the bound.
    if (w_n >= lower_bound)
      return;

    if (friction <= 0)
      {
        f[0] = (lower_bound - w_n) / g[0];
        return;
      }

    // Sticking: v_n = lower_bound, v_t = 0.
    const double det = g[0] * g[2] - g[1] * g[1];
    const double rn  = lower_bound - w_n;
    const double rt  = -w_t;
    const double fn  = (g[2] * rn - g[1] * rt) / det;
    const double ft  = (g[0] * rt - g[1] * rn) / det;
    if (fn > 0 && std::abs(ft) <= friction * fn)
      {
        f[0] = fn;
        f[1] = ft;
        return;
      }

    // Sliding: f_t = s mu f_n, with s the direction the sticking force
    // wanted; the slip then opposes f_t.
    const double s     = (ft >= 0 ? 1. : -1.);
    const double denom = g[0] + g[1] * s * friction;
    const double fs    = denom > 0 ? rn / denom : 0;
    if (fs > 0)
      {
        f[0] = fs;
        f[1] = s * friction * fs;
      }
  }



  namespace
  {
    /**
     * The sliding force of one 3D contact for the unit slip direction
     * (@p s1, @p s2) of its friction (f_t = mu f_n s, v_n at the bound), or
     * zero if no positive normal force does that; the tangential velocity
     * it leaves into @p v_t.
     */
    void
    sliding_force(const double g[9],
                  const double w[3],
                  const double r_n,
                  const double mu,
                  const double s1,
                  const double s2,
                  double       f[3],
                  double       v_t[2])
    {
      const double denom = g[0] + mu * (g[1] * s1 + g[2] * s2);
      const double fn    = denom > 0 ? r_n / denom : 0;
      f[0]               = fn > 0 ? fn : 0;
      f[1]               = mu * f[0] * s1;
      f[2]               = mu * f[0] * s2;
      v_t[0]             = w[1] + g[3] * f[0] + g[4] * f[1] + g[5] * f[2];
      v_t[1]             = w[2] + g[6] * f[0] + g[7] * f[1] + g[8] * f[2];
    }
  } // namespace



  void
  solve_local_contact_3d(const double g[9],
                         const double w[3],
                         const double lower_bound,
                         const double friction,
                         double       f[3])
  {
    f[0] = f[1] = f[2] = 0;
    if (w[0] >= lower_bound)
      return;
    const double r_n = lower_bound - w[0];
    if (friction <= 0)
      {
        f[0] = r_n / g[0];
        return;
      }

    // Sticking: v_n = lower_bound, v_t = 0.
    Tensor<2, 3> G;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        G[i][j] = g[3 * i + j];
    Tensor<1, 3> rhs;
    rhs[0]    = r_n;
    rhs[1]    = -w[1];
    rhs[2]    = -w[2];
    double s1 = -w[1], s2 = -w[2];
    if (determinant(G) > 0)
      {
        const Tensor<1, 3> fs = invert(G) * rhs;
        const double       ft = std::hypot(fs[1], fs[2]);
        if (fs[0] > 0 && ft <= friction * fs[0])
          {
            for (unsigned int r = 0; r < 3; ++r)
              f[r] = fs[r];
            return;
          }
        if (ft > 0)
          {
            s1 = fs[1];
            s2 = fs[2];
          }
      }
    double norm = std::hypot(s1, s2);
    if (norm == 0)
      {
        s1   = 1;
        s2   = 0;
        norm = 1;
      }
    s1 /= norm;
    s2 /= norm;

    // Sliding: f_t = mu f_n s with the slip v_t opposite to s. First the
    // fixed point s <- -v_t(s) / |v_t(s)|, exact in one iteration where G's
    // tangential block is isotropic and uncoupled from the normal.
    double v_t[2];
    for (unsigned int k = 0; k < 50; ++k)
      {
        sliding_force(g, w, r_n, friction, s1, s2, f, v_t);
        const double speed = std::hypot(v_t[0], v_t[1]);
        if (f[0] == 0)
          break;
        if (speed == 0)
          return;
        const double n1 = -v_t[0] / speed, n2 = -v_t[1] / speed;
        const bool   settled = std::hypot(n1 - s1, n2 - s2) <= 1e-13;
        s1                   = n1;
        s2                   = n2;
        if (settled)
          {
            sliding_force(g, w, r_n, friction, s1, s2, f, v_t);
            return;
          }
      }

    // Otherwise the angle theta of s where v_t is along -s: a zero of the
    // component of v_t across s, with v_t . s <= 0 and f_n > 0, bracketed on
    // 360 angles and bisected; the one nearest the fixed point's last
    // direction. Without one, no sliding state exists and the force is zero
    // (as in 2D).
    double     fn_root = 0;
    const auto across  = [&](const double theta, double &along) {
      double ff[3], vt[2];
      sliding_force(
        g, w, r_n, friction, std::cos(theta), std::sin(theta), ff, vt);
      along   = vt[0] * std::cos(theta) + vt[1] * std::sin(theta);
      fn_root = ff[0];
      return -vt[0] * std::sin(theta) + vt[1] * std::cos(theta);
    };
    const double pi     = numbers::PI;
    const double theta0 = std::atan2(s2, s1);
    double       along;

    // First the secant method from the fixed point's last direction, which
    // is close to the zero where the fixed point merely converges slowly
    // (a strongly anisotropic tangential block); accepted if it settles on
    // an admissible zero within a quarter turn.
    {
      double t0 = theta0, t1 = theta0 + 1e-4;
      double p0 = across(t0, along), p1 = across(t1, along);
      for (unsigned int k = 0; k < 40 && p1 != p0; ++k)
        {
          const double t2 = t1 - p1 * (t1 - t0) / (p1 - p0);
          t0              = t1;
          p0              = p1;
          t1              = t2;
          p1              = across(t1, along);
          if (std::abs(t1 - t0) <= 1e-14 * (1 + std::abs(t1)))
            {
              if (along <= 0 && fn_root > 0 && std::abs(t1 - theta0) < pi / 2)
                {
                  sliding_force(
                    g, w, r_n, friction, std::cos(t1), std::sin(t1), f, v_t);
                  return;
                }
              break;
            }
        }
    }

    // Otherwise bracketed on 360 angles.
    double best = theta0, best_distance = 2 * pi;
    bool   found = false;
    double a     = theta0 - pi;
    double phi_a = across(a, along);
    for (unsigned int i = 1; i <= 360; ++i)
      {
        const double b     = theta0 - pi + 2 * pi * i / 360;
        const double phi_b = across(b, along);
        if ((phi_a <= 0) != (phi_b <= 0))
          {
            double lo = a, hi = b, phi_lo = phi_a;
            for (unsigned int k = 0; k < 60; ++k)
              {
                const double mid     = (lo + hi) / 2;
                const double phi_mid = across(mid, along);
                if ((phi_mid <= 0) == (phi_lo <= 0))
                  {
                    lo     = mid;
                    phi_lo = phi_mid;
                  }
                else
                  hi = mid;
              }
            const double theta = (lo + hi) / 2;
            across(theta, along);
            const double distance = std::abs(theta - theta0);
            if (along <= 0 && fn_root > 0 && distance < best_distance)
              {
                best          = theta;
                best_distance = distance;
                found         = true;
              }
          }
        a     = b;
        phi_a = phi_b;
      }
    if (found)
      sliding_force(
        g, w, r_n, friction, std::cos(best), std::sin(best), f, v_t);
    else
      f[0] = f[1] = f[2] = 0;
  }
} // namespace mpmcd
