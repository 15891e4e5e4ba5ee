// Coulomb's cone in the 3D contact solver (contact/contact_solver.h):
//  * solve_local_contact_3d is exact for an open contact, a frictionless
//    one, a sticking one and a sliding one on an isotropic block (f_t =
//    -mu f_n w_t / |w_t|);
//  * on a block whose second tangent is uncoupled and idle it gives the 2D
//    solver's answer (solve_local_contact);
//  * for random anisotropic, coupled 3x3 blocks its answer satisfies
//    Signorini and Coulomb (f_n >= 0, v_n >= b, complementarity, |f_t| <=
//    mu f_n, v_t = 0 inside the cone, v_t against f_t on it) whenever an
//    admissible state exists (found by a search over 3600 slip directions),
//    and turning the tangent plane turns the answer with it (the cone is
//    isotropic);
//  * solve_contacts on random 3D problems (several coupled contacts):
//    Signorini and Coulomb at every contact, and a warm start from the
//    solution converges at once.

#include <mpmcd/contact/contact_solver.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <cmath>
#include <random>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  using Vec3 = std::array<double, 3>;

  // v = w + g f for one contact.
  Vec3
  local_velocity(const double g[9], const Vec3 &w, const double f[3])
  {
    Vec3 v = w;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        v[i] += g[3 * i + j] * f[j];
    return v;
  }


  // The state of (f, v) under the bound @p lb and the coefficient @p mu:
  // -1 if not admissible to the tolerance @p tol, else 0 open, 1 sticking,
  // 2 sliding.
  int
  state(const double *f,
        const Vec3   &v,
        const double  lb,
        const double  mu,
        const double  tol)
  {
    const double f_t = std::hypot(f[1], f[2]);
    const double v_t = std::hypot(v[1], v[2]);
    if (f[0] < -tol || v[0] < lb - tol || f_t > mu * f[0] + tol)
      return -1;
    if (f[0] <= tol)
      return f_t <= tol ? 0 : -1;
    if (std::abs(v[0] - lb) > tol)
      return -1;
    if (f_t < mu * f[0] - tol)
      return v_t <= tol ? 1 : -1;
    // On the cone: the slip v_t points against f_t.
    if (v_t <= tol)
      return 2;
    const double s = v_t / f_t;
    return std::hypot(v[1] + s * f[1], v[2] + s * f[2]) <= tol ? 2 : -1;
  }


  // Whether the local problem has an admissible state: open, sticking, or
  // sliding in one of 3600 directions s (bracketing a zero of the
  // component of v_t across s with v_t . s <= 0 and f_n > 0).
  bool
  has_admissible_state(const double g[9],
                       const Vec3  &w,
                       const double lb,
                       const double mu)
  {
    if (w[0] >= lb)
      return true;
    FullMatrix<double> G(3, 3), Gi(3, 3);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        G(i, j) = g[3 * i + j];
    Gi.invert(G);
    Vector<double> r(3), f(3);
    r[0] = lb - w[0];
    r[1] = -w[1];
    r[2] = -w[2];
    Gi.vmult(f, r);
    if (f[0] > 0 && std::hypot(f[1], f[2]) <= mu * f[0])
      return true;
    const auto slide = [&](const double theta, double &along, double &fn) {
      const double s1 = std::cos(theta), s2 = std::sin(theta);
      const double d  = g[0] + mu * (g[1] * s1 + g[2] * s2);
      fn              = d > 0 ? (lb - w[0]) / d : 0;
      const double v1 = w[1] + (g[3] + mu * (g[4] * s1 + g[5] * s2)) * fn;
      const double v2 = w[2] + (g[6] + mu * (g[7] * s1 + g[8] * s2)) * fn;
      along           = v1 * s1 + v2 * s2;
      return -v1 * s2 + v2 * s1;
    };
    double       along, fn;
    const double pi    = 3.14159265358979323846;
    double       phi_a = slide(0, along, fn);
    for (unsigned int i = 1; i <= 3600; ++i)
      {
        const double phi_b = slide(2 * pi * i / 3600, along, fn);
        if ((phi_a <= 0) != (phi_b <= 0) && along <= 0 && fn > 0)
          return true;
        phi_a = phi_b;
      }
    return false;
  }


  void
  test_exact_cases()
  {
    deallog << "local problem, exact cases" << std::endl;
    const double iso[9] = {2, 0, 0, 0, 3, 0, 0, 0, 3};
    double       f[3];

    const Vec3 away = {{0.5, 1, 1}};
    mpmcd::solve_local_contact_3d(iso, away.data(), 0.1, 0.5, f);
    mpmcd_tests::check("separating (w_n >= bound): f = 0 exactly",
                       f[0] == 0 && f[1] == 0 && f[2] == 0);

    const Vec3 in = {{-1, 0.3, -0.4}};
    mpmcd::solve_local_contact_3d(iso, in.data(), 0.1, 0, f);
    mpmcd_tests::check("frictionless: f_n = (b - w_n)/G_nn, f_t = 0",
                       std::abs(f[0] - 1.1 / 2) < 1e-14 && f[1] == 0 &&
                         f[2] == 0);

    // Sticking: f = G^{-1} (b - w_n, -w_t) = (0.55, -0.1, 0.4/3), inside
    // the cone of mu = 0.5.
    mpmcd::solve_local_contact_3d(iso, in.data(), 0.1, 0.5, f);
    mpmcd_tests::check("sticking: f = G^-1 (b - w_n, -w_t) (1e-14)",
                       std::abs(f[0] - 0.55) < 1e-14 &&
                         std::abs(f[1] + 0.1) < 1e-14 &&
                         std::abs(f[2] - 0.4 / 3) < 1e-14);

    // Sliding: mu = 0.2, |f_t| would be 0.1667 > 0.2 * 0.55.
    mpmcd::solve_local_contact_3d(iso, in.data(), 0.1, 0.2, f);
    const double fn = 0.55, ft = 0.2 * fn;
    mpmcd_tests::check(
      "sliding, isotropic: f_n = (b - w_n)/G_nn, f_t = -mu f_n w_t/|w_t| "
      "(1e-14)",
      std::abs(f[0] - fn) < 1e-14 && std::abs(f[1] + ft * 0.6) < 1e-14 &&
        std::abs(f[2] - ft * 0.8) < 1e-14);
  }


  void
  test_against_2d(std::mt19937 &rng)
  {
    deallog << "local problem, second tangent uncoupled and idle" << std::endl;
    std::uniform_real_distribution<double> u(-1, 1);
    unsigned int                           n_bad = 0;
    for (unsigned int k = 0; k < 2000; ++k)
      {
        // A 2x2 SPD block (n, t1) and G(t2, t2) = 1.
        const double a = u(rng), b = u(rng), c = u(rng), d = u(rng);
        const double gnn = a * a + b * b + 0.05, gnt = a * c + b * d,
                     gtt   = c * c + d * d + 0.05;
        const double g2[3] = {gnn, gnt, gtt};
        const double g3[9] = {gnn, gnt, 0, gnt, gtt, 0, 0, 0, 1};
        const Vec3   w     = {{u(rng) - 0.3, u(rng), 0}};
        const double lb = 0.2 * u(rng), mu = 0.5 * (1 + u(rng));
        double       f2[2], f3[3];
        mpmcd::solve_local_contact(g2, w[0], w[1], lb, mu, f2);
        mpmcd::solve_local_contact_3d(g3, w.data(), lb, mu, f3);
        if (std::abs(f2[0] - f3[0]) > 1e-12 ||
            std::abs(f2[1] - f3[1]) > 1e-12 || std::abs(f3[2]) > 1e-12)
          ++n_bad;
      }
    mpmcd_tests::check("the 3D answer is the 2D answer (1e-12), f_t2 = 0",
                       n_bad == 0);
  }


  void
  test_random_blocks(std::mt19937 &rng)
  {
    deallog << "local problem, random anisotropic blocks" << std::endl;
    std::uniform_real_distribution<double> u(-1, 1);
    const unsigned int                     n_cases = 20000;
    unsigned int                n_bad = 0, n_turn_bad = 0, n_none = 0;
    std::array<unsigned int, 3> n_state = {{0, 0, 0}};
    for (unsigned int k = 0; k < n_cases; ++k)
      {
        // G = A A^T + 0.05 I.
        double A[9], g[9];
        for (double &x : A)
          x = u(rng);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              g[3 * i + j] = i == j ? 0.05 : 0;
              for (unsigned int l = 0; l < 3; ++l)
                g[3 * i + j] += A[3 * i + l] * A[3 * j + l];
            }
        const Vec3   w  = {{u(rng) - 0.3, u(rng), u(rng)}};
        const double lb = 0.2 * u(rng), mu = 0.6 * (1 + u(rng));
        double       f[3];
        mpmcd::solve_local_contact_3d(g, w.data(), lb, mu, f);
        const int s = state(f, local_velocity(g, w, f), lb, mu, 1e-9);
        if (s >= 0)
          ++n_state[s];
        else if (has_admissible_state(g, w, lb, mu))
          ++n_bad;
        else
          ++n_none;

        // Turn the tangent plane by an angle: R G R^T, R w; the force turns.
        const double phi = 3 * u(rng), cs = std::cos(phi), sn = std::sin(phi);
        const double R[9] = {1, 0, 0, 0, cs, -sn, 0, sn, cs};
        double       gr[9];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            {
              gr[3 * i + j] = 0;
              for (unsigned int l = 0; l < 3; ++l)
                for (unsigned int m = 0; m < 3; ++m)
                  gr[3 * i + j] += R[3 * i + l] * g[3 * l + m] * R[3 * j + m];
            }
        Vec3 wr = {{0, 0, 0}}, fr_expected = {{0, 0, 0}};
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int l = 0; l < 3; ++l)
            {
              wr[i] += R[3 * i + l] * w[l];
              fr_expected[i] += R[3 * i + l] * f[l];
            }
        double fr[3];
        mpmcd::solve_local_contact_3d(gr, wr.data(), lb, mu, fr);
        for (unsigned int i = 0; i < 3; ++i)
          if (std::abs(fr[i] - fr_expected[i]) > 1e-8)
            {
              ++n_turn_bad;
              break;
            }
      }
    mpmcd_tests::check("every case with an admissible state is solved "
                       "admissibly (1e-9)",
                       n_bad == 0);
    mpmcd_tests::check("fewer than 1% of the cases have none",
                       n_none < n_cases / 100);
    mpmcd_tests::check("the cases cover open, sticking and sliding (> 10% "
                       "each)",
                       n_state[0] > n_cases / 10 && n_state[1] > n_cases / 10 &&
                         n_state[2] > n_cases / 10);
    mpmcd_tests::check("turning the tangent plane turns the force (1e-8)",
                       n_turn_bad == 0);
  }


  // A random 3D problem with n contacts: G = A A^T + 0.05 I.
  mpmcd::ContactProblem<3>
  random_problem(const unsigned int n, std::mt19937 &rng, const double mu_max)
  {
    std::uniform_real_distribution<double> u(-1, 1);
    FullMatrix<double>                     A(3 * n, 3 * n), G(3 * n, 3 * n);
    for (unsigned int i = 0; i < 3 * n; ++i)
      for (unsigned int j = 0; j < 3 * n; ++j)
        A(i, j) = u(rng) / std::sqrt(3. * n);
    A.mTmult(G, A);
    for (unsigned int i = 0; i < 3 * n; ++i)
      G(i, i) += 0.05;
    mpmcd::ContactProblem<3> p;
    p.compliance.copy_from(G);
    p.free_velocity.reinit(3 * n);
    p.lower_bound.resize(n);
    p.friction.resize(n);
    for (unsigned int c = 0; c < n; ++c)
      {
        p.free_velocity[3 * c]     = u(rng) - 0.3;
        p.free_velocity[3 * c + 1] = u(rng);
        p.free_velocity[3 * c + 2] = u(rng);
        p.lower_bound[c]           = 0.2 * u(rng);
        p.friction[c]              = mu_max * 0.5 * (1 + u(rng));
      }
    return p;
  }


  void
  test_gauss_seidel(std::mt19937 &rng)
  {
    deallog << "frictional, 8 contacts in 3D" << std::endl;
    bool                        all_ok = true, warm_ok = true, status_ok = true;
    std::array<unsigned int, 3> n_state = {{0, 0, 0}};
    for (unsigned int trial = 0; trial < 20; ++trial)
      {
        const unsigned int       n = 8;
        mpmcd::ContactProblem<3> p = random_problem(n, rng, 0.6);
        Vector<double>           f(3 * n);
        const auto result = mpmcd::solve_contacts(p, f, 1e-13, 100000);
        all_ok            = all_ok && result.converged;
        Vector<double> v(p.free_velocity);
        p.compliance.vmult_add(v, f);
        for (unsigned int c = 0; c < n; ++c)
          {
            const Vec3 vc = {{v[3 * c], v[3 * c + 1], v[3 * c + 2]}};
            const int  s =
              state(&f[3 * c], vc, p.lower_bound[c], p.friction[c], 1e-9);
            all_ok = all_ok && s >= 0;
            if (s >= 0)
              {
                ++n_state[s];
                status_ok = status_ok && static_cast<int>(
                                           mpmcd::contact_status(p, f, c)) == s;
              }
          }
        Vector<double> g(f);
        const auto     again = mpmcd::solve_contacts(p, g, 1e-13, 100000);
        Vector<double> diff(g);
        diff -= f;
        warm_ok = warm_ok && again.sweeps <= 2 && diff.linfty_norm() < 1e-12;
      }
    mpmcd_tests::check("Signorini and Coulomb hold at every contact (1e-9)",
                       all_ok);
    mpmcd_tests::check("the problems have open, sticking and sliding contacts",
                       n_state[0] > 0 && n_state[1] > 0 && n_state[2] > 0);
    mpmcd_tests::check("contact_status() names each contact's state",
                       status_ok);
    mpmcd_tests::check("warm start from the solution: <= 2 sweeps, same "
                       "forces",
                       warm_ok);
  }
} // namespace


int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  std::mt19937                     rng(2026);
  test_exact_cases();
  test_against_2d(rng);
  test_random_blocks(rng);
  test_gauss_seidel(rng);
}
