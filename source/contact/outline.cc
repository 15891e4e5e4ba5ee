#include <mpmcd/contact/outline.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpmcd
{
  template <int dim>
  void
  Outline<dim>::reinit(const std::vector<Point<dim>> &p)
  {
    points = p;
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
  void
  Outline<dim>::refine(const double max_spacing)
  {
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
    const unsigned int   n     = points.size();
    const Point<dim>    &p     = points[i];
    const Tensor<1, dim> e     = points[(i + 1) % n] - p;
    const Tensor<1, dim> w     = p - origin;
    const double         denom = cross(direction, e);
    const double         scale = e.norm();
    if (std::abs(denom) <= 1e-12 * scale)
      {
        // A segment along the line: its end points are crossings.
        if (std::abs(cross(w, direction)) <= 1e-12 * scale)
          for (const double t : {w * direction, (w + e) * direction})
            if (std::abs(t) < std::abs(best))
              best = t;
        return;
      }
    // origin + t d = p + s e
    const double t = cross(w, e) / denom;
    const double s = cross(w, direction) / denom;
    if (s >= -1e-12 && s <= 1 + 1e-12 && std::abs(t) < std::abs(best))
      best = t;
  }



  template <int dim>
  double
  Outline<dim>::nearest_crossing(const Point<dim>     &origin,
                                 const Tensor<1, dim> &direction) const
  {
    AssertThrow(dim == 2, ExcNotImplemented());
    double best = std::numeric_limits<double>::infinity();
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
    AssertThrow(dim == 2, ExcNotImplemented());
    double best = std::numeric_limits<double>::infinity();
    for (const unsigned int i : segments)
      add_crossing(i, origin, direction, best);
    return best;
  }



  template <int dim>
  OutlineSearch<dim>::OutlineSearch(const Outline<dim> &outline,
                                    const double        bucket_size)
    : outline(&outline)
    , bucket_size(bucket_size)
  {
    AssertThrow(dim == 2, ExcNotImplemented());
    Assert(bucket_size > 0, ExcInternalError());
    const auto        &p = outline.markers();
    const unsigned int n = p.size();
    for (unsigned int i = 0; i < n; ++i)
      {
        const Point<dim> &a  = p[i];
        const Point<dim> &b  = p[(i + 1) % n];
        const auto        lo = [&](const unsigned int d) {
          return static_cast<std::int64_t>(
            std::floor(std::min(a[d], b[d]) / bucket_size));
        };
        const auto hi = [&](const unsigned int d) {
          return static_cast<std::int64_t>(
            std::floor(std::max(a[d], b[d]) / bucket_size));
        };
        for (std::int64_t ix = lo(0); ix <= hi(0); ++ix)
          for (std::int64_t iy = lo(1); iy <= hi(1); ++iy)
            buckets[key(ix, iy)].push_back(i);
      }
  }



  template <int dim>
  std::int64_t
  OutlineSearch<dim>::key(const std::int64_t i, const std::int64_t j)
  {
    return (i << 32) ^ (j & 0xffffffff);
  }



  template <int dim>
  void
  OutlineSearch<dim>::segments_near(const Point<dim>          &center,
                                    const double               radius,
                                    std::vector<unsigned int> &segments) const
  {
    segments.clear();
    const auto lo = [&](const unsigned int d) {
      return static_cast<std::int64_t>(
        std::floor((center[d] - radius) / bucket_size));
    };
    const auto hi = [&](const unsigned int d) {
      return static_cast<std::int64_t>(
        std::floor((center[d] + radius) / bucket_size));
    };
    for (std::int64_t ix = lo(0); ix <= hi(0); ++ix)
      for (std::int64_t iy = lo(1); iy <= hi(1); ++iy)
        {
          const auto it = buckets.find(key(ix, iy));
          if (it != buckets.end())
            segments.insert(segments.end(),
                            it->second.begin(),
                            it->second.end());
        }
    std::sort(segments.begin(), segments.end());
    segments.erase(std::unique(segments.begin(), segments.end()),
                   segments.end());
  }



  template <int dim>
  double
  OutlineSearch<dim>::nearest_crossing(
    const Point<dim>                &origin,
    const Tensor<1, dim>            &direction,
    const std::vector<unsigned int> &segments,
    const double                     guaranteed) const
  {
    // Every crossing on a segment outside the square has |t| above the
    // guaranteed distance: a nearer one among the segments is the nearest
    // of all.
    const double best = outline->nearest_crossing(origin, direction, segments);
    if (std::abs(best) <= guaranteed)
      return best;
    return outline->nearest_crossing(origin, direction);
  }



  template <int dim>
  double
  Outline<dim>::enclosed_area() const
  {
    AssertThrow(dim == 2, ExcNotImplemented());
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



  template class Outline<2>;
  template class Outline<3>;
  template class OutlineSearch<2>;
  template class OutlineSearch<3>;
} // namespace mpmcd
