#ifndef mpmcd_body_rigid_motion_h
#define mpmcd_body_rigid_motion_h

#include <mpmcd/body/body.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <deal.II/lac/vector.h>

#include <cmath>

namespace mpmcd
{
  /**
   * The kinematics of a rigid body in 2D (a rotation about z) and 3D (a
   * rotation vector), written once for both so that the rigid bodies'
   * functions (source/body/rigid.cc) are the same code in either.
   */
  namespace RigidMotion
  {
    /** A rotation or a moment: about z in 2D, a vector in 3D. */
    template <int dim>
    using Rotation = Tensor<1, RigidBodyState<dim>::n_rotations>;

    /**
     * The nodal motion omega x r of the rotation @p omega at the arm @p r
     * (x - X about the centre of mass); in 2D omega is about z.
     */
    template <int dim>
    inline Tensor<1, dim>
    turn(const Rotation<dim> &omega, const Tensor<1, dim> &r)
    {
      if constexpr (dim == 2)
        {
          Tensor<1, dim> t;
          t[0] = omega[0] * -r[1];
          t[1] = omega[0] * r[0];
          return t;
        }
      else
        return cross_product_3d(omega, r);
    }

    /** The moment r x f of the force @p f at the arm @p r. */
    template <int dim>
    inline Rotation<dim>
    moment(const Tensor<1, dim> &r, const Tensor<1, dim> &f)
    {
      if constexpr (dim == 2)
        {
          Rotation<dim> m;
          m[0] = r[0] * f[1] - r[1] * f[0];
          return m;
        }
      else
        return cross_product_3d(r, f);
    }

    /** The inverse inertia applied to the moment @p m: I^-1 m. */
    template <int dim>
    inline Rotation<dim>
    inertia_solve(const RigidBodyState<dim> &state, const Rotation<dim> &m)
    {
      if constexpr (dim == 2)
        {
          Rotation<dim> w;
          w[0] = m[0] / state.inertia[0][0];
          return w;
        }
      else
        return invert(state.inertia) * m;
    }

    /** The rotation matrix of the rotation vector @p theta (Rodrigues). */
    template <int dim>
    inline Tensor<2, dim>
    rotation_matrix(const Rotation<dim> &theta)
    {
      Tensor<2, dim> R;
      if constexpr (dim == 2)
        {
          const double c = std::cos(theta[0]), s = std::sin(theta[0]);
          R[0][0] = c;
          R[0][1] = -s;
          R[1][0] = s;
          R[1][1] = c;
        }
      else
        {
          const double angle = theta.norm();
          R                  = unit_symmetric_tensor<dim>();
          if (angle == 0)
            return R;
          const Tensor<1, dim> axis = theta / angle;
          Tensor<2, dim>       K;
          K[0][1] = -axis[2];
          K[0][2] = axis[1];
          K[1][0] = axis[2];
          K[1][2] = -axis[0];
          K[2][0] = -axis[1];
          K[2][1] = axis[0];
          R += std::sin(angle) * K + (1 - std::cos(angle)) * (K * K);
        }
      return R;
    }

    /** Copy the rigid coordinates [from, from + n) of @p q into a vector. */
    template <int n>
    inline Tensor<1, n>
    coordinates(const Vector<double> &q, const unsigned int from)
    {
      Tensor<1, n> t;
      for (unsigned int i = 0; i < n; ++i)
        t[i] = q[from + i];
      return t;
    }
  } // namespace RigidMotion
} // namespace mpmcd

#endif
