// The contact solver of mpmcd (contact/contact_solver.h):
//  * solve_local_contact is exact for an open contact, a frictionless one,
//    a sticking one (v_n = bound, v_t = 0, |f_t| < mu f_n) and a sliding one
//    (|f_t| = mu f_n, f_t against the slip, v_n = bound), and its answer
//    satisfies Signorini and Coulomb for random 2x2 blocks whenever one of
//    the four candidate states (open, stick, slide +/-) does;
//  * solve_contacts on random symmetric positive definite compliances: the
//    frictionless answer is the unique LCP solution (found by enumerating
//    the active sets), the frictional one satisfies Signorini and Coulomb
//    at every contact, a warm start from the solution or from the solution
//    of a nearby problem gives the same answer in fewer sweeps, and a solve
//    stopped early says it has not converged;
//  * the storage of G: terms added by one sort (add_terms()), and the
//    blocks of several bodies added at once, column by column, give the
//    bits of adding them entry by entry;
//  * the normal end velocities that solve_contacts() returns are those of
//    vmult_add() for its forces, to the bit, with and without friction.

#include <mpmcd/contact/contact_solver.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <cmath>
#include <iostream>
#include <random>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  // v = w + g f for one contact.
  std::array<double, 2>
  local_velocity(const double g[3],
                 const double w_n,
                 const double w_t,
                 const double f[2])
  {
    return {{w_n + g[0] * f[0] + g[1] * f[1], w_t + g[1] * f[0] + g[2] * f[1]}};
  }


  // Whether (f_n, f_t) with velocity (v_n, v_t) satisfies Signorini and
  // Coulomb for the bound @p lb and coefficient @p mu, to the force
  // tolerance @p tf and the velocity tolerance @p tv.
  bool
  admissible(const double f_n,
             const double f_t,
             const double v_n,
             const double v_t,
             const double lb,
             const double mu,
             const double tf,
             const double tv)
  {
    // Signorini: f_n >= 0, v_n >= lb, complementary.
    if (f_n < -tf || v_n < lb - tv)
      return false;
    if (f_n > tf && std::abs(v_n - lb) > tv)
      return false;
    // Coulomb: inside the cone; strictly inside only when sticking; on the
    // cone, the force opposes the slip.
    if (std::abs(f_t) > mu * f_n + tf)
      return false;
    if (std::abs(v_t) > tv)
      {
        if (std::abs(f_t) < mu * f_n - tf)
          return false;
        if (f_t * v_t > 0 && std::abs(f_t) > tf)
          return false;
      }
    return true;
  }


  // Whether one of the candidate states (open, stick, slide +, slide -) of
  // the local problem is admissible.
  bool
  candidate_exists(const double g[3],
                   const double w_n,
                   const double w_t,
                   const double lb,
                   const double mu,
                   const double tf,
                   const double tv)
  {
    std::vector<std::array<double, 2>> candidates = {{{0., 0.}}};
    const double                       rn = lb - w_n, rt = -w_t;
    const double                       det = g[0] * g[2] - g[1] * g[1];
    candidates.push_back(
      {{(g[2] * rn - g[1] * rt) / det, (g[0] * rt - g[1] * rn) / det}});
    for (const double s : {1., -1.})
      if (g[0] + s * mu * g[1] > 0)
        {
          const double fn = rn / (g[0] + s * mu * g[1]);
          candidates.push_back({{fn, s * mu * fn}});
        }
    if (mu == 0)
      candidates.push_back({{rn / g[0], 0.}});
    for (const auto &c : candidates)
      {
        const double f[2] = {c[0], c[1]};
        const auto   v    = local_velocity(g, w_n, w_t, f);
        if (admissible(c[0], c[1], v[0], v[1], lb, mu, tf, tv))
          return true;
      }
    return false;
  }


  void
  test_local_cases()
  {
    deallog << "local problem, exact cases" << std::endl;
    const double g[3] = {2., 0.3, 1.5};
    double       f[2];

    // Open: the free velocity already satisfies the bound.
    mpmcd::solve_local_contact(g, 0.5, 0.7, -0.2, 0.5, f);
    bool open = f[0] == 0 && f[1] == 0;
    mpmcd::solve_local_contact(g, -0.2, 0.7, -0.2, 0.5, f);
    open = open && f[0] == 0 && f[1] == 0;
    mpmcd_tests::check("separating (w_n >= bound): f = 0 exactly", open);

    // Frictionless.
    mpmcd::solve_local_contact(g, -1., 0.4, 0.1, 0., f);
    auto v = local_velocity(g, -1., 0.4, f);
    mpmcd_tests::check("frictionless: f_n = (b - w_n)/G_nn, f_t = 0, v_n = b "
                       "(1e-12)",
                       std::abs(f[0] - 1.1 / 2.) < 1e-12 && f[1] == 0 &&
                         std::abs(v[0] - 0.1) < 1e-12);

    // Sticking: the force that stops the slip lies inside the cone
    // (|f_t| / f_n = 0.327 < 0.5).
    mpmcd::solve_local_contact(g, -1., 0.1, 0., 0.5, f);
    v = local_velocity(g, -1., 0.1, f);
    std::cout << "sticking: f = " << f[0] << ", " << f[1] << ", v = " << v[0]
              << ", " << v[1] << std::endl;
    mpmcd_tests::check("sticking: v_n = b, v_t = 0 (1e-12), 0 < |f_t| < mu "
                       "f_n",
                       std::abs(v[0]) < 1e-12 && std::abs(v[1]) < 1e-12 &&
                         f[0] > 0 && std::abs(f[1]) > 0 &&
                         std::abs(f[1]) < 0.5 * f[0]);
    mpmcd_tests::check("sticking: the force is (1.53, -0.5) / 2.91 (1e-12)",
                       std::abs(f[0] - 1.53 / 2.91) < 1e-12 &&
                         std::abs(f[1] + 0.5 / 2.91) < 1e-12);

    // Sliding: stopping the slip would need |f_t| / f_n = 2.05 > 0.5.
    mpmcd::solve_local_contact(g, -1., 2., 0., 0.5, f);
    v = local_velocity(g, -1., 2., f);
    std::cout << "sliding: f = " << f[0] << ", " << f[1] << ", v = " << v[0]
              << ", " << v[1] << std::endl;
    mpmcd_tests::check("sliding: |f_t| = mu f_n (1e-12), v_n = b (1e-12)",
                       f[0] > 0 &&
                         std::abs(std::abs(f[1]) - 0.5 * f[0]) < 1e-12 &&
                         std::abs(v[0]) < 1e-12);
    mpmcd_tests::check("sliding: f_t opposes the slip velocity v_t != 0",
                       std::abs(v[1]) > 0.1 && f[1] * v[1] < 0);
    mpmcd_tests::check("sliding: f_n = 1 / (G_nn - mu G_nt) (1e-12)",
                       std::abs(f[0] - 1. / (2. - 0.5 * 0.3)) < 1e-12);

    // Uncoupled block: f_t = -mu f_n sign(w_t).
    const double g0[3] = {0.7, 0., 1.3};
    mpmcd::solve_local_contact(g0, -0.3, -4., 0.05, 0.25, f);
    v = local_velocity(g0, -0.3, -4., f);
    mpmcd_tests::check("uncoupled sliding: f_n = (b - w_n)/G_nn, f_t = mu f_n "
                       "against w_t < 0 (1e-12)",
                       std::abs(f[0] - 0.35 / 0.7) < 1e-12 &&
                         std::abs(f[1] - 0.25 * f[0]) < 1e-12 &&
                         std::abs(v[0] - 0.05) < 1e-12 && v[1] < 0);
  }


  void
  test_local_random()
  {
    deallog << "local problem, random blocks" << std::endl;
    std::mt19937                           rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    unsigned int n_open = 0, n_stick = 0, n_slide = 0, n_bad = 0,
                 n_without_candidate = 0;
    const unsigned int n_cases       = 20000;
    for (unsigned int i = 0; i < n_cases; ++i)
      {
        const double g0 = std::exp(2 * u(rng)), g2 = std::exp(2 * u(rng));
        const double g[3] = {g0, 0.95 * u(rng) * std::sqrt(g0 * g2), g2};
        const double w_n = u(rng), w_t = u(rng), lb = 0.5 * u(rng);
        const double mu = i % 5 == 0 ? 0. : 0.75 * (1 + u(rng));
        double       f[2];
        mpmcd::solve_local_contact(g, w_n, w_t, lb, mu, f);
        const auto   v  = local_velocity(g, w_n, w_t, f);
        const double tv = 1e-12 * (1 + std::abs(w_n) + std::abs(w_t));
        const double tf = tv / std::min(g0, g2) * 10;
        const bool   ok = admissible(f[0], f[1], v[0], v[1], lb, mu, tf, tv);
        if (!candidate_exists(g, w_n, w_t, lb, mu, tf, tv))
          ++n_without_candidate;
        else if (!ok)
          {
            if (n_bad < 3)
              std::cout << "not admissible: g = " << g[0] << ' ' << g[1] << ' '
                        << g[2] << ", w = " << w_n << ' ' << w_t
                        << ", b = " << lb << ", mu = " << mu << ", f = " << f[0]
                        << ' ' << f[1] << ", v = " << v[0] << ' ' << v[1]
                        << std::endl;
            ++n_bad;
          }
        if (ok && f[0] == 0)
          ++n_open;
        else if (ok && std::abs(v[1]) <= tv)
          ++n_stick;
        else if (ok)
          ++n_slide;
      }
    std::cout << "random local problems: " << n_open << " open, " << n_stick
              << " sticking, " << n_slide << " sliding, " << n_bad
              << " not admissible, " << n_without_candidate
              << " without an admissible candidate" << std::endl;
    mpmcd_tests::check("every case with an admissible state is solved "
                       "admissibly",
                       n_bad == 0);
    mpmcd_tests::check("the cases cover open, sticking and sliding (> 10% "
                       "each)",
                       n_open > n_cases / 10 && n_stick > n_cases / 10 &&
                         n_slide > n_cases / 10);
  }


  // A random problem with n contacts: G = A A^T + 0.05 I.
  mpmcd::ContactProblem<2>
  random_problem(const unsigned int n, std::mt19937 &rng, const double mu_max)
  {
    std::uniform_real_distribution<double> u(-1, 1);
    FullMatrix<double>                     A(2 * n, 2 * n);
    for (unsigned int i = 0; i < 2 * n; ++i)
      for (unsigned int j = 0; j < 2 * n; ++j)
        A(i, j) = u(rng) / std::sqrt(2. * n);
    mpmcd::ContactProblem<2> p;
    FullMatrix<double>       G(2 * n, 2 * n);
    A.mTmult(G, A);
    for (unsigned int i = 0; i < 2 * n; ++i)
      G(i, i) += 0.05;
    p.compliance.copy_from(G);
    p.free_velocity.reinit(2 * n);
    p.lower_bound.resize(n);
    p.friction.resize(n);
    for (unsigned int c = 0; c < n; ++c)
      {
        p.free_velocity[2 * c]     = u(rng) - 0.3;
        p.free_velocity[2 * c + 1] = u(rng);
        p.lower_bound[c]           = 0.2 * u(rng);
        p.friction[c]              = mu_max * 0.5 * (1 + u(rng));
      }
    return p;
  }


  // Largest violation of Signorini and Coulomb over all contacts, and the
  // number of contacts in each state.
  bool
  all_admissible(const mpmcd::ContactProblem<2> &p,
                 const Vector<double>           &f,
                 const double                    tolerance,
                 std::array<unsigned int, 3>    &states)
  {
    Vector<double> v(p.free_velocity);
    p.compliance.vmult_add(v, f);
    bool ok = true;
    states  = {{0, 0, 0}};
    for (unsigned int c = 0; c < p.n_contacts(); ++c)
      {
        ok                = ok && admissible(f[2 * c],
                              f[2 * c + 1],
                              v[2 * c],
                              v[2 * c + 1],
                              p.lower_bound[c],
                              p.friction[c],
                              tolerance,
                              tolerance);
        const auto status = mpmcd::contact_status(p, f, c);
        ++states[static_cast<unsigned int>(status)];
        // The status agrees with the velocities.
        if (status == mpmcd::ContactStatus::open)
          ok = ok && f[2 * c] <= 0;
        else if (status == mpmcd::ContactStatus::sticking)
          ok = ok && std::abs(v[2 * c + 1]) <= tolerance;
      }
    return ok;
  }


  void
  test_frictionless(std::mt19937 &rng)
  {
    deallog << "frictionless, 6 contacts: against the enumerated LCP "
               "solution"
            << std::endl;
    bool         all_ok       = true;
    unsigned int active_total = 0;
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        const unsigned int       n = 6;
        mpmcd::ContactProblem<2> p = random_problem(n, rng, 0);
        Vector<double>           f(2 * n);
        const auto result = mpmcd::solve_contacts(p, f, 1e-13, 100000);

        // The unique solution of the LCP: the active set whose normal
        // forces are positive and whose inactive contacts keep v_n >= b.
        Vector<double> exact(2 * n);
        unsigned int   found = 0;
        for (unsigned int set = 0; set < (1u << n); ++set)
          {
            std::vector<unsigned int> active;
            for (unsigned int c = 0; c < n; ++c)
              if ((set >> c) & 1u)
                active.push_back(c);
            const unsigned int m = active.size();
            FullMatrix<double> G(m, m);
            Vector<double>     r(m), fa(m);
            for (unsigned int i = 0; i < m; ++i)
              {
                r[i] =
                  p.lower_bound[active[i]] - p.free_velocity[2 * active[i]];
                for (unsigned int j = 0; j < m; ++j)
                  G(i, j) = p.compliance(2 * active[i], 2 * active[j]);
              }
            if (m > 0)
              {
                G.gauss_jordan();
                G.vmult(fa, r);
              }
            Vector<double> candidate(2 * n);
            bool           ok = true;
            for (unsigned int i = 0; i < m; ++i)
              {
                ok                       = ok && fa[i] >= 0;
                candidate[2 * active[i]] = fa[i];
              }
            for (unsigned int c = 0; c < n && ok; ++c)
              {
                double v_n = p.free_velocity[2 * c];
                for (unsigned int e = 0; e < n; ++e)
                  v_n += p.compliance(2 * c, 2 * e) * candidate[2 * e];
                ok = ok && v_n >= p.lower_bound[c] - 1e-12;
              }
            if (ok)
              {
                exact = candidate;
                active_total += m;
                ++found;
              }
          }
        Vector<double> difference(f);
        difference -= exact;
        const double error =
          difference.linfty_norm() / std::max(exact.linfty_norm(), 1e-300);
        all_ok = all_ok && found == 1 && result.converged && error < 1e-9;
        for (unsigned int c = 0; c < n; ++c)
          all_ok = all_ok && f[2 * c + 1] == 0;
      }
    std::cout << "frictionless: " << active_total << " active contacts in 20 "
              << "problems of 6" << std::endl;
    mpmcd_tests::check("Gauss-Seidel = the unique LCP solution (1e-9), "
                       "f_t = 0",
                       all_ok);
    mpmcd_tests::check("the problems have active and inactive contacts",
                       active_total > 20 && active_total < 100);
  }


  void
  test_frictional(std::mt19937 &rng)
  {
    deallog << "frictional, 8 contacts" << std::endl;
    bool                        all_ok = true, warm_ok = true, nearby_ok = true;
    std::array<unsigned int, 3> total = {{0, 0, 0}};
    unsigned int cold_sweeps = 0, warm_sweeps = 0, nearby_sweeps = 0,
                 nearby_cold_sweeps = 0;
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        const unsigned int       n = 8;
        mpmcd::ContactProblem<2> p = random_problem(n, rng, 0.6);
        Vector<double>           f(2 * n);
        const auto result = mpmcd::solve_contacts(p, f, 1e-13, 100000);
        std::array<unsigned int, 3> states;
        all_ok =
          all_ok && result.converged && all_admissible(p, f, 1e-9, states);
        for (unsigned int s = 0; s < 3; ++s)
          total[s] += states[s];
        cold_sweeps += result.sweeps;

        // Warm start from the solution: one sweep, nothing changes.
        Vector<double> g(f);
        const auto     again = mpmcd::solve_contacts(p, g, 1e-13, 100000);
        Vector<double> difference(g);
        difference -= f;
        warm_ok = warm_ok && again.converged && again.sweeps <= 2 &&
                  difference.linfty_norm() <= 1e-12 * f.linfty_norm();
        warm_sweeps += again.sweeps;

        // A nearby problem (free velocities changed by 1%): the warm start
        // from this solution needs fewer sweeps than a cold start and finds
        // the same forces.
        mpmcd::ContactProblem<2>               q = p;
        std::uniform_real_distribution<double> u(-1, 1);
        for (unsigned int i = 0; i < 2 * n; ++i)
          q.free_velocity[i] += 0.01 * u(rng);
        Vector<double> warm(f), cold(2 * n);
        const auto     rw = mpmcd::solve_contacts(q, warm, 1e-13, 100000);
        const auto     rc = mpmcd::solve_contacts(q, cold, 1e-13, 100000);
        difference        = warm;
        difference -= cold;
        nearby_ok = nearby_ok && rw.converged && rc.converged &&
                    difference.linfty_norm() <= 1e-9 * cold.linfty_norm() &&
                    all_admissible(q, warm, 1e-9, states);
        nearby_sweeps += rw.sweeps;
        nearby_cold_sweeps += rc.sweeps;
      }
    std::cout << "frictional: states open/sticking/sliding " << total[0] << '/'
              << total[1] << '/' << total[2] << "; sweeps cold " << cold_sweeps
              << ", warm from the solution " << warm_sweeps << ", nearby warm "
              << nearby_sweeps << ", nearby cold " << nearby_cold_sweeps
              << std::endl;
    mpmcd_tests::check("Signorini and Coulomb hold at every contact (1e-9)",
                       all_ok);
    mpmcd_tests::check("the problems have open, sticking and sliding contacts",
                       total[0] > 0 && total[1] > 0 && total[2] > 0);
    mpmcd_tests::check("warm start from the solution: <= 2 sweeps, same "
                       "forces",
                       warm_ok);
    mpmcd_tests::check("warm start for a nearby problem: same forces as a cold "
                       "start (1e-9)",
                       nearby_ok);
    mpmcd_tests::check("warm start for a nearby problem: fewer sweeps",
                       nearby_sweeps < nearby_cold_sweeps);
  }


  void
  test_limits(std::mt19937 &rng)
  {
    deallog << "limits" << std::endl;
    mpmcd::ContactProblem<2> empty;
    empty.compliance.reinit(0, 0);
    empty.free_velocity.reinit(0);
    Vector<double> none(0);
    const auto     r0 = mpmcd::solve_contacts(empty, none, 1e-10, 10);
    mpmcd_tests::check("no contacts: converged in 0 sweeps",
                       r0.converged && r0.sweeps == 0);

    // Stopped after one sweep of a coupled problem with active contacts.
    mpmcd::ContactProblem<2> p = random_problem(8, rng, 0.3);
    for (unsigned int c = 0; c < 8; ++c)
      p.free_velocity[2 * c] = -1;
    Vector<double> f(16);
    const auto     r1 = mpmcd::solve_contacts(p, f, 1e-13, 1);
    mpmcd_tests::check("stopped after 1 sweep: not converged, 1 sweep, "
                       "change > tolerance",
                       !r1.converged && r1.sweeps == 1 && r1.change > 1e-13);
  }



  // Whether two compliances store the same blocks with the same bits.
  bool
  same_bits(const mpmcd::ContactCompliance<2> &a,
            const mpmcd::ContactCompliance<2> &b)
  {
    if (a.n() != b.n() || a.n_blocks() != b.n_blocks())
      return false;
    for (unsigned int c = 0; c < a.n() / 2; ++c)
      {
        const auto &x = a.column(c), &y = b.column(c);
        if (x.size() != y.size())
          return false;
        for (unsigned int k = 0; k < x.size(); ++k)
          if (x[k].first != y[k].first || x[k].second != y[k].second)
            return false;
      }
    return true;
  }



  // The normal end velocities solve_contacts() returns are v_free + G f of
  // its forces, as vmult_add() computes them, on the frictionless path (a
  // compact copy of G's normal entries) and on the frictional one.
  void
  test_normal_velocity(std::mt19937 &rng)
  {
    for (const double mu_max : {0., 0.8})
      {
        bool equal = true;
        for (unsigned int trial = 0; trial < 10; ++trial)
          {
            const unsigned int       n = 12;
            mpmcd::ContactProblem<2> p = random_problem(n, rng, mu_max);
            Vector<double>           f(2 * n);
            std::vector<double>      v_n;
            mpmcd::solve_contacts(p, f, 1e-13, 100000, &v_n);
            Vector<double> v(p.free_velocity);
            p.compliance.vmult_add(v, f);
            equal = equal && v_n.size() == n;
            for (unsigned int c = 0; c < n && equal; ++c)
              equal = v_n[c] == v[2 * c];
          }
        mpmcd_tests::check(mu_max == 0 ?
                             "frictionless: the returned normal velocities = "
                             "v_free + G f (bits)" :
                             "frictional: the returned normal velocities = "
                             "v_free + G f (bits)",
                           equal);
      }
  }


  void
  test_storage(std::mt19937 &rng)
  {
    deallog << "storage" << std::endl;
    const unsigned int                          n = 12;
    std::uniform_int_distribution<unsigned int> contact(0, n - 1), slot(0, 3);
    std::uniform_real_distribution<double>      u(-1, 1);

    // 300 terms, many on the same entries, in random order: add_terms()
    // against operator() += term by term.
    std::vector<mpmcd::ContactCompliance<2>::Term> terms;
    for (unsigned int k = 0; k < 300; ++k)
      terms.push_back({contact(rng), contact(rng), slot(rng), u(rng)});
    mpmcd::ContactCompliance<2> one_by_one, sorted;
    one_by_one.reinit(2 * n, 2 * n);
    sorted.reinit(2 * n, 2 * n);
    for (const auto &t : terms)
      one_by_one(2 * t.row + t.entry / 2, 2 * t.column + t.entry % 2) +=
        t.value;
    sorted.add_terms(terms);
    mpmcd_tests::check("add_terms() = operator() += term by term (bits)",
                       same_bits(one_by_one, sorted));

    // Blocks of five bodies with shared contacts, added at once (column by
    // column on threads) against one body after another, entry by entry.
    using Direction = mpmcd::ContactCompliance<2>::Direction;
    std::vector<std::vector<Direction>> rows(5), columns(5);
    std::vector<double>                 values;
    for (unsigned int b = 0; b < 5; ++b)
      {
        for (unsigned int c = 0; c < n; ++c)
          if (slot(rng) < 2)
            for (unsigned int r = 0; r < 1 + c % 2; ++r)
              {
                rows[b].emplace_back(c, r);
                if (slot(rng) < 2)
                  columns[b].emplace_back(c, r);
              }
        for (std::size_t k = 0; k < rows[b].size() * columns[b].size(); ++k)
          values.push_back(u(rng));
      }
    mpmcd::ContactCompliance<2> at_once, body_by_body;
    at_once.reinit(2 * n, 2 * n);
    body_by_body.reinit(2 * n, 2 * n);
    for (auto *G : {&at_once, &body_by_body})
      G->add_terms(terms);
    at_once.add(rows, columns, values.data(), 0.5);
    std::size_t offset = 0;
    for (unsigned int b = 0; b < 5; ++b)
      {
        const unsigned int m = rows[b].size(), m_new = columns[b].size();
        for (unsigned int j = 0; j < m_new; ++j)
          for (unsigned int i = 0; i < m; ++i)
            body_by_body(2 * rows[b][i].first + rows[b][i].second,
                         2 * columns[b][j].first + columns[b][j].second) +=
              0.5 * values[offset + i * m_new + j];
        offset += m * m_new;
      }
    mpmcd_tests::check("bodies' blocks at once = body by body (bits)",
                       same_bits(at_once, body_by_body));
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  std::mt19937                     rng(314159);
  test_local_cases();
  test_local_random();
  test_frictionless(rng);
  test_frictional(rng);
  test_limits(rng);
  test_storage(rng);
  test_normal_velocity(rng);
}
