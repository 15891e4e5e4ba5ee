#ifndef mpmcd_material_linear_elastic_h
#define mpmcd_material_linear_elastic_h

#include <mpmcd/material/material.h>

namespace mpmcd
{
  /**
   * Linear isotropic elasticity at small strain (the paper's law), in plane
   * stress or plane strain in 2D. The stress is updated incrementally,
   * sigma <- dR sigma dR^T + C : sym(grad u), with the incremental rotation
   * dR of the step (Hughes-Winget), so that rigid rotations leave the
   * stress unchanged.
   */
  template <int dim>
  class LinearElastic : public Material<dim>
  {
  public:
    /**
     * Declare the parameters of the law in the current subsection.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    void
    parse_parameters(ParameterHandler &prm) override;

    SymmetricTensor<2, dim>
    stress(const MaterialState<dim> &state) const override;

    Tensor<2, dim>
    step_stress(const MaterialState<dim> &state) const override;

    Tensor<4, dim>
    step_tangent(const MaterialState<dim> &state) const override;

    bool
    tangent_is_constant() const override;

    double
    strain_energy_density(const SymmetricTensor<2, dim> &stress,
                          const Tensor<2, dim>          &F) const override;

    double
    von_mises_stress(const SymmetricTensor<2, dim> &stress,
                     const Tensor<2, dim>          &F) const override;

    double
    p_wave_modulus() const override;

    /**
     * Set the moduli directly (for tests).
     */
    void
    set_moduli(const double E, const double nu, const bool plane_stress);

  private:
    double                  youngs_modulus = 1;
    double                  poisson_ratio  = 0;
    bool                    plane_stress   = true;
    SymmetricTensor<4, dim> elasticity     = {};
    SymmetricTensor<4, dim> compliance     = {};

    void
    compute_tensors();
  };
} // namespace mpmcd

#endif
