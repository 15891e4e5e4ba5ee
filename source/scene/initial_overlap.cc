#include <mpmcd/base/utilities.h>
#include <mpmcd/body/shape.h>
#include <mpmcd/geometry/overlap.h>
#include <mpmcd/scene/initial_overlap.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace mpmcd
{
  template <int dim>
  void
  check_initial_overlaps(const Parameters<dim> &parameters)
  {
    const unsigned int n = parameters.bodies.size();
    if (n < 2)
      return;
    const double                  h           = parameters.grid.cell_size;
    const double                  tolerance   = 1e-9 * h;
    [[maybe_unused]] const double area_margin = 1e-9 * h * h;

    std::vector<Point<dim>> lower(n), upper(n);
    Point<dim>              all_lower, all_upper;
    double                  extent_sum = 0;
    for (unsigned int b = 0; b < n; ++b)
      {
        const std::unique_ptr<Shape<dim>> shape =
          parameters.bodies[b].create_shape();
        lower[b] = shape->bounding_box_lower();
        upper[b] = shape->bounding_box_upper();
        for (unsigned int d = 0; d < dim; ++d)
          {
            all_lower[d] =
              b == 0 ? lower[b][d] : std::min(all_lower[d], lower[b][d]);
            all_upper[d] =
              b == 0 ? upper[b][d] : std::max(all_upper[d], upper[b][d]);
            extent_sum += upper[b][d] - lower[b][d];
          }
      }

    // Buckets at least as wide as a mean body, and not many more than
    // bodies.
    double volume = 1;
    for (unsigned int d = 0; d < dim; ++d)
      volume *= all_upper[d] - all_lower[d];
    const double width =
      std::max({extent_sum / (dim * n), std::pow(volume / n, 1. / dim), h});
    std::array<unsigned int, dim> n_buckets;
    std::size_t                   n_total = 1;
    for (unsigned int d = 0; d < dim; ++d)
      {
        n_buckets[d] =
          std::max(1u,
                   static_cast<unsigned int>(std::min(
                     1e6, std::ceil((all_upper[d] - all_lower[d]) / width))));
        n_total *= n_buckets[d];
      }
    const auto bucket_coordinate = [&](const double x, const unsigned int d) {
      const double t = (x - all_lower[d]) / width;
      return t <= 0 ? 0u :
                      std::min(static_cast<unsigned int>(t), n_buckets[d] - 1);
    };
    std::vector<std::vector<unsigned int>> buckets(n_total);
    for (unsigned int b = 0; b < n; ++b)
      {
        std::array<unsigned int, dim> first, last, c;
        for (unsigned int d = 0; d < dim; ++d)
          {
            first[d] = bucket_coordinate(lower[b][d], d);
            last[d]  = bucket_coordinate(upper[b][d], d);
          }
        c = first;
        while (true)
          {
            std::size_t index = 0;
            for (int d = dim - 1; d >= 0; --d)
              index = index * n_buckets[d] + c[d];
            buckets[index].push_back(b);
            unsigned int d = 0;
            for (; d < dim; ++d)
              {
                if (++c[d] <= last[d])
                  break;
                c[d] = first[d];
              }
            if (d == dim)
              break;
          }
      }

    for (std::size_t index = 0; index < n_total; ++index)
      {
        const std::vector<unsigned int> &in = buckets[index];
        std::array<unsigned int, dim>    c;
        std::size_t                      rest = index;
        for (unsigned int d = 0; d < dim; ++d)
          {
            c[d] = rest % n_buckets[d];
            rest /= n_buckets[d];
          }
        for (unsigned int i = 0; i < in.size(); ++i)
          for (unsigned int j = i + 1; j < in.size(); ++j)
            {
              const unsigned int a = std::min(in[i], in[j]);
              const unsigned int b = std::max(in[i], in[j]);
              // Boxes apart (or touching), or the pair is tested in
              // another bucket.
              bool apart = false, elsewhere = false;
              for (unsigned int d = 0; d < dim; ++d)
                {
                  const double lo = std::max(lower[a][d], lower[b][d]);
                  const double hi = std::min(upper[a][d], upper[b][d]);
                  apart           = apart || hi - lo <= tolerance;
                  elsewhere = elsewhere || bucket_coordinate(lo, d) != c[d];
                }
              if (apart || elsewhere)
                continue;

              const BodyParameters<dim> &p = parameters.bodies[a];
              const BodyParameters<dim> &q = parameters.bodies[b];
              std::string                how;
              if (p.shape == BodyShape::disk && q.shape == BodyShape::disk)
                {
                  const double distance = p.center.distance(q.center);
                  const double depth    = p.radius + q.radius - distance;
                  if (depth > tolerance)
                    how = "by " + format_number(depth) + " m (radii " +
                          format_number(p.radius) + " and " +
                          format_number(q.radius) + " m, centres " +
                          (distance <= tolerance ?
                             std::string("at the same place") :
                             format_number(distance) + " m apart") +
                          ")";
                }
              else if constexpr (dim == 2)
                {
                  const double area =
                    overlap_measure(p.create_shape()->outline(h / 4),
                                    q.create_shape()->outline(h / 4));
                  if (area > area_margin)
                    how = "by an area of " + format_number(area) + " m^2";
                }
              else
                {
                  // 3D: balls and boxes (axis-parallel): two boxes overlap
                  // by their bounding boxes' intersection (which is not
                  // empty here), a ball and a box where the box's point
                  // nearest the centre lies inside the ball.
                  const bool p_ball = p.shape == BodyShape::disk;
                  const bool q_ball = q.shape == BodyShape::disk;
                  if (!p_ball && !q_ball)
                    how = "(their boxes intersect)";
                  else
                    {
                      const unsigned int ball = p_ball ? a : b;
                      const unsigned int box  = p_ball ? b : a;
                      const Point<dim>  &x    = parameters.bodies[ball].center;
                      Point<dim>         nearest;
                      for (unsigned int d = 0; d < dim; ++d)
                        nearest[d] =
                          std::clamp(x[d], lower[box][d], upper[box][d]);
                      const double depth =
                        parameters.bodies[ball].radius - x.distance(nearest);
                      if (depth > tolerance)
                        how = "by " + format_number(depth) + " m";
                    }
                }
              AssertThrow(how.empty(),
                          ExcMessage(
                            parameters.body_name(a) + " and " +
                            parameters.body_name(b) + " overlap at the start " +
                            how +
                            ". Bodies must start apart or at most touching: "
                            "move or shrink one of them."));
            }
      }
  }



  template void
  check_initial_overlaps(const Parameters<2> &);
  template void
  check_initial_overlaps(const Parameters<3> &);
} // namespace mpmcd
