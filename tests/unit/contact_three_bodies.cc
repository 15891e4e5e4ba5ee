// The contact solver of mpmcd (contact/contact_solver.h) for three soft
// bodies a, b, c that meet at one grid node: three pairwise contacts (a,b),
// (a,c), (b,c) at the same node, each with its own normal n_pq (a unit
// vector from the second body into the first) and tangent (the normal
// turned by +90 degrees). G is built as the simulator builds it: body k has
// a 2x2 symmetric positive definite nodal compliance C_k (velocity change
// of its node per unit nodal force), a contact (p,q) with force f acts as
// +f on p and -f on q, so
//   G(2c+r, 2c'+r') = sum_k s_k(c) s_k(c') e_r(c) . C_k e_r'(c'),
// s_k(c) = +1 / -1 / 0 if k is the first / second / no body of c, e_0 the
// normal and e_1 the tangent; the free velocities are the relative
// velocities v_p - v_q of bodies converging on the node, in each frame.
// Cases: random bodies (random compliances, directions and velocities from
// a fixed seed), bodies with realistic anisotropy (compliance ratios 10 and
// 100), each with friction 0, 0.3, 1 and zero bounds, and with gaps
// (bounds -gap/dt) both frictionless and with mixed friction 0, 0.3, 1.
// Asserted:
//  * projected Gauss-Seidel converges (1e-12) in every case;
//  * at every pair, with v = v_free + G f: Signorini (f_n >= 0, v_n >= b,
//    f_n (v_n - b) = 0) and Coulomb (|f_t| <= mu f_n; where v_t != 0,
//    f_t = -mu f_n sign(v_t)), to 1e-9 of the force and velocity scales;
//  * momentum: the net force on the three bodies is zero, the relative
//    velocities of the bodies' end velocities u_k + C_k F_k are
//    v_free + G f, and the kinetic energy (masses C_k^{-1}) does not grow;
//  * frictionless: the answer is the unique LCP solution, found by
//    enumerating the 2^3 active sets (G_nn is positive definite, though the
//    full 6x6 G has rank 4: the net force on the three bodies vanishes);
//  * whenever some contact is frictionless, the simulator's layout of G (no
//    tangential columns for frictionless contacts) gives the same forces as
//    the full G;
//  * the coupling through the shared bodies matters: for a symmetric star
//    (three equal isotropic bodies at 120 degrees, approaching equally)
//    the forces are exactly s / (sqrt(3) c) and stop every body, while the
//    pairs solved one at a time push 3/2 as hard; for the anisotropic bodies
//    the pairs solved one at a time are not admissible for the three-body
//    problem, the coupled answer is;
//  * over all cases, open, sticking and sliding pairs occur.
// Sweep counts go to std::cerr only.

#include <mpmcd/contact/contact_solver.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  // The contacts (first body, second body): (a,b), (a,c), (b,c).
  constexpr std::array<std::array<unsigned int, 2>, 3> pairs = {
    {{{0, 1}}, {{0, 2}}, {{1, 2}}}};

  // +1 if body k is the first body of contact c, -1 if the second, else 0.
  double
  sign(const unsigned int k, const unsigned int c)
  {
    return k == pairs[c][0] ? 1. : (k == pairs[c][1] ? -1. : 0.);
  }


  // Three bodies at one node.
  struct Node
  {
    // Nodal compliance of each body.
    std::array<Tensor<2, 2>, 3> compliance;
    // Velocity of each body's node before the contact forces.
    std::array<Tensor<1, 2>, 3> velocity;
    // Frame of each contact.
    std::array<Tensor<1, 2>, 3> normal, tangent;
  };


  Tensor<1, 2>
  unit(const double angle)
  {
    Tensor<1, 2> d;
    d[0] = std::cos(angle);
    d[1] = std::sin(angle);
    return d;
  }


  // R(angle) diag(l0, l1) R(angle)^T.
  Tensor<2, 2>
  spd(const double angle, const double l0, const double l1)
  {
    const Tensor<1, 2> e0 = unit(angle), e1 = unit(angle + M_PI / 2);
    return l0 * outer_product(e0, e0) + l1 * outer_product(e1, e1);
  }


  // The frames from the directions d_k in which the bodies lie around the
  // node: the interface of p and q lies between them, its normal points
  // from q into p.
  void
  set_frames(Node &node, const std::array<Tensor<1, 2>, 3> &d)
  {
    for (unsigned int c = 0; c < 3; ++c)
      {
        const Tensor<1, 2> n = d[pairs[c][0]] - d[pairs[c][1]];
        node.normal[c]       = n / n.norm();
        node.tangent[c][0]   = -node.normal[c][1];
        node.tangent[c][1]   = node.normal[c][0];
      }
  }


  // Random bodies: compliances with eigenvalues in [e^-1.5, e^1.5] in random
  // axes, directions at roughly 120 degrees, velocities converging on the
  // node (speed 0.5..1.5) plus a random part up to 0.6.
  Node
  random_node(std::mt19937 &rng)
  {
    std::uniform_real_distribution<double> u(-1, 1);
    Node                                   node;
    std::array<Tensor<1, 2>, 3>            d;
    const double                           a0 = M_PI * u(rng);
    for (unsigned int k = 0; k < 3; ++k)
      {
        node.compliance[k] =
          spd(M_PI * u(rng), std::exp(1.5 * u(rng)), std::exp(1.5 * u(rng)));
        d[k]             = unit(a0 + k * 2 * M_PI / 3 + 0.5 * u(rng));
        node.velocity[k] = -(1 + 0.5 * u(rng)) * d[k];
        node.velocity[k][0] += 0.6 * u(rng);
        node.velocity[k][1] += 0.6 * u(rng);
      }
    set_frames(node, d);
    return node;
  }


  // Bodies with a realistic anisotropy, C = (2/dt) K^{-1} at the node for
  // dt = 1e-3 s and nodal stiffnesses 1e5..1e7 N/m: a thin plate (a) stiff
  // along its length (ratio 100) falling onto a nearly isotropic body (b)
  // and a body with ratio 10 (c), which slide against each other.
  Node
  anisotropic_node()
  {
    Node node;
    node.compliance[0] = spd(0.3, 2e-4, 2e-2);
    node.compliance[1] = spd(1.1, 4e-3, 5e-3);
    node.compliance[2] = spd(-0.7, 1e-3, 1e-2);
    set_frames(
      node, {{unit(M_PI / 2), unit(200 * M_PI / 180), unit(-40 * M_PI / 180)}});
    node.velocity[0][0] = 0.3;
    node.velocity[0][1] = -1.0;
    node.velocity[1][0] = 0.4;
    node.velocity[1][1] = 0.2;
    node.velocity[2][0] = -0.5;
    node.velocity[2][1] = 0.1;
    return node;
  }


  // Three equal isotropic bodies C_k = c I at 120 degrees, each moving
  // towards the node with speed s.
  constexpr double star_c = 4e-3, star_s = 0.5;

  Node
  star_node()
  {
    Node                        node;
    std::array<Tensor<1, 2>, 3> d;
    for (unsigned int k = 0; k < 3; ++k)
      {
        d[k]               = unit(M_PI / 2 + k * 2 * M_PI / 3);
        node.compliance[k] = spd(0, star_c, star_c);
        node.velocity[k]   = -star_s * d[k];
      }
    set_frames(node, d);
    return node;
  }


  // e_r(c): the normal (r = 0) or tangent (r = 1) of contact c.
  const Tensor<1, 2> &
  direction(const Node &node, const unsigned int c, const unsigned int r)
  {
    return r == 0 ? node.normal[c] : node.tangent[c];
  }


  // The relative velocities of body velocities @p u in the contact frames.
  Vector<double>
  relative_velocities(const Node &node, const std::array<Tensor<1, 2>, 3> &u)
  {
    Vector<double> v(6);
    for (unsigned int c = 0; c < 3; ++c)
      for (unsigned int r = 0; r < 2; ++r)
        v[2 * c + r] =
          (u[pairs[c][0]] - u[pairs[c][1]]) * direction(node, c, r);
    return v;
  }


  // The problem at the node, with G in full or in the simulator's layout
  // (tangential columns of frictionless contacts left zero).
  mpmcd::ContactProblem<2>
  make_problem(const Node                  &node,
               const std::array<double, 3> &friction,
               const std::array<double, 3> &bound,
               const bool                   simulator_layout)
  {
    mpmcd::ContactProblem<2> p;
    p.compliance.reinit(6, 6);
    for (unsigned int c = 0; c < 3; ++c)
      for (unsigned int r = 0; r < 2; ++r)
        for (unsigned int c2 = 0; c2 < 3; ++c2)
          for (unsigned int r2 = 0; r2 < 2; ++r2)
            {
              if (simulator_layout && r2 == 1 && friction[c2] == 0)
                continue;
              double g = 0;
              for (unsigned int k = 0; k < 3; ++k)
                g += sign(k, c) * sign(k, c2) *
                     (direction(node, c, r) *
                      (node.compliance[k] * direction(node, c2, r2)));
              p.compliance(2 * c + r, 2 * c2 + r2) = g;
            }
    p.free_velocity = relative_velocities(node, node.velocity);
    p.lower_bound.assign(bound.begin(), bound.end());
    p.friction.assign(friction.begin(), friction.end());
    return p;
  }


  // The net force on each body of the contact forces @p f.
  std::array<Tensor<1, 2>, 3>
  body_forces(const Node &node, const Vector<double> &f)
  {
    std::array<Tensor<1, 2>, 3> F;
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int c = 0; c < 3; ++c)
        F[k] += sign(k, c) *
                (f[2 * c] * node.normal[c] + f[2 * c + 1] * node.tangent[c]);
    return F;
  }


  // The velocity and force scales of a problem and its solution @p f.
  std::array<double, 2>
  scales(const mpmcd::ContactProblem<2> &p, const Vector<double> &f)
  {
    double v = p.free_velocity.linfty_norm(), g = 0;
    for (const double b : p.lower_bound)
      v = std::max(v, std::abs(b));
    for (unsigned int i = 0; i < 6; ++i)
      g = std::max(g, p.compliance(i, i));
    return {{v, std::max(f.linfty_norm(), v / g)}};
  }


  // Whether the forces @p f satisfy Signorini and Coulomb at every pair of
  // the problem @p p (whose G must be the full one), relative to the
  // scales to @p tol.
  std::array<bool, 2>
  admissible(const mpmcd::ContactProblem<2> &p,
             const Vector<double>           &f,
             const double                    tol)
  {
    Vector<double> v(p.free_velocity);
    p.compliance.vmult_add(v, f);
    const auto   s  = scales(p, f);
    const double tv = tol * s[0], tf = tol * s[1];
    bool         signorini = true, coulomb = true;
    for (unsigned int c = 0; c < 3; ++c)
      {
        const double fn = f[2 * c], ft = f[2 * c + 1];
        const double vn = v[2 * c], vt = v[2 * c + 1];
        const double b = p.lower_bound[c], mu = p.friction[c];
        if (fn < -tf || vn < b - tv || std::abs(fn * (vn - b)) > tf * s[0])
          signorini = false;
        if (std::abs(ft) > mu * fn + tf)
          coulomb = false;
        if (std::abs(vt) > tv &&
            std::abs(ft + mu * fn * (vt > 0 ? 1. : -1.)) > tf)
          coulomb = false;
      }
    return {{signorini, coulomb}};
  }


  // Momentum and energy: the net force on the bodies vanishes, the
  // relative velocities of the end velocities u_k + C_k F_k equal
  // v_free + G f, and the kinetic energy with masses C_k^{-1}, whose change
  // is sum_k F_k . u_k + F_k . C_k F_k / 2, does not grow.
  bool
  momentum_and_energy(const Node                     &node,
                      const mpmcd::ContactProblem<2> &p,
                      const Vector<double>           &f)
  {
    const auto                  s = scales(p, f);
    const auto                  F = body_forces(node, f);
    std::array<Tensor<1, 2>, 3> u_end;
    double                      energy_change = 0;
    for (unsigned int k = 0; k < 3; ++k)
      {
        u_end[k] = node.velocity[k] + node.compliance[k] * F[k];
        energy_change +=
          F[k] * node.velocity[k] + 0.5 * F[k] * (node.compliance[k] * F[k]);
      }
    Vector<double> v(p.free_velocity);
    p.compliance.vmult_add(v, f);
    Vector<double> difference = relative_velocities(node, u_end);
    difference -= v;
    return (F[0] + F[1] + F[2]).norm() <= 1e-12 * s[1] &&
           difference.linfty_norm() <= 1e-12 * s[0] * 10 &&
           energy_change <= 1e-9 * s[0] * s[1];
  }


  // The unique solution of the frictionless problem (an LCP in the normal
  // forces), by enumerating the active sets; @p found counts the sets that
  // give one.
  Vector<double>
  lcp_solution(const mpmcd::ContactProblem<2> &p, unsigned int &found)
  {
    Vector<double> exact(6);
    found = 0;
    for (unsigned int set = 0; set < 8; ++set)
      {
        std::vector<unsigned int> active;
        for (unsigned int c = 0; c < 3; ++c)
          if ((set >> c) & 1u)
            active.push_back(c);
        const unsigned int m = active.size();
        FullMatrix<double> A(m, m);
        Vector<double>     rhs(m), fa(m);
        for (unsigned int i = 0; i < m; ++i)
          {
            rhs[i] = p.lower_bound[active[i]] - p.free_velocity[2 * active[i]];
            for (unsigned int j = 0; j < m; ++j)
              A(i, j) = p.compliance(2 * active[i], 2 * active[j]);
          }
        if (m > 0)
          {
            A.gauss_jordan();
            A.vmult(fa, rhs);
          }
        Vector<double> candidate(6);
        bool           ok = true;
        for (unsigned int i = 0; i < m; ++i)
          {
            ok                       = ok && fa[i] >= 0;
            candidate[2 * active[i]] = fa[i];
          }
        const double tv = 1e-12 * scales(p, candidate)[0];
        for (unsigned int c = 0; c < 3 && ok; ++c)
          {
            double vn = p.free_velocity[2 * c];
            for (unsigned int e = 0; e < 3; ++e)
              vn += p.compliance(2 * c, 2 * e) * candidate[2 * e];
            ok = ok && vn >= p.lower_bound[c] - tv;
          }
        if (ok)
          {
            exact = candidate;
            ++found;
          }
      }
    return exact;
  }


  // The forces when each pair is solved as if it were the only contact.
  Vector<double>
  independent_pairs(const mpmcd::ContactProblem<2> &p)
  {
    Vector<double> f(6);
    for (unsigned int c = 0; c < 3; ++c)
      {
        mpmcd::ContactProblem<2> single;
        single.compliance.reinit(2, 2);
        single.free_velocity.reinit(2);
        for (unsigned int r = 0; r < 2; ++r)
          for (unsigned int r2 = 0; r2 < 2; ++r2)
            single.compliance(r, r2) = p.compliance(2 * c + r, 2 * c + r2);
        single.free_velocity[0] = p.free_velocity[2 * c];
        single.free_velocity[1] = p.free_velocity[2 * c + 1];
        single.lower_bound      = {p.lower_bound[c]};
        single.friction         = {p.friction[c]};
        Vector<double> fs(2);
        mpmcd::solve_contacts(single, fs, 1e-14, 100);
        f[2 * c]     = fs[0];
        f[2 * c + 1] = fs[1];
      }
    return f;
  }


  Vector<double>
  difference(const Vector<double> &a, const Vector<double> &b)
  {
    Vector<double> d(a);
    d -= b;
    return d;
  }


  // Pairs open, sticking and sliding (frictional ones) over all cases.
  std::array<unsigned int, 3> states = {{0, 0, 0}};


  // Solve the problems of @p nodes with the friction coefficients @p mu and
  // gaps @p gap (bound -gap/dt), and check the answers.
  void
  test_case(const std::string           &name,
            const std::vector<Node>     &nodes,
            const std::array<double, 3> &mu,
            const std::array<double, 3> &gap,
            const double                 dt)
  {
    deallog << name << std::endl;
    const bool frictionless           = mu[0] == 0 && mu[1] == 0 && mu[2] == 0;
    const bool some_frictionless      = mu[0] == 0 || mu[1] == 0 || mu[2] == 0;
    const std::array<double, 3> bound = {
      {-gap[0] / dt, -gap[1] / dt, -gap[2] / dt}};
    bool converged = true, signorini = true, coulomb = true, momentum = true,
         lcp = true, layout = true;
    for (unsigned int i = 0; i < nodes.size(); ++i)
      {
        const mpmcd::ContactProblem<2> p =
          make_problem(nodes[i], mu, bound, false);
        Vector<double> f(6);
        const auto     result = mpmcd::solve_contacts(p, f, 1e-12, 10000);
        converged             = converged && result.converged;
        const auto ok         = admissible(p, f, 1e-9);
        signorini             = signorini && ok[0];
        coulomb               = coulomb && ok[1];
        momentum              = momentum && momentum_and_energy(nodes[i], p, f);
        std::cerr << name << ", node " << i << ": " << result.sweeps
                  << " sweeps, status";
        for (unsigned int c = 0; c < 3; ++c)
          {
            // A frictionless contact with a force is reported sliding;
            // count only the frictional ones as sticking or sliding.
            const auto status = mpmcd::contact_status(p, f, c);
            if (status == mpmcd::ContactStatus::open || mu[c] > 0)
              ++states[static_cast<unsigned int>(status)];
            std::cerr << ' '
                      << (status == mpmcd::ContactStatus::open ?
                            "open" :
                            (status == mpmcd::ContactStatus::sticking ?
                               "sticking" :
                               "sliding"));
          }
        std::cerr << std::endl;

        if (frictionless)
          {
            unsigned int         found = 0;
            const Vector<double> exact = lcp_solution(p, found);
            lcp                        = lcp && found == 1 &&
                  difference(f, exact).linfty_norm() <=
                    1e-9 * std::max(exact.linfty_norm(), 1e-300);
          }
        if (some_frictionless)
          {
            const mpmcd::ContactProblem<2> q =
              make_problem(nodes[i], mu, bound, true);
            Vector<double> g(6);
            const auto     rq = mpmcd::solve_contacts(q, g, 1e-12, 10000);
            layout            = layout && rq.converged &&
                     difference(f, g).linfty_norm() <= 1e-14 * f.linfty_norm();
          }
      }
    mpmcd_tests::check("Gauss-Seidel converged (1e-12, 10000 sweeps)",
                       converged);
    mpmcd_tests::check("Signorini at every pair (1e-9)", signorini);
    mpmcd_tests::check("Coulomb at every pair (1e-9)", coulomb);
    mpmcd_tests::check("no net force on the bodies, their end velocities give "
                       "v_free + G f, kinetic energy does not grow",
                       momentum);
    if (frictionless)
      mpmcd_tests::check("the unique LCP solution of the 2^3 active sets "
                         "(1e-9)",
                         lcp);
    if (some_frictionless)
      mpmcd_tests::check("G without tangential columns of frictionless "
                         "contacts: the same forces",
                         layout);
  }


  void
  test_star()
  {
    deallog << "symmetric star, frictionless" << std::endl;
    const Node                     node = star_node();
    const mpmcd::ContactProblem<2> p =
      make_problem(node, {{0, 0, 0}}, {{0, 0, 0}}, false);
    Vector<double> f(6);
    const auto     result = mpmcd::solve_contacts(p, f, 1e-12, 10000);
    std::cerr << "symmetric star: " << result.sweeps << " sweeps" << std::endl;
    const double expected = star_s / (std::sqrt(3.) * star_c);
    bool         exact    = result.converged;
    for (unsigned int c = 0; c < 3; ++c)
      exact = exact && std::abs(f[2 * c] - expected) <= 1e-10 * expected &&
              f[2 * c + 1] == 0;
    mpmcd_tests::check("f_n = s / (sqrt(3) c) at each pair (1e-10), f_t = 0",
                       exact);
    const auto F       = body_forces(node, f);
    bool       stopped = true;
    for (unsigned int k = 0; k < 3; ++k)
      stopped =
        stopped &&
        (node.velocity[k] + node.compliance[k] * F[k]).norm() <= 1e-10 * star_s;
    mpmcd_tests::check("every body stops (1e-10)", stopped);

    const Vector<double> g        = independent_pairs(p);
    bool                 stronger = true;
    for (unsigned int c = 0; c < 3; ++c)
      stronger =
        stronger && std::abs(g[2 * c] - 1.5 * expected) <= 1e-12 * expected;
    mpmcd_tests::check("pairs solved one at a time push 3/2 as hard (1e-12)",
                       stronger);
    const auto ok = admissible(p, g, 1e-6);
    mpmcd_tests::check("pairs solved one at a time: Signorini fails for the "
                       "three bodies",
                       !ok[0]);
  }


  void
  test_coupling(const Node &node)
  {
    deallog << "anisotropic bodies: coupled against pairs solved one at a time"
            << std::endl;
    for (const double mu : {0., 0.3, 1.})
      {
        const mpmcd::ContactProblem<2> p =
          make_problem(node, {{mu, mu, mu}}, {{0, 0, 0}}, false);
        Vector<double> f(6);
        mpmcd::solve_contacts(p, f, 1e-12, 10000);
        const Vector<double> g       = independent_pairs(p);
        const auto           coupled = admissible(p, f, 1e-9);
        const auto           single  = admissible(p, g, 1e-6);
        const std::string    m       = mu == 0 ? "0" : (mu == 1 ? "1" : "0.3");
        mpmcd_tests::check("mu = " + m + ": the coupled forces are admissible",
                           coupled[0] && coupled[1]);
        mpmcd_tests::check("mu = " + m +
                             ": the pairs solved one at a time are not",
                           !(single[0] && single[1]));
        std::cerr << "coupling, mu " << m << ": independent pairs signorini "
                  << single[0] << " coulomb " << single[1] << ", force change "
                  << difference(f, g).linfty_norm() / f.linfty_norm()
                  << std::endl;
      }
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  std::mt19937      rng(20240607);
  std::vector<Node> random_nodes;
  for (unsigned int i = 0; i < 8; ++i)
    random_nodes.push_back(random_node(rng));
  const std::vector<Node> anisotropic = {anisotropic_node()};

  // Gaps: random bodies with h = 1e-2, dt = 1e-3, speeds ~ 1; anisotropic
  // ones with h = 1e-3, dt = 1e-3, speeds ~ 1.
  const double                dt              = 1e-3;
  const std::array<double, 3> no_gap          = {{0, 0, 0}};
  const std::array<double, 3> random_gap      = {{2e-4, 8e-4, 0}};
  const std::array<double, 3> anisotropic_gap = {{1e-4, 0, 5e-4}};

  const auto run_cases = [&](const std::string           &name,
                             const std::vector<Node>     &nodes,
                             const std::array<double, 3> &gap) {
    test_case(name + ", mu = 0, bounds 0", nodes, {{0, 0, 0}}, no_gap, dt);
    test_case(
      name + ", mu = 0.3, bounds 0", nodes, {{0.3, 0.3, 0.3}}, no_gap, dt);
    test_case(name + ", mu = 1, bounds 0", nodes, {{1, 1, 1}}, no_gap, dt);
    test_case(name + ", mu = 0, bounds -gap/dt", nodes, {{0, 0, 0}}, gap, dt);
    test_case(
      name + ", mu = 0, 0.3, 1, bounds -gap/dt", nodes, {{0, 0.3, 1}}, gap, dt);
  };
  run_cases("random bodies (8 draws)", random_nodes, random_gap);
  run_cases("anisotropic bodies", anisotropic, anisotropic_gap);

  test_star();
  test_coupling(anisotropic_node());

  std::cerr << "states open/sticking/sliding: " << states[0] << '/' << states[1]
            << '/' << states[2] << std::endl;
  deallog << "all cases" << std::endl;
  mpmcd_tests::check("open, sticking and sliding (frictional) pairs occur",
                     states[0] > 0 && states[1] > 0 && states[2] > 0);
}
