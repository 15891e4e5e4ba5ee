#include <mpmcd/geometry/outline.h>
#include <mpmcd/geometry/surface.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace mpmcd
{
  template <int dim>
  void
  Outline<dim>::reinit(const std::vector<Point<dim>> &p)
  {
    AssertThrow(dim == 2 || p.empty(),
                ExcMessage("A 3D outline is a triangulated surface: "
                           "initialise it with reinit(points, triangles)."));
    points = p;
    triangles.clear();
    anchor_ids.clear();
    anchor_offsets.clear();
  }



  template <int dim>
  void
  Outline<dim>::reinit(const std::vector<Point<dim>>                  &p,
                       const std::vector<std::array<unsigned int, 3>> &t)
  {
    AssertThrow(dim == 3,
                ExcMessage("A 2D outline is a polyline: initialise it with "
                           "reinit(points)."));
    for (const auto &triangle : t)
      for (const unsigned int i : triangle)
        AssertThrow(i < p.size(),
                    ExcMessage("A triangle of the surface refers to marker " +
                               std::to_string(i) + " of " +
                               std::to_string(p.size()) + "."));
    points    = p;
    triangles = t;
    anchor_ids.clear();
    anchor_offsets.clear();
  }



  template <int dim>
  const std::vector<Point<dim>> &
  Outline<dim>::markers() const
  {
    return points;
  }



  template <int dim>
  std::vector<Point<dim>> &
  Outline<dim>::markers()
  {
    return points;
  }



  template <int dim>
  unsigned int
  Outline<dim>::n_markers() const
  {
    return points.size();
  }



  template <int dim>
  const std::vector<std::array<unsigned int, 3>> &
  Outline<dim>::facets() const
  {
    return triangles;
  }



  template <int dim>
  unsigned int
  Outline<dim>::n_facets() const
  {
    return dim == 2 ? points.size() : triangles.size();
  }



  template <int dim>
  void
  Outline<dim>::refine(const double max_spacing)
  {
    if constexpr (dim == 3)
      {
        const bool anchored = has_anchors();
        if (triangles.empty())
          return;
        const std::vector<unsigned int> nearer =
          bisect_long_edges(points, triangles, max_spacing);
        if (anchored)
          {
            Tensor<1, dim> unset;
            for (unsigned int d = 0; d < dim; ++d)
              unset[d] = std::numeric_limits<double>::quiet_NaN();
            for (const unsigned int i : nearer)
              {
                anchor_ids.push_back(anchor_ids[i]);
                anchor_offsets.push_back(unset);
              }
          }
        return;
      }
    if (points.size() < 2)
      return;
    const bool                         anchored = has_anchors();
    std::vector<Point<dim>>            refined;
    std::vector<types::particle_index> refined_ids;
    std::vector<Tensor<1, dim>>        refined_offsets;
    refined.reserve(points.size());
    Tensor<1, dim> unset;
    for (unsigned int d = 0; d < dim; ++d)
      unset[d] = std::numeric_limits<double>::quiet_NaN();
    for (unsigned int i = 0; i < points.size(); ++i)
      {
        const unsigned int j = (i + 1) % points.size();
        const Point<dim>  &a = points[i];
        const Point<dim>  &b = points[j];
        refined.push_back(a);
        if (anchored)
          {
            refined_ids.push_back(anchor_ids[i]);
            refined_offsets.push_back(anchor_offsets[i]);
          }
        const unsigned int n =
          static_cast<unsigned int>(std::ceil(a.distance(b) / max_spacing));
        for (unsigned int k = 1; k < n; ++k)
          {
            refined.push_back(a + (b - a) * (double(k) / n));
            if (anchored)
              {
                refined_ids.push_back(anchor_ids[2 * k < n ? i : j]);
                refined_offsets.push_back(unset);
              }
          }
      }
    points.swap(refined);
    anchor_ids.swap(refined_ids);
    anchor_offsets.swap(refined_offsets);
  }



  template <int dim>
  void
  Outline<dim>::set_anchors(const std::vector<types::particle_index> &ids,
                            const std::vector<Tensor<1, dim>>        &offsets)
  {
    AssertDimension(ids.size(), points.size());
    AssertDimension(offsets.size(), points.size());
    anchor_ids     = ids;
    anchor_offsets = offsets;
  }



  template <int dim>
  bool
  Outline<dim>::has_anchors() const
  {
    return !anchor_ids.empty() && anchor_ids.size() == points.size();
  }



  template <int dim>
  const std::vector<types::particle_index> &
  Outline<dim>::anchors() const
  {
    return anchor_ids;
  }



  template <int dim>
  std::vector<Tensor<1, dim>> &
  Outline<dim>::offsets()
  {
    return anchor_offsets;
  }



  template <int dim>
  void
  Outline<dim>::add_crossing(const unsigned int    i,
                             const Point<dim>     &origin,
                             const Tensor<1, dim> &direction,
                             double               &best) const
  {
    const auto cross = [](const Tensor<1, dim> &a, const Tensor<1, dim> &b) {
      return a[0] * b[1] - a[1] * b[0];
    };
    const Point<dim>    &p = points[i];
    const Point<dim>    &q = points[i + 1 < points.size() ? i + 1 : 0];
    const Tensor<1, dim> w = p - origin;
    const Tensor<1, dim> e = q - p;
    // Both ends on one side of the line, farther from it than the
    // tolerances below allow: no crossing (s < -1e-12 or s > 1 + 1e-12, and
    // not along the line, as |cross(d, e)| <= |d|_1 |e|_1 and |d| = 1),
    // decided without the divisions.
    const double c_p   = cross(w, direction);
    const double c_q   = cross(q - origin, direction);
    const double bound = 1e-12 * (std::abs(e[0]) + std::abs(e[1])) *
                         (std::abs(direction[0]) + std::abs(direction[1]));
    if ((c_p > bound && c_q > bound) || (c_p < -bound && c_q < -bound))
      return;
    const double denom = cross(direction, e);
    const double scale = e.norm();
    if (std::abs(denom) <= 1e-12 * scale)
      {
        // A segment along the line: its end points are crossings.
        if (std::abs(c_p) <= 1e-12 * scale)
          for (const double t : {w * direction, (w + e) * direction})
            if (std::abs(t) < std::abs(best))
              best = t;
        return;
      }
    // origin + t d = p + s e
    const double t = cross(w, e) / denom;
    const double s = c_p / denom;
    if (s >= -1e-12 && s <= 1 + 1e-12 && std::abs(t) < std::abs(best))
      best = t;
  }



  template <int dim>
  double
  Outline<dim>::nearest_crossing(const Point<dim>     &origin,
                                 const Tensor<1, dim> &direction) const
  {
    double best = std::numeric_limits<double>::infinity();
    if constexpr (dim == 3)
      {
        for (const auto &t : triangles)
          add_triangle_crossing(
            points[t[0]], points[t[1]], points[t[2]], origin, direction, best);
        return best;
      }
    for (unsigned int i = 0; i < points.size(); ++i)
      add_crossing(i, origin, direction, best);
    return best;
  }



  template <int dim>
  double
  Outline<dim>::nearest_crossing(
    const Point<dim>                &origin,
    const Tensor<1, dim>            &direction,
    const std::vector<unsigned int> &segments) const
  {
    double best = std::numeric_limits<double>::infinity();
    if constexpr (dim == 3)
      {
        for (const unsigned int i : segments)
          {
            const auto &t = triangles[i];
            add_triangle_crossing(points[t[0]],
                                  points[t[1]],
                                  points[t[2]],
                                  origin,
                                  direction,
                                  best);
          }
        return best;
      }
    for (const unsigned int i : segments)
      add_crossing(i, origin, direction, best);
    return best;
  }



  template <int dim>
  double
  Outline<dim>::enclosed_area() const
  {
    AssertThrow(dim == 2,
                ExcMessage("enclosed_area() is 2D: use enclosed_volume()."));
    double             area = 0;
    const unsigned int n    = points.size();
    for (unsigned int i = 0; i < n; ++i)
      {
        const Point<dim> &a = points[i];
        const Point<dim> &b = points[(i + 1) % n];
        area += a[0] * b[1] - a[1] * b[0];
      }
    return area / 2;
  }



  template <int dim>
  double
  Outline<dim>::enclosed_volume() const
  {
    AssertThrow(dim == 3,
                ExcMessage("enclosed_volume() is 3D: use enclosed_area()."));
    if constexpr (dim == 3)
      return mpmcd::enclosed_volume(points, triangles);
    return 0;
  }



  template class Outline<2>;
  template class Outline<3>;
} // namespace mpmcd
