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



  void
  ContactCompliance::reinit(const unsigned int m, const unsigned int n)
  {
    Assert(m % 2 == 0 && n % 2 == 0, ExcInternalError());
    n_rows = m;
    columns.assign(n / 2, Column());
  }



  unsigned int
  ContactCompliance::m() const
  {
    return n_rows;
  }



  unsigned int
  ContactCompliance::n() const
  {
    return 2 * columns.size();
  }



  double
  ContactCompliance::operator()(const unsigned int i,
                                const unsigned int j) const
  {
    AssertIndexRange(i, n_rows);
    AssertIndexRange(j / 2, columns.size());
    const auto it = columns[j / 2].find(i / 2);
    return it == columns[j / 2].end() ? 0. : it->second[2 * (i % 2) + j % 2];
  }



  double &
  ContactCompliance::operator()(const unsigned int i, const unsigned int j)
  {
    AssertIndexRange(i, n_rows);
    AssertIndexRange(j / 2, columns.size());
    auto it = columns[j / 2].find(i / 2);
    if (it == columns[j / 2].end())
      it = columns[j / 2]
             .emplace(i / 2, std::array<double, 4>{{0, 0, 0, 0}})
             .first;
    return it->second[2 * (i % 2) + j % 2];
  }



  void
  ContactCompliance::vmult_add(Vector<double> &v, const Vector<double> &f) const
  {
    for (unsigned int c = 0; c < columns.size(); ++c)
      for (const auto &[c2, block] : columns[c])
        {
          v[2 * c2] += block[0] * f[2 * c] + block[1] * f[2 * c + 1];
          v[2 * c2 + 1] += block[2] * f[2 * c] + block[3] * f[2 * c + 1];
        }
  }



  void
  ContactCompliance::copy_from(const FullMatrix<double> &G)
  {
    reinit(G.m(), G.n());
    for (unsigned int i = 0; i < G.m(); ++i)
      for (unsigned int j = 0; j < G.n(); ++j)
        if (G(i, j) != 0)
          (*this)(i, j) = G(i, j);
  }



  const ContactCompliance::Column &
  ContactCompliance::column(const unsigned int c) const
  {
    AssertIndexRange(c, columns.size());
    return columns[c];
  }



  std::size_t
  ContactCompliance::n_blocks() const
  {
    std::size_t n = 0;
    for (const auto &column : columns)
      n += column.size();
    return n;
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
            const auto        &column = G.column(c);
            const auto         self   = column.find(c);
            // A contact on no mass has no compliance and takes no force.
            if (self == column.end() || self->second[0] <= 0)
              continue;
            const std::array<double, 4> &d = self->second;
            // Velocity without this contact's own contribution.
            const double w_n  = v[in] - d[0] * old_n - d[1] * old_t;
            const double w_t  = v[it] - d[2] * old_n - d[3] * old_t;
            const double g[3] = {d[0], d[1], d[3]};
            double       f[2];
            solve_local_contact(
              g, w_n, w_t, problem.lower_bound[c], problem.friction[c], f);
            const double dn = f[0] - old_n, dt = f[1] - old_t;
            if (dn != 0 || dt != 0)
              {
                for (const auto &[c2, block] : column)
                  {
                    v[2 * c2] += block[0] * dn + block[1] * dt;
                    v[2 * c2 + 1] += block[2] * dn + block[3] * dt;
                  }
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
