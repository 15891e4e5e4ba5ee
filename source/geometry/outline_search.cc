#include <mpmcd/geometry/outline.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

// OutlineSearch (declared in outline.h beside the Outline it searches).

namespace mpmcd
{
  template <int dim>
  OutlineSearch<dim>::OutlineSearch(const Outline<dim> &outline,
                                    const double        bucket_size)
    : outline(&outline)
    , bucket_size(bucket_size)
  {
    Assert(bucket_size > 0, ExcInternalError());
    const auto        &p = outline.markers();
    const unsigned int n = p.size();
    for (unsigned int d = 0; d < dim; ++d)
      {
        lowest[d]    = 0;
        n_buckets[d] = 0;
      }
    first.assign(1, 0);
    if (n == 0)
      return;
    std::int64_t highest[dim];
    for (unsigned int d = 0; d < dim; ++d)
      {
        lowest[d] = highest[d] = bucket(p[0][d]);
        for (const auto &x : p)
          {
            const std::int64_t k = bucket(x[d]);
            lowest[d]            = std::min(lowest[d], k);
            highest[d]           = std::max(highest[d], k);
          }
        n_buckets[d] = highest[d] - lowest[d] + 1;
      }
    if constexpr (dim == 3)
      {
        index_triangles();
        return;
      }

    // The buckets each segment's bounding box covers, counted, then filled
    // in the order of the segments.
    const auto for_each_bucket = [&](const unsigned int i, const auto &f) {
      const Point<dim>  &a  = p[i];
      const Point<dim>  &b  = p[i + 1 < n ? i + 1 : 0];
      const std::int64_t x0 = bucket(std::min(a[0], b[0])) - lowest[0];
      const std::int64_t x1 = bucket(std::max(a[0], b[0])) - lowest[0];
      const std::int64_t y0 = bucket(std::min(a[1], b[1])) - lowest[1];
      const std::int64_t y1 = bucket(std::max(a[1], b[1])) - lowest[1];
      for (std::int64_t iy = y0; iy <= y1; ++iy)
        for (std::int64_t ix = x0; ix <= x1; ++ix)
          f(ix + n_buckets[0] * iy);
    };
    first.assign(n_buckets[0] * n_buckets[1] + 1, 0);
    for (unsigned int i = 0; i < n; ++i)
      for_each_bucket(i, [&](const std::int64_t k) { ++first[k + 1]; });
    for (std::size_t k = 1; k < first.size(); ++k)
      first[k] += first[k - 1];
    bucket_segments.resize(first.back());
    std::vector<unsigned int> next(first.begin(), first.end() - 1);
    for (unsigned int i = 0; i < n; ++i)
      for_each_bucket(i, [&](const std::int64_t k) {
        bucket_segments[next[k]++] = i;
      });
  }



  template <int dim>
  std::int64_t
  OutlineSearch<dim>::bucket(const double x) const
  {
    return static_cast<std::int64_t>(std::floor(x / bucket_size));
  }



  template <int dim>
  void
  OutlineSearch<dim>::index_triangles()
  {
    if constexpr (dim == 3)
      {
        const auto &p = outline->markers();
        const auto &t = outline->facets();
        // The buckets each triangle's bounding box covers, counted, then
        // filled in the order of the triangles.
        const auto for_each_bucket = [&](const unsigned int i, const auto &f) {
          std::int64_t lo[dim], hi[dim];
          for (unsigned int d = 0; d < dim; ++d)
            {
              const double a = p[t[i][0]][d], b = p[t[i][1]][d],
                           c = p[t[i][2]][d];
              lo[d]          = bucket(std::min({a, b, c})) - lowest[d];
              hi[d]          = bucket(std::max({a, b, c})) - lowest[d];
            }
          for (std::int64_t iz = lo[2]; iz <= hi[2]; ++iz)
            for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy)
              for (std::int64_t ix = lo[0]; ix <= hi[0]; ++ix)
                f(ix + n_buckets[0] * (iy + n_buckets[1] * iz));
        };
        first.assign(n_buckets[0] * n_buckets[1] * n_buckets[2] + 1, 0);
        for (unsigned int i = 0; i < t.size(); ++i)
          for_each_bucket(i, [&](const std::int64_t k) { ++first[k + 1]; });
        triangle_lowest.resize(t.size());
        triangle_spheres.resize(t.size());
        for (unsigned int i = 0; i < t.size(); ++i)
          {
            const Point<dim> &a = p[t[i][0]];
            const Point<dim> &b = p[t[i][1]];
            const Point<dim> &c = p[t[i][2]];
            for (unsigned int d = 0; d < dim; ++d)
              triangle_lowest[i][d] =
                bucket(std::min({a[d], b[d], c[d]})) - lowest[d];
            Point<dim> m;
            for (unsigned int d = 0; d < dim; ++d)
              m[d] = (a[d] + b[d] + c[d]) / 3;
            triangle_spheres[i] = {
              m, std::max({m.distance(a), m.distance(b), m.distance(c)})};
          }
        for (std::size_t k = 1; k < first.size(); ++k)
          first[k] += first[k - 1];
        bucket_segments.resize(first.back());
        std::vector<unsigned int> next(first.begin(), first.end() - 1);
        for (unsigned int i = 0; i < t.size(); ++i)
          for_each_bucket(i, [&](const std::int64_t k) {
            bucket_segments[next[k]++] = i;
          });
      }
  }



  template <int dim>
  void
  OutlineSearch<dim>::triangles_near(const Point<dim>          &center,
                                     const double               radius,
                                     std::vector<unsigned int> &triangles) const
  {
    if constexpr (dim == 3)
      {
        std::int64_t lo[dim], hi[dim];
        for (unsigned int d = 0; d < dim; ++d)
          {
            lo[d] =
              std::max<std::int64_t>(bucket(center[d] - radius) - lowest[d], 0);
            hi[d] =
              std::min<std::int64_t>(bucket(center[d] + radius) - lowest[d],
                                     n_buckets[d] - 1);
          }
        // A triangle is taken from the first bucket of the cube that its
        // bounding box covers, so each once.
        const std::size_t start = triangles.size();
        for (std::int64_t iz = lo[2]; iz <= hi[2]; ++iz)
          for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy)
            for (std::int64_t ix = lo[0]; ix <= hi[0]; ++ix)
              {
                const std::int64_t k =
                  ix + n_buckets[0] * (iy + n_buckets[1] * iz);
                const std::int64_t here[dim] = {ix, iy, iz};
                for (unsigned int q = first[k]; q < first[k + 1]; ++q)
                  {
                    const unsigned int i          = bucket_segments[q];
                    bool               first_here = true;
                    for (unsigned int d = 0; d < dim; ++d)
                      first_here = first_here && std::max(triangle_lowest[i][d],
                                                          lo[d]) == here[d];
                    if (first_here)
                      triangles.push_back(i);
                  }
              }
        std::sort(triangles.begin() + start, triangles.end());
      }
  }



  template <int dim>
  void
  OutlineSearch<dim>::keep_triangles_in_cylinder(
    const Point<dim>          &center,
    const Tensor<1, dim>      &direction,
    const double               half_width,
    std::vector<unsigned int> &triangles) const
  {
    unsigned int kept = 0;
    for (const unsigned int i : triangles)
      {
        const auto &[m, r]        = triangle_spheres[i];
        const Tensor<1, dim> v    = m - center;
        const Tensor<1, dim> perp = v - (v * direction) * direction;
        // A margin for the crossings add_triangle_crossing() accepts just
        // outside a triangle, and for round-off.
        if (perp.norm() <= (half_width + r) * (1 + 1e-9) + 1e-12 * v.norm())
          triangles[kept++] = i;
      }
    triangles.resize(kept);
  }



  template <int dim>
  void
  OutlineSearch<dim>::segments_near(const Point<dim>          &center,
                                    const double               radius,
                                    std::vector<unsigned int> &segments) const
  {
    segments.clear();
    if (n_buckets[0] == 0)
      return;
    if constexpr (dim == 3)
      {
        triangles_near(center, radius, segments);
        return;
      }
    std::int64_t lo[2], hi[2];
    for (unsigned int d = 0; d < 2; ++d)
      {
        lo[d] =
          std::max<std::int64_t>(bucket(center[d] - radius) - lowest[d], 0);
        hi[d] = std::min<std::int64_t>(bucket(center[d] + radius) - lowest[d],
                                       n_buckets[d] - 1);
      }
    for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy)
      for (std::int64_t ix = lo[0]; ix <= hi[0]; ++ix)
        {
          const std::int64_t k = ix + n_buckets[0] * iy;
          segments.insert(segments.end(),
                          bucket_segments.begin() + first[k],
                          bucket_segments.begin() + first[k + 1]);
        }
    std::sort(segments.begin(), segments.end());
    segments.erase(std::unique(segments.begin(), segments.end()),
                   segments.end());
  }



  template <int dim>
  void
  OutlineSearch<dim>::keep_in_strip(const Point<dim>          &center,
                                    const Tensor<1, dim>      &direction,
                                    const double               half_width,
                                    std::vector<unsigned int> &segments) const
  {
    if constexpr (dim == 3)
      {
        keep_triangles_in_cylinder(center, direction, half_width, segments);
        return;
      }
    Tensor<1, dim> tangent;
    tangent[0]              = -direction[1];
    tangent[1]              = direction[0];
    const auto        &p    = outline->markers();
    const unsigned int n    = p.size();
    unsigned int       kept = 0;
    for (const unsigned int i : segments)
      {
        const Point<dim> &a   = p[i];
        const Point<dim> &b   = p[i + 1 < n ? i + 1 : 0];
        const double      t_a = (a - center) * tangent;
        const double      t_b = (b - center) * tangent;
        // A margin for the crossings add_crossing() accepts just beyond a
        // segment's ends, and for round-off.
        const double w = half_width * (1 + 1e-9) +
                         1e-9 * (std::abs(b[0] - a[0]) + std::abs(b[1] - a[1]));
        if (std::max(t_a, t_b) >= -w && std::min(t_a, t_b) <= w)
          segments[kept++] = i;
      }
    segments.resize(kept);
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
    if constexpr (dim == 3)
      return std::numeric_limits<double>::infinity();
    else
      return outline->nearest_crossing(origin, direction);
  }



  template class OutlineSearch<2>;
  template class OutlineSearch<3>;
} // namespace mpmcd
