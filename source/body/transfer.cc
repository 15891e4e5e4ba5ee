#include <mpmcd/base/exact_sum.h>
#include <mpmcd/base/exceptions.h>
#include <mpmcd/base/utilities.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/time_integration/newmark.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace mpmcd
{
  template <int dim>
  double
  BodySystem<dim>::point_half_width(const unsigned int b) const
  {
    return parameters.grid.shape_functions == ShapeFunctions::gimp ?
             grid.cell_size() /
               (2. * parameters.bodies[b].points_per_direction) :
             0.;
  }



  template <int dim>
  void
  BodySystem<dim>::transfer_to_grid()
  {
    setup_body_dofs();
    compute_point_cache();
    particles_to_grid();
  }



  template <int dim>
  void
  BodySystem<dim>::setup_body_dofs()
  {
    const double       dt = clock.step_size();
    const unsigned int n  = parameters.bodies.size();
    AssertDimension(bodies.size(), n);

    // The points of each body, in the handler's order; the nodes this
    // rank's points reach, per body; the points' shape functions go into
    // the cache at once (compute_point_cache() numbers their nodes).
    cache.resize(particle_handler.get_max_local_particle_index());
    support_nodes.resize(cache.size());
    body_points.resize(n);
    for (auto &list : body_points)
      list.clear();
    for (const auto &particle : particle_handler)
      {
        const unsigned int i     = particle.get_local_index();
        const auto         props = particle.get_properties();
        cache[i].body =
          static_cast<unsigned int>(props[PointProperty<dim>::body_id]);
        body_points[cache[i].body].push_back(i);
      }
    std::vector<std::vector<NodeIndex>> local(n);
    std::vector<unsigned int>           n_local_points(n, 0);
    const auto &pool = particle_handler.get_property_pool();
    for_each_index(n, [&](const unsigned int b) {
      for (const unsigned int i : body_points[b])
        {
          PointCache<dim>                       &c  = cache[i];
          const double                           lp = point_half_width(b);
          std::array<std::array<double, 2>, dim> bounds;
          const bool                             cut =
            lp > 0 && point_domain_bounds(pool.get_location(i), lp, bounds);
          c.n_nodes = grid.point_support(pool.get_location(i),
                                         lp,
                                         support_nodes[i],
                                         c.values,
                                         c.gradients,
                                         cut ? &bounds : nullptr);
        }
    });
    if (parameters.grid.minimum_node_volume > 0)
      drop_sparse_nodes();
    for_each_index(n, [&](const unsigned int b) {
      for (const unsigned int i : body_points[b])
        {
          const PointCache<dim> &c = cache[i];
          local[b].insert(local[b].end(),
                          support_nodes[i].begin(),
                          support_nodes[i].begin() + c.n_nodes);
        }
      n_local_points[b] = body_points[b].size();
      std::sort(local[b].begin(), local[b].end());
      local[b].erase(std::unique(local[b].begin(), local[b].end()),
                     local[b].end());
    });

    // One exchange for all bodies: (body, node) pairs.
    std::vector<std::pair<unsigned int, NodeIndex>> mine;
    for (unsigned int b = 0; b < n; ++b)
      for (const auto k : local[b])
        mine.emplace_back(b, k);
    std::vector<std::vector<NodeIndex>> all(n);
    if (Utilities::MPI::n_mpi_processes(mpi_communicator) > 1)
      {
        const auto gathered =
          Utilities::MPI::all_gather(mpi_communicator, mine);
        for (const auto &from_rank : gathered)
          for (const auto &entry : from_rank)
            all[entry.first].push_back(entry.second);
      }
    else
      all.swap(local);

    // 'Tangent update = when needed': a body that covers the same nodes
    // with the same time step keeps its factorisation (and its owner).
    const bool may_keep =
      parameters.solver.tangent_update == TangentUpdate::when_needed &&
      !renew_tangents;
    renew_tangents = false;
    std::vector<bool> kept(n, false);
    for (unsigned int b = 0; b < n; ++b)
      {
        BodyField<dim> &field = bodies[b].field;
        const bool could_keep = may_keep && !is_rigid(b) && field.factorised &&
                                field.factorised_dt == dt;
        std::vector<NodeIndex> old_nodes;
        if (could_keep)
          old_nodes = field.dofs.global_nodes();
        field.dofs.reinit_from_nodes(all[b], mpi_communicator);
        kept[b] = could_keep && old_nodes == field.dofs.global_nodes();
        const unsigned int n_dofs = field.dofs.n_dofs();
        field.mass.reinit(n_dofs);
        field.velocity.reinit(n_dofs);
        field.acceleration.reinit(n_dofs);
        field.external_force.reinit(n_dofs);
        field.mass_gradient.reinit(n_dofs);
        field.displacement.reinit(n_dofs);
        field.residual.reinit(n_dofs);
        field.contact_force.reinit(n_dofs);
        field.impulse_velocity.reinit(n_dofs);
        if (kept[b])
          continue;
        field.factorised = is_rigid(b);
        field.band.reset();
        field.cholmod.reset();
        field.direct.reset();
        field.amg.reset();
        field.amg_matrix.reset();
        field.matrix.reset();
        field.sparsity.reset();
      }

    // Owners: the rank with most of a body's points (the lowest of equals)
    // factorises its tangent; a rigid body's compliance share goes round.
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    std::vector<unsigned int> old_owner(n);
    for (unsigned int b = 0; b < n; ++b)
      {
        old_owner[b]    = bodies[b].owner;
        bodies[b].owner = 0;
        bodies[b].split = false;
        bodies[b].here  = n_local_points[b] > 0;
      }
    if (n_ranks > 1)
      {
        const auto counts =
          Utilities::MPI::all_gather(mpi_communicator, n_local_points);
        for (unsigned int b = 0; b < n; ++b)
          {
            unsigned int n_holding = 0;
            for (unsigned int r = 0; r < n_ranks; ++r)
              {
                n_holding += counts[r][b] > 0 ? 1 : 0;
                if (counts[r][b] > counts[bodies[b].owner][b])
                  bodies[b].owner = r;
              }
            if (is_rigid(b))
              bodies[b].owner = b % n_ranks;
            if (kept[b])
              bodies[b].owner = old_owner[b];
            bodies[b].split =
              n_holding > 1 ||
              (n_holding == 1 && counts[bodies[b].owner][b] == 0);
          }
      }
    record_owner_balance();
  }



  template <int dim>
  void
  BodySystem<dim>::compute_point_cache()
  {
    for_each_index(bodies.size(), [&](const unsigned int b) {
      for (const unsigned int i : body_points[b])
        {
          PointCache<dim> &c = cache[i];
          // point_support() gives the nodes in increasing order.
          bodies[b].field.dofs.compact_nodes(support_nodes[i].data(),
                                             c.n_nodes,
                                             c.nodes.data());
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            Assert(c.nodes[v] != numbers::invalid_unsigned_int,
                   ExcInternalError());
        }
    });
  }



  template <int dim>
  void
  BodySystem<dim>::particles_to_grid()
  {
    const double dt      = clock.step_size();
    const double time    = clock.time();
    using P              = PointProperty<dim>;
    const unsigned int n = bodies.size();

    // One buffer for all bodies: mass, momentum, m a and the mass gradient
    // sum_p m_p grad N_i(x_p) (entry k dim + d: component d at node k), each
    // per dof.
    std::vector<unsigned int> offset(n + 1, 0);
    for (unsigned int b = 0; b < n; ++b)
      offset[b + 1] = offset[b] + 4 * bodies[b].field.dofs.n_dofs();

    // With 'Reproducible sums', exact sums (ExactSum), so that the nodal
    // fields do not depend on how the points are split over the ranks.
    // Their bounds, the largest terms over all ranks: m, m |v_d|, m |a_d|
    // and m |grad_d N|.
    const bool            exact   = parameters.solver.reproducible_sums;
    std::array<double, 4> largest = {{0., 0., 0., 0.}};
    if (exact)
      {
        for (const auto &particle : particle_handler)
          {
            const PointCache<dim> &c     = cache[particle.get_local_index()];
            const auto             props = particle.get_properties();
            const double           m     = props[P::mass];
            largest[0]                   = std::max(largest[0], m);
            for (unsigned int d = 0; d < dim; ++d)
              {
                largest[1] =
                  std::max(largest[1], m * std::abs(props[P::velocity + d]));
                largest[2] = std::max(largest[2],
                                      m * std::abs(props[P::acceleration + d]));
                for (unsigned int v = 0; v < c.n_nodes; ++v)
                  largest[3] =
                    std::max(largest[3], m * std::abs(c.gradients[v][d]));
              }
          }
        if (Utilities::MPI::n_mpi_processes(mpi_communicator) > 1)
          Utilities::MPI::max(ArrayView<const double>(largest.data(), 4),
                              mpi_communicator,
                              ArrayView<double>(largest.data(), 4));
      }
    std::vector<double> bounds(offset[n]);
    for (unsigned int b = 0; b < n; ++b)
      {
        const unsigned int nd = bodies[b].field.dofs.n_dofs();
        for (unsigned int q = 0; q < 4; ++q)
          std::fill(bounds.begin() + offset[b] + q * nd,
                    bounds.begin() + offset[b] + (q + 1) * nd,
                    largest[q]);
      }
    ExactSum sum;
    if (exact)
      sum.reinit(bounds);
    else
      sum.reinit(offset[n], 0., false);

    // A body's entries are its own: the bodies on threads.
    auto &pool = particle_handler.get_property_pool();
    for_each_index(n, [&](const unsigned int b) {
      const unsigned int nd   = bodies[b].field.dofs.n_dofs();
      const std::size_t  base = offset[b];
      for (const unsigned int p : body_points[b])
        {
          const PointCache<dim> &c     = cache[p];
          const auto             props = pool.get_properties(p);
          const double           m     = props[P::mass];
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            {
              const double w = c.values[v] * m;
              // The mass once per node, in its first component's entry.
              sum.add(base + c.nodes[v] * dim, w);
              for (unsigned int d = 0; d < dim; ++d)
                {
                  const std::size_t i = base + c.nodes[v] * dim + d;
                  sum.add(nd + i, w * props[P::velocity + d]);
                  sum.add(2 * nd + i, w * props[P::acceleration + d]);
                  sum.add(3 * nd + i, m * c.gradients[v][d]);
                }
            }
        }
    });
    sum.sum_over_ranks(mpi_communicator);
    std::vector<double> buffer;
    sum.values(buffer);

    // The body force at the end of the step, where the residual is taken.
    // (None without gravity: external_force was zeroed with its size.)
    const Tensor<1, dim> gravity     = parameters.physics.gravity_at(time + dt);
    const bool           has_gravity = gravity.norm_square() > 0;
    for_each_index(n, [&](const unsigned int b) {
      BodyField<dim>    &field = bodies[b].field;
      const unsigned int nd    = field.dofs.n_dofs();
      const double      *base  = buffer.data() + offset[b];
      for (unsigned int i = 0; i < nd; ++i)
        {
          const double m = base[i - i % dim];
          field.mass[i]  = m;
          if (m > 0)
            {
              field.velocity[i]     = base[nd + i] / m;
              field.acceleration[i] = base[2 * nd + i] / m;
            }
          if (has_gravity)
            field.external_force[i] = m * gravity[i % dim];
          field.mass_gradient[i] = base[3 * nd + i];
        }
    });
    set_rigid_nodal_fields();
  }



  template <int dim>
  void
  BodySystem<dim>::interpolation_weights(
    const unsigned int                            b,
    const Point<dim>                             &x,
    std::vector<std::pair<unsigned int, double>> &weights) const
  {
    weights.clear();
    const BodyField<dim> &field = bodies[b].field;
    const auto            cell  = grid.cell_coordinates(x);
    std::array<double, BackgroundGrid<dim>::nodes_per_cell>         N;
    std::array<Tensor<1, dim>, BackgroundGrid<dim>::nodes_per_cell> grad;
    grid.shape_functions(cell, x, N, grad);
    double sum = 0;
    for (unsigned int v = 0; v < BackgroundGrid<dim>::nodes_per_cell; ++v)
      {
        const unsigned int k = field.dofs.node(grid.node_index(cell, v));
        if (k == numbers::invalid_unsigned_int || N[v] <= 0 ||
            field.mass[k * dim] <= 0)
          continue;
        weights.emplace_back(k, N[v]);
        sum += N[v];
      }
    if (sum <= 1e-12)
      {
        weights.clear();
        return;
      }
    for (auto &w : weights)
      w.second /= sum;
  }



  template <int dim>
  void
  BodySystem<dim>::transfer_to_points()
  {
    // The outline markers that move with the nodes move by the converged
    // step's compute_marker_moves() (which the Newton solve calls for its
    // check; computed here if it was not).
    for (unsigned int b = 0; b < bodies.size(); ++b)
      if (!is_rigid(b) && !bodies[b].outline.has_anchors() &&
          bodies[b].marker_moves.size() != bodies[b].outline.n_markers())
        {
          compute_marker_moves();
          break;
        }
    const double       dt   = clock.step_size();
    const double       time = clock.time();
    const unsigned int step = clock.step();
    using P                 = PointProperty<dim>;

    // End-of-step nodal accelerations and velocities.
    std::vector<Vector<double>> new_acceleration(bodies.size());
    for_each_index(bodies.size(), [&](const unsigned int b) {
      BodyField<dim> &field = bodies[b].field;
      for (const double u : field.displacement)
        AssertThrow(std::isfinite(u),
                    clock.failure(0,
                                  "the nodal displacement of body " +
                                    std::to_string(b) +
                                    " is not a finite number."));
      Vector<double> &a = new_acceleration[b];
      a.reinit(field.displacement.size());
      for (unsigned int i = 0; i < a.size(); ++i)
        a[i] = Newmark::end_acceleration(dt,
                                         field.displacement[i],
                                         field.velocity[i],
                                         field.acceleration[i]);
    });
    rigid_grid_to_particles();

    auto &pool = particle_handler.get_property_pool();
    for_each_index(bodies.size(), [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      const BodyField<dim> &field = bodies[b].field;
      const Vector<double> &an    = new_acceleration[b];
      for (const unsigned int p : body_points[b])
        {
          const PointCache<dim> &c     = cache[p];
          auto                   props = pool.get_properties(p);

          Tensor<1, dim> a, dv, u, impulse;
          Tensor<2, dim> grad_u;
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            {
              const unsigned int k = c.nodes[v];
              for (unsigned int d = 0; d < dim; ++d)
                {
                  const unsigned int i = k * dim + d;
                  a[d] += c.values[v] * an[i];
                  dv[d] += c.values[v] * (field.acceleration[i] + an[i]);
                  impulse[d] += c.values[v] * field.impulse_velocity[i];
                  u[d] += c.values[v] * field.displacement[i];
                  for (unsigned int e = 0; e < dim; ++e)
                    grad_u[d][e] += field.displacement[i] * c.gradients[v][e];
                }
            }

          const MaterialState<dim>      state = point_state(props, grad_u);
          const SymmetricTensor<2, dim> stress =
            parameters.bodies[b].material->stress(state);

          Tensor<2, dim> F = (unit_symmetric_tensor<dim>() + grad_u) *
                             state.old_deformation_gradient;
          const double J = determinant(F);
          AssertThrow(
            J > 0 && std::isfinite(J),
            clock.failure(0,
                          "a material point of body " + std::to_string(b) +
                            " was inverted (det F = " + format_number(J) +
                            "). Reduce 'Time/Time step' or refine "
                            "'Grid/Cell size'."));

          for (unsigned int d = 0; d < dim; ++d)
            {
              props[P::acceleration + d] = a[d];
              props[P::velocity + d] +=
                impulse[d] + Newmark::velocity_change(dt, dv[d]);
              for (unsigned int e = 0; e < dim; ++e)
                props[P::deformation_gradient + d * dim + e] = F[d][e];
            }
          for (unsigned int k = 0;
               k < SymmetricTensor<2, dim>::n_independent_components;
               ++k)
            props[P::stress + k] = stress.access_raw_entry(k);
          props[P::volume] = J * props[P::initial_volume];
          pool.set_location(p, pool.get_location(p) + u);
        }
    });
    particle_handler.sort_particles_into_subdomains_and_cells();
    AssertThrow(particle_handler.n_global_particles() == n_initial_particles,
                ExcMessage(
                  "In step " + std::to_string(step + 1) +
                  " (t = " + format_number(time + dt) +
                  ") material points left the grid: a body reached the "
                  "edge of the background grid. Enlarge the grid ('Grid/"
                  "Lower corner', 'Grid/Upper corner') or add walls."));

    // Move the outlines with the displacement of their bodies.
    const double h = grid.cell_size();
    move_anchored_outlines();
    for_each_index(bodies.size(), [&](const unsigned int b) {
      if (!is_rigid(b) && !bodies[b].outline.has_anchors())
        {
          // The moves of the converged step (compute_marker_moves()).
          auto &markers = bodies[b].outline.markers();
          AssertDimension(bodies[b].marker_moves.size(), markers.size());
          for (unsigned int i = 0; i < markers.size(); ++i)
            markers[i] += bodies[b].marker_moves[i];
          bodies[b].outline.refine(2 * parameters.contact.outline_spacing * h);
          bodies[b].marker_moves.clear();
        }

      // Keep the end-of-step nodal velocity for the output.
      BodyField<dim> &field = bodies[b].field;
      for (unsigned int i = 0; i < field.velocity.size(); ++i)
        field.velocity[i] =
          Newmark::end_velocity(dt, field.displacement[i], field.velocity[i]);
      field.acceleration = new_acceleration[b];
    });
  }



  template <int dim>
  void
  BodySystem<dim>::move_anchored_outlines()
  {
    using P = PointProperty<dim>;
    // Slots of the anchor points in the order of their ids, the same on
    // every rank; slot[id] for the ids up to the largest anchor's.
    std::vector<types::particle_index> ids;
    for (const auto &body : bodies)
      if (body.outline.has_anchors())
        ids.insert(ids.end(),
                   body.outline.anchors().begin(),
                   body.outline.anchors().end());
    if (ids.empty())
      return;
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    const unsigned int        n = ids.size();
    std::vector<unsigned int> slot(ids.back() + 1,
                                   numbers::invalid_unsigned_int);
    for (unsigned int k = 0; k < n; ++k)
      slot[ids[k]] = k;

    // Location and deformation gradient of each anchor, from its owner.
    constexpr unsigned int width = dim + dim * dim;
    std::vector<double>    local(n * width, 0.), state(n * width, 0.);
    for (const auto &particle : particle_handler)
      {
        const types::particle_index id = particle.get_id();
        if (id >= slot.size() || slot[id] == numbers::invalid_unsigned_int)
          continue;
        const auto props = particle.get_properties();
        double    *s     = &local[slot[id] * width];
        for (unsigned int d = 0; d < dim; ++d)
          s[d] = particle.get_location()[d];
        for (unsigned int k = 0; k < dim * dim; ++k)
          s[dim + k] = props[P::deformation_gradient + k];
      }
    Utilities::MPI::sum(ArrayView<const double>(local.data(), local.size()),
                        mpi_communicator,
                        ArrayView<double>(state.data(), state.size()));
    const auto anchor =
      [&](const types::particle_index id, Point<dim> &x, Tensor<2, dim> &F) {
        Assert(id < slot.size() && slot[id] != numbers::invalid_unsigned_int,
               ExcInternalError());
        const double *s = &state[slot[id] * width];
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = s[d];
        for (unsigned int d = 0; d < dim; ++d)
          for (unsigned int e = 0; e < dim; ++e)
            F[d][e] = s[dim + d * dim + e];
      };

    const double h = grid.cell_size();
    for (auto &body : bodies)
      {
        Outline<dim> &outline = body.outline;
        if (!outline.has_anchors())
          continue;
        Point<dim>     x;
        Tensor<2, dim> F;
        for (unsigned int i = 0; i < outline.n_markers(); ++i)
          {
            anchor(outline.anchors()[i], x, F);
            outline.markers()[i] = x + F * outline.offsets()[i];
          }
        outline.refine(2 * parameters.contact.outline_spacing * h);
        // Inserted markers: their offset in the anchor's initial frame.
        for (unsigned int i = 0; i < outline.n_markers(); ++i)
          if (!std::isfinite(outline.offsets()[i][0]))
            {
              anchor(outline.anchors()[i], x, F);
              outline.offsets()[i] = invert(F) * (outline.markers()[i] - x);
            }
      }
  }



  template class BodySystem<2>;
  template class BodySystem<3>;
} // namespace mpmcd
