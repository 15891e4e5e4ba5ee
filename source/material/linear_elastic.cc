#include <mpmcd/base/utilities.h>
#include <mpmcd/material/linear_elastic.h>

#include <deal.II/base/exceptions.h>

#include <cmath>

namespace mpmcd
{
  template <int dim>
  void
  LinearElastic<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Young's modulus",
                      "1e7",
                      Patterns::Double(0),
                      "Young's modulus E [Pa]; must be positive.");
    prm.declare_entry("Poisson's ratio",
                      "0.45",
                      Patterns::Double(-1, 0.5),
                      "Poisson's ratio nu; -1 < nu < 0.5.");
    prm.declare_entry(
      "Plane",
      "stress",
      Patterns::Selection("stress|strain"),
      "The 2D model: 'stress' (plane stress, the paper's choice: thin "
      "particles, sigma_zz = 0) or 'strain' (plane strain: long cylinders, "
      "eps_zz = 0). Ignored in 3D.");
  }



  template <int dim>
  void
  LinearElastic<dim>::parse_parameters(ParameterHandler &prm)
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
  LinearElastic<dim>::set_moduli(const double E,
                                 const double nu,
                                 const bool   plane)
  {
    youngs_modulus = E;
    poisson_ratio  = nu;
    plane_stress   = plane;
    compute_tensors();
  }



  template <int dim>
  void
  LinearElastic<dim>::compute_tensors()
  {
    const double E      = youngs_modulus;
    const double nu     = poisson_ratio;
    const double mu     = E / (2 * (1 + nu));
    double       lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
    if (dim == 2 && plane_stress)
      lambda = E * nu / (1 - nu * nu);
    elasticity = lambda * outer_product(unit_symmetric_tensor<dim>(),
                                        unit_symmetric_tensor<dim>()) +
                 2 * mu * identity_tensor<dim>();
    compliance = invert(elasticity);
  }



  template <int dim>
  SymmetricTensor<2, dim>
  LinearElastic<dim>::stress(const MaterialState<dim> &state) const
  {
    const Tensor<2, dim>   &G = state.displacement_gradient;
    const Tensor<2, dim>    I = unit_symmetric_tensor<dim>();
    Tensor<2, dim>          dR;
    SymmetricTensor<2, dim> strain;
    if constexpr (dim == 2)
      {
        // The polar decomposition I + G = dR U of the step (in 2D dR from
        // its angle): the stress
        // turns with dR, the strain increment is U - I. Exact for any
        // rotation: a body turned along the tangent of its rotation (as the
        // step moves its points) is stretched by U - I ~ (omega dt)^2 / 2
        // and resists it, where sym(G) = 0 would let it grow.
        const Tensor<2, dim> F = I + G;
        const double phi = std::atan2(F[1][0] - F[0][1], F[0][0] + F[1][1]);
        dR[0][0]         = std::cos(phi);
        dR[0][1]         = -std::sin(phi);
        dR[1][0]         = std::sin(phi);
        dR[1][1]         = std::cos(phi);
        strain = symmetrize(transpose(dR) * F) - unit_symmetric_tensor<dim>();
      }
    else
      {
        // The same in 3D: dR by Higham's iteration dR <- (dR + dR^{-T})/2
        // from F, which converges quadratically to the rotation of F = dR U
        // (three or four iterations for a step's F near a rotation).
        const Tensor<2, dim> F = I + G;
        dR                     = F;
        for (unsigned int k = 0; k < 30; ++k)
          {
            const Tensor<2, dim> next   = 0.5 * (dR + transpose(invert(dR)));
            const double         change = (next - dR).norm();
            dR                          = next;
            if (change <= 1e-14)
              break;
          }
        strain = symmetrize(transpose(dR) * F) - unit_symmetric_tensor<dim>();
      }
    const Tensor<2, dim> rotated =
      dR * Tensor<2, dim>(state.old_stress) * transpose(dR);
    return symmetrize(rotated) + elasticity * strain;
  }



  template <int dim>
  Tensor<2, dim>
  LinearElastic<dim>::step_stress(const MaterialState<dim> &state) const
  {
    // Small strain: the configurations of the step are not told apart.
    return stress(state);
  }



  template <int dim>
  Tensor<4, dim>
  LinearElastic<dim>::step_tangent(const MaterialState<dim> &) const
  {
    return elasticity;
  }



  template <int dim>
  bool
  LinearElastic<dim>::tangent_is_constant() const
  {
    return true;
  }



  template <int dim>
  double
  LinearElastic<dim>::strain_energy_density(
    const SymmetricTensor<2, dim> &stress,
    const Tensor<2, dim> &) const
  {
    return 0.5 * (stress * (compliance * stress));
  }



  template <int dim>
  double
  LinearElastic<dim>::von_mises_stress(const SymmetricTensor<2, dim> &stress,
                                       const Tensor<2, dim> &) const
  {
    SymmetricTensor<2, 3> s;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i; j < dim; ++j)
        s[i][j] = stress[i][j];
    if (dim == 2 && !plane_stress)
      s[2][2] = poisson_ratio * (stress[0][0] + stress[1][1]);
    const SymmetricTensor<2, 3> dev = deviator(s);
    return std::sqrt(1.5 * (dev * dev));
  }



  template <int dim>
  double
  LinearElastic<dim>::p_wave_modulus() const
  {
    return elasticity[0][0][0][0];
  }



  template class LinearElastic<2>;
  template class LinearElastic<3>;
} // namespace mpmcd

MPMCD_REGISTER_MATERIAL(
  LinearElastic,
  "linear elastic",
  "Linear isotropic elasticity at small strain (the paper's law), in 2D "
  "plane stress or plane strain, with an incrementally objective stress "
  "update (the polar decomposition of each step's deformation: the stress "
  "turns with its rotation, the strain increment is its stretch minus one).")
