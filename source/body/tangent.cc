#include <mpmcd/base/exact_sum.h>
#include <mpmcd/base/exceptions.h>
#include <mpmcd/base/utilities.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/time_integration/newmark.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <cmath>

namespace mpmcd
{
  namespace
  {
    /**
     * The one tangent kernel: the material stiffness of a point of volume
     * @p V and step tangent @p C between its nodes a = order[p] and
     * b = order[q], K_ab,ik = V sum_jl g_a,j C_ijkl g_b,l, through
     * T = g_a . C. Row (p, i) and column (q, k) are at
     * (p dim + i) n + q dim + k of @p K, with n = c.n_nodes dim.
     */
    template <int dim>
    void
    point_stiffness(const PointCache<dim> &c,
                    const unsigned int    *order,
                    const Tensor<4, dim>  &C,
                    const double           V,
                    double                *K)
    {
      const unsigned int n = c.n_nodes * dim;
      for (unsigned int p = 0; p < c.n_nodes; ++p)
        {
          const Tensor<1, dim> &ga = c.gradients[order[p]];
          Tensor<3, dim>        T;
          for (unsigned int i = 0; i < dim; ++i)
            for (unsigned int j = 0; j < dim; ++j)
              for (unsigned int k = 0; k < dim; ++k)
                for (unsigned int l = 0; l < dim; ++l)
                  T[i][k][l] += ga[j] * C[i][j][k][l];
          for (unsigned int i = 0; i < dim; ++i)
            for (unsigned int q = 0; q < c.n_nodes; ++q)
              {
                const Tensor<1, dim> &gb = c.gradients[order[q]];
                for (unsigned int k = 0; k < dim; ++k)
                  K[(p * dim + i) * n + q * dim + k] = V * (T[i][k] * gb);
              }
        }
    }



    /**
     * The scratch arrays of one point's stiffness: the order of its nodes,
     * its columns and its block.
     */
    template <int dim>
    struct PointScratch
    {
      /** The most nodes a point reaches. */
      static constexpr unsigned int n = BackgroundGrid<dim>::max_support;
      /** The order of the nodes. */
      using Order = std::array<unsigned int, n>;
      /** The columns. */
      using Columns = std::array<types::global_dof_index, n * dim>;
      /** The block. */
      using Block = std::array<double, n * dim * n * dim>;
    };



    /**
     * The order of the nodes of @p c by increasing index into @p order.
     */
    template <int dim>
    void
    sort_nodes(const PointCache<dim> &c, unsigned int *order)
    {
      for (unsigned int v = 0; v < c.n_nodes; ++v)
        {
          unsigned int w = v;
          for (; w > 0 && c.nodes[order[w - 1]] > c.nodes[v]; --w)
            order[w] = order[w - 1];
          order[w] = v;
        }
    }
  } // namespace


  template <int dim>
  void
  BodySystem<dim>::assemble_residual()
  {
    const double dt             = clock.step_size();
    using P                     = PointProperty<dim>;
    const unsigned int        n = bodies.size();
    std::vector<unsigned int> offset(n + 1, 0);
    for (unsigned int b = 0; b < n; ++b)
      offset[b + 1] = offset[b] + bodies[b].field.dofs.n_dofs();

    // The first stresses, then their forces in exact sums (ExactSum), whose
    // bound is the largest V |P| |grad N| over all ranks. A body's points
    // and entries are its own: the bodies on threads.
    const bool          exact = parameters.solver.reproducible_sums;
    auto               &pool  = particle_handler.get_property_pool();
    std::vector<double> largest(n, 0.);
    ExactSum            sum;
    const auto          add_forces = [&](const unsigned int b) {
      const std::size_t base = offset[b];
      for (const unsigned int p : body_points[b])
        {
          const PointCache<dim> &c = cache[p];
          const double           V = pool.get_properties(p)[P::volume];
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            {
              const Tensor<1, dim> f = -V * (c.step_stress * c.gradients[v]);
              for (unsigned int d = 0; d < dim; ++d)
                sum.add(base + c.nodes[v] * dim + d, f[d]);
            }
        }
    };
    if (!exact)
      sum.reinit(offset[n], 0., false);
    for_each_index(n, [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      const BodyField<dim> &field = bodies[b].field;
      for (const unsigned int p : body_points[b])
        {
          PointCache<dim> &c     = cache[p];
          const auto       props = pool.get_properties(p);

          Tensor<2, dim> grad_u;
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            for (unsigned int d = 0; d < dim; ++d)
              {
                const double u = field.displacement[c.nodes[v] * dim + d];
                for (unsigned int e = 0; e < dim; ++e)
                  grad_u[d][e] += u * c.gradients[v][e];
              }
          const MaterialState<dim> state = point_state(props, grad_u);
          c.displacement_gradient        = grad_u;
          const double J_step =
            determinant(unit_symmetric_tensor<dim>() + grad_u);
          const Point<dim> &x = pool.get_location(p);
          AssertThrow(J_step > 0 && std::isfinite(J_step),
                      ExcMessage("a material point of body " +
                                 std::to_string(b) + " at " +
                                 format_number(x[0]) + ", " +
                                 format_number(x[1]) +
                                 " is inverted by the trial displacement "
                                 "(det(I + grad u) = " +
                                 format_number(J_step) +
                                 "). Reduce 'Time/Time step' or refine 'Grid/"
                                 "Cell size'."));
          c.step_stress = parameters.bodies[b].material->step_stress(state);
          if (exact)
            {
              double gradient = 0;
              for (unsigned int v = 0; v < c.n_nodes; ++v)
                gradient = std::max(gradient, c.gradients[v].norm());
              largest[b] =
                std::max(largest[b],
                         props[P::volume] * c.step_stress.norm() * gradient);
            }
        }
      if (!exact)
        add_forces(b);
    });
    if (exact)
      {
        double bound = 0;
        for (const double x : largest)
          bound = std::max(bound, x);
        bound = Utilities::MPI::max(bound, mpi_communicator);
        sum.reinit(offset[n], bound, true);
        for_each_index(n, [&](const unsigned int b) {
          if (!is_rigid(b))
            add_forces(b);
        });
      }
    sum.sum_over_ranks(mpi_communicator);
    std::vector<double> buffer;
    sum.values(buffer);

    for (unsigned int b = 0; b < n; ++b)
      if (is_rigid(b))
        assemble_rigid_residual(b);
    for_each_index(n, [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      BodyField<dim> &field = bodies[b].field;
      for (unsigned int i = 0; i < field.residual.size(); ++i)
        {
          const double a_new = Newmark::end_acceleration(dt,
                                                         field.displacement[i],
                                                         field.velocity[i],
                                                         field.acceleration[i]);
          field.residual[i]  = buffer[offset[b] + i] + field.external_force[i] -
                              field.mass[i] * a_new;
        }
    });
  }



  template <int dim>
  unsigned int
  BodySystem<dim>::assemble_and_factorise()
  {
    const double       dt   = clock.step_size();
    const unsigned int step = clock.step();
    using P                 = PointProperty<dim>;
    const unsigned int reach =
      parameters.grid.shape_functions == ShapeFunctions::gimp ? 2 : 1;
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);

    // A body's tangent is assembled where its points are and summed on its
    // owner; every rank builds the pattern of a body whose points are on
    // several ranks, so that all take part in the one exchange. The pattern
    // is kept while the body's nodes are (setup_body_dofs() drops it when
    // they change); only bodies without a factorisation are assembled.
    unsigned int n_renewed = 0;
    for (const auto &body : bodies)
      n_renewed += body.field.factorised ? 0 : 1;
    // The factorisations with Trilinos' AMG stay on one thread.
    const bool threads =
      parameters.solver.linear_solver != LinearSolver::cg_amg;
    for_each_index(
      bodies.size(),
      [&](const unsigned int b) {
        BodyField<dim> &field = bodies[b].field;
        if (field.factorised)
          return;
        field.band.reset();
        field.cholmod.reset();
        field.direct.reset();
        field.amg.reset();
        field.amg_matrix.reset();
        if (!bodies[b].split && bodies[b].owner != rank)
          return;
        if (field.matrix)
          {
            *field.matrix = 0;
            return;
          }
        DynamicSparsityPattern dsp(field.dofs.n_dofs());
        field.dofs.make_sparsity_pattern(grid, dsp, reach);
        field.sparsity = std::make_unique<SparsityPattern>();
        field.sparsity->copy_from(dsp);
        field.half_bandwidth = field.sparsity->bandwidth();
        field.matrix = std::make_unique<SparseMatrix<double>>(*field.sparsity);
      },
      threads);

    if (parameters.solver.reproducible_sums)
      assemble_tangents_exactly();
    else
      assemble_tangents();

    for_each_index(
      bodies.size(),
      [&](const unsigned int b) {
        BodyField<dim> &field = bodies[b].field;
        if (field.factorised)
          return;
        field.factorised      = true;
        field.factorised_dt   = dt;
        field.factorised_step = step;
        if (bodies[b].owner != rank)
          return;
        for (unsigned int i = 0; i < field.dofs.n_dofs(); ++i)
          field.matrix->add(i, i, Newmark::mass_factor(dt) * field.mass[i]);
        if (parameters.solver.tangent_update == TangentUpdate::when_needed)
          {
            field.factorised_mass = field.mass;
            field.factorised_diagonal.reinit(field.mass.size());
            for (unsigned int i = 0; i < field.mass.size(); ++i)
              field.factorised_diagonal[i] = field.matrix->diag_element(i);
          }

        if (field.dofs.n_dofs() == 0)
          ;
        else if (parameters.solver.linear_solver != LinearSolver::cg_amg)
          {
            // For a symmetric positive definite tangent a band Cholesky
            // while n kd^2 <= 4e8, CHOLMOD above, where it factorises as
            // fast and solves faster (tests/performance/factorisation.cc);
            // sparse LU otherwise.
            const double n    = field.dofs.n_dofs();
            const double kd   = field.half_bandwidth;
            const bool   band = n * (kd + 1) * (kd + 1) <= 4e8;
            if (parameters.solver.linear_solver == LinearSolver::direct && band)
              {
                field.band = std::make_unique<BandCholesky>();
                if (!field.band->factorize(
                      *field.matrix,
                      field.half_bandwidth,
                      parameters.solver.band_factorisation ==
                        BandFactorisation::lapack))
                  field.band.reset();
              }
            if (parameters.solver.linear_solver == LinearSolver::direct &&
                !band)
              {
                field.cholmod = std::make_unique<SparseCholesky>();
                if (!field.cholmod->factorize(*field.matrix))
                  field.cholmod.reset();
              }
            if (!field.band && !field.cholmod)
              {
                field.direct = std::make_unique<SparseDirectUMFPACK>();
                const std::lock_guard<std::mutex> lock(blas_mutex());
                field.direct->initialize(*field.matrix);
              }
          }
        else
          {
            field.amg_matrix =
              std::make_unique<TrilinosWrappers::SparseMatrix>();
            field.amg_matrix->reinit(*field.matrix);
            field.amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
            TrilinosWrappers::PreconditionAMG::AdditionalData data;
            data.elliptic              = true;
            data.higher_order_elements = false;
            data.smoother_sweeps       = 2;
            data.aggregation_threshold = 0.02;
            field.amg->initialize(*field.amg_matrix, data);
          }
      },
      threads);
    n_factorisations += n_renewed;
    return n_renewed;
  }



  template <int dim>
  void
  BodySystem<dim>::assemble_tangents()
  {
    using P = PointProperty<dim>;
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    using Scratch = PointScratch<dim>;
    auto &pool    = particle_handler.get_property_pool();
    // Each body into its own matrix: the bodies on threads.
    for_each_index(bodies.size(), [&](const unsigned int b) {
      BodyField<dim> &field = bodies[b].field;
      if (field.factorised)
        return;
      typename Scratch::Order   order;
      typename Scratch::Columns columns;
      typename Scratch::Block   K;
      for (const unsigned int p : body_points[b])
        {
          const PointCache<dim> &c     = cache[p];
          const unsigned int     nc    = c.n_nodes;
          const auto             props = pool.get_properties(p);

          const MaterialState<dim> state =
            point_state(props, c.displacement_gradient);
          const Tensor<4, dim> C =
            parameters.bodies[b].material->step_tangent(state);
          const double V = props[P::volume];

          // The point's nodes in increasing order, so that each row goes
          // into the matrix by a merge with its sorted columns.
          sort_nodes(c, order.data());
          for (unsigned int q = 0; q < nc; ++q)
            for (unsigned int k = 0; k < dim; ++k)
              columns[q * dim + k] = c.nodes[order[q]] * dim + k;

          point_stiffness(c, order.data(), C, V, K.data());
          for (unsigned int r = 0; r < nc * dim; ++r)
            field.matrix->add(columns[r],
                              nc * dim,
                              columns.data(),
                              &K[r * nc * dim],
                              false,
                              true);
        }
    });

    // One exchange of the entries of all tangents split over ranks.
    if (n_ranks > 1)
      {
        std::vector<double> values;
        for (unsigned int b = 0; b < bodies.size(); ++b)
          if (bodies[b].split && !bodies[b].field.factorised)
            for (auto it = bodies[b].field.matrix->begin();
                 it != bodies[b].field.matrix->end();
                 ++it)
              values.push_back(it->value());
        if (!values.empty())
          Utilities::MPI::sum(ArrayView<const double>(values.data(),
                                                      values.size()),
                              mpi_communicator,
                              ArrayView<double>(values.data(), values.size()));
        std::size_t k = 0;
        for (unsigned int b = 0; b < bodies.size(); ++b)
          if (bodies[b].split && !bodies[b].field.factorised)
            {
              BodyField<dim> &field = bodies[b].field;
              if (bodies[b].owner != rank)
                {
                  k += field.sparsity->n_nonzero_elements();
                  continue;
                }
              for (auto it = field.matrix->begin(); it != field.matrix->end();
                   ++it)
                it->value() = values[k++];
            }
      }
  }



  template <int dim>
  void
  BodySystem<dim>::assemble_tangents_exactly()
  {
    using P = PointProperty<dim>;
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    // The entries are exact sums (ExactSum) over the points, in one
    // sum for the bodies split over ranks (the same layout on every rank)
    // and one for the rest, so that a tangent does not depend on how the
    // points are split or ordered. Their bound, the largest V |C| |grad N|^2
    // over all ranks, from the points' tangents C, kept for the second pass.
    const auto assembled_here = [&](const unsigned int b) {
      return !bodies[b].field.factorised &&
             (bodies[b].split || bodies[b].owner == rank);
    };
    std::vector<std::size_t> offset(bodies.size(), 0);
    std::size_t              n_split = 0, n_entries = 0;
    for (const bool split : {true, false})
      for (unsigned int b = 0; b < bodies.size(); ++b)
        if (assembled_here(b) && bodies[b].split == split)
          {
            offset[b] = n_entries;
            n_entries += bodies[b].field.sparsity->n_nonzero_elements();
            if (split)
              n_split = n_entries;
          }

    point_tangents.resize(cache.size());
    double largest = 0;
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (bodies[c.body].field.factorised)
          continue;
        const auto               props = particle.get_properties();
        const MaterialState<dim> state =
          point_state(props, c.displacement_gradient);
        Tensor<4, dim> &C = point_tangents[particle.get_local_index()];
        C = parameters.bodies[c.body].material->step_tangent(state);
        double gradient = 0;
        for (unsigned int v = 0; v < c.n_nodes; ++v)
          gradient = std::max(gradient, c.gradients[v].norm());
        largest =
          std::max(largest, props[P::volume] * C.norm() * gradient * gradient);
      }
    largest = Utilities::MPI::max(largest, mpi_communicator);

    ExactSum split_sum, local_sum;
    split_sum.reinit(n_split, largest);
    local_sum.reinit(n_entries - n_split, largest);

    constexpr unsigned int max_support = BackgroundGrid<dim>::max_support;
    std::array<types::global_dof_index, max_support * dim>    columns;
    std::array<double, max_support * dim * max_support * dim> K;
    std::array<unsigned int, max_support>                     identity;
    for (unsigned int v = 0; v < max_support; ++v)
      identity[v] = v;
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (bodies[c.body].field.factorised)
          continue;
        const unsigned int     nc       = c.n_nodes;
        const BodyField<dim>  &field    = bodies[c.body].field;
        const SparsityPattern &sparsity = *field.sparsity;
        const Tensor<4, dim>  &C = point_tangents[particle.get_local_index()];
        const double           V = particle.get_properties()[P::volume];
        const bool             split = bodies[c.body].split;
        ExactSum              &sum   = split ? split_sum : local_sum;
        const std::size_t      start = offset[c.body] - (split ? 0 : n_split);

        for (unsigned int q = 0; q < nc; ++q)
          for (unsigned int k = 0; k < dim; ++k)
            columns[q * dim + k] = c.nodes[q] * dim + k;

        // C has major symmetry, so K is symmetric: only the entries on and
        // above the diagonal are summed, and mirrored below.
        point_stiffness(c, identity.data(), C, V, K.data());
        for (unsigned int p = 0; p < nc; ++p)
          for (unsigned int q = p; q < nc; ++q)
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int k = (q == p ? i : 0); k < dim; ++k)
                {
                  const auto row = columns[p * dim + i],
                             col = columns[q * dim + k];
                  sum.add(start +
                            sparsity(std::min(row, col), std::max(row, col)),
                          K[(p * dim + i) * nc * dim + q * dim + k]);
                }
      }
    split_sum.sum_over_ranks(mpi_communicator);

    // The owners' matrices from the sums.
    for (unsigned int b = 0; b < bodies.size(); ++b)
      if (assembled_here(b) && bodies[b].owner == rank)
        {
          const bool             split    = bodies[b].split;
          const ExactSum        &sum      = split ? split_sum : local_sum;
          const std::size_t      start    = offset[b] - (split ? 0 : n_split);
          const SparsityPattern &sparsity = *bodies[b].field.sparsity;
          for (auto it = bodies[b].field.matrix->begin();
               it != bodies[b].field.matrix->end();
               ++it)
            it->value() =
              sum.value(start + (it->row() <= it->column() ?
                                   it->global_index() :
                                   sparsity(it->column(), it->row())));
        }
  }



  template <int dim>
  MaterialState<dim>
  BodySystem<dim>::point_state(const ArrayView<const double> &props,
                               const Tensor<2, dim>          &grad_u) const
  {
    using P = PointProperty<dim>;
    MaterialState<dim> state;
    state.displacement_gradient = grad_u;
    for (unsigned int k = 0;
         k < SymmetricTensor<2, dim>::n_independent_components;
         ++k)
      state.old_stress.access_raw_entry(k) = props[P::stress + k];
    for (unsigned int d = 0; d < dim; ++d)
      for (unsigned int e = 0; e < dim; ++e)
        state.old_deformation_gradient[d][e] =
          props[P::deformation_gradient + d * dim + e];
    return state;
  }



  template <int dim>
  double
  BodySystem<dim>::mass_drift(const unsigned int b) const
  {
    const double          dt    = clock.step_size();
    const BodyField<dim> &field = bodies[b].field;
    if (field.factorised_mass.size() != field.mass.size())
      return std::numeric_limits<double>::infinity();
    double drift = 0;
    for (unsigned int i = 0; i < field.mass.size(); ++i)
      drift = std::max(drift,
                       Newmark::mass_factor(dt) *
                         std::abs(field.mass[i] - field.factorised_mass[i]) /
                         field.factorised_diagonal[i]);
    return drift;
  }



  template class BodySystem<2>;
  template class BodySystem<3>;
} // namespace mpmcd
