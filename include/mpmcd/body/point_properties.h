#ifndef mpmcd_body_point_properties_h
#define mpmcd_body_point_properties_h

#include <deal.II/base/symmetric_tensor.h>

namespace mpmcd
{
  using namespace dealii;

  /**
   * Indices of the properties that travel with a material point in the
   * particle pool of the Particles::ParticleHandler. Vector and tensor
   * quantities occupy consecutive slots starting at their index: velocity
   * and acceleration dim slots, the deformation gradient dim*dim slots (row
   * major), the Cauchy stress the independent components of a
   * SymmetricTensor<2,dim>. Per-step scratch data does not live here but in
   * vectors indexed by ParticleAccessor::get_local_index().
   */
  template <int dim>
  struct PointProperty
  {
    /**
     * The property indices.
     */
    enum : unsigned int
    {
      /** Fixed mass m_p (per unit thickness in 2D). */
      mass = 0,
      /** Current volume V_p = det(F_p) V_p^0. */
      volume,
      /** Initial volume V_p^0. */
      initial_volume,
      /** Index of the body the point belongs to. */
      body_id,
      /** Velocity v_p. */
      velocity,
      /** Acceleration a_p. */
      acceleration = velocity + dim,
      /** Deformation gradient F_p. */
      deformation_gradient = acceleration + dim,
      /** Cauchy stress sigma_p. */
      stress = deformation_gradient + dim * dim,
      /** Number of properties. */
      n_properties = stress + SymmetricTensor<2, dim>::n_independent_components
    };
  };
} // namespace mpmcd

#endif
