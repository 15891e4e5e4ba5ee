#include <mpmcd/simulator.h>

#include <cmath>

namespace mpmcd
{
  template <int dim>
  void
  Simulator<dim>::find_contacts()
  {
    contacts.clear();
    for (unsigned int b = 0; b < fields.size(); ++b)
      for (unsigned int w = 0; w < parameters.walls.size(); ++w)
        find_wall_contacts(b, w);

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
        const double g = contacts[c].gap;
        double       bound;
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
  Simulator<dim>::find_wall_contacts(const unsigned int b, const unsigned int w)
  {
    AssertThrow(dim == 2, ExcNotImplemented());
    const WallParameters<dim> &wall  = parameters.walls[w];
    const BodyField<dim>      &field = fields[b];
    if (field.dofs.n_nodes() == 0)
      return;
    const double         h     = grid.cell_size();
    const Point<dim>     plane = wall.point + wall.velocity * time;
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

    for (unsigned int i = first; i <= last; ++i)
      {
        Point<dim> x;
        x[a]                = grid.lower_corner()[a] + i * h;
        x[m]                = plane[m] - n[a] * (x[a] - plane[a]) / n[m];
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
        const int    inward   = n[m] > 0 ? 1 : -1;
        const long   near_row = inward > 0 ? j + 1 : j;
        const long   far_row  = inward > 0 ? j : j + 1;
        const double w_near   = inward > 0 ? s : 1 - s;
        const double w_far    = 1 - w_near;

        ContactPoint<dim>  contact;
        const unsigned int k_near = body_node(near_row);
        const unsigned int k_far  = body_node(far_row);
        if (w_far == 0 || (k_far != numbers::invalid_unsigned_int &&
                           k_near != numbers::invalid_unsigned_int))
          {
            if (w_near > 0)
              {
                if (k_near == numbers::invalid_unsigned_int)
                  continue;
                contact.nodes_a.emplace_back(k_near, w_near);
              }
            if (w_far > 0)
              contact.nodes_a.emplace_back(k_far, w_far);
          }
        else if (k_near != numbers::invalid_unsigned_int)
          {
            const unsigned int k_next = body_node(near_row + inward);
            if (k_next != numbers::invalid_unsigned_int)
              {
                contact.nodes_a.emplace_back(k_near, w_near + 2 * w_far);
                contact.nodes_a.emplace_back(k_next, -w_far);
              }
            else
              contact.nodes_a.emplace_back(k_near, 1.);
          }
        else if (k_far != numbers::invalid_unsigned_int && w_near == 0)
          contact.nodes_a.emplace_back(k_far, 1.);
        else
          continue;

        const double gap = outlines[b].nearest_crossing(x, n);
        if (!std::isfinite(gap) || gap > parameters.activation_distance * h)
          continue;

        contact.body_a     = b;
        contact.body_b     = numbers::invalid_unsigned_int;
        contact.wall       = w;
        contact.location   = x;
        contact.normal     = n;
        contact.tangent[0] = -n[1];
        contact.tangent[1] = n[0];
        contact.gap        = gap;
        contact.friction   = wall.friction;
        contact.key = std::make_tuple(b, fields.size() + w, NodeIndex(i));
        contacts.push_back(contact);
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

    for (unsigned int b = 0; b < fields.size(); ++b)
      {
        const unsigned int nd = fields[b].dofs.n_dofs();
        Vector<double>     rhs(nd), x;
        for (const auto &[c, sign] : touching[b])
          for (unsigned int r = 0; r < 2; ++r)
            {
              // No friction, no tangential column.
              if (r == 1 && contacts[c].friction == 0)
                continue;
              const Tensor<1, dim> &dir =
                r == 0 ? contacts[c].normal : contacts[c].tangent;
              rhs = 0;
              for (const auto &[k, w] : nodes_of(c, sign))
                for (unsigned int d = 0; d < dim; ++d)
                  rhs[k * dim + d] += sign * w * dir[d];
              solve_linear(b, rhs, x);

              for (const auto &[c2, sign2] : touching[b])
                for (unsigned int r2 = 0; r2 < 2; ++r2)
                  {
                    const Tensor<1, dim> &dir2 =
                      r2 == 0 ? contacts[c2].normal : contacts[c2].tangent;
                    double value = 0;
                    for (const auto &[k2, w2] : nodes_of(c2, sign2))
                      for (unsigned int d = 0; d < dim; ++d)
                        value += sign2 * w2 * dir2[d] * x[k2 * dim + d];
                    contact_problem.compliance(2 * c2 + r2, 2 * c + r) +=
                      2 / dt * value;
                  }
            }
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
          rel -= parameters.walls[contact.wall].velocity;
        result[2 * c]     = rel * contact.normal;
        result[2 * c + 1] = rel * contact.tangent;
      }
    return result;
  }



  template class Simulator<2>;
} // namespace mpmcd
