#include <mpmcd/base/utilities.h>
#include <mpmcd/material/neo_hookean.h>

#include <deal.II/base/exceptions.h>

#include <cmath>

namespace mpmcd
{
  namespace
  {
    /**
     * The 3D deformation gradient F (+) lambda_3 of an in-plane @p F (@p F
     * itself in 3D).
     */
    template <int dim>
    Tensor<2, 3>
    embed(const Tensor<2, dim> &F, const double lambda_3)
    {
      Tensor<2, 3> F3;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
          F3[i][j] = F[i][j];
      for (unsigned int i = dim; i < 3; ++i)
        F3[i][i] = lambda_3;
      return F3;
    }



    /**
     * The 3D first Piola-Kirchhoff stress at @p F (det F > 0).
     */
    Tensor<2, 3>
    piola_3d(const Tensor<2, 3> &F, const double mu, const double lambda)
    {
      const Tensor<2, 3> F_inv_T = transpose(invert(F));
      return mu * (F - F_inv_T) + lambda * std::log(determinant(F)) * F_inv_T;
    }



    /**
     * The 3D tangent dP_iJ/dF_kL = mu d_ik d_JL
     * + (mu - lambda ln J) Finv_Li Finv_Jk + lambda Finv_Ji Finv_Lk at @p F.
     */
    Tensor<4, 3>
    tangent_3d(const Tensor<2, 3> &F, const double mu, const double lambda)
    {
      const Tensor<2, 3> F_inv = invert(F);
      const double       c     = mu - lambda * std::log(determinant(F));
      Tensor<4, 3>       A;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int J = 0; J < 3; ++J)
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int L = 0; L < 3; ++L)
              A[i][J][k][L] = (i == k && J == L ? mu : 0.) +
                              c * F_inv[L][i] * F_inv[J][k] +
                              lambda * F_inv[J][i] * F_inv[L][k];
      return A;
    }
  } // namespace



  template <int dim>
  void
  NeoHookean<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Young's modulus",
                      "1e7",
                      Patterns::Double(0),
                      "Young's modulus E [Pa] of the small-strain limit; "
                      "must be positive.");
    prm.declare_entry("Poisson's ratio",
                      "0.45",
                      Patterns::Double(-1, 0.5),
                      "Poisson's ratio nu of the small-strain limit; "
                      "-1 < nu < 0.5.");
    prm.declare_entry(
      "Plane",
      "stress",
      Patterns::Selection("stress|strain"),
      "The 2D model: 'stress' (plane stress: thin particles whose thickness "
      "stretch makes sigma_zz = 0; forces per unit initial thickness) or "
      "'strain' (plane strain: long cylinders, F_zz = 1). Ignored in 3D.");
  }



  template <int dim>
  void
  NeoHookean<dim>::parse_parameters(ParameterHandler &prm)
  {
    const double E  = prm.get_double("Young's modulus");
    const double nu = prm.get_double("Poisson's ratio");
    AssertThrow(E > 0,
                ExcMessage("Parameter 'Young's modulus' must be positive, "
                           "but is " +
                           format_number(E) + "."));
    AssertThrow(nu > -1 && nu < 0.5,
                ExcMessage("Parameter 'Poisson's ratio' must lie in "
                           "(-1, 0.5), but is " +
                           format_number(nu) + "."));
    set_moduli(E, nu, prm.get("Plane") == "stress");
  }



  template <int dim>
  void
  NeoHookean<dim>::set_moduli(const double E, const double nu, const bool plane)
  {
    youngs_modulus = E;
    poisson_ratio  = nu;
    plane_stress   = plane;
    mu             = E / (2 * (1 + nu));
    lambda         = E * nu / ((1 + nu) * (1 - 2 * nu));
  }



  template <int dim>
  void
  NeoHookean<dim>::check_orientation(const double J) const
  {
    AssertThrow(J > 0 && std::isfinite(J),
                ExcMessage(
                  "A material point was inverted (det F = " + format_number(J) +
                  "): the neo-Hookean law needs det F > 0. Reduce "
                  "'Time/Time step' or refine 'Grid/Cell size'."));
  }



  template <int dim>
  double
  NeoHookean<dim>::thickness_stretch(const Tensor<2, dim> &F) const
  {
    if (dim == 3 || !plane_stress)
      return 1;
    const double J_2 = determinant(F);
    check_orientation(J_2);
    // Newton in t = ln lambda_3 on
    // g(t) = mu (exp(2t) - 1) + lambda (ln J_2 + t), convex in t and
    // increasing from t = 0 on: the iterates approach the root from above
    // after the first step.
    const double ln_J_2 = std::log(J_2);
    double       t      = 0;
    bool         done   = false;
    for (unsigned int it = 0; it < 100 && !done; ++it)
      {
        const double e  = std::exp(2 * t);
        const double g  = mu * (e - 1) + lambda * (ln_J_2 + t);
        const double dg = 2 * mu * e + lambda;
        const double dt = -g / dg;
        t += dt;
        done = std::abs(dt) <= 1e-14;
      }
    AssertThrow(done && std::isfinite(t),
                ExcMessage("The plane-stress thickness stretch of a material "
                           "point (det F = " +
                           format_number(J_2) +
                           ") was not found: the neo-Hookean law has no "
                           "state with sigma_zz = 0 there."));
    return std::exp(t);
  }



  template <int dim>
  Tensor<2, dim>
  NeoHookean<dim>::reference_stress(const Tensor<2, dim> &F) const
  {
    const Tensor<2, 3> F3 = embed(F, thickness_stretch(F));
    check_orientation(determinant(F3));
    const Tensor<2, 3> P3 = piola_3d(F3, mu, lambda);
    Tensor<2, dim>     P;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        P[i][j] = P3[i][j];
    return P;
  }



  template <int dim>
  Tensor<4, dim>
  NeoHookean<dim>::reference_tangent(const Tensor<2, dim> &F) const
  {
    const Tensor<2, 3> F3 = embed(F, thickness_stretch(F));
    check_orientation(determinant(F3));
    const Tensor<4, 3> A3 = tangent_3d(F3, mu, lambda);
    // Plane stress: F_33 follows the in-plane deformation with dP_33 = 0.
    const bool     condense = dim == 2 && plane_stress;
    Tensor<4, dim> A;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int l = 0; l < dim; ++l)
            A[i][j][k][l] =
              A3[i][j][k][l] -
              (condense ? A3[i][j][2][2] * A3[2][2][k][l] / A3[2][2][2][2] :
                          0.);
    return A;
  }



  template <int dim>
  SymmetricTensor<2, dim>
  NeoHookean<dim>::stress(const MaterialState<dim> &state) const
  {
    const Tensor<2, dim> F = (Tensor<2, dim>(unit_symmetric_tensor<dim>()) +
                              state.displacement_gradient) *
                             state.old_deformation_gradient;
    const double J_2 = determinant(F);
    check_orientation(J_2);
    const double            J    = J_2 * thickness_stretch(F);
    const double            ln_J = std::log(J);
    const Tensor<2, dim>    b    = F * transpose(F);
    SymmetricTensor<2, dim> sigma;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i; j < dim; ++j)
        sigma[i][j] = (mu * (b[i][j] - (i == j ? 1. : 0.)) +
                       (i == j ? lambda * ln_J : 0.)) /
                      J;
    return sigma;
  }



  template <int dim>
  Tensor<2, dim>
  NeoHookean<dim>::step_stress(const MaterialState<dim> &state) const
  {
    const Tensor<2, dim> &F_n = state.old_deformation_gradient;
    const double          J_n = determinant(F_n);
    check_orientation(J_n);
    const Tensor<2, dim> F = (Tensor<2, dim>(unit_symmetric_tensor<dim>()) +
                              state.displacement_gradient) *
                             F_n;
    return reference_stress(F) * transpose(F_n) / J_n;
  }



  template <int dim>
  Tensor<4, dim>
  NeoHookean<dim>::step_tangent(const MaterialState<dim> &state) const
  {
    const Tensor<2, dim> &F_n = state.old_deformation_gradient;
    const double          J_n = determinant(F_n);
    check_orientation(J_n);
    const Tensor<2, dim> F = (Tensor<2, dim>(unit_symmetric_tensor<dim>()) +
                              state.displacement_gradient) *
                             F_n;
    const Tensor<4, dim> A = reference_tangent(F);
    // A_s,iJkL = A_iMkN F_n,JM F_n,LN / J_n: first over N, then over M.
    Tensor<4, dim> B, A_s;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int M = 0; M < dim; ++M)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            for (unsigned int N = 0; N < dim; ++N)
              B[i][M][k][L] += A[i][M][k][N] * F_n[L][N];
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            for (unsigned int M = 0; M < dim; ++M)
              A_s[i][J][k][L] += B[i][M][k][L] * F_n[J][M] / J_n;
    return A_s;
  }



  template <int dim>
  bool
  NeoHookean<dim>::tangent_is_constant() const
  {
    return false;
  }



  template <int dim>
  double
  NeoHookean<dim>::strain_energy_density(const SymmetricTensor<2, dim> &,
                                         const Tensor<2, dim> &F) const
  {
    const double J_2 = determinant(F);
    check_orientation(J_2);
    const Tensor<2, 3> F3   = embed(F, thickness_stretch(F));
    const double       ln_J = std::log(determinant(F3));
    const double       W = 0.5 * mu * (scalar_product(F3, F3) - 3) - mu * ln_J +
                     0.5 * lambda * ln_J * ln_J;
    return W / J_2;
  }



  template <int dim>
  double
  NeoHookean<dim>::von_mises_stress(const SymmetricTensor<2, dim> &stress,
                                    const Tensor<2, dim>          &F) const
  {
    SymmetricTensor<2, 3> s;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i; j < dim; ++j)
        s[i][j] = stress[i][j];
    if (dim == 2 && !plane_stress)
      {
        // sigma_33 = (mu (b_33 - 1) + lambda ln J) / J with b_33 = 1.
        const double J = determinant(F);
        check_orientation(J);
        s[2][2] = lambda * std::log(J) / J;
      }
    const SymmetricTensor<2, 3> dev = deviator(s);
    return std::sqrt(1.5 * (dev * dev));
  }



  template <int dim>
  double
  NeoHookean<dim>::p_wave_modulus() const
  {
    if (dim == 2 && plane_stress)
      return youngs_modulus / (1 - poisson_ratio * poisson_ratio);
    return lambda + 2 * mu;
  }



  template class NeoHookean<2>;
  template class NeoHookean<3>;
} // namespace mpmcd

MPMCD_REGISTER_MATERIAL(
  NeoHookean,
  "neo-Hookean",
  "Compressible neo-Hookean hyperelasticity at finite strain, "
  "W = mu/2 (tr(F^T F) - 3) - mu ln J + lambda/2 (ln J)^2 with the Lame "
  "constants of E and nu; in 2D plane strain (F_zz = 1) or plane stress "
  "(the thickness stretch that makes sigma_zz = 0, forces per unit initial "
  "thickness). Exactly objective; its tangent is updated every Newton "
  "iteration.")
