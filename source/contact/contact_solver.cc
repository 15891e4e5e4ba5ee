#include <mpmcd/base/utilities.h>
#include <mpmcd/contact/contact_solver.h>

#include <algorithm>
#include <cmath>
#include <utility>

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



  namespace
  {
    /**
     * The first block of @p column whose row contact is not below @p c2.
     */
    template <typename Iterator>
    Iterator
    find_row(Iterator begin, Iterator end, const unsigned int c2)
    {
      return std::lower_bound(begin,
                              end,
                              c2,
                              [](const auto &entry, const unsigned int c) {
                                return entry.first < c;
                              });
    }



    /**
     * Give @p column a block, zero where it has none, for the row contact
     * row_of(*i) of every i in [first, last), sorted by it (a contact may
     * repeat); @p merged is scratch.
     */
    template <typename Iterator, typename RowOf>
    void
    make_room(ContactCompliance::Column &column,
              Iterator                   first,
              const Iterator             last,
              const RowOf               &row_of,
              ContactCompliance::Column &merged)
    {
      merged.clear();
      merged.reserve(column.size() + (last - first));
      auto it = column.begin();
      for (; first != last; ++first)
        {
          const unsigned int c2 = row_of(*first);
          if (!merged.empty() && merged.back().first == c2)
            continue;
          for (; it != column.end() && it->first < c2; ++it)
            merged.push_back(*it);
          if (it != column.end() && it->first == c2)
            merged.push_back(*it++);
          else
            merged.emplace_back(c2, std::array<double, 4>{{0, 0, 0, 0}});
        }
      merged.insert(merged.end(), it, column.end());
      column.swap(merged);
    }
  } // namespace



  const std::array<double, 4> *
  ContactCompliance::block(const unsigned int c2, const unsigned int c) const
  {
    AssertIndexRange(c, columns.size());
    const auto it = find_row(columns[c].begin(), columns[c].end(), c2);
    return it == columns[c].end() || it->first != c2 ? nullptr : &it->second;
  }



  double
  ContactCompliance::operator()(const unsigned int i,
                                const unsigned int j) const
  {
    AssertIndexRange(i, n_rows);
    const std::array<double, 4> *b = block(i / 2, j / 2);
    return b == nullptr ? 0. : (*b)[2 * (i % 2) + j % 2];
  }



  double &
  ContactCompliance::operator()(const unsigned int i, const unsigned int j)
  {
    AssertIndexRange(i, n_rows);
    AssertIndexRange(j / 2, columns.size());
    Column    &column = columns[j / 2];
    const auto it     = find_row(column.begin(), column.end(), i / 2);
    if (it != column.end() && it->first == i / 2)
      return it->second[2 * (i % 2) + j % 2];
    return column.emplace(it, i / 2, std::array<double, 4>{{0, 0, 0, 0}})
      ->second[2 * (i % 2) + j % 2];
  }



  void
  ContactCompliance::add_to_column(
    Column                          &column,
    const std::vector<unsigned int> &row_contacts,
    const std::vector<Direction>    &row_directions,
    const unsigned int               r,
    const double                    *values,
    const unsigned int               n,
    const bool                       have_rows,
    const double                     factor,
    Column                          &merged)
  {
    if (!have_rows)
      make_room(
        column,
        row_contacts.begin(),
        row_contacts.end(),
        [](const unsigned int c2) { return c2; },
        merged);
    auto it = column.begin();
    for (unsigned int i = 0; i < row_directions.size(); ++i)
      {
        const auto [c2, r2] = row_directions[i];
        while (it->first < c2)
          ++it;
        it->second[2 * r2 + r] += factor * values[i * n];
      }
  }



  void
  ContactCompliance::add(const std::vector<std::vector<Direction>> &rows,
                         const std::vector<std::vector<Direction>> &columns_of,
                         const double                              *values,
                         const double                               factor)
  {
    Assert(rows.size() == columns_of.size(), ExcInternalError());
    const unsigned int nb = rows.size();
    // Per body its row contacts and the start of its block; per column
    // contact the bodies' columns that go into it, in the order of the
    // bodies.
    std::vector<std::vector<unsigned int>> row_contacts(nb);
    std::vector<std::size_t>               offset(nb + 1, 0);
    std::vector<std::vector<std::pair<unsigned int, unsigned int>>> into(
      columns.size());
    for (unsigned int b = 0; b < nb; ++b)
      {
        Assert(std::is_sorted(rows[b].begin(), rows[b].end()),
               ExcInternalError());
        Assert(std::is_sorted(columns_of[b].begin(), columns_of[b].end()),
               ExcInternalError());
        offset[b + 1] = offset[b] + rows[b].size() * columns_of[b].size();
        if (columns_of[b].empty())
          continue;
        for (const auto &[c, r] : rows[b])
          if (row_contacts[b].empty() || row_contacts[b].back() != c)
            row_contacts[b].push_back(c);
        for (unsigned int j = 0; j < columns_of[b].size(); ++j)
          {
            AssertIndexRange(columns_of[b][j].first, columns.size());
            into[columns_of[b][j].first].emplace_back(b, j);
          }
      }
    for_each_index(columns.size(), [&](const unsigned int c) {
      Column merged;
      for (unsigned int k = 0; k < into[c].size(); ++k)
        {
          const auto [b, j] = into[c][k];
          add_to_column(columns[c],
                        row_contacts[b],
                        rows[b],
                        columns_of[b][j].second,
                        values + offset[b] + j,
                        columns_of[b].size(),
                        k > 0 && into[c][k - 1].first == b,
                        factor,
                        merged);
        }
    });
  }



  void
  ContactCompliance::add_terms(std::vector<Term> &terms)
  {
    std::stable_sort(terms.begin(),
                     terms.end(),
                     [](const Term &a, const Term &b) {
                       return a.column < b.column ||
                              (a.column == b.column && a.row < b.row);
                     });
    Column merged;
    for (auto t = terms.begin(); t != terms.end();)
      {
        AssertIndexRange(t->column, columns.size());
        Column &column = columns[t->column];
        auto    end    = t;
        while (end != terms.end() && end->column == t->column)
          ++end;
        make_room(
          column, t, end, [](const Term &term) { return term.row; }, merged);
        auto it = column.begin();
        for (; t != end; ++t)
          {
            while (it->first < t->row)
              ++it;
            it->second[t->entry] += t->value;
          }
      }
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
  ContactCompliance::vmult_add_normal(Vector<double>       &v,
                                      const Vector<double> &f) const
  {
    for (unsigned int c = 0; c < columns.size(); ++c)
      if (f[2 * c] != 0 || f[2 * c + 1] != 0)
        for (const auto &[c2, block] : columns[c])
          v[2 * c2] += block[0] * f[2 * c] + block[1] * f[2 * c + 1];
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
    bool
    is_frictionless(const ContactProblem &problem, const Vector<double> &forces)
    {
      for (unsigned int c = 0; c < problem.n_contacts(); ++c)
        if (problem.friction[c] > 0 || forces[2 * c + 1] != 0)
          return false;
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
    ContactSolverResult
    solve_frictionless(const ContactProblem &problem,
                       Vector<double>       &forces,
                       const double          tolerance,
                       const unsigned int    max_sweeps,
                       std::vector<double>  *normal_velocity)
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
        v[c] = problem.free_velocity[2 * c];
      for (unsigned int c = 0; c < n; ++c)
        {
          for (const auto &[c2, block] : G.column(c))
            {
              row.push_back(c2);
              value.push_back(block[0]);
              v[c2] += block[0] * forces[2 * c];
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
            const double old_n = forces[2 * c];
            const double w_n   = v[c] - d * old_n;
            const double f_n   = w_n >= problem.lower_bound[c] ?
                                   0. :
                                   (problem.lower_bound[c] - w_n) / d;
            const double dn    = f_n - old_n;
            if (dn != 0)
              {
                for (std::size_t k = start[c]; k < start[c + 1]; ++k)
                  v[row[k]] += value[k] * dn;
                forces[2 * c]     = f_n;
                forces[2 * c + 1] = 0;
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
            w[c] = problem.free_velocity[2 * c];
          for (unsigned int c = 0; c < n; ++c)
            if (forces[2 * c] != 0)
              for (std::size_t k = start[c]; k < start[c + 1]; ++k)
                w[row[k]] += value[k] * forces[2 * c];
        }
      return result;
    }
  } // namespace



  ContactSolverResult
  solve_contacts(const ContactProblem &problem,
                 Vector<double>       &forces,
                 const double          tolerance,
                 const unsigned int    max_sweeps,
                 std::vector<double>  *normal_velocity)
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

    // Velocities of the current forces, updated incrementally.
    Vector<double> v(problem.free_velocity);
    G.vmult_add(v, forces);
    // The diagonal blocks, found once for all sweeps.
    std::vector<const std::array<double, 4> *> diagonal(n);
    for (unsigned int c = 0; c < n; ++c)
      diagonal[c] = G.block(c, c);

    const auto sweep = [&]() {
      double max_change = 0, max_force = 0;
      for (unsigned int c = 0; c < n; ++c)
        {
          const unsigned int           in = 2 * c, it = 2 * c + 1;
          const double                 old_n = forces[in], old_t = forces[it];
          const auto                  &column = G.column(c);
          const std::array<double, 4> *self   = diagonal[c];
          // A contact on no mass has no compliance and takes no force.
          if (self == nullptr || (*self)[0] <= 0)
            continue;
          const std::array<double, 4> &d = *self;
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
      return std::make_pair(max_change, max_force);
    };
    result = run_sweeps(sweep, tolerance, max_sweeps);

    if (normal_velocity != nullptr)
      {
        Vector<double> w(problem.free_velocity);
        G.vmult_add_normal(w, forces);
        normal_velocity->resize(n);
        for (unsigned int c = 0; c < n; ++c)
          (*normal_velocity)[c] = w[2 * c];
      }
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
