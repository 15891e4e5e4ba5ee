// The contact compliance G = (2/dt) H K^{-1} H^T of a step (linear and uGIMP
// shape functions): for a disk
// squeezed between two frictional plates (the Hertz scene, coarse), every
// column of G -- normal and tangential -- equals the velocity response of
// the body's tangent to the unit nodal force of that contact direction
// (built from the contact's node weights), projected back onto every
// contact with the same weights. Also: the response solves K x = f, G is
// symmetric and positive definite, and no contact is more compliant than
// its nodes' masses alone allow (K >= 4/dt^2 M gives
// G_nn <= dt/2 sum_k w_k^2 / m_k). Both ways of building G: 'all
// candidates' (every column) and 'as needed' (the columns of the contacts
// the solve finds to take a force): there every stored column is checked
// the same way, every contact with a force has its column, and every
// contact -- also those without a column -- ends the step satisfying
// Signorini and Coulomb.

#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "../tests.h"

using namespace dealii;

namespace
{
  constexpr int dim = 2;

  const char *scene = R"(
subsection Time
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 1.1e-3, 1.05e-3
end
subsection Bodies
  subsection Body 0
    set Shape    = disk
    set Center   = 5.5e-4, 5e-4
    set Radius   = 5e-4
    set Velocity = 0, -0.025
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
end
subsection Walls
  set Names = bottom, top
  subsection bottom
    set Point    = 0, 0
    set Normal   = 0, 1
    set Friction coefficient = 0.3
  end
  subsection top
    set Point    = 0, 1e-3
    set Normal   = 0, -1
    set Velocity = 0, -0.05
    set Friction coefficient = 0.3
  end
end
subsection Output
  set Interval = 0
end
)";

  // Whether the symmetric matrix @p A is positive definite (Cholesky).
  bool
  positive_definite(const FullMatrix<double> &A)
  {
    const unsigned int n = A.m();
    FullMatrix<double> L(n, n);
    for (unsigned int j = 0; j < n; ++j)
      {
        double d = A(j, j);
        for (unsigned int k = 0; k < j; ++k)
          d -= L(j, k) * L(j, k);
        if (!(d > 0))
          return false;
        L(j, j) = std::sqrt(d);
        for (unsigned int i = j + 1; i < n; ++i)
          {
            double s = A(i, j);
            for (unsigned int k = 0; k < j; ++k)
              s -= L(i, k) * L(j, k);
            L(i, j) = s / L(j, j);
          }
      }
    return true;
  }
} // namespace



namespace
{
  void
  run_case(const bool         frictional,
           const std::string &shape_functions,
           const std::string &compliance)
  {
    deallog << (frictional ? "friction 0.3" : "frictionless") << ", "
            << shape_functions << " shape functions, compliance " << compliance
            << std::endl;
    ParameterHandler       prm;
    mpmcd::Parameters<dim> parameters;
    std::string            text(scene);
    if (!frictional)
      for (std::string::size_type p = text.find("= 0.3");
           p != std::string::npos;
           p = text.find("= 0.3"))
        text.replace(p, 5, "= 0");
    text.replace(text.find("set Cell size"),
                 0,
                 "set Shape functions = " + shape_functions + "\n  ");
    text += "subsection Contact\n  set Compliance = " + compliance + "\nend\n";
    mpmcd_tests::read_scene<dim>(
      text,
      prm,
      parameters,
      std::string(frictional ? "run_frictional_" : "run_frictionless_") +
        shape_functions + "_" + (compliance == "as needed" ? "needed" : "all"));
    const double          dt = parameters.time.time_step;
    mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run_steps(5);

    const auto        &contacts         = sim.get_contacts();
    const auto        &G                = sim.get_contact_problem().compliance;
    const auto        &forces           = sim.get_contact_forces();
    const unsigned int n                = contacts.size();
    unsigned int       active           = 0;
    bool               walls_touched[2] = {false, false};
    for (unsigned int c = 0; c < n; ++c)
      if (forces[2 * c] > 0)
        {
          ++active;
          walls_touched[contacts[c].wall] = true;
        }
    std::cout << n << " contacts, " << active << " active" << std::endl;
    mpmcd_tests::check("there are active contacts at both walls",
                       walls_touched[0] && walls_touched[1]);
    mpmcd_tests::check("G is 2 n_contacts square",
                       G.m() == 2 * n && G.n() == 2 * n && n > 0);

    // The contacts whose columns G holds.
    std::vector<unsigned int> stored;
    bool                      forces_stored = true;
    for (unsigned int c = 0; c < n; ++c)
      if (G.block(c, c) != nullptr)
        stored.push_back(c);
      else
        forces_stored = forces_stored && forces[2 * c] == 0;
    std::cout << stored.size() << " columns stored" << std::endl;
    if (compliance == "all candidates")
      mpmcd_tests::check("G holds every contact's column", stored.size() == n);
    else
      mpmcd_tests::check("G holds the column of every contact with a force, "
                         "and fewer than all",
                         forces_stored && stored.size() < n);

    const auto &field     = sim.get_body_field(0);
    const auto  direction = [&](const unsigned int c, const unsigned int r) {
      return r == 0 ? contacts[c].normal : contacts[c].tangent;
    };

    double max_G = 0;
    for (unsigned int i = 0; i < G.m(); ++i)
      for (unsigned int j = 0; j < G.n(); ++j)
        max_G = std::max(max_G, std::abs(G(i, j)));

    double probe_error = 0, solve_error = 0;
    // Without friction the tangential columns and rows are not assembled
    // (no tangential force can arise): probe the normal block only.
    const unsigned int n_directions = frictional ? 2 : 1;
    for (const unsigned int c : stored)
      for (unsigned int r = 0; r < n_directions; ++r)
        {
          // The unit force of contact c in direction r, on the nodes of body a.
          Vector<double> f(field.dofs.n_dofs());
          for (const auto &[k, w] : contacts[c].nodes_a)
            for (unsigned int d = 0; d < dim; ++d)
              f[k * dim + d] += w * direction(c, r)[d];
          const std::vector<Vector<double>> response =
            sim.velocity_response({f});

          // Projected back onto every contact (without friction, onto the
          // normals: the tangential rows are not assembled either).
          for (unsigned int c2 = 0; c2 < n; ++c2)
            for (unsigned int r2 = 0; r2 < n_directions; ++r2)
              {
                double value = 0;
                for (const auto &[k, w] : contacts[c2].nodes_a)
                  for (unsigned int d = 0; d < dim; ++d)
                    value +=
                      w * direction(c2, r2)[d] * response[0][k * dim + d];
                probe_error =
                  std::max(probe_error,
                           std::abs(value - G(2 * c2 + r2, 2 * c + r)));
              }

          // The response solves K (dt/2 v) = f, on the rank that holds the
          // body's complete tangent.
          double local = 0;
          if (sim.body_owner(0) ==
              Utilities::MPI::this_mpi_process(MPI_COMM_WORLD))
            {
              Vector<double> x(f.size()), Kx(f.size());
              for (unsigned int i = 0; i < x.size(); ++i)
                x[i] = dt / 2 * response[0][i];
              field.matrix->vmult(Kx, x);
              for (unsigned int i = 0; i < x.size(); ++i)
                local = std::max(local, std::abs(Kx[i] - f[i]));
            }
          solve_error =
            std::max(solve_error, Utilities::MPI::max(local, MPI_COMM_WORLD));
        }
    std::cout << "probe error / max |G| = " << probe_error / max_G
              << ", |K x - f| = " << solve_error << std::endl;
    mpmcd_tests::check(std::string("every stored ") +
                         (frictional ? "" : "normal ") +
                         "column of G = projected velocity response of a "
                         "unit contact force (1e-8 max|G|)",
                       probe_error < 1e-8 * max_G);
    mpmcd_tests::check("velocity_response solves K (dt/2 v) = f (1e-9)",
                       solve_error < 1e-9);

    // Symmetry and definiteness of the assembled part: all of G with
    // friction, its normal block without.
    // (Over the stored columns.)
    const unsigned int m = n_directions * stored.size();
    FullMatrix<double> A(m, m);
    const auto         index = [&](const unsigned int i) {
      return 2 * stored[i / n_directions] + i % n_directions;
    };
    for (unsigned int i = 0; i < m; ++i)
      for (unsigned int j = 0; j < m; ++j)
        A(i, j) = G(index(i), index(j));
    double asymmetry = 0;
    for (unsigned int i = 0; i < m; ++i)
      for (unsigned int j = 0; j < i; ++j)
        asymmetry = std::max(asymmetry, std::abs(A(i, j) - A(j, i)));
    std::cout << "asymmetry / max |G| = " << asymmetry / max_G << std::endl;
    const std::string part = frictional ? "G" : "G_nn block";
    mpmcd_tests::check(part + " is symmetric (1e-10 max|G|)",
                       asymmetry < 1e-10 * max_G);
    mpmcd_tests::check(part + " is positive definite", positive_definite(A));

    double worst_ratio = 0;
    for (const unsigned int c : stored)
      {
        double bound = 0;
        for (const auto &[k, w] : contacts[c].nodes_a)
          bound += w * w / field.mass[k * dim];
        bound *= dt / 2;
        worst_ratio = std::max(worst_ratio, G(2 * c, 2 * c) / bound);
      }
    std::cout << "largest G_nn / (dt/2 sum w^2/m) = " << worst_ratio
              << std::endl;
    mpmcd_tests::check("G_nn <= dt/2 sum_k w_k^2 / m_k at every contact",
                       worst_ratio <= 1 + 1e-12);

    // The contact problem is the step's: the end-of-step relative velocities
    // of the nodes (against the walls' velocities) are v_free + G f (without
    // friction only the normal ones: the tangential rows are not assembled),
    // and satisfy Signorini and Coulomb with the step's bounds.
    const auto    &problem = sim.get_contact_problem();
    Vector<double> v(problem.free_velocity);
    G.vmult_add(v, forces);
    double consistency = 0, scale = 0, violation = 0;
    for (unsigned int c = 0; c < n; ++c)
      {
        Tensor<1, dim> rel = -parameters.walls[contacts[c].wall].velocity;
        for (const auto &[k, w] : contacts[c].nodes_a)
          for (unsigned int d = 0; d < dim; ++d)
            rel[d] += w * field.velocity[k * dim + d];
        for (unsigned int r = 0; r < n_directions; ++r)
          {
            consistency =
              std::max(consistency,
                       std::abs(rel * direction(c, r) - v[2 * c + r]));
            scale = std::max(scale, std::abs(v[2 * c + r]));
          }
      }
    const double tolerance = 1e-6 * scale;
    for (unsigned int c = 0; c < n; ++c)
      {
        const double f_n = forces[2 * c], f_t = forces[2 * c + 1];
        const double gap = v[2 * c] - problem.lower_bound[c];
        violation        = std::max(
          {violation, -gap, f_n > 0 ? std::abs(gap) : 0., -f_n * 1e300});
        if (std::abs(f_t) >
            problem.friction[c] * f_n * (1 + 1e-9) + 1e-12 * std::abs(f_n))
          violation = 1e300;
      }
    std::cout << "|v_end - (v_free + G f)| / max |v| = " << consistency / scale
              << ", Signorini violation / max |v| = " << violation / scale
              << std::endl;
    mpmcd_tests::check("end-of-step relative velocities = v_free + G f "
                       "(1e-8 max|v|)",
                       consistency < 1e-8 * scale);
    mpmcd_tests::check("they satisfy Signorini and Coulomb (1e-6 max|v|)",
                       violation <= tolerance);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  for (const std::string compliance : {"all candidates", "as needed"})
    for (const std::string shape_functions : {"linear", "gimp"})
      {
        run_case(true, shape_functions, compliance);
        run_case(false, shape_functions, compliance);
      }
}
