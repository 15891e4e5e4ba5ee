#include <mpmcd/base/utilities.h>
#include <mpmcd/contact/contact_solver.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace mpmcd
{
  namespace
  {
    /**
     * Gauss-Seidel sweeps by @p sweep (one sweep over the contacts,
     * returning the largest change of a force and the largest force) until
     * the largest change over the largest force is at most @p tolerance, or
     * @p max_sweeps of them.
     */
    template <typename Sweep>
    ContactSolverResult
    run_sweeps(const Sweep       &sweep,
               const double       tolerance,
               const unsigned int max_sweeps)
    {
      ContactSolverResult result;
      for (result.sweeps = 1; result.sweeps <= max_sweeps; ++result.sweeps)
        {
          const auto [max_change, max_force] = sweep();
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



    /**
     * Whether every contact of @p problem is frictionless and takes no
     * tangential force in @p forces: then only the normal entries G(2 c2,
     * 2 c) are ever used.
     */
    template <int dim>
    bool
    is_frictionless(const ContactProblem<dim> &problem,
                    const Vector<double>      &forces)
    {
      for (unsigned int c = 0; c < problem.n_contacts(); ++c)
        {
          if (problem.friction[c] > 0)
            return false;
          for (unsigned int r = 1; r < dim; ++r)
            if (forces[dim * c + r] != 0)
              return false;
        }
      return true;
    }



    /**
     * solve_contacts() for a frictionless problem (is_frictionless()): the
     * same Gauss-Seidel, the same operations on the normal forces and
     * velocities in the same order (the tangential terms it leaves out are
     * products with a zero force), on a compact copy of the normal entries
     * of G (12 bytes an entry instead of 40, and one update instead of two),
     * since the sweeps are bound by the memory they read.
     */
    template <int dim>
    ContactSolverResult
    solve_frictionless(const ContactProblem<dim> &problem,
                       Vector<double>            &forces,
                       const double               tolerance,
                       const unsigned int         max_sweeps,
                       std::vector<double>       *normal_velocity)
    {
      const unsigned int       n = problem.n_contacts();
      const auto              &G = problem.compliance;
      std::vector<std::size_t> start(n + 1, 0);
      for (unsigned int c = 0; c < n; ++c)
        start[c + 1] = start[c] + G.column(c).size();
      std::vector<unsigned int> row;
      std::vector<double>       value;
      row.reserve(start[n]);
      value.reserve(start[n]);
      // The normal velocities of the current forces, summed in the order of
      // vmult_add(), and the diagonal entries (zero where none is stored).
      std::vector<double> v(n), diagonal(n, 0.);
      for (unsigned int c = 0; c < n; ++c)
        v[c] = problem.free_velocity[dim * c];
      for (unsigned int c = 0; c < n; ++c)
        {
          for (const auto &[c2, block] : G.column(c))
            {
              row.push_back(c2);
              value.push_back(block[0]);
              v[c2] += block[0] * forces[dim * c];
              if (c2 == c)
                diagonal[c] = block[0];
            }
        }

      const auto sweep = [&]() {
        double max_change = 0, max_force = 0;
        for (unsigned int c = 0; c < n; ++c)
          {
            // A contact on no mass has no compliance and takes no force.
            const double d = diagonal[c];
            if (d <= 0)
              continue;
            const double old_n = forces[dim * c];
            const double w_n   = v[c] - d * old_n;
            const double f_n   = w_n >= problem.lower_bound[c] ?
                                   0. :
                                   (problem.lower_bound[c] - w_n) / d;
            const double dn    = f_n - old_n;
            if (dn != 0)
              {
                for (std::size_t k = start[c]; k < start[c + 1]; ++k)
                  v[row[k]] += value[k] * dn;
                forces[dim * c] = f_n;
                for (unsigned int r = 1; r < dim; ++r)
                  forces[dim * c + r] = 0;
              }
            max_change = std::max(max_change, std::abs(dn));
            max_force  = std::max(max_force, std::abs(f_n));
          }
        return std::make_pair(max_change, max_force);
      };
      const ContactSolverResult result =
        run_sweeps(sweep, tolerance, max_sweeps);

      if (normal_velocity != nullptr)
        {
          std::vector<double> &w = *normal_velocity;
          w.resize(n);
          for (unsigned int c = 0; c < n; ++c)
            w[c] = problem.free_velocity[dim * c];
          for (unsigned int c = 0; c < n; ++c)
            if (forces[dim * c] != 0)
              for (std::size_t k = start[c]; k < start[c + 1]; ++k)
                w[row[k]] += value[k] * forces[dim * c];
        }
      return result;
    }
  } // namespace



  template <int dim>
  ContactSolverResult
  solve_contacts(const ContactProblem<dim> &problem,
                 Vector<double>            &forces,
                 const double               tolerance,
                 const unsigned int         max_sweeps,
                 std::vector<double>       *normal_velocity)
  {
    const unsigned int  n = problem.n_contacts();
    const auto         &G = problem.compliance;
    ContactSolverResult result;
    if (n == 0)
      {
        result.converged = true;
        if (normal_velocity != nullptr)
          normal_velocity->clear();
        return result;
      }
    if (is_frictionless(problem, forces))
      return solve_frictionless(
        problem, forces, tolerance, max_sweeps, normal_velocity);

    using Block = typename ContactCompliance<dim>::Block;
    // Velocities of the current forces, updated incrementally.
    Vector<double> v(problem.free_velocity);
    G.vmult_add(v, forces);
    // The diagonal blocks, found once for all sweeps.
    std::vector<const Block *> diagonal(n);
    for (unsigned int c = 0; c < n; ++c)
      diagonal[c] = G.block(c, c);

    const auto sweep = [&]() {
      double max_change = 0, max_force = 0;
      for (unsigned int c = 0; c < n; ++c)
        {
          double old[dim];
          for (unsigned int r = 0; r < dim; ++r)
            old[r] = forces[dim * c + r];
          const auto  &column = G.column(c);
          const Block *self   = diagonal[c];
          // A contact on no mass has no compliance and takes no force.
          if (self == nullptr || (*self)[0] <= 0)
            continue;
          const Block &d = *self;
          // Velocity without this contact's own contribution.
          double w[dim];
          for (unsigned int r2 = 0; r2 < dim; ++r2)
            {
              w[r2] = v[dim * c + r2];
              for (unsigned int r = 0; r < dim; ++r)
                w[r2] -= d[dim * r2 + r] * old[r];
            }
          double f[dim];
          if constexpr (dim == 2)
            {
              const double g[3] = {d[0], d[1], d[3]};
              solve_local_contact(
                g, w[0], w[1], problem.lower_bound[c], problem.friction[c], f);
            }
          else
            solve_local_contact_3d(
              d.data(), w, problem.lower_bound[c], problem.friction[c], f);
          double df[dim];
          bool   changed = false;
          for (unsigned int r = 0; r < dim; ++r)
            {
              df[r]   = f[r] - old[r];
              changed = changed || df[r] != 0;
            }
          if (changed)
            {
              for (const auto &[c2, block] : column)
                for (unsigned int r2 = 0; r2 < dim; ++r2)
                  v[dim * c2 + r2] +=
                    internal::block_row_times<dim>(block, r2, df);
              for (unsigned int r = 0; r < dim; ++r)
                forces[dim * c + r] = f[r];
            }
          for (unsigned int r = 0; r < dim; ++r)
            {
              max_change = std::max(max_change, std::abs(df[r]));
              max_force  = std::max(max_force, std::abs(f[r]));
            }
        }
      return std::make_pair(max_change, max_force);
    };
    result = run_sweeps(sweep, tolerance, max_sweeps);

    if (normal_velocity != nullptr)
      {
        Vector<double> w(problem.free_velocity);
        G.vmult_add_normal(w, forces);
        normal_velocity->resize(n);
        for (unsigned int c = 0; c < n; ++c)
          (*normal_velocity)[c] = w[dim * c];
      }
    return result;
  }



  template <int dim>
  ContactStatus
  contact_status(const ContactProblem<dim> &problem,
                 const Vector<double>      &forces,
                 const unsigned int         c)
  {
    const double fn = forces[dim * c];
    if (fn <= 0)
      return ContactStatus::open;
    double ft = std::abs(forces[dim * c + 1]);
    if constexpr (dim == 3)
      ft = std::hypot(forces[dim * c + 1], forces[dim * c + 2]);
    if (ft < problem.friction[c] * fn * (1 - 1e-10))
      return ContactStatus::sticking;
    return ContactStatus::sliding;
  }



  template ContactSolverResult
  solve_contacts<2>(const ContactProblem<2> &,
                    Vector<double> &,
                    const double,
                    const unsigned int,
                    std::vector<double> *);
  template ContactSolverResult
  solve_contacts<3>(const ContactProblem<3> &,
                    Vector<double> &,
                    const double,
                    const unsigned int,
                    std::vector<double> *);
  template ContactStatus
  contact_status<2>(const ContactProblem<2> &,
                    const Vector<double> &,
                    const unsigned int);
  template ContactStatus
  contact_status<3>(const ContactProblem<3> &,
                    const Vector<double> &,
                    const unsigned int);
} // namespace mpmcd
