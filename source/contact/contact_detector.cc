#include <mpmcd/base/utilities.h>
#include <mpmcd/contact/contact_detector.h>
#include <mpmcd/geometry/contact_frame.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <tuple>

namespace mpmcd
{
  template <int dim>
  ContactDetector<dim>::ContactDetector(const Parameters<dim>     &parameters,
                                        const BackgroundGrid<dim> &grid)
    : parameters(parameters)
    , grid(grid)
  {}



  template <int dim>
  void
  ContactDetector<dim>::detect(const BodySystem<dim> &bodies,
                               const Walls<dim>      &walls,
                               ContactSet<dim>       &contacts)
  {
    contacts.clear();
    const unsigned int nb = bodies.n_bodies();
    // The outlines' segments on buckets of a cell: a gap query looks at the
    // segments within two cells first. Built body by body on threads.
    searches.clear();
    within_a_cell.assign(nb, false);
    if (nb > 1 || walls.n_walls() > 0)
      {
        std::vector<std::optional<OutlineSearch<dim>>> built(nb);
        std::vector<char>                              small(nb, 0);
        for_each_index(nb, [&](const unsigned int b) {
          built[b].emplace(bodies.body(b).outline, grid.cell_size());
          const auto &markers = bodies.body(b).outline.markers();
          if (markers.empty())
            return;
          Point<dim> lo = markers[0], hi = markers[0];
          for (const auto &x : markers)
            for (unsigned int d = 0; d < dim; ++d)
              {
                lo[d] = std::min(lo[d], x[d]);
                hi[d] = std::max(hi[d], x[d]);
              }
          bool fits = true;
          for (unsigned int d = 0; d < dim; ++d)
            fits = fits && hi[d] - lo[d] < grid.cell_size();
          small[b] = fits;
        });
        searches.reserve(nb);
        for (unsigned int b = 0; b < nb; ++b)
          {
            searches.push_back(std::move(*built[b]));
            within_a_cell[b] = small[b];
          }
      }

    // The wall contacts of each body into its own set, on threads; then
    // appended in the order of the bodies.
    if (walls.n_walls() > 0)
      {
        std::vector<ContactSet<dim>> at_walls(nb);
        for_each_index(nb, [&](const unsigned int b) {
          for (unsigned int w = 0; w < walls.n_walls(); ++w)
            if (parameters.contact.wall_contacts == WallContacts::outline)
              find_wall_outline_contacts(bodies, walls, b, w, at_walls[b]);
            else
              find_wall_contacts(bodies, walls, b, w, at_walls[b]);
        });
        for (auto &set : at_walls)
          contacts.append(set);
      }
    // No contact search with one body.
    if (nb > 1)
      find_body_contacts(bodies, contacts);
  }



  template <int dim>
  void
  ContactDetector<dim>::find_wall_contacts(const BodySystem<dim> &bodies,
                                           const Walls<dim>      &walls,
                                           const unsigned int     b,
                                           const unsigned int     w,
                                           ContactSet<dim>       &contacts)
  {
    if constexpr (dim == 3)
      {
        find_wall_plane_contacts(bodies, walls, b, w, contacts);
        return;
      }
    if (parameters.contact.wall_contacts == WallContacts::lines_and_outline)
      {
        find_wall_line_and_outline_contacts(bodies, walls, b, w, contacts);
        return;
      }
    find_wall_line_contacts(bodies, walls, b, w, contacts);
  }



  template <int dim>
  void
  ContactDetector<dim>::find_wall_line_contacts(const BodySystem<dim> &bodies,
                                                const Walls<dim>      &walls,
                                                const unsigned int     b,
                                                const unsigned int     w,
                                                ContactSet<dim>       &contacts)
  {
    const WallParameters<dim> &wall  = parameters.walls[w];
    const BodyField<dim>      &field = bodies.body(b).field;
    if (field.dofs.n_nodes() == 0)
      return;
    const double         h     = grid.cell_size();
    const Point<dim>     plane = walls.state(w).point;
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
    const unsigned int per_cell = parameters.contact.wall_points_per_cell;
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

          searches[b].segments_near(x, 2 * h, near);
          const double gap = searches[b].nearest_crossing(x, n, near, 2 * h);
          if (!std::isfinite(gap) ||
              gap > parameters.contact.activation_distance * h)
            continue;

          contact.set(b,
                      numbers::invalid_unsigned_int,
                      w,
                      x,
                      n,
                      gap,
                      wall.friction,
                      std::make_tuple(b,
                                      bodies.n_bodies() + w,
                                      NodeIndex((first + l) * per_cell + q)));
          contacts.add(contact);
        }
  }



  template <int dim>
  void
  ContactDetector<dim>::find_wall_line_and_outline_contacts(
    const BodySystem<dim> &bodies,
    const Walls<dim>      &walls,
    const unsigned int     b,
    const unsigned int     w,
    ContactSet<dim>       &contacts)
  {
    const WallParameters<dim> &wall = parameters.walls[w];
    if (bodies.body(b).field.dofs.n_nodes() == 0)
      return;
    const double         h     = grid.cell_size();
    const Point<dim>     plane = walls.state(w).point;
    const Tensor<1, dim> n     = wall.normal;
    const unsigned int   a     = std::abs(n[1]) >= std::abs(n[0]) ? 0 : 1;

    // The contacts at the grid lines, and each line's gap.
    ContactSet<dim> lines;
    find_wall_line_contacts(bodies, walls, b, w, lines);
    const unsigned int     per_cell = parameters.contact.wall_points_per_cell;
    std::map<long, double> line_gap;
    for (const auto &contact : lines.points())
      {
        contacts.add(contact);
        const NodeIndex k = std::get<2>(contact.key);
        if (k % per_cell == 0)
          line_gap[long(k / per_cell)] = contact.gap;
      }
    const auto gap_at = [&](const long line) {
      const auto it = line_gap.find(line);
      return it == line_gap.end() ? std::numeric_limits<double>::infinity() :
                                    it->second;
    };

    // Between two lines, the marker closest to the wall.
    const auto &markers = bodies.body(b).outline.markers();
    std::map<long, std::pair<double, unsigned int>> closest;
    for (unsigned int i = 0; i < markers.size(); ++i)
      {
        const double gap = (markers[i] - plane) * n;
        if (gap > parameters.contact.activation_distance * h)
          continue;
        const long strip = static_cast<long>(
          std::floor((markers[i][a] - grid.lower_corner()[a]) / h));
        const auto it = closest.find(strip);
        if (it == closest.end() || gap < it->second.first)
          closest[strip] = {gap, i};
      }
    // Gaps within this of each other are equal (round-off of the lines'
    // crossings and of a contact's closure).
    const double tie   = 1e-4 * h;
    const double allow = parameters.contact.wall_sag_allowance;
    for (const auto &[strip, entry] : closest)
      {
        const auto [gap, i] = entry;
        // Where the outline touches the wall at both lines, it is held
        // there: the outline between them (its curvature, which the nodal
        // field cannot flatten) is left inside the wall.
        const double g0 = gap_at(strip), g1 = gap_at(strip + 1);
        if (std::max(g0, g1) <= std::max(gap, 0.) + tie)
          continue;
        // Otherwise a contact at the marker if it is closer to the wall
        // than both lines, less the allowed part of the outline's sagitta
        // below the chord between the lines' crossings.
        double allowed_gap = gap;
        if (std::isfinite(g0) && std::isfinite(g1))
          {
            const double s =
              (markers[i][a] - grid.lower_corner()[a]) / h - strip;
            allowed_gap += allow * std::max(0., (1 - s) * g0 + s * g1 - gap);
          }
        if (allowed_gap >= std::min(g0, g1) - tie)
          continue;
        ContactPoint<dim> contact;
        bodies.interpolation_weights(b, markers[i], contact.nodes_a);
        if (contact.nodes_a.empty())
          continue;
        contact.set(b,
                    numbers::invalid_unsigned_int,
                    w,
                    markers[i],
                    n,
                    allowed_gap,
                    wall.friction,
                    std::make_tuple(b,
                                    bodies.n_bodies() + w,
                                    NodeIndex(per_cell * (grid.n_cells(a) + 2) +
                                              strip)));
        contacts.add(contact);
      }
  }



  template <int dim>
  void
  ContactDetector<dim>::find_wall_outline_contacts(
    const BodySystem<dim> &bodies,
    const Walls<dim>      &walls,
    const unsigned int     b,
    const unsigned int     w,
    ContactSet<dim>       &contacts)
  {
    const WallParameters<dim> &wall = parameters.walls[w];
    if (bodies.body(b).field.dofs.n_nodes() == 0)
      return;
    const double         h     = grid.cell_size();
    const Point<dim>     plane = walls.state(w).point;
    const Tensor<1, dim> n     = wall.normal;

    // One contact per grid cell that holds outline markers near the wall:
    // at the marker closest to the wall (more would constrain the few nodes
    // of a cell many times over). The gap is the marker's distance to the
    // plane; the body's velocity is interpolated at the marker, as the
    // marker itself moves.
    const auto &markers = bodies.body(b).outline.markers();
    std::map<NodeIndex, std::pair<double, unsigned int>> closest;
    for (unsigned int i = 0; i < markers.size(); ++i)
      {
        const double gap = (markers[i] - plane) * n;
        if (gap > parameters.contact.activation_distance * h)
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
        bodies.interpolation_weights(b, markers[i], contact.nodes_a);
        if (contact.nodes_a.empty())
          continue;
        contact.set(b,
                    numbers::invalid_unsigned_int,
                    w,
                    markers[i],
                    n,
                    gap,
                    wall.friction,
                    std::make_tuple(b, bodies.n_bodies() + w, cell));
        contacts.add(contact);
      }
  }



  template <int dim>
  void
  ContactDetector<dim>::find_body_contacts(const BodySystem<dim> &bodies,
                                           ContactSet<dim>       &contacts)
  {
    // Every (node, body, compact node) where a body has mass, grouped by
    // node: the search costs what the bodies' own nodes cost.
    std::vector<NodeEntry> entries;
    for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
      for (unsigned int k = 0; k < bodies.body(b).field.dofs.n_nodes(); ++k)
        if (bodies.body(b).field.mass[k * dim] > 0)
          entries.emplace_back(bodies.body(b).field.dofs.global_node(k), b, k);
    std::sort(entries.begin(), entries.end());

    // The nodes where two or more bodies have mass, [first, last) in the
    // entries; their pairs on threads, a fixed number of nodes per task,
    // each task into its own set, appended in the order of the nodes: the
    // contacts and their order do not depend on the threads.
    std::vector<std::pair<unsigned int, unsigned int>> shared;
    for (unsigned int first = 0; first < entries.size();)
      {
        unsigned int last = first + 1;
        while (last < entries.size() &&
               std::get<0>(entries[last]) == std::get<0>(entries[first]))
          ++last;
        if (last - first > 1)
          shared.emplace_back(first, last);
        first = last;
      }
    const unsigned int nodes_per_task = 32;
    const unsigned int n_tasks =
      (shared.size() + nodes_per_task - 1) / nodes_per_task;
    std::vector<ContactSet<dim>> found(n_tasks);
    for_each_index(n_tasks, [&](const unsigned int t) {
      std::vector<unsigned int> near_a, near_b;
      const unsigned int        end =
        std::min<unsigned int>(shared.size(), (t + 1) * nodes_per_task);
      for (unsigned int i = t * nodes_per_task; i < end; ++i)
        find_node_contacts(bodies,
                           entries,
                           shared[i].first,
                           shared[i].second,
                           near_a,
                           near_b,
                           found[t]);
    });
    for (auto &set : found)
      contacts.append(set);
  }



  template <int dim>
  void
  ContactDetector<dim>::find_node_contacts(
    const BodySystem<dim>        &bodies,
    const std::vector<NodeEntry> &entries,
    const unsigned int            first,
    const unsigned int            last,
    std::vector<unsigned int>    &near_a,
    std::vector<unsigned int>    &near_b,
    ContactSet<dim>              &contacts) const
  {
    const double h = grid.cell_size();

    // The gap queries: the segments within 'radius' of the node, cut to the
    // strip of the patch's lines, n_side lines on each side of the node's,
    // which are within 'Gap patch' cells of it ('sure': see
    // OutlineSearch::nearest_crossing()).
    const auto        &search     = searches;
    const double       radius     = 2 * h;
    const double       half_width = parameters.contact.gap_patch * h;
    const double       sure       = radius - half_width;
    const unsigned int n_side     = static_cast<unsigned int>(
      std::ceil(parameters.contact.gap_patch / 0.25 - 1e-9));

    // The unit outward normal of body b at compact node k, or zero.
    const auto outward = [&](const unsigned int b, const unsigned int k) {
      Tensor<1, dim> g;
      for (unsigned int d = 0; d < dim; ++d)
        g[d] = bodies.body(b).field.mass_gradient[k * dim + d];
      const double norm = g.norm();
      return norm > 0 ? Tensor<1, dim>(g / norm) : Tensor<1, dim>();
    };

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
          const double t_a = search[a].nearest_crossing(x, n, near_a, radius);
          const double t_b = search[b].nearest_crossing(x, n, near_b, radius);
          // A body within a cell can lie between the node's line and the
          // next grid line, missed by the line: then the patch's lines
          // alone measure the gap, so that bodies that share the node are
          // not missed. (A larger body is always crossed by the line of
          // some node it shares: its pairs keep the node's line.)
          const bool crossed = std::isfinite(t_a) && std::isfinite(t_b);
          if (!crossed && !((std::isfinite(t_a) || within_a_cell[a]) &&
                            (std::isfinite(t_b) || within_a_cell[b])))
            continue;
          double gap =
            crossed ? t_a - t_b : std::numeric_limits<double>::infinity();
          // Over the node's patch: the smallest gap on lines a quarter
          // of a cell apart up to +- 'Gap patch' cells along the
          // tangent.
          if (parameters.contact.gap_patch > 0)
            {
              // 2D: along the tangent; 3D: along both tangents (a cross).
              std::array<Tensor<1, dim>, dim - 1> tangents;
              tangents[0] = ContactFrame<dim>::tangent(n);
              if constexpr (dim == 3)
                tangents[1] = cross_product_3d(n, tangents[0]);
              for (const Tensor<1, dim> &tangent : tangents)
                for (unsigned int k = 1; k <= n_side; ++k)
                  for (const double side : {-1., 1.})
                    {
                      const Point<dim> y = x + side * k *
                                                 parameters.contact.gap_patch /
                                                 n_side * h * tangent;
                      const double s_a =
                        search[a].nearest_crossing(y, n, near_a, sure);
                      const double s_b =
                        search[b].nearest_crossing(y, n, near_b, sure);
                      if (std::isfinite(s_a) && std::isfinite(s_b))
                        gap = std::min(gap, s_a - s_b);
                    }
            }
          if (!std::isfinite(gap) ||
              gap > parameters.contact.activation_distance * h)
            continue;

          ContactPoint<dim> contact;
          contact.set(a,
                      b,
                      numbers::invalid_unsigned_int,
                      x,
                      n,
                      gap,
                      parameters.contact.body_friction,
                      std::make_tuple(a, b, node));
          contact.nodes_a.emplace_back(k_a, 1.);
          contact.nodes_b.emplace_back(k_b, 1.);
          contacts.add(contact);
        }
  }



  template class ContactDetector<2>;
  template class ContactDetector<3>;
} // namespace mpmcd
