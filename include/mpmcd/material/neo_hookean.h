#ifndef mpmcd_material_neo_hookean_h
#define mpmcd_material_neo_hookean_h

#include <mpmcd/material/material.h>

namespace mpmcd
{
  /**
   * Compressible neo-Hookean hyperelasticity at finite strain, with the
   * strain energy per unit reference volume
   * W(F) = mu/2 (tr(F^T F) - 3) - mu ln J + lambda/2 (ln J)^2, the first
   * Piola-Kirchhoff stress P = mu (F - F^{-T}) + lambda ln J F^{-T} and the
   * Cauchy stress sigma = (mu (b - I) + lambda ln J I) / J, b = F F^T, where
   * mu = E / (2 (1 + nu)) and lambda = E nu / ((1 + nu) (1 - 2 nu)) are the
   * Lame constants of the 3D law. The stress depends on the total
   * deformation gradient F = (I + grad u) F_n only, so it is exactly
   * objective and path independent.
   *
   * In 2D the in-plane deformation gradient F_2 is completed to
   * F_2 (+) lambda_3: plane strain has lambda_3 = 1; plane stress has the
   * thickness stretch lambda_3(F_2) with sigma_33 = 0, the root of
   * mu (lambda_3^2 - 1) + lambda ln(J_2 lambda_3) = 0, J_2 = det F_2.
   *
   * Thickness convention of plane stress: whatever the simulator integrates
   * is per unit initial thickness. W_2D(F_2) = W(F_2 (+) lambda_3(F_2)) is
   * the energy per unit reference area; its derivative P_2D = dW_2D/dF_2 is
   * the in-plane block of P (since dW/d lambda_3 = P_33 = 0) and its second
   * derivative the static condensation of the 3D tangent on F_33. With the
   * point's area V_n = J_2n V_0, the internal force -V_n P_s grad N of the
   * step stress P_s = P_2D F_n^T / J_2n is then the exact force per unit
   * initial thickness. stress() returns the physical in-plane Cauchy stress
   * sigma = P_2D F_2^T / (J_2 lambda_3) (force per unit current thickness),
   * and strain_energy_density() W_2D / J_2, the energy per unit current area
   * and unit initial thickness.
   */
  template <int dim>
  class NeoHookean : public Material<dim>
  {
  public:
    /**
     * Declare the parameters of the law in the current subsection.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read Young's modulus, Poisson's ratio and the 2D model.
     */
    void
    parse_parameters(ParameterHandler &prm) override;

    /**
     * The (physical, in-plane in 2D) Cauchy stress at
     * F = (I + grad u) F_n.
     */
    SymmetricTensor<2, dim>
    stress(const MaterialState<dim> &state) const override;

    /**
     * The first Piola-Kirchhoff stress of the step,
     * P_s = P_2D(F) F_n^T / J_n.
     */
    Tensor<2, dim>
    step_stress(const MaterialState<dim> &state) const override;

    /**
     * The exact derivative of step_stress() with respect to grad u,
     * A_s,iJkL = A_iMkN F_n,JM F_n,LN / J_n with A = dP_2D/dF.
     */
    Tensor<4, dim>
    step_tangent(const MaterialState<dim> &state) const override;

    /**
     * False: the tangent changes with the deformation.
     */
    bool
    tangent_is_constant() const override;

    /**
     * The strain energy W_2D(F) / J_2 per unit current volume (in 2D per
     * unit current area and unit initial thickness); @p stress is not used.
     */
    double
    strain_energy_density(const SymmetricTensor<2, dim> &stress,
                          const Tensor<2, dim>          &F) const override;

    /**
     * The von Mises stress of @p stress with the out-of-plane stress of the
     * 2D model: lambda ln J / J in plane strain, 0 in plane stress.
     */
    double
    von_mises_stress(const SymmetricTensor<2, dim> &stress,
                     const Tensor<2, dim>          &F) const override;

    /**
     * The small-strain P-wave modulus: lambda + 2 mu in 3D and plane
     * strain, E / (1 - nu^2) in plane stress.
     */
    double
    p_wave_modulus() const override;

    /**
     * Set the moduli directly (for tests).
     */
    void
    set_moduli(const double E, const double nu, const bool plane_stress);

    /**
     * The out-of-plane stretch lambda_3 of the 2D model at the in-plane
     * deformation gradient @p F: the root of sigma_33 = 0 in plane stress
     * (scalar Newton iteration), 1 in plane strain and in 3D.
     */
    double
    thickness_stretch(const Tensor<2, dim> &F) const;

  private:
    double youngs_modulus = 1e7;
    double poisson_ratio  = 0.45;
    bool   plane_stress   = true;
    double mu             = 0;
    double lambda         = 0;

    /**
     * P_2D = dW_2D/dF at the (in-plane) deformation gradient @p F.
     */
    Tensor<2, dim>
    reference_stress(const Tensor<2, dim> &F) const;

    /**
     * dP_2D/dF at @p F: the 3D tangent, statically condensed on F_33 in
     * plane stress.
     */
    Tensor<4, dim>
    reference_tangent(const Tensor<2, dim> &F) const;

    /**
     * Throw if the determinant @p J of a deformation gradient is not
     * positive: the material point is inverted.
     */
    void
    check_orientation(const double J) const;
  };
} // namespace mpmcd

#endif
