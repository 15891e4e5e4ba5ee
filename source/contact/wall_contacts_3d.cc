#include <mpmcd/contact/contact_detector.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace mpmcd
{
  template <int dim>
  void
  ContactDetector<dim>::find_wall_plane_contacts(const BodySystem<dim> &bodies,
                                                 const Walls<dim>      &walls,
                                                 const unsigned int     b,
                                                 const unsigned int     w,
                                                 ContactSet<dim> &contacts)
  {
    const WallParameters<dim> &wall  = parameters.walls[w];
    const BodyField<dim>      &field = bodies.body(b).field;
    if (field.dofs.n_nodes() == 0)
      return;
    const double         h     = grid.cell_size();
    const Point<dim>     plane = walls.state(w).point;
    const Tensor<1, dim> n     = wall.normal;

    // The grid axis closest to the normal, m, and the others: contacts lie
    // where the wall's plane crosses the grid lines along m, one per column
    // of the other coordinates, as the 2D rule's along the grid lines.
    unsigned int m = 0;
    for (unsigned int d = 1; d < dim; ++d)
      if (std::abs(n[d]) > std::abs(n[m]))
        m = d;
    std::array<unsigned int, dim - 1> across;
    for (unsigned int d = 0, i = 0; d < dim; ++d)
      if (d != m)
        across[i++] = d;

    // The body's extent in column indices.
    std::array<unsigned int, dim - 1> first, last;
    first.fill(numbers::invalid_unsigned_int);
    last.fill(0);
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        const auto c = grid.node_coordinates(field.dofs.global_node(k));
        for (unsigned int i = 0; i < dim - 1; ++i)
          {
            first[i] = std::min(first[i], c[across[i]]);
            last[i]  = std::max(last[i], c[across[i]]);
          }
      }

    std::vector<unsigned int>         near;
    std::array<unsigned int, dim - 1> column = first;
    while (true)
      {
        // Where the plane crosses the column's line.
        Point<dim> x;
        double     offset = 0;
        for (unsigned int i = 0; i < dim - 1; ++i)
          {
            const unsigned int d = across[i];
            x[d]                 = grid.lower_corner()[d] + column[i] * h;
            offset += n[d] * (x[d] - plane[d]);
          }
        x[m] = plane[m] - offset / n[m];

        // The body's velocity there, from the nodes on either side of the
        // plane along the line; extrapolated from the body's side where the
        // body has no node beyond the plane (as in 2D).
        std::vector<std::pair<unsigned int, double>> nodes;
        const double s_real = (x[m] - grid.lower_corner()[m]) / h;
        if (s_real >= -1e-12 && s_real <= grid.n_cells(m) + 1e-12)
          {
            long   j = static_cast<long>(std::floor(s_real));
            double s = s_real - j;
            if (s > 1 - 1e-12)
              {
                ++j;
                s = 0;
              }
            if (s < 1e-12)
              s = 0;
            const auto body_node = [&](const long row) {
              if (row < 0 || row > long(grid.n_cells(m)))
                return numbers::invalid_unsigned_int;
              std::array<unsigned int, dim> coordinates;
              for (unsigned int i = 0; i < dim - 1; ++i)
                coordinates[across[i]] = column[i];
              coordinates[m] = row;
              return field.dofs.node(grid.node_index(coordinates));
            };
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
                if (w_near > 0 && k_near != numbers::invalid_unsigned_int)
                  nodes.emplace_back(k_near, w_near);
                if (w_far > 0)
                  nodes.emplace_back(k_far, w_far);
                if (w_near > 0 && k_near == numbers::invalid_unsigned_int)
                  nodes.clear();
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

        if (!nodes.empty())
          {
            searches[b].segments_near(x, 2 * h, near);
            const double gap = searches[b].nearest_crossing(x, n, near, 2 * h);
            if (std::isfinite(gap) &&
                gap <= parameters.contact.activation_distance * h)
              {
                ContactPoint<dim> contact;
                contact.nodes_a = nodes;
                NodeIndex key   = 0;
                for (int i = dim - 2; i >= 0; --i)
                  key = key * (grid.n_cells(across[i]) + 1) + column[i];
                contact.set(b,
                            numbers::invalid_unsigned_int,
                            w,
                            x,
                            n,
                            gap,
                            wall.friction,
                            std::make_tuple(b, bodies.n_bodies() + w, key));
                contacts.add(contact);
              }
          }

        // The next column.
        unsigned int i = 0;
        for (; i < dim - 1; ++i)
          {
            if (++column[i] <= last[i])
              break;
            column[i] = first[i];
          }
        if (i == dim - 1)
          break;
      }
  }



  template class ContactDetector<3>;
} // namespace mpmcd
