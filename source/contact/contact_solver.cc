#include <mpmcd/contact/contact_solver.h>

#include <algorithm>
#include <cmath>

namespace mpmcd
{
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



  ContactSolverResult
  solve_contacts(const ContactProblem &problem,
                 Vector<double>       &forces,
                 const double          tolerance,
                 const unsigned int    max_sweeps)
  {
    const unsigned int  n = problem.n_contacts();
    const auto         &G = problem.compliance;
    ContactSolverResult result;
    if (n == 0)
      {
        result.converged = true;
        return result;
      }

    // Velocities of the current forces, updated incrementally.
    Vector<double> v(problem.free_velocity);
    G.vmult_add(v, forces);

    for (result.sweeps = 1; result.sweeps <= max_sweeps; ++result.sweeps)
      {
        double max_change = 0, max_force = 0;
        for (unsigned int c = 0; c < n; ++c)
          {
            const unsigned int in = 2 * c, it = 2 * c + 1;
            const double       old_n = forces[in], old_t = forces[it];
            // Velocity without this contact's own contribution.
            const double w_n  = v[in] - G(in, in) * old_n - G(in, it) * old_t;
            const double w_t  = v[it] - G(it, in) * old_n - G(it, it) * old_t;
            const double g[3] = {G(in, in), G(in, it), G(it, it)};
            double       f[2];
            solve_local_contact(
              g, w_n, w_t, problem.lower_bound[c], problem.friction[c], f);
            const double dn = f[0] - old_n, dt = f[1] - old_t;
            if (dn != 0 || dt != 0)
              {
                for (unsigned int i = 0; i < 2 * n; ++i)
                  v[i] += G(i, in) * dn + G(i, it) * dt;
                forces[in] = f[0];
                forces[it] = f[1];
              }
            max_change = std::max({max_change, std::abs(dn), std::abs(dt)});
            max_force  = std::max({max_force, std::abs(f[0]), std::abs(f[1])});
          }
        result.change = max_force > 0 ? max_change / max_force : 0;
        if (result.change <= tolerance)
          {
            result.converged = true;
            break;
          }
      }
    if (result.sweeps > max_sweeps)
      result.sweeps = max_sweeps;
    return result;
  }



  ContactStatus
  contact_status(const ContactProblem &problem,
                 const Vector<double> &forces,
                 const unsigned int    c)
  {
    const double fn = forces[2 * c], ft = forces[2 * c + 1];
    if (fn <= 0)
      return ContactStatus::open;
    if (std::abs(ft) < problem.friction[c] * fn * (1 - 1e-10))
      return ContactStatus::sticking;
    return ContactStatus::sliding;
  }
} // namespace mpmcd
