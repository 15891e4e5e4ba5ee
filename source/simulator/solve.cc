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
        try
          {
            TimerOutput::Scope t(*timer, "3 assembly and factorisation");
            assemble_residual();
            if (k == 1 || !tangent_constant)
              assemble_and_factorise_tangent();
          }
        catch (const ExceptionBase &e)
          {
            AssertThrow(false,
                        ExcMessage(failure_message(k,
                                                   error_message(e) +
                                                     "\nResidual history:\n" +
                                                     monitor.history())));
          }
        if (!contacts.empty() && (k == 1 || !tangent_constant))
          {
            TimerOutput::Scope t(*timer, "4 contact compliance");
            assemble_contact_compliance();
          }
        {
          TimerOutput::Scope t(*timer, "3 linear solve");
          for (unsigned int b = 0; b < nb; ++b)
            solve_linear(b, fields[b].residual, free_increment[b]);
        }

        bool contact_converged = true;
        for (unsigned int b = 0; b < nb; ++b)
          fields[b].contact_force = 0;
        if (!contacts.empty())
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
            const ContactSolverResult result =
              solve_contacts(contact_problem,
                             contact_forces,
                             parameters.contact_tolerance,
                             parameters.max_contact_sweeps);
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
          TimerOutput::Scope t(*timer, "3 linear solve");
          for (unsigned int b = 0; b < nb; ++b)
            {
              BodyField<dim> &field = fields[b];
              increment[b]          = free_increment[b];
              if (!contacts.empty() && field.contact_force.l2_norm() > 0)
                {
                  Vector<double> correction;
                  solve_linear(b, field.contact_force, correction);
                  increment[b] += correction;
                }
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
    std::vector<double> buffer(offset[n], 0.);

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
        c.displacement_gradient = grad_u;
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
        const Tensor<2, dim> P_step =
          parameters.bodies[c.body].material->step_stress(state);

        const double  V    = props[P::volume];
        double *const base = buffer.data() + offset[c.body];
        for (unsigned int v = 0; v < c.n_nodes; ++v)
          {
            const Tensor<1, dim> f = -V * (P_step * c.gradients[v]);
            for (unsigned int d = 0; d < dim; ++d)
              base[c.nodes[v] * dim + d] += f[d];
          }
      }
    if (Utilities::MPI::n_mpi_processes(mpi_communicator) > 1 &&
        !buffer.empty())
      Utilities::MPI::sum(ArrayView<const double>(buffer.data(), buffer.size()),
                          mpi_communicator,
                          ArrayView<double>(buffer.data(), buffer.size()));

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
  void
  Simulator<dim>::assemble_and_factorise_tangent()
  {
    using P                  = PointProperty<dim>;
    const unsigned int reach = parameters.shape_functions == "gimp" ? 2 : 1;

    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        BodyField<dim> &field = fields[b];
        if (is_rigid(b))
          {
            field.factorised = true;
            continue;
          }
        DynamicSparsityPattern dsp;
        field.dofs.make_sparsity_pattern(grid, dsp, reach);
        field.matrix.reinit(field.dofs.locally_owned_dofs(),
                            field.dofs.locally_owned_dofs(),
                            dsp,
                            mpi_communicator);
      }

    FullMatrix<double>                   local;
    std::vector<types::global_dof_index> indices;
    for (const auto &particle : particle_handler)
      {
        const PointCache<dim> &c = cache[particle.get_local_index()];
        if (is_rigid(c.body))
          continue;
        const unsigned int nc = c.n_nodes;
        local.reinit(nc * dim, nc * dim);
        indices.resize(nc * dim);
        BodyField<dim> &field = fields[c.body];
        const auto      props = particle.get_properties();

        MaterialState<dim> state;
        state.displacement_gradient = c.displacement_gradient;
        for (unsigned int k = 0;
             k < SymmetricTensor<2, dim>::n_independent_components;
             ++k)
          state.old_stress.access_raw_entry(k) = props[P::stress + k];
        for (unsigned int d = 0; d < dim; ++d)
          for (unsigned int e = 0; e < dim; ++e)
            state.old_deformation_gradient[d][e] =
              props[P::deformation_gradient + d * dim + e];
        const Tensor<4, dim> C =
          parameters.bodies[c.body].material->step_tangent(state);
        const double V = props[P::volume];

        for (unsigned int a = 0; a < nc; ++a)
          for (unsigned int i = 0; i < dim; ++i)
            {
              indices[a * dim + i] = c.nodes[a] * dim + i;
              for (unsigned int b = 0; b < nc; ++b)
                for (unsigned int k = 0; k < dim; ++k)
                  {
                    double value = 0;
                    for (unsigned int j = 0; j < dim; ++j)
                      for (unsigned int l = 0; l < dim; ++l)
                        value +=
                          c.gradients[a][j] * C[i][j][k][l] * c.gradients[b][l];
                    local(a * dim + i, b * dim + k) = V * value;
                  }
            }
        field.matrix.add(indices, local);
      }

    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        BodyField<dim> &field = fields[b];
        if (is_rigid(b))
          continue;
        for (const auto i : field.dofs.locally_owned_dofs())
          field.matrix.add(i, i, 4 / (dt * dt) * field.mass[i]);
        field.matrix.compress(VectorOperation::add);

        field.control =
          std::make_unique<SolverControl>(10000, 1e-300, false, false);
        if (parameters.linear_solver == "direct")
          {
            field.direct = std::make_unique<TrilinosWrappers::SolverDirect>(
              *field.control,
              TrilinosWrappers::SolverDirect::AdditionalData(false,
                                                             "Amesos_Klu"));
            field.direct->initialize(field.matrix);
          }
        else
          {
            field.amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
            TrilinosWrappers::PreconditionAMG::AdditionalData data;
            data.elliptic              = true;
            data.higher_order_elements = false;
            data.smoother_sweeps       = 2;
            data.aggregation_threshold = 0.02;
            field.amg->initialize(field.matrix, data);
          }
        field.factorised = true;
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
    const IndexSet &owned = field.dofs.locally_owned_dofs();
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

    TrilinosWrappers::MPI::Vector rhs(owned, mpi_communicator);
    TrilinosWrappers::MPI::Vector solution(owned, mpi_communicator);
    for (const auto i : owned)
      rhs[i] = f[i];
    rhs.compress(VectorOperation::insert);

    if (parameters.linear_solver == "direct")
      field.direct->solve(solution, rhs);
    else
      {
        ReductionControl control(
          10000, 1e-300, parameters.linear_tolerance, false, false);
        SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
        cg.solve(field.matrix, solution, rhs, *field.amg);
      }

    for (const auto i : owned)
      x[i] = solution[i];
    if (Utilities::MPI::n_mpi_processes(mpi_communicator) > 1)
      Utilities::MPI::sum(ArrayView<const double>(x.begin(), x.size()),
                          mpi_communicator,
                          ArrayView<double>(x.begin(), x.size()));
  }



  template <int dim>
  std::vector<Vector<double>>
  Simulator<dim>::velocity_response(const std::vector<Vector<double>> &f)
  {
    std::vector<Vector<double>> v(f.size());
    for (unsigned int b = 0; b < f.size(); ++b)
      {
        solve_linear(b, f[b], v[b]);
        v[b] *= 2 / dt;
      }
    return v;
  }



  template class Simulator<2>;
} // namespace mpmcd
