#include <mpmcd/base/utilities.h>
#include <mpmcd/contact/compliance.h>
#include <mpmcd/time_integration/newmark.h>

#include <deal.II/base/mpi.h>

namespace mpmcd
{
  template <int dim>
  Compliance<dim>::Compliance(const Parameters<dim> &parameters,
                              const MPI_Comm         mpi_communicator)
    : parameters(parameters)
    , mpi_communicator(mpi_communicator)
  {}



  template <int dim>
  void
  Compliance<dim>::renew(const BodySystem<dim> &bodies,
                         ContactSet<dim>       &contacts,
                         const double           dt) const
  {
    const unsigned int n = contacts.n_contacts();
    const bool         all =
      parameters.contact.compliance == ComplianceColumns::all_candidates;
    if (all)
      assemble_all(bodies, contacts, dt);
    else
      contacts.problem().compliance.reinit(dim * n, dim * n);
    contacts.in_compliance.assign(n, all);
  }



  template <int dim>
  void
  Compliance<dim>::assemble_all(const BodySystem<dim> &bodies,
                                ContactSet<dim>       &contacts,
                                const double           dt) const
  {
    const unsigned int n  = contacts.n_contacts();
    const unsigned int nb = bodies.n_bodies();
    contacts.problem().compliance.reinit(dim * n, dim * n);

    // Which contacts touch each body.
    std::vector<std::vector<unsigned int>> touching(nb);
    for (unsigned int c = 0; c < n; ++c)
      {
        touching[contacts[c].body_a].push_back(c);
        if (contacts[c].body_b != numbers::invalid_unsigned_int)
          touching[contacts[c].body_b].push_back(c);
      }

    // Per body, the directions (c, r) it needs: the normal of every
    // contact, the tangents of the frictional ones (with mu = 0 the
    // tangential rows and columns stay zero: no friction work). Each body's
    // block of G is computed by its owner rank; the values travel in one
    // exchange, in the order in which every rank adds them to G.
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    std::vector<std::vector<std::pair<unsigned int, unsigned int>>> directions(
      nb);
    std::size_t n_values = 0;
    for (unsigned int b = 0; b < nb; ++b)
      {
        for (const unsigned int c : touching[b])
          {
            directions[b].emplace_back(c, 0);
            if (contacts[c].friction != 0)
              for (unsigned int r = 1; r < dim; ++r)
                directions[b].emplace_back(c, r);
          }
        n_values += directions[b].size() * directions[b].size();
      }
    std::vector<double> values(n_values, 0.);

    // Each body's block into its own part of the values: on threads.
    std::vector<std::size_t> offset(nb + 1, 0);
    for (unsigned int b = 0; b < nb; ++b)
      offset[b + 1] = offset[b] + directions[b].size() * directions[b].size();
    for_each_index(
      nb,
      [&](const unsigned int b) {
        const unsigned int m = directions[b].size();
        if (bodies.body(b).owner == rank && m > 0)
          {
            // The unit force of each direction on the body's nodes.
            const unsigned int          nd = bodies.body(b).field.dofs.n_dofs();
            std::vector<Vector<double>> h(m, Vector<double>(nd));
            for (unsigned int i = 0; i < m; ++i)
              for (const auto &[dof, value] : contacts.unit_force(
                     b, directions[b][i].first, directions[b][i].second))
                h[i][dof] += value;
            bodies.compliance_block(b, h, values.data() + offset[b]);
          }
      },
      bodies.solves_on_threads());
    add_blocks(directions, directions, values, contacts, dt);
  }



  template <int dim>
  void
  Compliance<dim>::add_blocks(
    const std::vector<std::vector<std::pair<unsigned int, unsigned int>>> &rows,
    const std::vector<std::vector<std::pair<unsigned int, unsigned int>>>
                        &columns,
    std::vector<double> &values,
    ContactSet<dim>     &contacts,
    const double         dt) const
  {
    if (Utilities::MPI::n_mpi_processes(mpi_communicator) > 1 &&
        !values.empty())
      Utilities::MPI::sum(ArrayView<const double>(values.data(), values.size()),
                          mpi_communicator,
                          ArrayView<double>(values.data(), values.size()));
    contacts.problem().compliance.add(rows,
                                      columns,
                                      values.data(),
                                      Newmark::velocity_factor(dt));
  }



  template <int dim>
  void
  Compliance<dim>::add_columns(const BodySystem<dim>           &bodies,
                               ContactSet<dim>                 &contacts,
                               const std::vector<unsigned int> &new_contacts,
                               const double                     dt) const
  {
    const unsigned int n  = contacts.n_contacts();
    const unsigned int nb = bodies.n_bodies();
    Assert(contacts.in_compliance.size() == n, ExcInternalError());
    std::vector<bool> is_new(n, false);
    for (const unsigned int c : new_contacts)
      {
        Assert(!contacts.in_compliance[c], ExcInternalError());
        is_new[c] = true;
      }

    // Per body, the rows: the directions of every contact on it (the normal,
    // and the tangents of a frictional one), and the new columns among them.
    using Direction = std::pair<unsigned int, unsigned int>;
    std::vector<std::vector<Direction>> rows(nb), columns(nb);
    const auto add_directions = [&](const unsigned int b,
                                    const unsigned int c) {
      for (unsigned int r = 0; r < (contacts[c].friction != 0 ? dim : 1u); ++r)
        {
          rows[b].emplace_back(c, r);
          if (is_new[c])
            columns[b].emplace_back(c, r);
        }
    };
    for (unsigned int c = 0; c < n; ++c)
      {
        add_directions(contacts[c].body_a, c);
        if (contacts[c].body_b != numbers::invalid_unsigned_int)
          add_directions(contacts[c].body_b, c);
      }
    std::size_t n_values = 0;
    for (unsigned int b = 0; b < nb; ++b)
      n_values += rows[b].size() * columns[b].size();
    std::vector<double> values(n_values, 0.);

    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    std::vector<std::size_t> offset(nb + 1, 0);
    for (unsigned int b = 0; b < nb; ++b)
      offset[b + 1] = offset[b] + rows[b].size() * columns[b].size();
    for_each_index(
      nb,
      [&](const unsigned int b) {
        const unsigned int m = rows[b].size(), m_new = columns[b].size();
        if (bodies.body(b).owner == rank && m_new > 0)
          {
            std::vector<typename ContactSet<dim>::SparseNodal> h(m), g(m_new);
            for (unsigned int i = 0; i < m; ++i)
              h[i] =
                contacts.unit_force(b, rows[b][i].first, rows[b][i].second);
            for (unsigned int j = 0; j < m_new; ++j)
              g[j] = contacts.unit_force(b,
                                         columns[b][j].first,
                                         columns[b][j].second);
            bodies.compliance_columns(b, h, g, values.data() + offset[b]);
          }
      },
      bodies.solves_on_threads());
    add_blocks(rows, columns, values, contacts, dt);
    for (const unsigned int c : new_contacts)
      contacts.in_compliance[c] = true;
  }



  template <int dim>
  ContactSolverResult
  Compliance<dim>::solve(const BodySystem<dim> &bodies,
                         ContactSet<dim>       &contacts,
                         const double           dt,
                         TimerOutput           &timer) const
  {
    if (parameters.contact.compliance == ComplianceColumns::all_candidates)
      {
        TimerOutput::Scope t(timer, "solve_contacts");
        return solve_contacts(contacts.problem(),
                              contacts.forces(),
                              parameters.contact.tolerance,
                              parameters.contact.max_sweeps);
      }

    const unsigned int         n       = contacts.n_contacts();
    const ContactProblem<dim> &problem = contacts.problem();
    std::vector<unsigned int>  needed;
    for (unsigned int c = 0; c < n; ++c)
      if (!contacts.in_compliance[c] &&
          (contacts.forces()[dim * c] > 0 ||
           problem.free_velocity[dim * c] < problem.lower_bound[c]))
        needed.push_back(c);

    ContactSolverResult total;
    while (true)
      {
        if (!needed.empty())
          {
            TimerOutput::Scope t(timer, "assemble_compliance");
            add_columns(bodies, contacts, needed, dt);
          }
        TimerOutput::Scope        t(timer, "solve_contacts");
        std::vector<double>       v_n;
        const ContactSolverResult result =
          solve_contacts(problem,
                         contacts.forces(),
                         parameters.contact.tolerance,
                         parameters.contact.max_sweeps,
                         &v_n);
        total.sweeps += result.sweeps;
        total.converged = result.converged;
        total.change    = result.change;

        // The contacts outside G take no force; with the forces found, would
        // their end velocity fall below the bound?
        needed.clear();
        for (unsigned int c = 0; c < n; ++c)
          if (!contacts.in_compliance[c] && v_n[c] < problem.lower_bound[c])
            needed.push_back(c);
        if (needed.empty())
          return total;
      }
  }



  template class Compliance<2>;
  template class Compliance<3>;
} // namespace mpmcd
