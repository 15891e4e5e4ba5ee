#include <mpmcd/base/exact_sum.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace mpmcd
{

  template <int dim>
  void
  Simulator<dim>::solve_time_step()
  {
    const unsigned int nb = fields.size();

    // Predictor: constant acceleration over the step.
    for (auto &field : fields)
      for (unsigned int i = 0; i < field.displacement.size(); ++i)
        field.displacement[i] =
          dt * field.velocity[i] + dt * dt / 4 * field.acceleration[i];

    bool tangent_constant = true;
    for (const auto &body : parameters.bodies)
      tangent_constant = tangent_constant &&
                         (body.rigid || body.material->tangent_is_constant());

    // Warm start from the previous step's forces.
    contact_forces.reinit(2 * contacts.size());
    for (unsigned int c = 0; c < contacts.size(); ++c)
      {
        const auto it = previous_forces.find(contacts[c].key);
        if (it != previous_forces.end())
          {
            contact_forces[2 * c]     = it->second.first;
            contact_forces[2 * c + 1] = it->second.second;
          }
      }

    newton_halvings = 0;
    monitor.reset(parameters.displacement_tolerance,
                  parameters.energy_tolerance);
    std::vector<Vector<double>> free_increment(nb), increment(nb);
    bool                        converged                    = false;
    unsigned int                n_unconverged_contact_solves = 0;
    for (unsigned int k = 1; k <= parameters.max_newton_iterations; ++k)
      {
        // A full Newton increment of a finite-strain body can invert a
        // point far from the solution; then it is halved (a backtracking
        // line search on det(I + grad u) > 0), at most 10 times.
        if (k == 1 && !tangent_constant)
          AssertThrow(smallest_step_jacobian() > 0,
                      ExcMessage(failure_message(
                        0,
                        "the predicted displacement inverts a "
                        "material point. Reduce 'Time/Time step'.")));
        if (k > 1 && !tangent_constant)
          {
            double       J          = smallest_step_jacobian();
            double       alpha      = 1;
            unsigned int n_halvings = 0;
            for (; !(J > 0) && n_halvings < 10; ++n_halvings)
              {
                alpha *= 0.5;
                for (unsigned int b = 0; b < nb; ++b)
                  fields[b].displacement.add(-alpha, increment[b]);
                J = smallest_step_jacobian();
              }
            newton_halvings += n_halvings;
            AssertThrow(J > 0,
                        ExcMessage(failure_message(
                          k,
                          "the increment inverts a material point even "
                          "when cut to 1/1024 (smallest det(I + grad u) = " +
                            format_number(J) +
                            "). Reduce 'Time/Time step' or refine "
                            "'Grid/Cell size'.\nResidual history:\n" +
                            monitor.history())));
          }
        // Which tangents to renew: at the first iteration those without a
        // factorisation (all but the kept ones); later every one in Newton's
        // method; with 'when needed' at the third iteration those kept from
        // an earlier step, from the fourth all (of a non-constant tangent).
        const std::string &update = parameters.tangent_update;
        // A kept tangent whose mass term has drifted by more than
        // 'Solver/Tangent drift' of its diagonal anywhere is renewed.
        // (The owners know the diagonal: one exchange of the maxima.)
        if (k == 1 && update == "when needed")
          {
            std::vector<double> drift(nb, 0.);
            for (unsigned int b = 0; b < nb; ++b)
              if (fields[b].factorised && !is_rigid(b) &&
                  fields[b].factorised_step != step &&
                  owner_rank[b] ==
                    Utilities::MPI::this_mpi_process(mpi_communicator))
                drift[b] = mass_drift(b);
            Utilities::MPI::max(drift, mpi_communicator, drift);
            for (unsigned int b = 0; b < nb; ++b)
              if (drift[b] > parameters.tangent_drift)
                fields[b].factorised = false;
          }
        if (k > 1)
          for (unsigned int b = 0; b < nb; ++b)
            if (!is_rigid(b) &&
                ((update == "every iteration" && !tangent_constant) ||
                 (update == "when needed" && k == 3 &&
                  fields[b].factorised_step != step) ||
                 (update == "when needed" && k >= 4 && !tangent_constant)))
              fields[b].factorised = false;
        unsigned int n_renewed = 0;
        try
          {
            TimerOutput::Scope t(*timer, "3 assembly and factorisation");
            assemble_residual();
            n_renewed = assemble_and_factorise_tangent();
          }
        catch (const ExceptionBase &e)
          {
            AssertThrow(false,
                        ExcMessage(failure_message(k,
                                                   error_message(e) +
                                                     "\nResidual history:\n" +
                                                     monitor.history())));
          }
        // G follows the factorisations; 'as needed' starts it empty and adds
        // the columns the contact solve asks for.
        if (!contacts.empty() && (k == 1 || n_renewed > 0))
          {
            TimerOutput::Scope t(*timer, "4 contact compliance");
            const bool all = parameters.contact_compliance == "all candidates";
            if (all)
              assemble_contact_compliance();
            else
              contact_problem.compliance.reinit(2 * contacts.size(),
                                                2 * contacts.size());
            contact_in_compliance.assign(contacts.size(), all);
          }
        {
          TimerOutput::Scope t(*timer, "3 linear solve");
          for (unsigned int b = 0; b < nb; ++b)
            solve_linear(b, fields[b].residual, free_increment[b]);
          reduce_over_owners(free_increment);
        }

        bool contact_converged = true;
        for (unsigned int b = 0; b < nb; ++b)
          fields[b].contact_force = 0;
        if (!contacts.empty())
          {
            ContactSolverResult result;
            {
              TimerOutput::Scope          t(*timer, "4 contact solve");
              std::vector<Vector<double>> v_free(nb);
              for (unsigned int b = 0; b < nb; ++b)
                {
                  const BodyField<dim> &field = fields[b];
                  v_free[b].reinit(field.displacement.size());
                  for (unsigned int i = 0; i < v_free[b].size(); ++i)
                    v_free[b][i] =
                      2 / dt * (field.displacement[i] + free_increment[b][i]) -
                      field.velocity[i];
                }
              contact_problem.free_velocity = relative_velocities(v_free);
              if (parameters.contact_compliance == "all candidates")
                result = solve_contacts(contact_problem,
                                        contact_forces,
                                        parameters.contact_tolerance,
                                        parameters.max_contact_sweeps);
            }
            if (parameters.contact_compliance != "all candidates")
              result = solve_contacts_as_needed();
            contact_sweeps += result.sweeps;
            contact_converged = result.converged;
            // With step halving allowed, three contact solves in a row that
            // do not converge fail the step at once: a smaller step is
            // cheaper than the remaining Newton iterations.
            n_unconverged_contact_solves =
              contact_converged ? 0 : n_unconverged_contact_solves + 1;
            AssertThrow(!steps_may_be_redone() ||
                          n_unconverged_contact_solves < 3,
                        ExcMessage(failure_message(
                          k,
                          "the contact solve did not converge in three "
                          "iterations in a row ('Contact/Max sweeps').")));
            for (unsigned int b = 0; b < nb; ++b)
              contact_nodal_forces(b, contact_forces, fields[b].contact_force);
          }

        double norm_square = 0, energy = 0, u_square = 0;
        {
          TimerOutput::Scope          t(*timer, "3 linear solve");
          std::vector<Vector<double>> correction(nb);
          for (unsigned int b = 0; b < nb; ++b)
            if (!contacts.empty() && fields[b].contact_force.l2_norm() > 0)
              solve_linear(b, fields[b].contact_force, correction[b]);
            else
              correction[b].reinit(fields[b].contact_force.size());
          if (!contacts.empty())
            reduce_over_owners(correction);
          for (unsigned int b = 0; b < nb; ++b)
            {
              BodyField<dim> &field = fields[b];
              increment[b]          = free_increment[b];
              if (!contacts.empty())
                increment[b] += correction[b];
              field.displacement += increment[b];
              norm_square += increment[b].norm_sqr();
              u_square += field.displacement.norm_sqr();
              for (unsigned int i = 0; i < increment[b].size(); ++i)
                energy += increment[b][i] *
                          (field.residual[i] + field.contact_force[i]);
            }
        }
        newton_iterations = k;
        // A material point moves by less than a cell in a step; an iterate
        // beyond that is a failed solve, not a state to converge to. (Nodes
        // of tiny mass may move further: the points do not feel them.)
        const double largest   = largest_point_displacement();
        max_point_displacement = largest;
        AssertThrow(std::isfinite(largest) && largest < grid.cell_size(),
                    ExcMessage(failure_message(
                      k,
                      "a nodal displacement of " + format_number(largest) +
                        " m of a material point exceeds the cell size in one "
                        "step" +
                        (contact_converged ? "" :
                                             " (the contact solve did not "
                                             "converge)") +
                        ". Reduce 'Time/Time step'.\nResidual history:\n" +
                        monitor.history())));
        if (monitor.add_iteration(std::sqrt(norm_square),
                                  std::sqrt(u_square),
                                  energy,
                                  contact_converged))
          {
            converged = true;
            break;
          }
      }

    AssertThrow(converged,
                ExcMessage(
                  "Newton's method did not converge in step " +
                  std::to_string(step + 1) + " (t = " + format_number(time) +
                  " s to " + format_number(time + dt) + " s) within " +
                  std::to_string(parameters.max_newton_iterations) +
                  " iterations ('Solver/Max Newton iterations'). Residual "
                  "history:\n" +
                  monitor.history() +
                  "Reduce 'Time/Time step', loosen 'Solver/Displacement "
                  "tolerance' or 'Solver/Energy tolerance', or allow more "
                  "iterations."));

    AssertThrow(tangent_constant || smallest_step_jacobian() > 0,
                ExcMessage(
                  failure_message(0,
                                  "the converged displacement inverts a "
                                  "material point. Reduce 'Time/Time step'.")));

    // A marker that follows a node of little mass can be flung away while
    // the points barely move; its outline would then be refined without
    // end. Such a step fails here (and may be redone smaller).
    {
      const auto [body, moved] = compute_marker_moves();
      AssertThrow(moved < grid.cell_size(),
                  ExcMessage(failure_message(
                    0,
                    "an outline marker of body " + std::to_string(body) +
                      " would move " + format_number(moved) +
                      " m in one step, more than the cell size " +
                      format_number(grid.cell_size()) +
                      " m: it follows nodes where the body has little mass "
                      "(typically where a contact crosses a grid line). Set "
                      "'Contact/Outline motion = points', or reduce "
                      "'Time/Time step'.")));
    }

    // Keep the forces for the next step's warm start.
    previous_forces.clear();
    for (unsigned int c = 0; c < contacts.size(); ++c)
      if (contact_forces[2 * c] > 0)
        previous_forces[contacts[c].key] = {contact_forces[2 * c],
                                            contact_forces[2 * c + 1]};
  }



  template <int dim>
  double
  Simulator<dim>::largest_point_displacement() const
  {
    double largest = 0;
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (is_rigid(c.body))
          continue;
        const BodyField<dim> &field = fields[c.body];
        Tensor<1, dim>        u;
        for (unsigned int v = 0; v < c.n_nodes; ++v)
          for (unsigned int d = 0; d < dim; ++d)
            u[d] += c.values[v] * field.displacement[c.nodes[v] * dim + d];
        const double norm = u.norm();
        largest           = std::isfinite(norm) ? std::max(largest, norm) :
                                                  std::numeric_limits<double>::infinity();
      }
    return Utilities::MPI::max(largest, mpi_communicator);
  }



  template <int dim>
  std::pair<unsigned int, double>
  Simulator<dim>::compute_marker_moves()
  {
    // The outlines are moved on every rank alike: no exchange.
    std::pair<unsigned int, double>              largest(0, 0.);
    std::vector<std::pair<unsigned int, double>> weights;
    marker_moves.resize(outlines.size());
    for (unsigned int b = 0; b < outlines.size(); ++b)
      {
        marker_moves[b].clear();
        if (is_rigid(b) || outlines[b].has_anchors())
          continue;
        const Vector<double> &u = fields[b].displacement;
        for (const auto &marker : outlines[b].markers())
          {
            interpolation_weights(b, marker, weights);
            Tensor<1, dim> v;
            for (const auto &[k, w] : weights)
              for (unsigned int d = 0; d < dim; ++d)
                v[d] += w * u[k * dim + d];
            marker_moves[b].push_back(v);
            const double norm = v.norm();
            if (!(norm <= largest.second))
              largest = {b,
                         std::isfinite(norm) ?
                           norm :
                           std::numeric_limits<double>::infinity()};
          }
      }
    return largest;
  }



  template <int dim>
  double
  Simulator<dim>::smallest_step_jacobian() const
  {
    double J = std::numeric_limits<double>::max();
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (is_rigid(c.body))
          continue;
        const BodyField<dim> &field = fields[c.body];
        Tensor<2, dim>        F     = unit_symmetric_tensor<dim>();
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
    return Utilities::MPI::min(J, mpi_communicator);
  }



  template <int dim>
  void
  Simulator<dim>::assemble_residual()
  {
    using P                     = PointProperty<dim>;
    const unsigned int        n = fields.size();
    std::vector<unsigned int> offset(n + 1, 0);
    for (unsigned int b = 0; b < n; ++b)
      offset[b + 1] = offset[b] + fields[b].dofs.n_dofs();

    // The first stresses, then their forces in exact sums (ExactSum), whose
    // bound is the largest V |P| |grad N| over all ranks.
    double largest = 0;
    for (const auto &particle : particle_handler)
      {
        PointCache<dim> &c = cache[particle.get_local_index()];
        if (is_rigid(c.body))
          continue;
        const BodyField<dim> &field = fields[c.body];
        const auto            props = particle.get_properties();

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
        AssertThrow(J_step > 0 && std::isfinite(J_step),
                    ExcMessage(
                      "a material point of body " + std::to_string(c.body) +
                      " at " + format_number(particle.get_location()[0]) +
                      ", " + format_number(particle.get_location()[1]) +
                      " is inverted by the trial displacement "
                      "(det(I + grad u) = " +
                      format_number(J_step) +
                      "). Reduce 'Time/Time step' or refine 'Grid/"
                      "Cell size'."));
        c.step_stress = parameters.bodies[c.body].material->step_stress(state);
        if (parameters.reproducible_sums)
          {
            double gradient = 0;
            for (unsigned int v = 0; v < c.n_nodes; ++v)
              gradient = std::max(gradient, c.gradients[v].norm());
            largest =
              std::max(largest,
                       props[P::volume] * c.step_stress.norm() * gradient);
          }
      }
    if (parameters.reproducible_sums)
      largest = Utilities::MPI::max(largest, mpi_communicator);

    ExactSum sum;
    sum.reinit(offset[n], largest, parameters.reproducible_sums);
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (is_rigid(c.body))
          continue;
        const double      V    = particle.get_properties()[P::volume];
        const std::size_t base = offset[c.body];
        for (unsigned int v = 0; v < c.n_nodes; ++v)
          {
            const Tensor<1, dim> f = -V * (c.step_stress * c.gradients[v]);
            for (unsigned int d = 0; d < dim; ++d)
              sum.add(base + c.nodes[v] * dim + d, f[d]);
          }
      }
    sum.sum_over_ranks(mpi_communicator);
    std::vector<double> buffer;
    sum.values(buffer);

    for (unsigned int b = 0; b < n; ++b)
      {
        if (is_rigid(b))
          {
            assemble_rigid_residual(b);
            continue;
          }
        BodyField<dim> &field = fields[b];
        for (unsigned int i = 0; i < field.residual.size(); ++i)
          {
            const double a_new = 4 / (dt * dt) * field.displacement[i] -
                                 4 / dt * field.velocity[i] -
                                 field.acceleration[i];
            field.residual[i] = buffer[offset[b] + i] +
                                field.external_force[i] - field.mass[i] * a_new;
          }
      }
  }



  template <int dim>
  unsigned int
  Simulator<dim>::assemble_and_factorise_tangent()
  {
    using P                  = PointProperty<dim>;
    const unsigned int reach = parameters.shape_functions == "gimp" ? 2 : 1;
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);

    // A body's tangent is assembled where its points are and summed on its
    // owner; every rank builds the pattern of a body whose points are on
    // several ranks, so that all take part in the one exchange. The pattern
    // is kept while the body's nodes are (setup_body_dofs() drops it when
    // they change); only bodies without a factorisation are assembled.
    unsigned int n_renewed = 0;
    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        BodyField<dim> &field = fields[b];
        if (field.factorised)
          continue;
        ++n_renewed;
        field.band.reset();
        field.direct.reset();
        field.amg.reset();
        field.amg_matrix.reset();
        if (!body_split[b] && owner_rank[b] != rank)
          continue;
        if (field.matrix)
          {
            *field.matrix = 0;
            continue;
          }
        DynamicSparsityPattern dsp(field.dofs.n_dofs());
        field.dofs.make_sparsity_pattern(grid, dsp, reach);
        field.sparsity = std::make_unique<SparsityPattern>();
        field.sparsity->copy_from(dsp);
        field.matrix = std::make_unique<SparseMatrix<double>>(*field.sparsity);
      }

    if (parameters.reproducible_sums)
      assemble_tangents_exactly();
    else
      assemble_tangents();

    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        BodyField<dim> &field = fields[b];
        if (field.factorised)
          continue;
        field.factorised      = true;
        field.factorised_dt   = dt;
        field.factorised_step = step;
        if (owner_rank[b] != rank)
          continue;
        for (unsigned int i = 0; i < field.dofs.n_dofs(); ++i)
          field.matrix->add(i, i, 4 / (dt * dt) * field.mass[i]);
        if (parameters.tangent_update == "when needed")
          {
            field.factorised_mass = field.mass;
            field.factorised_diagonal.reinit(field.mass.size());
            for (unsigned int i = 0; i < field.mass.size(); ++i)
              field.factorised_diagonal[i] = field.matrix->diag_element(i);
          }

        if (field.dofs.n_dofs() == 0)
          ;
        else if (parameters.linear_solver != "cg-amg")
          {
            // A band Cholesky for a symmetric positive definite tangent
            // while its cost n kd^2 stays below about a second; sparse LU
            // otherwise. (With Debian's reference BLAS, UMFPACK was slower
            // at every size measured, up to 10686 dofs: 1.9x in the
            // factorisation, 18x in the contact compliance's solves.)
            const double n  = field.dofs.n_dofs();
            const double kd = BandCholesky::half_bandwidth(*field.matrix);
            if (parameters.linear_solver == "direct" &&
                n * (kd + 1) * (kd + 1) <= 2e9)
              {
                field.band = std::make_unique<BandCholesky>();
                if (!field.band->factorize(*field.matrix))
                  field.band.reset();
              }
            if (!field.band)
              {
                field.direct = std::make_unique<SparseDirectUMFPACK>();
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
      }
    n_factorisations += n_renewed;
    return n_renewed;
  }



  template <int dim>
  void
  Simulator<dim>::assemble_tangents()
  {
    using P = PointProperty<dim>;
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    constexpr unsigned int max_support = BackgroundGrid<dim>::max_support;
    std::array<unsigned int, max_support>                  order;
    std::array<types::global_dof_index, max_support * dim> columns;
    std::array<double, max_support * dim>                  row;
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (fields[c.body].factorised)
          continue;
        const unsigned int nc    = c.n_nodes;
        BodyField<dim>    &field = fields[c.body];
        const auto         props = particle.get_properties();

        const MaterialState<dim> state =
          point_state(props, c.displacement_gradient);
        const Tensor<4, dim> C =
          parameters.bodies[c.body].material->step_tangent(state);
        const double V = props[P::volume];

        // The point's nodes in increasing order, so that each row goes into
        // the matrix by a merge with its sorted columns.
        for (unsigned int v = 0; v < nc; ++v)
          {
            unsigned int w = v;
            for (; w > 0 && c.nodes[order[w - 1]] > c.nodes[v]; --w)
              order[w] = order[w - 1];
            order[w] = v;
          }
        for (unsigned int q = 0; q < nc; ++q)
          for (unsigned int k = 0; k < dim; ++k)
            columns[q * dim + k] = c.nodes[order[q]] * dim + k;

        // K_ab,ik = V sum_jl g_a,j C_ijkl g_b,l, through T = g_a . C.
        for (unsigned int p = 0; p < nc; ++p)
          {
            const Tensor<1, dim> &ga = c.gradients[order[p]];
            Tensor<3, dim>        T;
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int j = 0; j < dim; ++j)
                for (unsigned int k = 0; k < dim; ++k)
                  for (unsigned int l = 0; l < dim; ++l)
                    T[i][k][l] += ga[j] * C[i][j][k][l];
            for (unsigned int i = 0; i < dim; ++i)
              {
                for (unsigned int q = 0; q < nc; ++q)
                  {
                    const Tensor<1, dim> &gb = c.gradients[order[q]];
                    for (unsigned int k = 0; k < dim; ++k)
                      row[q * dim + k] = V * (T[i][k] * gb);
                  }
                field.matrix->add(columns[p * dim + i],
                                  nc * dim,
                                  columns.data(),
                                  row.data(),
                                  false,
                                  true);
              }
          }
      }

    // One exchange of the entries of all tangents split over ranks.
    if (n_ranks > 1)
      {
        std::vector<double> values;
        for (unsigned int b = 0; b < fields.size(); ++b)
          if (body_split[b] && !fields[b].factorised)
            for (auto it = fields[b].matrix->begin();
                 it != fields[b].matrix->end();
                 ++it)
              values.push_back(it->value());
        if (!values.empty())
          Utilities::MPI::sum(ArrayView<const double>(values.data(),
                                                      values.size()),
                              mpi_communicator,
                              ArrayView<double>(values.data(), values.size()));
        std::size_t k = 0;
        for (unsigned int b = 0; b < fields.size(); ++b)
          if (body_split[b] && !fields[b].factorised)
            {
              BodyField<dim> &field = fields[b];
              if (owner_rank[b] != rank)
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
  Simulator<dim>::assemble_tangents_exactly()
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
      return !fields[b].factorised && (body_split[b] || owner_rank[b] == rank);
    };
    std::vector<std::size_t> offset(fields.size(), 0);
    std::size_t              n_split = 0, n_entries = 0;
    for (const bool split : {true, false})
      for (unsigned int b = 0; b < fields.size(); ++b)
        if (assembled_here(b) && body_split[b] == split)
          {
            offset[b] = n_entries;
            n_entries += fields[b].sparsity->n_nonzero_elements();
            if (split)
              n_split = n_entries;
          }

    point_tangents.resize(cache.size());
    double largest = 0;
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (fields[c.body].factorised)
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
    std::array<types::global_dof_index, max_support * dim> columns;
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (fields[c.body].factorised)
          continue;
        const unsigned int     nc       = c.n_nodes;
        const BodyField<dim>  &field    = fields[c.body];
        const SparsityPattern &sparsity = *field.sparsity;
        const Tensor<4, dim>  &C = point_tangents[particle.get_local_index()];
        const double           V = particle.get_properties()[P::volume];
        const bool             split = body_split[c.body];
        ExactSum              &sum   = split ? split_sum : local_sum;
        const std::size_t      start = offset[c.body] - (split ? 0 : n_split);

        for (unsigned int q = 0; q < nc; ++q)
          for (unsigned int k = 0; k < dim; ++k)
            columns[q * dim + k] = c.nodes[q] * dim + k;

        // K_ab,ik = V sum_jl g_a,j C_ijkl g_b,l, through T = g_a . C. C has
        // major symmetry, so K is symmetric: only the entries on and above
        // the diagonal are summed, and mirrored below.
        for (unsigned int p = 0; p < nc; ++p)
          {
            const Tensor<1, dim> &ga = c.gradients[p];
            Tensor<3, dim>        T;
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int j = 0; j < dim; ++j)
                for (unsigned int k = 0; k < dim; ++k)
                  for (unsigned int l = 0; l < dim; ++l)
                    T[i][k][l] += ga[j] * C[i][j][k][l];
            for (unsigned int q = p; q < nc; ++q)
              {
                const Tensor<1, dim> &gb = c.gradients[q];
                for (unsigned int i = 0; i < dim; ++i)
                  for (unsigned int k = (q == p ? i : 0); k < dim; ++k)
                    {
                      const auto row = columns[p * dim + i],
                                 col = columns[q * dim + k];
                      sum.add(start + sparsity(std::min(row, col),
                                               std::max(row, col)),
                              V * (T[i][k] * gb));
                    }
              }
          }
      }
    split_sum.sum_over_ranks(mpi_communicator);

    // The owners' matrices from the sums.
    for (unsigned int b = 0; b < fields.size(); ++b)
      if (assembled_here(b) && owner_rank[b] == rank)
        {
          const bool             split    = body_split[b];
          const ExactSum        &sum      = split ? split_sum : local_sum;
          const std::size_t      start    = offset[b] - (split ? 0 : n_split);
          const SparsityPattern &sparsity = *fields[b].sparsity;
          for (auto it = fields[b].matrix->begin();
               it != fields[b].matrix->end();
               ++it)
            it->value() =
              sum.value(start + (it->row() <= it->column() ?
                                   it->global_index() :
                                   sparsity(it->column(), it->row())));
        }
  }



  template <int dim>
  void
  Simulator<dim>::solve_linear(const unsigned int    b,
                               const Vector<double> &f,
                               Vector<double>       &x)
  {
    BodyField<dim> &field = fields[b];
    Assert(field.factorised, ExcInternalError());
    x.reinit(f.size());
    if (f.size() == 0)
      return;
    if (is_rigid(b))
      {
        // K = 4/dt^2 M on the three rigid coordinates.
        Vector<double> q = rigid_resultant(b, f);
        q[0] *= dt * dt / 4 / rigid_states[b].mass;
        q[1] *= dt * dt / 4 / rigid_states[b].mass;
        q[2] *= dt * dt / 4 / rigid_states[b].inertia;
        rigid_to_nodes(b, q, x);
        return;
      }
    if (owner_rank[b] != Utilities::MPI::this_mpi_process(mpi_communicator))
      return;

    if (field.band)
      field.band->vmult(x, f);
    else if (field.direct)
      field.direct->vmult(x, f);
    else
      {
        ReductionControl control(
          10000, 1e-300, parameters.linear_tolerance, false, false);
        SolverCG<Vector<double>> cg(control);
        cg.solve(*field.matrix, x, f, *field.amg);
      }
  }



  template <int dim>
  double
  Simulator<dim>::mass_drift(const unsigned int b) const
  {
    const BodyField<dim> &field = fields[b];
    if (field.factorised_mass.size() != field.mass.size())
      return std::numeric_limits<double>::infinity();
    double drift = 0;
    for (unsigned int i = 0; i < field.mass.size(); ++i)
      drift = std::max(drift,
                       4 / (dt * dt) *
                         std::abs(field.mass[i] - field.factorised_mass[i]) /
                         field.factorised_diagonal[i]);
    return drift;
  }



  template <int dim>
  void
  Simulator<dim>::reduce_over_owners(std::vector<Vector<double>> &x) const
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
  Simulator<dim>::velocity_response(const std::vector<Vector<double>> &f)
  {
    std::vector<Vector<double>> v(f.size());
    for (unsigned int b = 0; b < f.size(); ++b)
      solve_linear(b, f[b], v[b]);
    reduce_over_owners(v);
    for (auto &vb : v)
      vb *= 2 / dt;
    return v;
  }



  template <int dim>
  MaterialState<dim>
  Simulator<dim>::point_state(const ArrayView<const double> &props,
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



  template class Simulator<2>;
} // namespace mpmcd
