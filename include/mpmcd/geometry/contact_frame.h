#ifndef mpmcd_geometry_contact_frame_h
#define mpmcd_geometry_contact_frame_h

#include <deal.II/base/exceptions.h>
#include <deal.II/base/tensor.h>

#include <cmath>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The contact frame of a unit normal: the tangent directions along which
   * friction acts. In 2D one tangent, the normal turned by +90 degrees; in
   * 3D two, tangent() and n x tangent() (ContactPoint::second_tangent): the
   * contact problem has dim unknowns per contact.
   */
  template <int dim>
  struct ContactFrame
  {
    /** Number of tangent directions. */
    static constexpr unsigned int n_tangents = dim - 1;

    /**
     * The tangent of the unit normal @p n.
     */
    static Tensor<1, dim>
    tangent(const Tensor<1, dim> &n);
  };



  template <int dim>
  Tensor<1, dim>
  ContactFrame<dim>::tangent(const Tensor<1, dim> &)
  {
    AssertThrow(false, ExcNotImplemented());
    return Tensor<1, dim>();
  }



  /** The 2D frame: the normal turned by +90 degrees. */
  template <>
  inline Tensor<1, 2>
  ContactFrame<2>::tangent(const Tensor<1, 2> &n)
  {
    Tensor<1, 2> t;
    t[0] = -n[1];
    t[1] = n[0];
    return t;
  }

  /**
   * The first tangent of the 3D frame: the unit vector normal to @p n in the
   * plane of n and the coordinate axis along which n is smallest; the
   * second tangent is n x t.
   */
  template <>
  inline Tensor<1, 3>
  ContactFrame<3>::tangent(const Tensor<1, 3> &n)
  {
    unsigned int smallest = 0;
    for (unsigned int d = 1; d < 3; ++d)
      if (std::abs(n[d]) < std::abs(n[smallest]))
        smallest = d;
    Tensor<1, 3> t;
    t[smallest] = 1;
    t -= (t * n) * n;
    return t / t.norm();
  }
} // namespace mpmcd

#endif
