#include <mpmcd/base/exact_sum.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/time_integration/newmark.h>

#include <deal.II/base/mpi.h>

#include <cmath>

namespace mpmcd
{
  namespace
  {
    /**
     * The arm x - X of a node or marker about the centre of mass, turned by
     * +90 degrees: e_z x r, the nodal motion of a unit rotation.
     */
    template <int dim>
    Tensor<1, dim>
    rotation_mode(const Tensor<1, dim> &r)
    {
      Tensor<1, dim> t;
      t[0] = -r[1];
      t[1] = r[0];
      return t;
    }
  } // namespace



  template <int dim>
  bool
  BodySystem<dim>::is_rigid(const unsigned int b) const
  {
    return parameters.bodies[b].rigid;
  }



  template <int dim>
  void
  BodySystem<dim>::initialize_rigid_bodies()
  {
    using P               = PointProperty<dim>;
    const unsigned int nb = parameters.bodies.size();
    for (auto &body : bodies)
      body.rigid_state = RigidBodyState<dim>();
    bool any = false;
    for (unsigned int b = 0; b < nb; ++b)
      any = any || is_rigid(b);
    if (!any)
      return;
    AssertThrow(dim == 2,
                ExcMessage("Rigid bodies are implemented in 2D only."));

    // Per body: m, m x, m y, m (x^2 + y^2), with
    // 'Solver/Reproducible sums' in exact sums.
    TermSum terms(4 * nb, parameters.solver.reproducible_sums);
    for (const auto &particle : particle_handler)
      {
        const auto         props = particle.get_properties();
        const unsigned int b     = static_cast<unsigned int>(props[P::body_id]);
        if (!is_rigid(b))
          continue;
        const double     m = props[P::mass];
        const Point<dim> x = particle.get_location();
        terms.add(4 * b, m);
        terms.add(4 * b + 1, m * x[0]);
        terms.add(4 * b + 2, m * x[1]);
        terms.add(4 * b + 3, m * x.norm_square());
      }
    std::vector<double> sums;
    terms.sum_over_ranks(mpi_communicator, sums);
    for (unsigned int b = 0; b < nb; ++b)
      if (is_rigid(b))
        {
          RigidBodyState<dim> &state = bodies[b].rigid_state;
          state.mass                 = sums[4 * b];
          AssertThrow(state.mass > 0, ExcInternalError());
          state.center[0] = sums[4 * b + 1] / state.mass;
          state.center[1] = sums[4 * b + 2] / state.mass;
          state.inertia =
            sums[4 * b + 3] - state.mass * state.center.norm_square();
          // One point has no inertia of its own: that of its cell's square.
          if (state.inertia <= 0)
            state.inertia = state.mass * parameters.grid.cell_size *
                            parameters.grid.cell_size / 6;
          state.velocity         = parameters.bodies[b].velocity;
          state.angular_velocity = parameters.bodies[b].angular_velocity;
          state.acceleration     = parameters.physics.gravity_at(0);
        }
  }



  template <int dim>
  void
  BodySystem<dim>::set_rigid_nodal_fields()
  {
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        if (!is_rigid(b))
          continue;
        BodyField<dim>      &field = bodies[b].field;
        RigidBodyState<dim> &state = bodies[b].rigid_state;

        // sum_k m_k B_k^T B_k with B_k = [e_x, e_y, e_z x r_k].
        FullMatrix<double> gram(3, 3);
        for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
          {
            const double         m = field.mass[k * dim];
            const Tensor<1, dim> r =
              grid.node_location(field.dofs.global_node(k)) - state.center;
            gram(0, 0) += m;
            gram(1, 1) += m;
            gram(0, 2) -= m * r[1];
            gram(1, 2) += m * r[0];
            gram(2, 2) += m * r.norm_square();
          }
        gram(2, 0) = gram(0, 2);
        gram(2, 1) = gram(1, 2);
        state.nodal_gram_inverse.reinit(3, 3);
        state.nodal_gram_inverse.invert(gram);

        Vector<double> q(3);
        q[0] = state.velocity[0];
        q[1] = state.velocity[1];
        q[2] = state.angular_velocity;
        rigid_to_nodes(b, q, field.velocity);
        q[0] = state.acceleration[0];
        q[1] = state.acceleration[1];
        q[2] = state.angular_acceleration;
        rigid_to_nodes(b, q, field.acceleration);
      }
  }



  template <int dim>
  Vector<double>
  BodySystem<dim>::rigid_resultant(const unsigned int    b,
                                   const Vector<double> &f) const
  {
    const BodyField<dim> &field = bodies[b].field;
    Vector<double>        R(3);
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        const Tensor<1, dim> r = grid.node_location(field.dofs.global_node(k)) -
                                 bodies[b].rigid_state.center;
        R[0] += f[k * dim];
        R[1] += f[k * dim + 1];
        R[2] += r[0] * f[k * dim + 1] - r[1] * f[k * dim];
      }
    return R;
  }



  template <int dim>
  void
  BodySystem<dim>::rigid_to_nodes(const unsigned int    b,
                                  const Vector<double> &q,
                                  Vector<double>       &nodal) const
  {
    const BodyField<dim> &field = bodies[b].field;
    nodal.reinit(field.dofs.n_dofs());
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        const Tensor<1, dim> t =
          rotation_mode<dim>(grid.node_location(field.dofs.global_node(k)) -
                             bodies[b].rigid_state.center);
        nodal[k * dim]     = q[0] + q[2] * t[0];
        nodal[k * dim + 1] = q[1] + q[2] * t[1];
      }
  }



  template <int dim>
  Vector<double>
  BodySystem<dim>::rigid_from_nodes(const unsigned int    b,
                                    const Vector<double> &u) const
  {
    const BodyField<dim> &field = bodies[b].field;
    Vector<double>        rhs(3), q(3);
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        const double         m = field.mass[k * dim];
        const Tensor<1, dim> r = grid.node_location(field.dofs.global_node(k)) -
                                 bodies[b].rigid_state.center;
        rhs[0] += m * u[k * dim];
        rhs[1] += m * u[k * dim + 1];
        rhs[2] += m * (r[0] * u[k * dim + 1] - r[1] * u[k * dim]);
      }
    bodies[b].rigid_state.nodal_gram_inverse.vmult(q, rhs);
    return q;
  }



  template <int dim>
  void
  BodySystem<dim>::assemble_rigid_residual(const unsigned int b)
  {
    const double               dt    = clock.step_size();
    const double               time  = clock.time();
    BodyField<dim>            &field = bodies[b].field;
    const RigidBodyState<dim> &state = bodies[b].rigid_state;
    const Vector<double>       q     = rigid_from_nodes(b, field.displacement);
    const Tensor<1, dim>       g     = parameters.physics.gravity_at(time + dt);

    // The trapezoidal rule's end accelerations and the generalised residual.
    Vector<double> R(3);
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double a = Newmark::end_acceleration(dt,
                                                   q[d],
                                                   state.velocity[d],
                                                   state.acceleration[d]);
        R[d]           = state.mass * (g[d] - a);
      }
    const double alpha = Newmark::end_acceleration(dt,
                                                   q[2],
                                                   state.angular_velocity,
                                                   state.angular_acceleration);
    R[2]               = -state.inertia * alpha;

    // Spread as r_k = m_k B_k G^-1 R, so that B^T r = R.
    Vector<double> y(3);
    state.nodal_gram_inverse.vmult(y, R);
    rigid_to_nodes(b, y, field.residual);
    for (unsigned int i = 0; i < field.residual.size(); ++i)
      field.residual[i] *= field.mass[i];
  }



  template <int dim>
  void
  BodySystem<dim>::add_rigid_impact_compliance(const ContactSet<dim>  &contacts,
                                               ContactCompliance<dim> &W) const
  {
    // Per rigid body, its contacts with their sign (+1 on side a) and arm.
    std::vector<std::vector<std::tuple<unsigned int, double, Tensor<1, dim>>>>
      on_body(bodies.size());
    contacts.for_each_side(
      [&](const unsigned int                                  c,
          const unsigned int                                  b,
          const double                                        sign,
          const std::vector<std::pair<unsigned int, double>> &nodes) {
        if (!is_rigid(b))
          return;
        Tensor<1, dim> arm;
        for (const auto &[k, w] : nodes)
          arm += w * (grid.node_location(bodies[b].field.dofs.global_node(k)) -
                      bodies[b].rigid_state.center);
        on_body[b].emplace_back(c, sign, arm);
      });

    const auto cross = [](const Tensor<1, dim> &r, const Tensor<1, dim> &d) {
      return r[0] * d[1] - r[1] * d[0];
    };
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const double m = bodies[b].rigid_state.mass,
                     I = bodies[b].rigid_state.inertia;
        for (const auto &[c, s, r] : on_body[b])
          for (const auto &[c2, s2, r2] : on_body[b])
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int i2 = 0; i2 < dim; ++i2)
                {
                  if ((i > 0 && contacts[c].friction == 0) ||
                      (i2 > 0 && contacts[c2].friction == 0))
                    continue;
                  const Tensor<1, dim> &d  = contacts[c].direction(i);
                  const Tensor<1, dim> &d2 = contacts[c2].direction(i2);
                  W(dim * c + i, dim * c2 + i2) +=
                    s * s2 * ((d * d2) / m + cross(r, d) * cross(r2, d2) / I);
                }
      }
  }



  template <int dim>
  void
  BodySystem<dim>::apply_rigid_impulses(const ContactSet<dim> &contacts,
                                        const Vector<double>  &impulses)
  {
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        if (!is_rigid(b))
          continue;
        BodyField<dim>      &field = bodies[b].field;
        RigidBodyState<dim> &state = bodies[b].rigid_state;
        Vector<double>       nodal;
        contacts.nodal_forces(b, field.dofs.n_dofs(), impulses, nodal);
        Vector<double> dq = rigid_resultant(b, nodal);
        dq[0] /= state.mass;
        dq[1] /= state.mass;
        dq[2] /= state.inertia;
        state.velocity[0] += dq[0];
        state.velocity[1] += dq[1];
        state.angular_velocity += dq[2];
        rigid_to_nodes(b, dq, field.impulse_velocity);
        field.velocity += field.impulse_velocity;
      }
  }



  template <int dim>
  void
  BodySystem<dim>::rigid_grid_to_particles()
  {
    const double dt       = clock.step_size();
    using P               = PointProperty<dim>;
    const unsigned int nb = bodies.size();

    // Each rigid body's step: translation U, rotation theta, new rates.
    std::vector<Tensor<1, dim>> U(nb);
    std::vector<double>         theta(nb, 0.);
    for (unsigned int b = 0; b < nb; ++b)
      {
        if (!is_rigid(b))
          continue;
        RigidBodyState<dim> &state = bodies[b].rigid_state;
        const Vector<double> q =
          rigid_from_nodes(b, bodies[b].field.displacement);
        for (unsigned int d = 0; d < dim; ++d)
          {
            U[b][d]        = q[d];
            const double a = Newmark::end_acceleration(dt,
                                                       q[d],
                                                       state.velocity[d],
                                                       state.acceleration[d]);
            state.velocity[d] =
              Newmark::end_velocity(dt, q[d], state.velocity[d]);
            state.acceleration[d] = a;
          }
        theta[b]           = q[2];
        const double alpha = Newmark::end_acceleration(
          dt, q[2], state.angular_velocity, state.angular_acceleration);
        state.angular_velocity =
          Newmark::end_velocity(dt, q[2], state.angular_velocity);
        state.angular_acceleration = alpha;
      }

    // The rigid map x -> X + U + R(theta) (x - X), exact in the rotation.
    const auto move = [&](const unsigned int b, const Point<dim> &x) {
      const double         c = std::cos(theta[b]), s = std::sin(theta[b]);
      const Tensor<1, dim> r = x - bodies[b].rigid_state.center;
      Tensor<1, dim>       turned;
      turned[0] = c * r[0] - s * r[1];
      turned[1] = s * r[0] + c * r[1];
      return std::make_pair(bodies[b].rigid_state.center + U[b] + turned,
                            turned);
    };

    for (auto &particle : particle_handler)
      {
        auto               props = particle.get_properties();
        const unsigned int b     = static_cast<unsigned int>(props[P::body_id]);
        if (!is_rigid(b))
          continue;
        const RigidBodyState<dim> &state = bodies[b].rigid_state;
        const auto [x, r]                = move(b, particle.get_location());
        const Tensor<1, dim> t           = rotation_mode<dim>(r);
        const double         omega       = state.angular_velocity;
        const double         c           = std::cos(theta[b]);
        const double         s           = std::sin(theta[b]);
        Tensor<2, dim>       rotation;
        rotation[0][0] = c;
        rotation[0][1] = -s;
        rotation[1][0] = s;
        rotation[1][1] = c;
        Tensor<2, dim> F;
        for (unsigned int d = 0; d < dim; ++d)
          for (unsigned int e = 0; e < dim; ++e)
            F[d][e] = props[P::deformation_gradient + d * dim + e];
        F = rotation * F;
        for (unsigned int d = 0; d < dim; ++d)
          {
            props[P::velocity + d]     = state.velocity[d] + omega * t[d];
            props[P::acceleration + d] = state.acceleration[d] +
                                         state.angular_acceleration * t[d] -
                                         omega * omega * r[d];
            for (unsigned int e = 0; e < dim; ++e)
              props[P::deformation_gradient + d * dim + e] = F[d][e];
          }
        particle.set_location(x);
      }

    for (unsigned int b = 0; b < nb; ++b)
      if (is_rigid(b))
        {
          for (auto &marker : bodies[b].outline.markers())
            marker = move(b, marker).first;
          bodies[b].rigid_state.center += U[b];
        }
  }



  template class BodySystem<2>;
  template class BodySystem<3>;
} // namespace mpmcd
