// The compressible neo-Hookean law mpmcd::NeoHookean in plane strain, plane
// stress and 3D (E = 1e7, nu = 0.45): uniaxial stress at 50% stretch and
// simple shear with gamma = 0.5, both reached in 50 updated-Lagrangian
// increments, against closed forms from the principal stretches; the step
// tangent against central differences of the step stress; the step stress
// against differences of the strain energy; objectivity under a rigid
// rotation of 90 degrees in 100 increments; the small-strain limit of the
// tangent; sigma_33 = 0 at the plane-stress thickness stretch; the 2D
// models against the 3D law; the parameters and the inversion guard.

#include <mpmcd/base/utilities.h>
#include <mpmcd/material/neo_hookean.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <cmath>
#include <iostream>
#include <random>
#include <string>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  constexpr double E      = 1e7;
  constexpr double nu     = 0.45;
  const double     mu     = E / (2 * (1 + nu));
  const double     lambda = E * nu / ((1 + nu) * (1 - 2 * nu));

  template <int dim>
  Tensor<2, dim>
  identity()
  {
    return Tensor<2, dim>(unit_symmetric_tensor<dim>());
  }

  // The state of a step from F_n to F.
  template <int dim>
  mpmcd::MaterialState<dim>
  step(const Tensor<2, dim> &F_n, const Tensor<2, dim> &F)
  {
    mpmcd::MaterialState<dim> state;
    state.old_deformation_gradient = F_n;
    state.displacement_gradient    = F * invert(F_n) - identity<dim>();
    return state;
  }

  template <int dim>
  double
  max_abs(const Tensor<2, dim> &t)
  {
    double m = 0;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        m = std::max(m, std::abs(t[i][j]));
    return m;
  }

  template <int dim>
  double
  max_abs(const Tensor<4, dim> &t)
  {
    double m = 0;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        m = std::max(m, max_abs(t[i][j]));
    return m;
  }

  // Root of the increasing function f on [lo, hi] by bisection.
  template <typename Function>
  double
  bisect(const Function &f, double lo, double hi)
  {
    for (unsigned int i = 0; i < 200; ++i)
      {
        const double mid       = 0.5 * (lo + hi);
        (f(mid) < 0 ? lo : hi) = mid;
      }
    return 0.5 * (lo + hi);
  }

  // The principal Cauchy stress (mu (l_i^2 - 1) + lambda ln J) / J.
  double
  principal_stress(const double l_i, const double J)
  {
    return (mu * (l_i * l_i - 1) + lambda * std::log(J)) / J;
  }

  // A random matrix I + A, A with entries in [-a, a] and det(I + A) > 0.1.
  template <int dim>
  Tensor<2, dim>
  random_deformation(std::mt19937 &rng, const double a)
  {
    std::uniform_real_distribution<double> u(-a, a);
    while (true)
      {
        Tensor<2, dim> F = identity<dim>();
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            F[i][j] += u(rng);
        if (determinant(F) > 0.1)
          return F;
      }
  }

  // The rotation by @p angle about the z axis (2D) or about (1, 2, 3).
  template <int dim>
  Tensor<2, dim>
  rotation(const double angle)
  {
    Tensor<2, dim> R;
    if constexpr (dim == 2)
      {
        R[0][0] = std::cos(angle);
        R[0][1] = -std::sin(angle);
        R[1][0] = std::sin(angle);
        R[1][1] = std::cos(angle);
      }
    else
      {
        Tensor<1, 3> n({1., 2., 3.});
        n /= n.norm();
        Tensor<2, 3> K;
        K[0][1] = -n[2];
        K[0][2] = n[1];
        K[1][0] = n[2];
        K[1][2] = -n[0];
        K[2][0] = -n[1];
        K[2][1] = n[0];
        R =
          identity<3>() + std::sin(angle) * K + (1 - std::cos(angle)) * (K * K);
      }
    return R;
  }

  template <int dim>
  void
  check_model(const bool plane_stress)
  {
    const std::string name =
      dim == 3 ? "3D" : (plane_stress ? "plane stress" : "plane strain");
    mpmcd::NeoHookean<dim> law;
    law.set_moduli(E, nu, plane_stress);
    const Tensor<2, dim> I = identity<dim>();
    // Whether the lateral directions (2 and, but in plane strain, 3) stretch
    // alike.
    const bool lateral_3 = dim == 3 || plane_stress;

    // 1. Uniaxial stress: lambda_1 = 1.5 in 50 increments, the lateral
    // stretch from sigma_22 = 0 by Newton with the law's stress only.
    {
      const auto deformation = [&](const double l1, const double l2) {
        Tensor<2, dim> F = I;
        F[0][0]          = l1;
        F[1][1]          = l2;
        if (dim == 3)
          F[dim - 1][dim - 1] = l2;
        return F;
      };
      Tensor<2, dim>          F_n = I;
      double                  l2  = 1;
      SymmetricTensor<2, dim> sigma;
      for (unsigned int k = 1; k <= 50; ++k)
        {
          const double l1       = 1 + 0.5 * k / 50;
          const auto   sigma_22 = [&](const double s) {
            return law.stress(step(F_n, deformation(l1, s)))[1][1];
          };
          for (unsigned int it = 0; it < 50; ++it)
            {
              const double h = 1e-7;
              const double ds =
                -sigma_22(l2) * 2 * h / (sigma_22(l2 + h) - sigma_22(l2 - h));
              l2 += ds;
              if (std::abs(ds) < 1e-15)
                break;
            }
          const Tensor<2, dim> F = deformation(l1, l2);
          sigma                  = law.stress(step(F_n, F));
          F_n                    = F;
        }
      // The closed form: sigma_2 = 0 (and sigma_3 = 0 with lambda_3 = lambda_2
      // but in plane strain, where lambda_3 = 1).
      const double l1   = 1.5;
      const auto   J_of = [&](const double s) {
        return lateral_3 ? l1 * s * s : l1 * s;
      };
      const double s =
        bisect([&](const double s) { return principal_stress(s, J_of(s)); },
               0.1,
               1.);
      const double exact = principal_stress(l1, J_of(s));
      const double error = mpmcd_tests::relative_difference(sigma[0][0], exact);
      const double error_lateral = std::abs(l2 - s);
      const double error_thickness =
        plane_stress && dim == 2 ? std::abs(law.thickness_stretch(F_n) - s) :
                                   0.;
      std::cerr << name << ": uniaxial sigma_11 " << sigma[0][0] << " exact "
                << exact << " relative error " << error << ", lateral stretch "
                << l2 << " error " << error_lateral
                << ", thickness stretch error " << error_thickness << std::endl;
      mpmcd_tests::check(name + ": uniaxial stress at lambda_1 = 1.5, sigma_11 "
                                "= closed form (0.1%)",
                         error < 1e-3);
      mpmcd_tests::check(name + ": uniaxial lateral (and thickness) stretch = "
                                "closed form (1e-8)",
                         error_lateral < 1e-8 && error_thickness < 1e-8);
    }

    // 2. Simple shear with gamma = 0.5 in 50 increments: J_2 = 1 gives
    // lambda_3 = 1 in plane stress too, so b = [[1 + g^2, g], [g, 1]], J = 1
    // and sigma = mu (b - I) in every model.
    {
      const double            gamma = 0.5;
      Tensor<2, dim>          F_n   = I;
      SymmetricTensor<2, dim> sigma;
      for (unsigned int k = 1; k <= 50; ++k)
        {
          Tensor<2, dim> F = I;
          F[0][1]          = gamma * k / 50;
          sigma            = law.stress(step(F_n, F));
          F_n              = F;
        }
      const double error_12 =
        mpmcd_tests::relative_difference(sigma[0][1], mu * gamma);
      const double error_normal =
        mpmcd_tests::relative_difference(sigma[0][0] - sigma[1][1],
                                         mu * gamma * gamma);
      const double sigma_22 = std::abs(sigma[1][1]) / E;
      std::cerr << name << ": simple shear sigma_12 error " << error_12
                << ", sigma_11 - sigma_22 error " << error_normal
                << ", |sigma_22| / E " << sigma_22 << ", thickness stretch "
                << law.thickness_stretch(F_n) << std::endl;
      mpmcd_tests::check(name + ": simple shear sigma_12 = mu gamma / J and "
                                "sigma_11 - sigma_22 = mu gamma^2 / J (0.1%)",
                         error_12 < 1e-3 && error_normal < 1e-3);
    }

    // 3. and 4. At random states: the tangent against differences of the
    // step stress, the step stress against differences of the energy
    // J_2 W_2D(F) (F = (I + G) F_n, dW/dG = J_n P_s).
    {
      std::mt19937 rng(20240612 + 10 * dim + plane_stress);
      double       tangent_error = 0, energy_error = 0;
      const double h = 1e-6;
      for (unsigned int sample = 0; sample < 6; ++sample)
        {
          mpmcd::MaterialState<dim> state;
          state.old_deformation_gradient = random_deformation<dim>(rng, 0.3);
          state.displacement_gradient = random_deformation<dim>(rng, 0.3) - I;
          const Tensor<2, dim> &F_n   = state.old_deformation_gradient;
          const Tensor<4, dim>  A     = law.step_tangent(state);
          const Tensor<2, dim>  P     = law.step_stress(state);
          const auto energy = [&](const mpmcd::MaterialState<dim> &s) {
            const Tensor<2, dim> F = (I + s.displacement_gradient) * F_n;
            return law.strain_energy_density(law.stress(s), F) * determinant(F);
          };
          Tensor<4, dim> A_fd;
          Tensor<2, dim> P_fd;
          for (unsigned int k = 0; k < dim; ++k)
            for (unsigned int l = 0; l < dim; ++l)
              {
                mpmcd::MaterialState<dim> plus = state, minus = state;
                plus.displacement_gradient[k][l] += h;
                minus.displacement_gradient[k][l] -= h;
                const Tensor<2, dim> dP =
                  (law.step_stress(plus) - law.step_stress(minus)) / (2 * h);
                for (unsigned int i = 0; i < dim; ++i)
                  for (unsigned int j = 0; j < dim; ++j)
                    A_fd[i][j][k][l] = dP[i][j];
                P_fd[k][l] =
                  (energy(plus) - energy(minus)) / (2 * h) / determinant(F_n);
              }
          tangent_error =
            std::max(tangent_error,
                     max_abs(Tensor<4, dim>(A - A_fd)) / max_abs(A));
          energy_error =
            std::max(energy_error,
                     max_abs(Tensor<2, dim>(P - P_fd)) / max_abs(P));
        }
      std::cerr << name << ": step tangent vs differences " << tangent_error
                << ", step stress vs energy differences " << energy_error
                << std::endl;
      mpmcd_tests::check(name + ": step_tangent = central differences of "
                                "step_stress (1e-6)",
                         tangent_error < 1e-6);
      mpmcd_tests::check(name + ": step_stress = derivative of the energy "
                                "(1e-6)",
                         energy_error < 1e-6);
    }

    // 5. Objectivity: 90 degrees in 100 increments, from the undeformed
    // state and from a stretched one.
    {
      Tensor<2, dim> F0 = I;
      F0[0][0]          = 1.2;
      F0[1][1]          = 0.9;
      if (dim == 3)
        F0[2][2] = 1.1;
      double                  undeformed = 0;
      Tensor<2, dim>          F_n = I, F_n0 = F0;
      SymmetricTensor<2, dim> sigma;
      for (unsigned int k = 1; k <= 100; ++k)
        {
          const Tensor<2, dim> R = rotation<dim>(0.5 * M_PI * k / 100);
          undeformed =
            std::max(undeformed, law.stress(step(F_n, R)).norm() / E);
          sigma = law.stress(step(F_n0, Tensor<2, dim>(R * F0)));
          F_n   = R;
          F_n0  = R * F0;
        }
      const Tensor<2, dim> R      = rotation<dim>(0.5 * M_PI);
      const Tensor<2, dim> sigma0 = law.stress(step(I, F0));
      const double         error =
        (Tensor<2, dim>(sigma) - R * sigma0 * transpose(R)).norm() /
        sigma0.norm();
      std::cerr << name << ": rigid rotation |sigma| / E " << undeformed
                << ", rotated stretched stress error " << error << std::endl;
      mpmcd_tests::check(name + ": a rigid rotation leaves the undeformed "
                                "state stress free (1e-9 E)",
                         undeformed < 1e-9);
      mpmcd_tests::check(name + ": sigma(R F) = R sigma(F) R^T (1e-12)",
                         error < 1e-12);
    }

    // 6. Small-strain limit of the tangent.
    {
      const double lambda_eff =
        dim == 2 && plane_stress ? 2 * lambda * mu / (lambda + 2 * mu) : lambda;
      Tensor<4, dim> C;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
          for (unsigned int k = 0; k < dim; ++k)
            for (unsigned int l = 0; l < dim; ++l)
              C[i][j][k][l] = lambda_eff * (i == j) * (k == l) +
                              mu * ((i == k) * (j == l) + (i == l) * (j == k));
      mpmcd::MaterialState<dim> state;
      state.old_deformation_gradient = I;
      const Tensor<4, dim> A         = law.step_tangent(state);
      const double         error = max_abs(Tensor<4, dim>(A - C)) / max_abs(C);
      const double         p_wave =
        mpmcd_tests::relative_difference(law.p_wave_modulus(),
                                         lambda_eff + 2 * mu);
      std::cerr << name << ": small-strain tangent error " << error
                << ", P-wave modulus error " << p_wave << std::endl;
      mpmcd_tests::check(name + ": step_tangent at F = I = linear elastic "
                                "C (1e-10)",
                         error < 1e-10);
      mpmcd_tests::check(name + ": p_wave_modulus = lambda_eff + 2 mu "
                                "(1e-14)",
                         p_wave < 1e-14);
      mpmcd_tests::check(name + ": stress free and tangent not constant",
                         law.stress(state).norm() == 0 &&
                           !law.tangent_is_constant());
    }
  }



  // 7. and the 2D models against the 3D law at F_2 (+) lambda_3: the
  // in-plane blocks of stress() and step_stress(), sigma_33 = 0 in plane
  // stress, the von Mises stress and the energy.
  void
  check_against_3d(const bool plane_stress)
  {
    const std::string    name = plane_stress ? "plane stress" : "plane strain";
    mpmcd::NeoHookean<2> law;
    mpmcd::NeoHookean<3> law_3d;
    law.set_moduli(E, nu, plane_stress);
    law_3d.set_moduli(E, nu, false);
    std::mt19937 rng(20240613 + plane_stress);
    double       sigma_33 = 0, sigma_33_3d = 0, difference = 0;
    for (unsigned int sample = 0; sample < 20; ++sample)
      {
        mpmcd::MaterialState<2> state;
        state.old_deformation_gradient = random_deformation<2>(rng, 0.3);
        state.displacement_gradient =
          random_deformation<2>(rng, 0.3) - identity<2>();
        const Tensor<2, 2> F = (identity<2>() + state.displacement_gradient) *
                               state.old_deformation_gradient;
        const double l3 = law.thickness_stretch(F);
        const double J  = determinant(F) * l3;
        if (plane_stress)
          sigma_33 = std::max(sigma_33, std::abs(principal_stress(l3, J)) / E);

        mpmcd::MaterialState<3> state_3d;
        for (unsigned int i = 0; i < 2; ++i)
          for (unsigned int j = 0; j < 2; ++j)
            {
              state_3d.old_deformation_gradient[i][j] =
                state.old_deformation_gradient[i][j];
              state_3d.displacement_gradient[i][j] =
                state.displacement_gradient[i][j];
            }
        // The thickness stretch all in the step: F_n,33 = 1.
        state_3d.old_deformation_gradient[2][2] = 1;
        state_3d.displacement_gradient[2][2]    = l3 - 1;
        Tensor<2, 3> F_3d;
        for (unsigned int i = 0; i < 2; ++i)
          for (unsigned int j = 0; j < 2; ++j)
            F_3d[i][j] = F[i][j];
        F_3d[2][2] = l3;

        const SymmetricTensor<2, 2> sigma    = law.stress(state);
        const SymmetricTensor<2, 3> sigma_3d = law_3d.stress(state_3d);
        const Tensor<2, 2>          P        = law.step_stress(state);
        const Tensor<2, 3>          P_3d     = law_3d.step_stress(state_3d);
        if (plane_stress)
          sigma_33_3d = std::max(sigma_33_3d, std::abs(sigma_3d[2][2]) / E);
        double d = 0;
        for (unsigned int i = 0; i < 2; ++i)
          for (unsigned int j = 0; j < 2; ++j)
            d = std::max({d,
                          std::abs(sigma[i][j] - sigma_3d[i][j]),
                          std::abs(P[i][j] - P_3d[i][j])});
        d = std::max(d,
                     std::abs(law.von_mises_stress(sigma, F) -
                              law_3d.von_mises_stress(sigma_3d, F_3d)));
        // Energy per unit current area vs per unit current volume.
        d =
          std::max(d,
                   std::abs(law.strain_energy_density(sigma, F) -
                            l3 * law_3d.strain_energy_density(sigma_3d, F_3d)));
        difference = std::max(difference, d / E);
      }
    std::cerr << name << ": sigma_33 / E " << sigma_33
              << ", 3D law sigma_33 / E " << sigma_33_3d
              << ", 2D vs 3D law / E " << difference << std::endl;
    if (plane_stress)
      mpmcd_tests::check(name + ": sigma_33 = 0 at the thickness stretch "
                                "(1e-10 E)",
                         sigma_33 < 1e-10 && sigma_33_3d < 1e-10);
    mpmcd_tests::check(name + ": stress, step stress, von Mises and energy "
                              "= 3D law at F_2 (+) lambda_3 (1e-12 E)",
                       difference < 1e-12);
  }



  // The parameters through the factory, and the inversion guard.
  void
  check_parameters()
  {
    ParameterHandler prm;
    mpmcd::MaterialFactory<2>::declare_parameters(prm);
    const std::string names = mpmcd::MaterialFactory<2>::names();
    mpmcd_tests::check("registered as 'neo-Hookean'",
                       names.find("neo-Hookean") != std::string::npos &&
                         mpmcd::MaterialFactory<2>::subsection_name(
                           "neo-Hookean") == "Neo-Hookean");
    prm.enter_subsection("Neo-Hookean");
    mpmcd_tests::check("defaults: E = 1e7, nu = 0.45, plane stress",
                       prm.get_double("Young's modulus") == 1e7 &&
                         prm.get_double("Poisson's ratio") == 0.45 &&
                         prm.get("Plane") == "stress");
    prm.set("Young's modulus", "2e7");
    prm.set("Plane", "strain");
    prm.leave_subsection();
    const auto   law = mpmcd::MaterialFactory<2>::create("neo-Hookean", prm);
    const double mu2 = 2e7 / (2 * (1 + nu));
    const double l2  = 2e7 * nu / ((1 + nu) * (1 - 2 * nu));
    mpmcd_tests::check("created from the parameters (plane strain, E = 2e7)",
                       mpmcd_tests::relative_difference(law->p_wave_modulus(),
                                                        l2 + 2 * mu2) < 1e-14);

    prm.enter_subsection("Neo-Hookean");
    prm.set("Young's modulus", "0");
    prm.leave_subsection();
    bool thrown = false;
    try
      {
        mpmcd::MaterialFactory<2>::create("neo-Hookean", prm);
      }
    catch (const std::exception &e)
      {
        thrown =
          mpmcd::error_message(e).find("Young's modulus") != std::string::npos;
      }
    mpmcd_tests::check("E = 0 is rejected", thrown);

    mpmcd::MaterialState<2> state;
    state.old_deformation_gradient    = identity<2>();
    state.displacement_gradient[0][0] = -2;
    for (const bool plane_stress : {true, false})
      {
        mpmcd::NeoHookean<2> nh;
        nh.set_moduli(E, nu, plane_stress);
        unsigned int n_thrown = 0;
        for (unsigned int f = 0; f < 3; ++f)
          try
            {
              if (f == 0)
                nh.stress(state);
              else if (f == 1)
                nh.step_stress(state);
              else
                nh.step_tangent(state);
            }
          catch (const std::exception &e)
            {
              n_thrown += mpmcd::error_message(e).find(
                            "material point was inverted") != std::string::npos;
            }
        mpmcd_tests::check(std::string(plane_stress ? "plane stress" :
                                                      "plane strain") +
                             ": an inverted point throws",
                           n_thrown == 3);
      }
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  std::cerr << std::setprecision(3);

  check_model<2>(false);
  check_model<2>(true);
  check_model<3>(false);
  check_against_3d(false);
  check_against_3d(true);
  check_parameters();
}
