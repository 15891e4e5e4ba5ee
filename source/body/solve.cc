#include <mpmcd/base/utilities.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/time_integration/newmark.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpmcd
{
  template <int dim>
  bool
  BodySystem<dim>::solves_on_threads() const
  {
    return parameters.solver.linear_solver != LinearSolver::cg_amg;
  }



  template <int dim>
  void
  BodySystem<dim>::solve_linear(const unsigned int    b,
                                const Vector<double> &f,
                                Vector<double>       &x) const
  {
    const BodyField<dim> &field = bodies[b].field;
    Assert(field.factorised, ExcInternalError());
    x.reinit(f.size());
    if (f.size() == 0)
      return;
    if (is_rigid(b))
      {
        rigid_solve(b, f, x);
        return;
      }
    if (bodies[b].owner != this_rank)
      return;

    if (field.band)
      field.band->vmult(x, f);
    else if (field.cholmod)
      field.cholmod->vmult(x, f);
    else if (field.direct)
      {
        const std::lock_guard<std::mutex> lock(blas_mutex());
        field.direct->vmult(x, f);
      }
    else
      {
        ReductionControl control(
          10000, 1e-300, parameters.solver.linear_tolerance, false, false);
        SolverCG<Vector<double>> cg(control);
        cg.solve(*field.matrix, x, f, *field.amg);
      }
  }



  template <int dim>
  void
  BodySystem<dim>::reduce_over_owners(std::vector<Vector<double>> &x) const
  {
    if (Utilities::MPI::n_mpi_processes(mpi_communicator) == 1)
      return;
    std::vector<double> values;
    for (unsigned int b = 0; b < x.size(); ++b)
      if (!is_rigid(b))
        values.insert(values.end(), x[b].begin(), x[b].end());
    if (values.empty())
      return;
    Utilities::MPI::sum(ArrayView<const double>(values.data(), values.size()),
                        mpi_communicator,
                        ArrayView<double>(values.data(), values.size()));
    std::size_t k = 0;
    for (unsigned int b = 0; b < x.size(); ++b)
      if (!is_rigid(b))
        for (auto &v : x[b])
          v = values[k++];
  }



  template <int dim>
  std::vector<Vector<double>>
  BodySystem<dim>::velocity_response(const std::vector<Vector<double>> &f) const
  {
    const double                dt = clock.step_size();
    std::vector<Vector<double>> v(f.size());
    for_each_index(
      f.size(),
      [&](const unsigned int b) { solve_linear(b, f[b], v[b]); },
      solves_on_threads());
    reduce_over_owners(v);
    for (auto &vb : v)
      vb *= Newmark::velocity_factor(dt);
    return v;
  }



  template <int dim>
  double
  BodySystem<dim>::smallest_step_jacobian() const
  {
    // Per body (a non-finite determinant counts as -1), then the smallest.
    std::vector<double> smallest(bodies.size(),
                                 std::numeric_limits<double>::max());
    for_each_index(bodies.size(), [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      const BodyField<dim> &field = bodies[b].field;
      double               &J     = smallest[b];
      for (const unsigned int p : body_points[b])
        {
          const PointCache<dim> &c = cache[p];
          Tensor<2, dim>         F = unit_symmetric_tensor<dim>();
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            for (unsigned int d = 0; d < dim; ++d)
              {
                const double u = field.displacement[c.nodes[v] * dim + d];
                for (unsigned int e = 0; e < dim; ++e)
                  F[d][e] += u * c.gradients[v][e];
              }
          const double det = determinant(F);
          J                = std::isfinite(det) ? std::min(J, det) : -1;
        }
    });
    double J = std::numeric_limits<double>::max();
    for (const double x : smallest)
      J = std::min(J, x);
    return Utilities::MPI::min(J, mpi_communicator);
  }



  template <int dim>
  std::vector<std::pair<double, double>>
  BodySystem<dim>::jacobian_ranges() const
  {
    using P = PointProperty<dim>;
    // Per body the smallest det F and the negated largest, reduced by one
    // minimum; a non-finite determinant counts as an inverted point.
    const double        huge = std::numeric_limits<double>::max();
    std::vector<double> local(2 * bodies.size(), huge);
    auto               &pool = particle_handler.get_property_pool();
    for_each_index(bodies.size(), [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      const BodyField<dim> &field    = bodies[b].field;
      double               &smallest = local[2 * b];
      double               &largest  = local[2 * b + 1];
      for (const unsigned int p : body_points[b])
        {
          const PointCache<dim> &c     = cache[p];
          const auto             props = pool.get_properties(p);
          Tensor<2, dim>         step  = unit_symmetric_tensor<dim>();
          Tensor<2, dim>         F_old;
          for (unsigned int d = 0; d < dim; ++d)
            for (unsigned int e = 0; e < dim; ++e)
              F_old[d][e] = props[P::deformation_gradient + d * dim + e];
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            for (unsigned int d = 0; d < dim; ++d)
              {
                const double u = field.displacement[c.nodes[v] * dim + d];
                for (unsigned int e = 0; e < dim; ++e)
                  step[d][e] += u * c.gradients[v][e];
              }
          const double J = determinant(step * F_old);
          smallest       = std::isfinite(J) ? std::min(smallest, J) : -1;
          largest        = std::isfinite(J) ? std::min(largest, -J) : largest;
        }
    });
    std::vector<double> global(local.size());
    const int           ierr = MPI_Allreduce(local.data(),
                                   global.data(),
                                   local.size(),
                                   MPI_DOUBLE,
                                   MPI_MIN,
                                   mpi_communicator);
    AssertThrowMPI(ierr);
    std::vector<std::pair<double, double>> ranges(bodies.size(), {1., 1.});
    for (unsigned int b = 0; b < bodies.size(); ++b)
      if (global[2 * b] < huge)
        ranges[b] = {global[2 * b], -global[2 * b + 1]};
    return ranges;
  }



  template <int dim>
  double
  BodySystem<dim>::largest_point_displacement() const
  {
    // Per body, then the largest (infinity stays: the order does not
    // matter).
    std::vector<double> per_body(bodies.size(), 0.);
    for_each_index(bodies.size(), [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      const BodyField<dim> &field   = bodies[b].field;
      double               &largest = per_body[b];
      for (const unsigned int p : body_points[b])
        {
          const PointCache<dim> &c = cache[p];
          Tensor<1, dim>         u;
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            for (unsigned int d = 0; d < dim; ++d)
              u[d] += c.values[v] * field.displacement[c.nodes[v] * dim + d];
          const double norm = u.norm();
          largest           = std::isfinite(norm) ?
                                std::max(largest, norm) :
                                std::numeric_limits<double>::infinity();
        }
    });
    double largest = 0;
    for (const double x : per_body)
      largest = std::max(largest, x);
    return Utilities::MPI::max(largest, mpi_communicator);
  }



  template <int dim>
  std::pair<unsigned int, double>
  BodySystem<dim>::compute_marker_moves()
  {
    // The outlines are moved on every rank alike: no exchange.
    // The moves body by body on threads, the largest in one pass after.
    for_each_index(bodies.size(), [&](const unsigned int b) {
      bodies[b].marker_moves.clear();
      if (is_rigid(b) || bodies[b].outline.has_anchors())
        return;
      std::vector<std::pair<unsigned int, double>> weights;
      const Vector<double> &u = bodies[b].field.displacement;
      for (const auto &marker : bodies[b].outline.markers())
        {
          interpolation_weights(b, marker, weights);
          Tensor<1, dim> v;
          for (const auto &[k, w] : weights)
            for (unsigned int d = 0; d < dim; ++d)
              v[d] += w * u[k * dim + d];
          bodies[b].marker_moves.push_back(v);
        }
    });
    std::pair<unsigned int, double> largest(0, 0.);
    for (unsigned int b = 0; b < bodies.size(); ++b)
      for (const auto &v : bodies[b].marker_moves)
        {
          const double norm = v.norm();
          if (!(norm <= largest.second))
            largest = {b,
                       std::isfinite(norm) ?
                         norm :
                         std::numeric_limits<double>::infinity()};
        }
    return largest;
  }



  template <int dim>
  void
  BodySystem<dim>::compliance_block(const unsigned int                 b,
                                    const std::vector<Vector<double>> &h,
                                    double *values) const
  {
    // With a Cholesky factor K = L L^T (CHOLMOD's: P K P^T = L L^T),
    // G = (L^{-1} P H)^T (L^{-1} P H): one forward solve per direction.
    // Otherwise h_i . K^{-1} h_j.
    const unsigned int          m       = h.size();
    const unsigned int          nd      = bodies[b].field.dofs.n_dofs();
    const BandCholesky         *band    = bodies[b].field.band.get();
    const SparseCholesky       *cholmod = bodies[b].field.cholmod.get();
    std::vector<Vector<double>> x(m);
    std::vector<unsigned int>   first(m, 0);
    for (unsigned int j = 0; j < m; ++j)
      if (band != nullptr)
        first[j] = band->forward_solve(x[j], h[j]);
      else if (cholmod != nullptr)
        cholmod->forward_solve(x[j], h[j]);
      else
        solve_linear(b, h[j], x[j]);
    for (unsigned int j = 0; j < m; ++j)
      for (unsigned int i = 0; i < m; ++i)
        {
          double value = 0;
          if (band != nullptr || cholmod != nullptr)
            {
              if (i < j)
                value = values[j * m + i];
              else
                for (unsigned int k = std::max(first[i], first[j]); k < nd; ++k)
                  value += x[i][k] * x[j][k];
            }
          else
            value = h[i] * x[j];
          values[i * m + j] = value;
        }
  }



  template <int dim>
  void
  BodySystem<dim>::compliance_columns(
    const unsigned int                                               b,
    const std::vector<std::vector<std::pair<unsigned int, double>>> &rows,
    const std::vector<std::vector<std::pair<unsigned int, double>>> &columns,
    double *values) const
  {
    const unsigned int m = rows.size(), m_new = columns.size();
    unsigned int       lowest = bodies[b].field.dofs.n_dofs();
    for (unsigned int i = 0; i < m; ++i)
      for (const auto &[dof, value] : rows[i])
        lowest = std::min(lowest, dof);
    // Only the entries of x_j at the rows' dofs are needed: the back
    // substitution of a band factor stops at the lowest of them. The band's
    // substitutions run four columns at a time.
    const BandCholesky           *band  = bodies[b].field.band.get();
    const unsigned int            nd    = bodies[b].field.dofs.n_dofs();
    const unsigned int            block = (band != nullptr ? 4 : 1);
    std::vector<Vector<double>>   x(block, Vector<double>(nd));
    std::vector<Vector<double> *> x_pointers;
    std::vector<unsigned int>     first;
    Vector<double>                f(nd);
    for (unsigned int j0 = 0; j0 < m_new; j0 += block)
      {
        const unsigned int n_j = std::min(block, m_new - j0);
        x_pointers.clear();
        for (unsigned int k = 0; k < n_j; ++k)
          {
            Vector<double> &load = (band != nullptr ? x[k] : f);
            load                 = 0;
            for (const auto &[dof, value] : columns[j0 + k])
              load[dof] += value;
            if (band == nullptr)
              solve_linear(b, f, x[k]);
            x_pointers.push_back(&x[k]);
          }
        if (band != nullptr)
          {
            band->forward_solve(x_pointers, first);
            band->backward_solve(x_pointers, lowest);
          }
        for (unsigned int k = 0; k < n_j; ++k)
          for (unsigned int i = 0; i < m; ++i)
            {
              double value = 0;
              for (const auto &[dof, w] : rows[i])
                value += w * x[k][dof];
              values[i * m_new + j0 + k] = value;
            }
      }
  }



  template <int dim>
  void
  BodySystem<dim>::add_impact_compliance(const ContactSet<dim>  &contacts,
                                         ContactCompliance<dim> &W) const
  {
    // The instantaneous compliance W = H M^-1 H^T of the lumped masses: the
    // contacts couple where they share a node of a body. The sides of the
    // contacts by node (stable: in the order of the contacts at each), and
    // the terms of W in that order.
    struct Side
    {
      unsigned int body, node, contact;
      double       weight;
    };
    std::vector<Side> sides;
    contacts.for_each_side(
      [&](const unsigned int                                  c,
          const unsigned int                                  b,
          const double                                        sign,
          const std::vector<std::pair<unsigned int, double>> &nodes) {
        if (!is_rigid(b))
          for (const auto &[k, w] : nodes)
            sides.push_back({b, k, c, sign * w});
      });
    std::stable_sort(sides.begin(),
                     sides.end(),
                     [](const Side &a, const Side &b) {
                       return a.body < b.body ||
                              (a.body == b.body && a.node < b.node);
                     });
    std::vector<typename ContactCompliance<dim>::Term> terms;
    for (auto first = sides.begin(); first != sides.end();)
      {
        auto last = first;
        while (last != sides.end() && last->body == first->body &&
               last->node == first->node)
          ++last;
        const double m = bodies[first->body].field.mass[first->node * dim];
        if (m > 0)
          for (auto s = first; s != last; ++s)
            for (auto s2 = first; s2 != last; ++s2)
              for (unsigned int r = 0; r < dim; ++r)
                for (unsigned int r2 = 0; r2 < dim; ++r2)
                  {
                    const unsigned int c = s->contact, c2 = s2->contact;
                    if ((r > 0 && contacts[c].friction == 0) ||
                        (r2 > 0 && contacts[c2].friction == 0))
                      continue;
                    terms.push_back({c2,
                                     c,
                                     dim * r + r2,
                                     s->weight * s2->weight *
                                       (contacts[c].direction(r) *
                                        contacts[c2].direction(r2)) /
                                       m});
                  }
        first = last;
      }
    W.add_terms(terms);
    add_rigid_impact_compliance(contacts, W);
  }



  template <int dim>
  void
  BodySystem<dim>::apply_impulses(const ContactSet<dim> &contacts,
                                  const Vector<double>  &impulses)
  {
    // The impulses change the nodal velocities at the start of the step.
    for_each_index(bodies.size(), [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      BodyField<dim> &field = bodies[b].field;
      Vector<double>  nodal;
      contacts.nodal_forces(b, field.dofs.n_dofs(), impulses, nodal);
      for (unsigned int i = 0; i < nodal.size(); ++i)
        if (field.mass[i] > 0)
          field.impulse_velocity[i] = nodal[i] / field.mass[i];
      field.velocity += field.impulse_velocity;
    });
    apply_rigid_impulses(contacts, impulses);
  }



  template <int dim>
  void
  BodySystem<dim>::solve_free(std::vector<Vector<double>> &free_increment) const
  {
    for_each_index(
      bodies.size(),
      [&](const unsigned int b) {
        solve_linear(b, bodies[b].field.residual, free_increment[b]);
      },
      solves_on_threads());
    reduce_over_owners(free_increment);
  }



  template <int dim>
  std::vector<Vector<double>>
  BodySystem<dim>::end_velocities(
    const std::vector<Vector<double>> &increment) const
  {
    const double                dt = clock.step_size();
    std::vector<Vector<double>> v(bodies.size());
    for_each_index(bodies.size(), [&](const unsigned int b) {
      const BodyField<dim> &field = bodies[b].field;
      v[b].reinit(field.displacement.size());
      for (unsigned int i = 0; i < v[b].size(); ++i)
        v[b][i] = Newmark::end_velocity(dt,
                                        field.displacement[i] + increment[b][i],
                                        field.velocity[i]);
    });
    return v;
  }



  template <int dim>
  void
  BodySystem<dim>::set_contact_forces(const ContactSet<dim> &contacts,
                                      const bool             none)
  {
    for_each_index(bodies.size(), [&](const unsigned int b) {
      bodies[b].field.contact_force = 0;
      if (!none)
        contacts.nodal_forces(b,
                              bodies[b].field.dofs.n_dofs(),
                              contacts.forces(),
                              bodies[b].field.contact_force);
    });
  }



  template <int dim>
  typename BodySystem<dim>::IncrementNorms
  BodySystem<dim>::correct(const std::vector<Vector<double>> &free_increment,
                           const bool                         without_contacts,
                           std::vector<Vector<double>>       &increment)
  {
    const unsigned int          nb = bodies.size();
    std::vector<Vector<double>> correction(nb);
    for_each_index(
      nb,
      [&](const unsigned int b) {
        if (!without_contacts && bodies[b].field.contact_force.l2_norm() > 0)
          solve_linear(b, bodies[b].field.contact_force, correction[b]);
        else
          correction[b].reinit(bodies[b].field.contact_force.size());
      },
      solves_on_threads());
    if (!without_contacts)
      reduce_over_owners(correction);
    // The norms per body, summed in the order of the bodies; the energy in
    // one running sum, as it always was.
    std::vector<std::pair<double, double>> squares(nb);
    for_each_index(nb, [&](const unsigned int b) {
      BodyField<dim> &field = bodies[b].field;
      increment[b]          = free_increment[b];
      if (!without_contacts)
        increment[b] += correction[b];
      field.displacement += increment[b];
      squares[b] = {increment[b].norm_sqr(), field.displacement.norm_sqr()};
    });
    IncrementNorms norms;
    for (unsigned int b = 0; b < nb; ++b)
      {
        const BodyField<dim> &field = bodies[b].field;
        norms.increment_square += squares[b].first;
        norms.displacement_square += squares[b].second;
        for (unsigned int i = 0; i < increment[b].size(); ++i)
          norms.energy +=
            increment[b][i] * (field.residual[i] + field.contact_force[i]);
      }
    return norms;
  }



  template <int dim>
  void
  BodySystem<dim>::add_to_displacements(
    const double                       factor,
    const std::vector<Vector<double>> &increment)
  {
    for (unsigned int b = 0; b < bodies.size(); ++b)
      bodies[b].field.displacement.add(factor, increment[b]);
  }


  template class BodySystem<2>;
  template class BodySystem<3>;
} // namespace mpmcd
