#include <mpmcd/base/exact_sum.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/body/rigid_motion.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/time_integration/newmark.h>

#include <deal.II/base/mpi.h>

#include <cmath>

namespace mpmcd
{
  using namespace RigidMotion;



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

    // Per body: m, then m x, then in 2D m |x|^2 and in 3D m x (x) x about
    // the centre (a second pass), with 'Solver/Reproducible sums' exact.
    const unsigned int n_first = (dim == 2 ? 4 : 1 + dim);
    TermSum            terms(n_first * nb, parameters.solver.reproducible_sums);
    for (const auto &particle : particle_handler)
      {
        const auto         props = particle.get_properties();
        const unsigned int b     = static_cast<unsigned int>(props[P::body_id]);
        if (!is_rigid(b))
          continue;
        const double     m = props[P::mass];
        const Point<dim> x = particle.get_location();
        terms.add(n_first * b, m);
        for (unsigned int d = 0; d < dim; ++d)
          terms.add(n_first * b + 1 + d, m * x[d]);
        if (dim == 2)
          terms.add(n_first * b + 3, m * x.norm_square());
      }
    std::vector<double> sums;
    terms.sum_over_ranks(mpi_communicator, sums);
    for (unsigned int b = 0; b < nb; ++b)
      if (is_rigid(b))
        {
          RigidBodyState<dim> &state = bodies[b].rigid_state;
          state.mass                 = sums[n_first * b];
          AssertThrow(state.mass > 0, ExcInternalError());
          for (unsigned int d = 0; d < dim; ++d)
            state.center[d] = sums[n_first * b + 1 + d] / state.mass;
          if constexpr (dim == 2)
            state.inertia[0][0] =
              sums[n_first * b + 3] - state.mass * state.center.norm_square();
          state.velocity = parameters.bodies[b].velocity;
          state.angular_velocity[RigidBodyState<dim>::n_rotations - 1] =
            parameters.bodies[b].angular_velocity;
          state.acceleration = parameters.physics.gravity_at(0);
        }

    if constexpr (dim == 3)
      {
        // I = sum m (|r|^2 1 - r (x) r) about the centre.
        TermSum second(6 * nb, parameters.solver.reproducible_sums);
        for (const auto &particle : particle_handler)
          {
            const auto         props = particle.get_properties();
            const unsigned int b = static_cast<unsigned int>(props[P::body_id]);
            if (!is_rigid(b))
              continue;
            const double         m = props[P::mass];
            const Tensor<1, dim> r =
              particle.get_location() - bodies[b].rigid_state.center;
            unsigned int i = 0;
            for (unsigned int d = 0; d < dim; ++d)
              for (unsigned int e = d; e < dim; ++e, ++i)
                second.add(6 * b + i, m * r[d] * r[e]);
          }
        second.sum_over_ranks(mpi_communicator, sums);
        for (unsigned int b = 0; b < nb; ++b)
          if (is_rigid(b))
            {
              SymmetricTensor<2, dim> S;
              unsigned int            i = 0;
              for (unsigned int d = 0; d < dim; ++d)
                for (unsigned int e = d; e < dim; ++e, ++i)
                  S[d][e] = sums[6 * b + i];
              bodies[b].rigid_state.inertia =
                Tensor<2, dim>(trace(S) * unit_symmetric_tensor<dim>() - S);
            }
      }

    // Points on a line or at one place have no inertia of their own about
    // it: add that of each point's cell cube.
    for (unsigned int b = 0; b < nb; ++b)
      if (is_rigid(b))
        {
          RigidBodyState<dim>   &state = bodies[b].rigid_state;
          constexpr unsigned int n     = RigidBodyState<dim>::n_rotations;
          if (determinant(state.inertia) <= 0)
            {
              if constexpr (dim == 2)
                state.inertia = Tensor<2, n>();
              state.inertia += state.mass * parameters.grid.cell_size *
                               parameters.grid.cell_size / 6 *
                               Tensor<2, n>(unit_symmetric_tensor<n>());
            }
        }
  }



  template <int dim>
  void
  BodySystem<dim>::set_rigid_nodal_fields()
  {
    constexpr unsigned int n_rot = RigidBodyState<dim>::n_rotations;
    constexpr unsigned int n_q   = RigidBodyState<dim>::n_coordinates;
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        if (!is_rigid(b))
          continue;
        BodyField<dim>      &field = bodies[b].field;
        RigidBodyState<dim> &state = bodies[b].rigid_state;

        // sum_k m_k B_k^T B_k with B_k = [e_x, e_y, (e_z), e_j x r_k].
        FullMatrix<double> gram(n_q, n_q);
        for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
          {
            const double         m = field.mass[k * dim];
            const Tensor<1, dim> r =
              grid.node_location(field.dofs.global_node(k)) - state.center;
            std::array<Tensor<1, dim>, n_rot> modes;
            for (unsigned int j = 0; j < n_rot; ++j)
              {
                Rotation<dim> e;
                e[j]     = 1;
                modes[j] = turn<dim>(e, r);
              }
            for (unsigned int d = 0; d < dim; ++d)
              {
                gram(d, d) += m;
                for (unsigned int j = 0; j < n_rot; ++j)
                  gram(d, dim + j) += m * modes[j][d];
              }
            for (unsigned int j = 0; j < n_rot; ++j)
              for (unsigned int l = j; l < n_rot; ++l)
                gram(dim + j, dim + l) += m * (modes[j] * modes[l]);
          }
        for (unsigned int i = 0; i < n_q; ++i)
          for (unsigned int j = 0; j < i; ++j)
            gram(i, j) = gram(j, i);
        state.nodal_gram_inverse.reinit(n_q, n_q);
        state.nodal_gram_inverse.invert(gram);

        Vector<double> q(n_q);
        for (unsigned int d = 0; d < dim; ++d)
          q[d] = state.velocity[d];
        for (unsigned int j = 0; j < n_rot; ++j)
          q[dim + j] = state.angular_velocity[j];
        rigid_to_nodes(b, q, field.velocity);
        for (unsigned int d = 0; d < dim; ++d)
          q[d] = state.acceleration[d];
        for (unsigned int j = 0; j < n_rot; ++j)
          q[dim + j] = state.angular_acceleration[j];
        rigid_to_nodes(b, q, field.acceleration);
      }
  }



  template <int dim>
  Vector<double>
  BodySystem<dim>::rigid_resultant(const unsigned int    b,
                                   const Vector<double> &f) const
  {
    const BodyField<dim> &field = bodies[b].field;
    Vector<double>        R(RigidBodyState<dim>::n_coordinates);
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        const Tensor<1, dim> r = grid.node_location(field.dofs.global_node(k)) -
                                 bodies[b].rigid_state.center;
        Tensor<1, dim> fk;
        for (unsigned int d = 0; d < dim; ++d)
          {
            fk[d] = f[k * dim + d];
            R[d] += fk[d];
          }
        const Rotation<dim> M = moment(r, fk);
        for (unsigned int j = 0; j < M.dimension; ++j)
          R[dim + j] += M[j];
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
    const Rotation<dim>   theta = coordinates<Rotation<dim>::dimension>(q, dim);
    nodal.reinit(field.dofs.n_dofs());
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        const Tensor<1, dim> t =
          turn<dim>(theta,
                    grid.node_location(field.dofs.global_node(k)) -
                      bodies[b].rigid_state.center);
        for (unsigned int d = 0; d < dim; ++d)
          nodal[k * dim + d] = q[d] + t[d];
      }
  }



  template <int dim>
  Vector<double>
  BodySystem<dim>::rigid_from_nodes(const unsigned int    b,
                                    const Vector<double> &u) const
  {
    const BodyField<dim> &field = bodies[b].field;
    Vector<double>        rhs(RigidBodyState<dim>::n_coordinates),
      q(RigidBodyState<dim>::n_coordinates);
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        const double         m = field.mass[k * dim];
        const Tensor<1, dim> r = grid.node_location(field.dofs.global_node(k)) -
                                 bodies[b].rigid_state.center;
        Tensor<1, dim> uk;
        for (unsigned int d = 0; d < dim; ++d)
          {
            uk[d] = u[k * dim + d];
            rhs[d] += m * uk[d];
          }
        const Rotation<dim> M = moment(r, uk);
        for (unsigned int j = 0; j < M.dimension; ++j)
          rhs[dim + j] += m * M[j];
      }
    bodies[b].rigid_state.nodal_gram_inverse.vmult(q, rhs);
    return q;
  }



  template <int dim>
  void
  BodySystem<dim>::rigid_solve(const unsigned int    b,
                               const Vector<double> &f,
                               Vector<double>       &x) const
  {
    const double               dt    = clock.step_size();
    const RigidBodyState<dim> &state = bodies[b].rigid_state;
    Vector<double>             q     = rigid_resultant(b, f);
    for (unsigned int d = 0; d < dim; ++d)
      q[d] *= Newmark::inverse_mass_tangent(dt, state.mass);
    if constexpr (dim == 2)
      q[2] *= Newmark::inverse_mass_tangent(dt, state.inertia[0][0]);
    else
      {
        const Rotation<dim> w = Newmark::inverse_mass_tangent(dt, 1.) *
                                inertia_solve(state, coordinates<dim>(q, dim));
        for (unsigned int j = 0; j < dim; ++j)
          q[dim + j] = w[j];
      }
    rigid_to_nodes(b, q, x);
  }



  template <int dim>
  void
  BodySystem<dim>::assemble_rigid_residual(const unsigned int b)
  {
    constexpr unsigned int     n_rot = RigidBodyState<dim>::n_rotations;
    const double               dt    = clock.step_size();
    const double               time  = clock.time();
    BodyField<dim>            &field = bodies[b].field;
    const RigidBodyState<dim> &state = bodies[b].rigid_state;
    const Vector<double>       q     = rigid_from_nodes(b, field.displacement);
    const Tensor<1, dim>       g     = parameters.physics.gravity_at(time + dt);

    // The trapezoidal rule's end accelerations and the generalised residual.
    Vector<double> R(RigidBodyState<dim>::n_coordinates);
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double a = Newmark::end_acceleration(dt,
                                                   q[d],
                                                   state.velocity[d],
                                                   state.acceleration[d]);
        R[d]           = state.mass * (g[d] - a);
      }
    Rotation<dim> alpha;
    for (unsigned int j = 0; j < n_rot; ++j)
      alpha[j] = Newmark::end_acceleration(dt,
                                           q[dim + j],
                                           state.angular_velocity[j],
                                           state.angular_acceleration[j]);
    if constexpr (dim == 2)
      R[2] = -state.inertia[0][0] * alpha[0];
    else
      {
        // Euler's equations, I alpha + omega x I omega = M, with the
        // gyroscopic moment of the step's start.
        const Tensor<1, dim> L = state.inertia * state.angular_velocity;
        const Tensor<1, dim> M = -(state.inertia * alpha) -
                                 cross_product_3d(state.angular_velocity, L);
        for (unsigned int j = 0; j < dim; ++j)
          R[dim + j] = M[j];
      }

    // Spread as r_k = m_k B_k G^-1 R, so that B^T r = R.
    Vector<double> y(RigidBodyState<dim>::n_coordinates);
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

    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const RigidBodyState<dim> &state = bodies[b].rigid_state;
        const double               m     = state.mass;
        // 3D: I^-1 once a body, not once a pair of contact directions.
        Tensor<2, RigidBodyState<dim>::n_rotations> inverse_inertia;
        if constexpr (dim == 3)
          if (!on_body[b].empty())
            inverse_inertia = invert(state.inertia);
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
                  const Rotation<dim>   M  = moment(r, d);
                  const Rotation<dim>   M2 = moment(r2, d2);
                  double                turning;
                  if constexpr (dim == 2)
                    turning = M[0] * M2[0] / state.inertia[0][0];
                  else
                    turning = M * (inverse_inertia * M2);
                  W(dim * c + i, dim * c2 + i2) +=
                    s * s2 * ((d * d2) / m + turning);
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
        for (unsigned int d = 0; d < dim; ++d)
          {
            dq[d] /= state.mass;
            state.velocity[d] += dq[d];
          }
        const Rotation<dim> dw =
          inertia_solve(state, coordinates<Rotation<dim>::dimension>(dq, dim));
        for (unsigned int j = 0; j < dw.dimension; ++j)
          dq[dim + j] = dw[j];
        state.angular_velocity += dw;
        rigid_to_nodes(b, dq, field.impulse_velocity);
        field.velocity += field.impulse_velocity;
      }
  }



  template <int dim>
  void
  BodySystem<dim>::rigid_grid_to_particles()
  {
    constexpr unsigned int n_rot = RigidBodyState<dim>::n_rotations;
    const double           dt    = clock.step_size();
    using P                      = PointProperty<dim>;
    const unsigned int nb        = bodies.size();

    // Each rigid body's step: translation U, rotation matrix, new rates.
    std::vector<Tensor<1, dim>> U(nb);
    std::vector<Tensor<2, dim>> rotation(nb);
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
        Rotation<dim> theta;
        for (unsigned int j = 0; j < n_rot; ++j)
          {
            theta[j] = q[dim + j];
            const double alpha =
              Newmark::end_acceleration(dt,
                                        q[dim + j],
                                        state.angular_velocity[j],
                                        state.angular_acceleration[j]);
            state.angular_velocity[j] =
              Newmark::end_velocity(dt, q[dim + j], state.angular_velocity[j]);
            state.angular_acceleration[j] = alpha;
          }
        rotation[b] = rotation_matrix<dim>(theta);
        if constexpr (dim == 3)
          state.inertia = rotation[b] * state.inertia * transpose(rotation[b]);
      }

    // The rigid map x -> X + U + R (x - X), exact in the rotation.
    const auto move = [&](const unsigned int b, const Point<dim> &x) {
      const Tensor<1, dim> turned =
        rotation[b] * (x - bodies[b].rigid_state.center);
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
        const Tensor<1, dim> v           = turn<dim>(state.angular_velocity, r);
        const Tensor<1, dim> a = turn<dim>(state.angular_acceleration, r);
        Tensor<1, dim>       centripetal;
        if constexpr (dim == 2)
          centripetal =
            -(state.angular_velocity[0] * state.angular_velocity[0]) * r;
        else
          centripetal = cross_product_3d(state.angular_velocity, v);
        Tensor<2, dim> F;
        for (unsigned int d = 0; d < dim; ++d)
          for (unsigned int e = 0; e < dim; ++e)
            F[d][e] = props[P::deformation_gradient + d * dim + e];
        F = rotation[b] * F;
        for (unsigned int d = 0; d < dim; ++d)
          {
            props[P::velocity + d] = state.velocity[d] + v[d];
            props[P::acceleration + d] =
              state.acceleration[d] + a[d] + centripetal[d];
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
