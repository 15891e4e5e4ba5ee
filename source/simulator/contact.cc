#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace mpmcd
{
  template <int dim>
  void
  Simulator<dim>::find_contacts()
  {
    contacts.clear();
    contact_sweeps = 0;
    // The outlines' segments on buckets of a cell: a gap query looks at the
    // segments within two cells first.
    outline_searches.clear();
    if (fields.size() > 1 || parameters.walls.size() > 0)
      for (unsigned int b = 0; b < fields.size(); ++b)
        outline_searches.emplace_back(outlines[b], grid.cell_size());
    for (unsigned int b = 0; b < fields.size(); ++b)
      for (unsigned int w = 0; w < parameters.walls.size(); ++w)
        if (parameters.wall_contacts == "outline")
          find_wall_outline_contacts(b, w);
        else
          find_wall_contacts(b, w);
    // No contact search with one body.
    if (fields.size() > 1)
      find_body_contacts();

    contact_impulses.reinit(2 * contacts.size());
    if (parameters.gap_rule == "inelastic")
      apply_contact_impacts();

    // The Signorini bounds of the step, from the gaps and the velocities at
    // its start.
    std::vector<Vector<double>> v(fields.size());
    for (unsigned int b = 0; b < fields.size(); ++b)
      v[b] = fields[b].velocity;
    const Vector<double> v_start = relative_velocities(v);

    const unsigned int n = contacts.size();
    contact_problem.lower_bound.resize(n);
    contact_problem.friction.resize(n);
    for (unsigned int c = 0; c < n; ++c)
      {
        // An overlap (g < 0) is pushed apart by at most V dt in the step
        // with 'Overlap recovery speed' V > 0.
        const double V = parameters.overlap_recovery_speed;
        const double g =
          V > 0 ? std::max(contacts[c].gap, -V * dt) : contacts[c].gap;
        double bound;
        if (parameters.gap_rule == "clipped")
          bound = -std::max(g, 0.) / dt;
        else if (parameters.gap_rule == "full")
          bound = -g / dt;
        else
          bound = -2 * g / dt - v_start[2 * c];
        contact_problem.lower_bound[c] = bound;
        contact_problem.friction[c]    = contacts[c].friction;
      }
  }



  template <int dim>
  void
  Simulator<dim>::apply_contact_impacts()
  {
    const unsigned int nb = fields.size();
    const unsigned int n  = contacts.size();
    for (auto &field : fields)
      field.impulse_velocity.reinit(field.velocity.size());

    // Contacts whose start velocity would close more than the gap within the
    // step, with zero end velocity: under the displacement rule they would
    // have to bounce back.
    std::vector<Vector<double>> v(nb);
    for (unsigned int b = 0; b < nb; ++b)
      v[b] = fields[b].velocity;
    const Vector<double> v_start = relative_velocities(v);
    ContactProblem       impact;
    impact.lower_bound.resize(n);
    impact.friction.resize(n);
    bool any = false;
    for (unsigned int c = 0; c < n; ++c)
      {
        impact.lower_bound[c] = -2 * std::max(contacts[c].gap, 0.) / dt;
        impact.friction[c]    = contacts[c].friction;
        any                   = any || v_start[2 * c] < impact.lower_bound[c];
      }
    if (!any)
      return;

    // The instantaneous compliance W = H M^-1 H^T of the lumped masses: the
    // contacts couple where they share a node of a body.
    std::map<std::pair<unsigned int, unsigned int>,
             std::vector<std::pair<unsigned int, double>>>
      at_node;
    for (unsigned int c = 0; c < n; ++c)
      {
        if (!is_rigid(contacts[c].body_a))
          for (const auto &[k, w] : contacts[c].nodes_a)
            at_node[{contacts[c].body_a, k}].emplace_back(c, w);
        if (contacts[c].body_b != numbers::invalid_unsigned_int &&
            !is_rigid(contacts[c].body_b))
          for (const auto &[k, w] : contacts[c].nodes_b)
            at_node[{contacts[c].body_b, k}].emplace_back(c, -w);
      }
    impact.compliance.reinit(2 * n, 2 * n);
    for (const auto &[node, list] : at_node)
      {
        const double m = fields[node.first].mass[node.second * dim];
        if (m <= 0)
          continue;
        for (const auto &[c, w] : list)
          for (const auto &[c2, w2] : list)
            for (unsigned int r = 0; r < 2; ++r)
              for (unsigned int r2 = 0; r2 < 2; ++r2)
                {
                  if ((r == 1 && contacts[c].friction == 0) ||
                      (r2 == 1 && contacts[c2].friction == 0))
                    continue;
                  const Tensor<1, dim> &d =
                    r == 0 ? contacts[c].normal : contacts[c].tangent;
                  const Tensor<1, dim> &d2 =
                    r2 == 0 ? contacts[c2].normal : contacts[c2].tangent;
                  impact.compliance(2 * c + r, 2 * c2 + r2) +=
                    w * w2 * (d * d2) / m;
                }
      }
    add_rigid_impact_compliance(impact.compliance);
    impact.free_velocity = v_start;

    // The impulses are a velocity correction: where redundant contacts
    // (several sharing the same nodes) keep the forces from settling, the
    // velocities have, and the last sweep's forces are used.
    const ContactSolverResult result =
      solve_contacts(impact,
                     contact_impulses,
                     parameters.contact_tolerance,
                     std::min(parameters.max_contact_sweeps, 1000u));
    contact_sweeps += result.sweeps;

    // The impulses change the nodal velocities at the start of the step.
    for (unsigned int b = 0; b < nb; ++b)
      {
        if (is_rigid(b))
          continue;
        Vector<double> nodal;
        contact_nodal_forces(b, contact_impulses, nodal);
        BodyField<dim> &field = fields[b];
        for (unsigned int i = 0; i < nodal.size(); ++i)
          if (field.mass[i] > 0)
            field.impulse_velocity[i] = nodal[i] / field.mass[i];
        field.velocity += field.impulse_velocity;
      }
    apply_rigid_impulses(contact_impulses);
  }



  template <int dim>
  void
  Simulator<dim>::find_wall_contacts(const unsigned int b, const unsigned int w)
  {
    AssertThrow(dim == 2, ExcNotImplemented());
    const WallParameters<dim> &wall  = parameters.walls[w];
    const BodyField<dim>      &field = fields[b];
    if (field.dofs.n_nodes() == 0)
      return;
    const double         h     = grid.cell_size();
    const Point<dim>     plane = wall_states[w].point;
    const Tensor<1, dim> n     = wall.normal;

    // Contacts lie where the wall's line crosses the grid lines that are
    // closest to perpendicular to it; the body's velocity there is
    // interpolated from the two nodes on either side.
    const unsigned int a = std::abs(n[1]) >= std::abs(n[0]) ? 0 : 1;
    const unsigned int m = 1 - a;

    // The body's extent in line indices.
    unsigned int first = numbers::invalid_unsigned_int, last = 0;
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        const auto c = grid.node_coordinates(field.dofs.global_node(k));
        first        = std::min(first, c[a]);
        last         = std::max(last, c[a]);
      }

    // Per grid line: where the wall crosses it and the interpolation of the
    // body's velocity there (empty if the body has no nodes to give it).
    std::vector<Point<dim>>                                   crossing;
    std::vector<std::vector<std::pair<unsigned int, double>>> weights;
    for (unsigned int i = first; i <= last; ++i)
      {
        Point<dim> x;
        x[a] = grid.lower_corner()[a] + i * h;
        x[m] = plane[m] - n[a] * (x[a] - plane[a]) / n[m];
        crossing.push_back(x);
        weights.emplace_back();
        auto        &nodes  = weights.back();
        const double s_real = (x[m] - grid.lower_corner()[m]) / h;
        if (s_real < -1e-12 || s_real > grid.n_cells(m) + 1e-12)
          continue;
        long   j = static_cast<long>(std::floor(s_real));
        double s = s_real - j;
        if (s > 1 - 1e-12)
          {
            ++j;
            s = 0;
          }
        if (s < 1e-12)
          s = 0;

        // The velocity at the wall line, interpolated between the nodes on
        // either side. Where the body has no node beyond the line (its points
        // have left that cell), the missing node's velocity is extrapolated
        // linearly from the next two nodes on the body's side, so that the
        // constraint does not jump when points cross a grid row.
        const auto body_node = [&](const long row) {
          if (row < 0 || row > long(grid.n_cells(m)))
            return numbers::invalid_unsigned_int;
          std::array<unsigned int, dim> coordinates;
          coordinates[a] = i;
          coordinates[m] = row;
          return field.dofs.node(grid.node_index(coordinates));
        };
        // Rows on the body's side of the line and beyond it.
        const int          inward   = n[m] > 0 ? 1 : -1;
        const long         near_row = inward > 0 ? j + 1 : j;
        const long         far_row  = inward > 0 ? j : j + 1;
        const double       w_near   = inward > 0 ? s : 1 - s;
        const double       w_far    = 1 - w_near;
        const unsigned int k_near   = body_node(near_row);
        const unsigned int k_far    = body_node(far_row);
        if (w_far == 0 || (k_far != numbers::invalid_unsigned_int &&
                           k_near != numbers::invalid_unsigned_int))
          {
            if (w_near > 0)
              {
                if (k_near == numbers::invalid_unsigned_int)
                  continue;
                nodes.emplace_back(k_near, w_near);
              }
            if (w_far > 0)
              nodes.emplace_back(k_far, w_far);
          }
        else if (k_near != numbers::invalid_unsigned_int)
          {
            const unsigned int k_next = body_node(near_row + inward);
            if (k_next != numbers::invalid_unsigned_int)
              {
                nodes.emplace_back(k_near, w_near + 2 * w_far);
                nodes.emplace_back(k_next, -w_far);
              }
            else
              nodes.emplace_back(k_near, 1.);
          }
        else if (k_far != numbers::invalid_unsigned_int && w_near == 0)
          nodes.emplace_back(k_far, 1.);
      }

    // Contact points at the crossings and, between two crossings that both
    // have velocities, at equally spaced points along the wall, whose
    // velocity is interpolated linearly between the crossings': the curved
    // outline does not sag between grid lines, and where it does not touch
    // in between, the extra points are redundant.
    const unsigned int        per_cell = parameters.wall_points_per_cell;
    std::vector<unsigned int> near;
    for (unsigned int l = 0; l < crossing.size(); ++l)
      for (unsigned int q = 0; q < per_cell; ++q)
        {
          if (weights[l].empty() ||
              (q > 0 && (l + 1 == crossing.size() || weights[l + 1].empty())))
            continue;
          const double      xi = double(q) / per_cell;
          ContactPoint<dim> contact;
          Point<dim>        x = crossing[l];
          for (const auto &[k, weight] : weights[l])
            contact.nodes_a.emplace_back(k, (1 - xi) * weight);
          if (q > 0)
            {
              x = x + xi * (crossing[l + 1] - crossing[l]);
              for (const auto &[k, weight] : weights[l + 1])
                contact.nodes_a.emplace_back(k, xi * weight);
            }

          outline_searches[b].segments_near(x, 2 * h, near);
          const double gap =
            outline_searches[b].nearest_crossing(x, n, near, 2 * h);
          if (!std::isfinite(gap) || gap > parameters.activation_distance * h)
            continue;

          contact.set(b,
                      numbers::invalid_unsigned_int,
                      w,
                      x,
                      n,
                      gap,
                      wall.friction,
                      std::make_tuple(b,
                                      fields.size() + w,
                                      NodeIndex((first + l) * per_cell + q)));
          contacts.push_back(contact);
        }
  }



  template <int dim>
  void
  Simulator<dim>::find_wall_outline_contacts(const unsigned int b,
                                             const unsigned int w)
  {
    const WallParameters<dim> &wall = parameters.walls[w];
    if (fields[b].dofs.n_nodes() == 0)
      return;
    const double         h     = grid.cell_size();
    const Point<dim>     plane = wall_states[w].point;
    const Tensor<1, dim> n     = wall.normal;

    // One contact per grid cell that holds outline markers near the wall:
    // at the marker closest to the wall (more would constrain the few nodes
    // of a cell many times over). The gap is the marker's distance to the
    // plane; the body's velocity is interpolated at the marker, as the
    // marker itself moves.
    const auto &markers = outlines[b].markers();
    std::map<NodeIndex, std::pair<double, unsigned int>> closest;
    for (unsigned int i = 0; i < markers.size(); ++i)
      {
        const double gap = (markers[i] - plane) * n;
        if (gap > parameters.activation_distance * h)
          continue;
        const NodeIndex cell =
          grid.cell_index(grid.cell_coordinates(markers[i]));
        const auto it = closest.find(cell);
        if (it == closest.end() || gap < it->second.first)
          closest[cell] = {gap, i};
      }
    for (const auto &[cell, entry] : closest)
      {
        const auto [gap, i] = entry;
        ContactPoint<dim> contact;
        interpolation_weights(b, markers[i], contact.nodes_a);
        if (contact.nodes_a.empty())
          continue;
        contact.set(b,
                    numbers::invalid_unsigned_int,
                    w,
                    markers[i],
                    n,
                    gap,
                    wall.friction,
                    std::make_tuple(b, fields.size() + w, cell));
        contacts.push_back(contact);
      }
  }



  template <int dim>
  void
  Simulator<dim>::find_body_contacts()
  {
    const double h = grid.cell_size();

    // Every (node, body, compact node) where a body has mass, grouped by
    // node: the search costs what the bodies' own nodes cost.
    std::vector<std::tuple<NodeIndex, unsigned int, unsigned int>> entries;
    for (unsigned int b = 0; b < fields.size(); ++b)
      for (unsigned int k = 0; k < fields[b].dofs.n_nodes(); ++k)
        if (fields[b].mass[k * dim] > 0)
          entries.emplace_back(fields[b].dofs.global_node(k), b, k);
    std::sort(entries.begin(), entries.end());

    // The gap queries: the segments within 'radius' of the node, cut to the
    // strip of the patch's lines, n_side lines on each side of the node's,
    // which are within 'Gap patch' cells of it ('sure': see
    // OutlineSearch::nearest_crossing()).
    const auto        &search     = outline_searches;
    const double       radius     = 2 * h;
    const double       half_width = parameters.gap_patch * h;
    const double       sure       = radius - half_width;
    const unsigned int n_side =
      static_cast<unsigned int>(std::ceil(parameters.gap_patch / 0.25 - 1e-9));
    std::vector<unsigned int> near_a, near_b;

    // The unit outward normal of body b at compact node k, or zero.
    const auto outward = [&](const unsigned int b, const unsigned int k) {
      Tensor<1, dim> g;
      for (unsigned int d = 0; d < dim; ++d)
        g[d] = fields[b].mass_gradient[k * dim + d];
      const double norm = g.norm();
      return norm > 0 ? Tensor<1, dim>(g / norm) : Tensor<1, dim>();
    };

    for (unsigned int first = 0; first < entries.size();)
      {
        unsigned int last = first + 1;
        while (last < entries.size() &&
               std::get<0>(entries[last]) == std::get<0>(entries[first]))
          ++last;
        const NodeIndex  node = std::get<0>(entries[first]);
        const Point<dim> x    = grid.node_location(node);

        // Every pair of bodies with mass here: the normal points from b into
        // a, i.e. along b's outward normal and against a's.
        for (unsigned int i = first; i < last; ++i)
          for (unsigned int j = i + 1; j < last; ++j)
            {
              const auto [node_a, a, k_a] = entries[i];
              const auto [node_b, b, k_b] = entries[j];
              (void)node_a;
              (void)node_b;
              Tensor<1, dim> n    = outward(b, k_b) - outward(a, k_a);
              const double   norm = n.norm();
              if (norm < 1e-12)
                continue;
              n /= norm;

              // Activation by the geometric gap between the outlines.
              // Only the segments that a line of the patch can cross.
              search[a].segments_near(x, radius, near_a);
              search[b].segments_near(x, radius, near_b);
              search[a].keep_in_strip(x, n, half_width, near_a);
              search[b].keep_in_strip(x, n, half_width, near_b);
              const double t_a =
                search[a].nearest_crossing(x, n, near_a, radius);
              const double t_b =
                search[b].nearest_crossing(x, n, near_b, radius);
              if (!std::isfinite(t_a) || !std::isfinite(t_b))
                continue;
              double gap = t_a - t_b;
              // Over the node's patch: the smallest gap on lines a quarter
              // of a cell apart up to +- 'Gap patch' cells along the
              // tangent.
              if (parameters.gap_patch > 0)
                {
                  Tensor<1, dim> tangent;
                  tangent[0] = -n[1];
                  tangent[1] = n[0];
                  for (unsigned int k = 1; k <= n_side; ++k)
                    for (const double side : {-1., 1.})
                      {
                        const Point<dim> y = x + side * k *
                                                   parameters.gap_patch /
                                                   n_side * h * tangent;
                        const double s_a =
                          search[a].nearest_crossing(y, n, near_a, sure);
                        const double s_b =
                          search[b].nearest_crossing(y, n, near_b, sure);
                        if (std::isfinite(s_a) && std::isfinite(s_b))
                          gap = std::min(gap, s_a - s_b);
                      }
                }
              if (gap > parameters.activation_distance * h)
                continue;

              ContactPoint<dim> contact;
              contact.set(a,
                          b,
                          numbers::invalid_unsigned_int,
                          x,
                          n,
                          gap,
                          parameters.body_friction,
                          std::make_tuple(a, b, node));
              contact.nodes_a.emplace_back(k_a, 1.);
              contact.nodes_b.emplace_back(k_b, 1.);
              contacts.push_back(contact);
            }
        first = last;
      }
  }



  template <int dim>
  void
  Simulator<dim>::assemble_contact_compliance()
  {
    const unsigned int n = contacts.size();
    contact_problem.compliance.reinit(2 * n, 2 * n);

    // Which contacts touch each body, with the sign of the force on it.
    std::vector<std::vector<std::pair<unsigned int, double>>> touching(
      fields.size());
    for (unsigned int c = 0; c < n; ++c)
      {
        touching[contacts[c].body_a].emplace_back(c, 1.);
        if (contacts[c].body_b != numbers::invalid_unsigned_int)
          touching[contacts[c].body_b].emplace_back(c, -1.);
      }
    const auto nodes_of = [&](const unsigned int c, const double sign)
      -> const std::vector<std::pair<unsigned int, double>> & {
      return sign > 0 ? contacts[c].nodes_a : contacts[c].nodes_b;
    };

    // Per body, the directions (c, r) it needs: the normal of every
    // contact, the tangent of the frictional ones (with mu = 0 the
    // tangential rows and columns stay zero: no friction work). Each body's
    // block of G is computed by its owner rank; the values travel in one
    // exchange, in the order in which every rank adds them to G.
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    std::vector<std::vector<std::pair<unsigned int, unsigned int>>> directions(
      fields.size());
    std::size_t n_values = 0;
    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        for (const auto &[c, sign] : touching[b])
          {
            (void)sign;
            directions[b].emplace_back(c, 0);
            if (contacts[c].friction != 0)
              directions[b].emplace_back(c, 1);
          }
        n_values += directions[b].size() * directions[b].size();
      }
    std::vector<double> values(n_values, 0.);

    std::size_t offset = 0;
    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        const unsigned int m = directions[b].size();
        if (owner_rank[b] == rank && m > 0)
          {
            // The unit force of each direction on the body's nodes.
            const unsigned int          nd = fields[b].dofs.n_dofs();
            std::vector<Vector<double>> h(m, Vector<double>(nd)), x(m);
            for (unsigned int i = 0; i < m; ++i)
              {
                const auto [c, r]          = directions[b][i];
                const double          sign = contacts[c].body_a == b ? 1. : -1.;
                const Tensor<1, dim> &dir =
                  r == 0 ? contacts[c].normal : contacts[c].tangent;
                for (const auto &[k, w] : nodes_of(c, sign))
                  for (unsigned int d = 0; d < dim; ++d)
                    h[i][k * dim + d] += sign * w * dir[d];
              }
            // With a Cholesky factor K = L L^T, G = (L^{-1} H)^T (L^{-1} H):
            // one forward solve per direction. Otherwise h_i . K^{-1} h_j.
            const BandCholesky       *band = fields[b].band.get();
            std::vector<unsigned int> first(m, 0);
            for (unsigned int j = 0; j < m; ++j)
              if (band != nullptr)
                first[j] = band->forward_solve(x[j], h[j]);
              else
                solve_linear(b, h[j], x[j]);
            for (unsigned int j = 0; j < m; ++j)
              for (unsigned int i = 0; i < m; ++i)
                {
                  double value = 0;
                  if (band != nullptr)
                    {
                      if (i < j)
                        value = values[offset + j * m + i];
                      else
                        for (unsigned int k = std::max(first[i], first[j]);
                             k < nd;
                             ++k)
                          value += x[i][k] * x[j][k];
                    }
                  else
                    value = h[i] * x[j];
                  values[offset + i * m + j] = value;
                }
          }
        offset += m * m;
      }
    add_compliance_blocks(directions, directions, values);
  }



  template <int dim>
  void
  Simulator<dim>::add_compliance_blocks(
    const std::vector<std::vector<std::pair<unsigned int, unsigned int>>> &rows,
    const std::vector<std::vector<std::pair<unsigned int, unsigned int>>>
                        &columns,
    std::vector<double> &values)
  {
    if (Utilities::MPI::n_mpi_processes(mpi_communicator) > 1 &&
        !values.empty())
      Utilities::MPI::sum(ArrayView<const double>(values.data(), values.size()),
                          mpi_communicator,
                          ArrayView<double>(values.data(), values.size()));
    std::size_t offset = 0;
    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        if (!columns[b].empty())
          contact_problem.compliance.add(rows[b],
                                         columns[b],
                                         values.data() + offset,
                                         2 / dt);
        offset += rows[b].size() * columns[b].size();
      }
  }



  template <int dim>
  void
  Simulator<dim>::add_compliance_columns(
    const std::vector<unsigned int> &new_contacts)
  {
    const unsigned int n = contacts.size();
    Assert(contact_in_compliance.size() == n, ExcInternalError());
    std::vector<bool> is_new(n, false);
    for (const unsigned int c : new_contacts)
      {
        Assert(!contact_in_compliance[c], ExcInternalError());
        is_new[c] = true;
      }

    // Per body, the rows: the directions of every contact on it (the normal,
    // and the tangent of a frictional one), and the new columns among them.
    using Direction = std::pair<unsigned int, unsigned int>;
    std::vector<std::vector<Direction>> rows(fields.size()),
      columns(fields.size());
    const auto add_directions = [&](const unsigned int b,
                                    const unsigned int c) {
      for (unsigned int r = 0; r < (contacts[c].friction != 0 ? 2u : 1u); ++r)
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
    for (unsigned int b = 0; b < fields.size(); ++b)
      n_values += rows[b].size() * columns[b].size();
    std::vector<double> values(n_values, 0.);

    // The unit force of direction (c, r) on body b's nodes, as (dof, value).
    const auto unit_force = [&](const unsigned int b, const Direction &dir) {
      const ContactPoint<dim> &contact = contacts[dir.first];
      const bool               on_a    = contact.body_a == b;
      const Tensor<1, dim>    &d =
        dir.second == 0 ? contact.normal : contact.tangent;
      std::vector<std::pair<unsigned int, double>> entries;
      for (const auto &[k, w] : on_a ? contact.nodes_a : contact.nodes_b)
        for (unsigned int e = 0; e < dim; ++e)
          entries.emplace_back(k * dim + e, (on_a ? w : -w) * d[e]);
      return entries;
    };

    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    std::size_t offset = 0;
    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        const unsigned int m = rows[b].size(), m_new = columns[b].size();
        if (owner_rank[b] == rank && m_new > 0)
          {
            std::vector<std::vector<std::pair<unsigned int, double>>> h(m);
            unsigned int lowest = fields[b].dofs.n_dofs();
            for (unsigned int i = 0; i < m; ++i)
              {
                h[i] = unit_force(b, rows[b][i]);
                for (const auto &[dof, value] : h[i])
                  lowest = std::min(lowest, dof);
              }
            // Only the entries of x_j at the rows' dofs are needed: the back
            // substitution of a band factor stops at the lowest of them.
            const BandCholesky *band = fields[b].band.get();
            Vector<double>      f(fields[b].dofs.n_dofs()), x;
            for (unsigned int j = 0; j < m_new; ++j)
              {
                f = 0;
                for (const auto &[dof, value] : unit_force(b, columns[b][j]))
                  f[dof] += value;
                if (band != nullptr)
                  {
                    band->forward_solve(x, f);
                    band->backward_solve(x, lowest);
                  }
                else
                  solve_linear(b, f, x);
                for (unsigned int i = 0; i < m; ++i)
                  {
                    double value = 0;
                    for (const auto &[dof, w] : h[i])
                      value += w * x[dof];
                    values[offset + i * m_new + j] = value;
                  }
              }
          }
        offset += m * m_new;
      }
    add_compliance_blocks(rows, columns, values);
    for (const unsigned int c : new_contacts)
      contact_in_compliance[c] = true;
  }



  template <int dim>
  ContactSolverResult
  Simulator<dim>::solve_contacts_as_needed()
  {
    const unsigned int        n       = contacts.size();
    const ContactProblem     &problem = contact_problem;
    std::vector<unsigned int> needed;
    for (unsigned int c = 0; c < n; ++c)
      if (!contact_in_compliance[c] &&
          (contact_forces[2 * c] > 0 ||
           problem.free_velocity[2 * c] < problem.lower_bound[c]))
        needed.push_back(c);

    ContactSolverResult total;
    while (true)
      {
        if (!needed.empty())
          {
            TimerOutput::Scope t(*timer, "4 contact compliance");
            add_compliance_columns(needed);
          }
        TimerOutput::Scope        t(*timer, "4 contact solve");
        const ContactSolverResult result =
          solve_contacts(problem,
                         contact_forces,
                         parameters.contact_tolerance,
                         parameters.max_contact_sweeps);
        total.sweeps += result.sweeps;
        total.converged = result.converged;
        total.change    = result.change;

        // The contacts outside G take no force; with the forces found, would
        // their end velocity fall below the bound?
        Vector<double> v(problem.free_velocity);
        problem.compliance.vmult_add(v, contact_forces);
        needed.clear();
        for (unsigned int c = 0; c < n; ++c)
          if (!contact_in_compliance[c] && v[2 * c] < problem.lower_bound[c])
            needed.push_back(c);
        if (needed.empty())
          return total;
      }
  }



  template <int dim>
  void
  Simulator<dim>::contact_nodal_forces(const unsigned int    b,
                                       const Vector<double> &forces,
                                       Vector<double>       &nodal) const
  {
    nodal.reinit(fields[b].dofs.n_dofs());
    for (unsigned int c = 0; c < contacts.size(); ++c)
      {
        const ContactPoint<dim> &contact = contacts[c];
        if (contact.body_a != b && contact.body_b != b)
          continue;
        const Tensor<1, dim> f =
          forces[2 * c] * contact.normal + forces[2 * c + 1] * contact.tangent;
        const bool  on_a  = contact.body_a == b;
        const auto &nodes = on_a ? contact.nodes_a : contact.nodes_b;
        for (const auto &[k, w] : nodes)
          for (unsigned int d = 0; d < dim; ++d)
            nodal[k * dim + d] += (on_a ? w : -w) * f[d];
      }
  }



  template <int dim>
  Vector<double>
  Simulator<dim>::relative_velocities(
    const std::vector<Vector<double>> &v) const
  {
    Vector<double> result(2 * contacts.size());
    for (unsigned int c = 0; c < contacts.size(); ++c)
      {
        const ContactPoint<dim> &contact = contacts[c];
        Tensor<1, dim>           rel;
        for (const auto &[k, w] : contact.nodes_a)
          for (unsigned int d = 0; d < dim; ++d)
            rel[d] += w * v[contact.body_a][k * dim + d];
        if (contact.body_b != numbers::invalid_unsigned_int)
          {
            for (const auto &[k, w] : contact.nodes_b)
              for (unsigned int d = 0; d < dim; ++d)
                rel[d] -= w * v[contact.body_b][k * dim + d];
          }
        else
          rel -= wall_states[contact.wall].velocity;
        result[2 * c]     = rel * contact.normal;
        result[2 * c + 1] = rel * contact.tangent;
      }
    return result;
  }



  template class Simulator<2>;
} // namespace mpmcd
