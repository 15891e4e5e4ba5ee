#include <mpmcd/geometry/surface.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <queue>
#include <tuple>
#include <unordered_map>

namespace mpmcd
{
  namespace
  {
    /**
     * Update @p best with the crossing of the line through @p origin along
     * the unit direction @p direction with the segment from @p p to @p q,
     * both in one plane: as Outline<2>'s segment crossing, with the cross
     * products taken along the plane's normal.
     */
    void
    add_coplanar_segment_crossing(const Point<3>     &p,
                                  const Point<3>     &q,
                                  const Point<3>     &origin,
                                  const Tensor<1, 3> &direction,
                                  double             &best)
    {
      const Tensor<1, 3> w     = p - origin;
      const Tensor<1, 3> e     = q - p;
      const Tensor<1, 3> m     = cross_product_3d(direction, e);
      const double       scale = e.norm();
      if (m.norm() <= 1e-12 * scale)
        {
          // An edge along the line: its ends are crossings.
          if (cross_product_3d(w, direction).norm() <= 1e-12 * scale)
            for (const double t : {w * direction, (w + e) * direction})
              if (std::abs(t) < std::abs(best))
                best = t;
          return;
        }
      // Not in one plane after all (a degenerate triangle's normal is
      // round-off): the lines pass each other.
      if (std::abs(w * m) > 1e-12 * m.norm() * (scale + w.norm()))
        return;
      // origin + t d = p + s e
      const double mm = m * m;
      const double t  = (cross_product_3d(w, e) * m) / mm;
      const double s  = (cross_product_3d(w, direction) * m) / mm;
      if (s >= -1e-12 && s <= 1 + 1e-12 && std::abs(t) < std::abs(best))
        best = t;
    }



    /**
     * The geodesic sphere of radius @p radius about @p center with each
     * face of the icosahedron split into @p n^2 triangles: its points and
     * triangles (counter-clockwise seen from outside).
     */
    void
    subdivided_icosahedron(const Point<3>                           &center,
                           const double                              radius,
                           const unsigned int                        n,
                           std::vector<Point<3>>                    &points,
                           std::vector<std::array<unsigned int, 3>> &triangles)
    {
      // The icosahedron (0, +-1, +-phi) and its cyclic permutations: the
      // midpoints of six of its edges lie on the axes.
      const double          phi = (1 + std::sqrt(5.)) / 2;
      std::vector<Point<3>> corners;
      for (unsigned int axis = 0; axis < 3; ++axis)
        for (const double a : {-1., 1.})
          for (const double b : {-phi, phi})
            {
              Point<3> v;
              v[(axis + 1) % 3] = a;
              v[(axis + 2) % 3] = b;
              corners.push_back(v);
            }
      // Its edges have length 2, its faces are the triples of corners
      // joined by edges, turned to face outward.
      const auto joined = [&](const unsigned int i, const unsigned int j) {
        return std::abs(corners[i].distance_square(corners[j]) - 4) < 1e-9;
      };
      std::vector<std::array<unsigned int, 3>> faces;
      for (unsigned int i = 0; i < 12; ++i)
        for (unsigned int j = i + 1; j < 12; ++j)
          for (unsigned int k = j + 1; k < 12; ++k)
            if (joined(i, j) && joined(j, k) && joined(i, k))
              {
                const Tensor<1, 3> normal =
                  cross_product_3d(corners[j] - corners[i],
                                   corners[k] - corners[i]);
                if (normal * corners[i] > 0)
                  faces.push_back({{i, j, k}});
                else
                  faces.push_back({{i, k, j}});
              }
      Assert(faces.size() == 20, ExcInternalError());

      // Exact on the axes: (0, 0, phi) goes to the centre + (0, 0, radius).
      const auto project = [&](const Point<3> &x) {
        return Point<3>(center + radius * (x / x.norm()));
      };
      points.clear();
      triangles.clear();
      for (const auto &c : corners)
        points.push_back(project(c));
      // The points inside each edge, from its lower corner to its higher.
      std::map<std::pair<unsigned int, unsigned int>, unsigned int> edge_first;
      const auto on_edge = [&](const unsigned int u,
                               const unsigned int v,
                               const unsigned int k) {
        const unsigned int lo = std::min(u, v), hi = std::max(u, v);
        auto               e = edge_first.find({lo, hi});
        if (e == edge_first.end())
          {
            e = edge_first.emplace(std::make_pair(lo, hi), points.size()).first;
            for (unsigned int l = 1; l < n; ++l)
              points.push_back(project(
                corners[lo] + (double(l) / n) * (corners[hi] - corners[lo])));
          }
        return e->second + (u < v ? k : n - k) - 1;
      };

      // Point (i, j) of a face (a, b, c) is at a + i/n (b - a) + j/n (c - a).
      std::vector<unsigned int> index((n + 1) * (n + 1));
      for (const auto &f : faces)
        {
          const unsigned int a = f[0], b = f[1], c = f[2];
          for (unsigned int i = 0; i <= n; ++i)
            for (unsigned int j = 0; i + j <= n; ++j)
              {
                unsigned int &k = index[i * (n + 1) + j];
                if (i == 0 && j == 0)
                  k = a;
                else if (i == n)
                  k = b;
                else if (j == n)
                  k = c;
                else if (j == 0)
                  k = on_edge(a, b, i);
                else if (i == 0)
                  k = on_edge(a, c, j);
                else if (i + j == n)
                  k = on_edge(b, c, j);
                else
                  {
                    k = points.size();
                    points.push_back(project(
                      corners[a] + (double(i) / n) * (corners[b] - corners[a]) +
                      (double(j) / n) * (corners[c] - corners[a])));
                  }
              }
          const auto at = [&](const unsigned int i, const unsigned int j) {
            return index[i * (n + 1) + j];
          };
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; i + j < n; ++j)
              {
                triangles.push_back({{at(i, j), at(i + 1, j), at(i, j + 1)}});
                if (i + j + 1 < n)
                  triangles.push_back(
                    {{at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}});
              }
        }
    }
  } // namespace



  void
  add_triangle_crossing(const Point<3>     &a,
                        const Point<3>     &b,
                        const Point<3>     &c,
                        const Point<3>     &origin,
                        const Tensor<1, 3> &direction,
                        double             &best)
  {
    const Tensor<1, 3> e1     = b - a;
    const Tensor<1, 3> e2     = c - a;
    const Tensor<1, 3> p      = cross_product_3d(direction, e2);
    const double       det    = e1 * p;
    const Tensor<1, 3> normal = cross_product_3d(e1, e2);
    const double       scale  = normal.norm();
    const Tensor<1, 3> w      = origin - a;
    if (std::abs(det) <= 1e-12 * scale)
      {
        // The line is parallel to the triangle: it crosses it only in its
        // plane, where it crosses its edges.
        if (std::abs(w * normal) <=
            1e-12 * scale * (e1.norm() + e2.norm() + (c - b).norm()))
          {
            add_coplanar_segment_crossing(a, b, origin, direction, best);
            add_coplanar_segment_crossing(b, c, origin, direction, best);
            add_coplanar_segment_crossing(c, a, origin, direction, best);
          }
        return;
      }
    // origin + t d = a + u e1 + v e2
    const double u = (w * p) / det;
    if (u < -1e-12 || u > 1 + 1e-12)
      return;
    const Tensor<1, 3> q = cross_product_3d(w, e1);
    const double       v = (direction * q) / det;
    if (v < -1e-12 || u + v > 1 + 1e-12)
      return;
    const double t = (e2 * q) / det;
    if (std::abs(t) < std::abs(best))
      best = t;
  }



  double
  enclosed_volume(const std::vector<Point<3>>                    &points,
                  const std::vector<std::array<unsigned int, 3>> &triangles)
  {
    if (triangles.empty())
      return 0;
    // Measured from a point of the surface, not from the coordinates'
    // origin: no cancellation for a surface far from it.
    const Point<3> &o      = points[triangles[0][0]];
    double          volume = 0;
    for (const auto &t : triangles)
      volume += (points[t[0]] - o) *
                cross_product_3d(points[t[1]] - o, points[t[2]] - o);
    return volume / 6;
  }



  std::vector<unsigned int>
  bisect_long_edges(std::vector<Point<3>>                    &points,
                    std::vector<std::array<unsigned int, 3>> &triangles,
                    const double                              max_spacing)
  {
    Assert(max_spacing > 0, ExcInternalError());
    // The triangle that holds each directed edge.
    const auto key = [](const unsigned int a, const unsigned int b) {
      return (std::uint64_t(a) << 32) | b;
    };
    std::unordered_map<std::uint64_t, unsigned int> owner;
    for (unsigned int i = 0; i < triangles.size(); ++i)
      for (unsigned int k = 0; k < 3; ++k)
        {
          const bool added =
            owner.emplace(key(triangles[i][k], triangles[i][(k + 1) % 3]), i)
              .second;
          (void)added;
          Assert(added,
                 ExcMessage("A directed edge in two triangles: the surface "
                            "is not consistently oriented."));
        }

    // The edges to split, longest first (ties by their ends' indices),
    // each as (length, lower end, higher end).
    std::priority_queue<std::tuple<double, unsigned int, unsigned int>> queue;
    const auto push = [&](const unsigned int a, const unsigned int b) {
      const double length = points[a].distance(points[b]);
      if (length > max_spacing)
        queue.emplace(length, std::min(a, b), std::max(a, b));
    };
    for (const auto &t : triangles)
      for (unsigned int k = 0; k < 3; ++k)
        {
          const unsigned int a = t[k], b = t[(k + 1) % 3];
          // Each edge once: from the triangle holding it from lower to
          // higher end, or from its only triangle.
          if (a < b || owner.find(key(b, a)) == owner.end())
            push(a, b);
        }

    // Replace triangle i, which holds the directed edge from a to b, by the
    // two halves on either side of m, the edge's midpoint.
    const auto split = [&](const unsigned int i,
                           const unsigned int a,
                           const unsigned int b,
                           const unsigned int m) {
      const auto  &t = triangles[i];
      unsigned int k = 0;
      while (t[k] != a)
        ++k;
      Assert(t[(k + 1) % 3] == b, ExcInternalError());
      const unsigned int c = t[(k + 2) % 3];
      const unsigned int j = triangles.size();
      triangles[i]         = {{a, m, c}};
      triangles.push_back({{m, b, c}});
      owner.erase(key(a, b));
      owner[key(a, m)] = i;
      owner[key(m, c)] = i;
      owner[key(m, b)] = j;
      owner[key(b, c)] = j;
      owner[key(c, m)] = j;
      push(m, c);
    };

    std::vector<unsigned int> nearer;
    while (!queue.empty())
      {
        const unsigned int a = std::get<1>(queue.top());
        const unsigned int b = std::get<2>(queue.top());
        queue.pop();
        // The triangles on either side (none: split already).
        const auto ab = owner.find(key(a, b));
        const auto ba = owner.find(key(b, a));
        if (ab == owner.end() && ba == owner.end())
          continue;
        const unsigned int none  = numbers::invalid_unsigned_int;
        const unsigned int left  = ab != owner.end() ? ab->second : none;
        const unsigned int right = ba != owner.end() ? ba->second : none;
        const unsigned int m     = points.size();
        points.push_back(points[a] + 0.5 * (points[b] - points[a]));
        nearer.push_back(a);
        if (left != none)
          split(left, a, b, m);
        if (right != none)
          split(right, b, a, m);
        push(a, m);
        push(m, b);
      }
    return nearer;
  }



  void
  geodesic_sphere(const Point<3>                           &center,
                  const double                              radius,
                  const double                              spacing,
                  std::vector<Point<3>>                    &points,
                  std::vector<std::array<unsigned int, 3>> &triangles)
  {
    AssertThrow(spacing > 0, ExcMessage("The spacing must be positive."));
    // The n edges along an icosahedron's edge span at least its chord.
    const double chord = 4 / std::sqrt(10 + 2 * std::sqrt(5.)) * radius;
    unsigned int n     = std::max(1., std::ceil(chord / spacing));
    n += n % 2;
    while (true)
      {
        subdivided_icosahedron(center, radius, n, points, triangles);
        double longest = 0;
        for (const auto &t : triangles)
          for (unsigned int k = 0; k < 3; ++k)
            longest =
              std::max(longest, points[t[k]].distance(points[t[(k + 1) % 3]]));
        if (longest <= spacing)
          return;
        n += 2;
      }
  }



  void
  box_surface(const Point<3>                           &lower,
              const Point<3>                           &upper,
              const double                              spacing,
              std::vector<Point<3>>                    &points,
              std::vector<std::array<unsigned int, 3>> &triangles)
  {
    AssertThrow(spacing > 0, ExcMessage("The spacing must be positive."));
    unsigned int n[3];
    for (unsigned int d = 0; d < 3; ++d)
      n[d] = std::max(1., std::ceil((upper[d] - lower[d]) / spacing));
    // The points of the box's lattice on its faces, once each.
    std::map<std::array<unsigned int, 3>, unsigned int> index;
    const auto at = [&](const std::array<unsigned int, 3> &ijk) {
      const auto [entry, added] = index.emplace(ijk, points.size());
      if (added)
        {
          Point<3> x;
          for (unsigned int d = 0; d < 3; ++d)
            x[d] = ijk[d] == n[d] ?
                     upper[d] :
                     lower[d] + (upper[d] - lower[d]) * ijk[d] / n[d];
          points.push_back(x);
        }
      return entry->second;
    };
    points.clear();
    triangles.clear();
    for (unsigned int d = 0; d < 3; ++d)
      for (const bool high : {false, true})
        {
          // Along a and b, with e_a x e_b = e_d.
          const unsigned int          a = (d + 1) % 3, b = (d + 2) % 3;
          std::array<unsigned int, 3> ijk;
          ijk[d]            = high ? n[d] : 0;
          const auto vertex = [&](const unsigned int i, const unsigned int j) {
            ijk[a] = i;
            ijk[b] = j;
            return at(ijk);
          };
          for (unsigned int j = 0; j < n[b]; ++j)
            for (unsigned int i = 0; i < n[a]; ++i)
              {
                const unsigned int v00 = vertex(i, j), v10 = vertex(i + 1, j),
                                   v11 = vertex(i + 1, j + 1),
                                   v01 = vertex(i, j + 1);
                if (high)
                  {
                    triangles.push_back({{v00, v10, v11}});
                    triangles.push_back({{v00, v11, v01}});
                  }
                else
                  {
                    triangles.push_back({{v00, v11, v10}});
                    triangles.push_back({{v00, v01, v11}});
                  }
              }
        }
  }
} // namespace mpmcd
