#include <mpmcd/body/shape.h>
#include <mpmcd/geometry/surface.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <deal.II/physics/transformations.h>

#include <cmath>
#include <limits>

namespace mpmcd
{
  namespace
  {
    using Triangles = std::vector<std::array<unsigned int, 3>>;
  } // namespace



  template <int dim>
  std::vector<std::array<unsigned int, 3>>
  Shape<dim>::surface_triangles(const double) const
  {
    AssertThrow(dim == 2,
                ExcMessage("This shape has no triangulated surface in 3D."));
    return {};
  }



  template <int dim>
  Disk<dim>::Disk(const Point<dim> &center, const double radius)
    : center(center)
    , radius(radius)
  {}



  template <int dim>
  bool
  Disk<dim>::contains(const Point<dim> &p) const
  {
    return p.distance_square(center) <= radius * radius;
  }



  template <int dim>
  Point<dim>
  Disk<dim>::bounding_box_lower() const
  {
    Point<dim> p = center;
    for (unsigned int d = 0; d < dim; ++d)
      p[d] -= radius;
    return p;
  }



  template <int dim>
  Point<dim>
  Disk<dim>::bounding_box_upper() const
  {
    Point<dim> p = center;
    for (unsigned int d = 0; d < dim; ++d)
      p[d] += radius;
    return p;
  }



  template <int dim>
  double
  Disk<dim>::measure() const
  {
    return dim == 2 ? numbers::PI * radius * radius :
                      4. / 3. * numbers::PI * radius * radius * radius;
  }



  template <int dim>
  std::vector<Point<dim>>
  Disk<dim>::outline(const double spacing) const
  {
    if constexpr (dim == 3)
      {
        std::vector<Point<3>> points;
        Triangles             triangles;
        geodesic_sphere(center, radius, spacing, points, triangles);
        return points;
      }
    // A multiple of four, so that the extreme points in x and y are
    // markers: a disk placed on an axis-parallel wall touches it exactly.
    const unsigned int n =
      4 *
      std::max<unsigned int>(4,
                             std::ceil(2 * numbers::PI * radius / spacing / 4));
    std::vector<Point<dim>> points(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        const double phi = 2 * numbers::PI * i / n;
        points[i]        = center;
        points[i][0] += radius * std::cos(phi);
        points[i][1] += radius * std::sin(phi);
      }
    return points;
  }



  template <int dim>
  std::vector<std::array<unsigned int, 3>>
  Disk<dim>::surface_triangles(const double spacing) const
  {
    if constexpr (dim == 3)
      {
        std::vector<Point<3>> points;
        Triangles             triangles;
        geodesic_sphere(center, radius, spacing, points, triangles);
        return triangles;
      }
    return {};
  }



  template <int dim>
  Rectangle<dim>::Rectangle(const Point<dim> &lower, const Point<dim> &upper)
    : lower(lower)
    , upper(upper)
  {}



  template <int dim>
  bool
  Rectangle<dim>::contains(const Point<dim> &p) const
  {
    for (unsigned int d = 0; d < dim; ++d)
      if (p[d] < lower[d] || p[d] > upper[d])
        return false;
    return true;
  }



  template <int dim>
  Point<dim>
  Rectangle<dim>::bounding_box_lower() const
  {
    return lower;
  }



  template <int dim>
  Point<dim>
  Rectangle<dim>::bounding_box_upper() const
  {
    return upper;
  }



  template <int dim>
  double
  Rectangle<dim>::measure() const
  {
    double m = 1;
    for (unsigned int d = 0; d < dim; ++d)
      m *= upper[d] - lower[d];
    return m;
  }



  template <int dim>
  std::vector<Point<dim>>
  Rectangle<dim>::outline(const double spacing) const
  {
    if constexpr (dim == 3)
      {
        std::vector<Point<3>> points;
        Triangles             triangles;
        box_surface(lower, upper, spacing, points, triangles);
        return points;
      }
    const Point<dim>        corners[4] = {lower,
                                          Point<dim>(upper[0], lower[1]),
                                          upper,
                                          Point<dim>(lower[0], upper[1])};
    std::vector<Point<dim>> points;
    for (unsigned int e = 0; e < 4; ++e)
      {
        const Point<dim>  &a = corners[e];
        const Point<dim>  &b = corners[(e + 1) % 4];
        const unsigned int n =
          std::max<unsigned int>(1, std::ceil(a.distance(b) / spacing));
        for (unsigned int i = 0; i < n; ++i)
          points.push_back(a + (b - a) * (double(i) / n));
      }
    return points;
  }



  template <int dim>
  std::vector<std::array<unsigned int, 3>>
  Rectangle<dim>::surface_triangles(const double spacing) const
  {
    if constexpr (dim == 3)
      {
        std::vector<Point<3>> points;
        Triangles             triangles;
        box_surface(lower, upper, spacing, points, triangles);
        return triangles;
      }
    return {};
  }



  template <int dim>
  RotatedShape<dim>::RotatedShape(std::unique_ptr<Shape<dim>> shape,
                                  const double                angle)
    : shape(std::move(shape))
    , angle(angle)
  {
    AssertThrow(dim == 2,
                ExcMessage("A rotated shape is 2D only: in 3D, bodies are "
                           "axis-parallel boxes or balls."));
    // The bounding box of the turned outline, widened by the outline's
    // chord error.
    const Point<dim> bl      = this->shape->bounding_box_lower();
    const Point<dim> bu      = this->shape->bounding_box_upper();
    const double     spacing = 1e-3 * bl.distance(bu);
    for (unsigned int d = 0; d < dim; ++d)
      {
        lower[d] = std::numeric_limits<double>::max();
        upper[d] = -std::numeric_limits<double>::max();
      }
    for (const auto &p : outline(spacing))
      for (unsigned int d = 0; d < dim; ++d)
        {
          lower[d] = std::min(lower[d], p[d] - spacing);
          upper[d] = std::max(upper[d], p[d] + spacing);
        }
  }



  template <int dim>
  Tensor<1, dim>
  rotate_about_z(const Tensor<1, dim> &v, const double angle)
  {
    if constexpr (dim == 2)
      return Physics::Transformations::Rotations::rotation_matrix_2d(angle) * v;
    else
      {
        Tensor<1, 3> z;
        z[2] = 1;
        return Physics::Transformations::Rotations::rotation_matrix_3d(
                 Point<3>(z), angle) *
               v;
      }
  }



  template <int dim>
  bool
  RotatedShape<dim>::contains(const Point<dim> &p) const
  {
    return shape->contains(Point<dim>(rotate_about_z(p, -angle)));
  }



  template <int dim>
  Point<dim>
  RotatedShape<dim>::bounding_box_lower() const
  {
    return lower;
  }



  template <int dim>
  Point<dim>
  RotatedShape<dim>::bounding_box_upper() const
  {
    return upper;
  }



  template <int dim>
  double
  RotatedShape<dim>::measure() const
  {
    return shape->measure();
  }



  template <int dim>
  std::vector<Point<dim>>
  RotatedShape<dim>::outline(const double spacing) const
  {
    std::vector<Point<dim>> points = shape->outline(spacing);
    for (auto &p : points)
      p = Point<dim>(rotate_about_z(p, angle));
    return points;
  }



  template <int dim>
  std::vector<SeedPoint<dim>>
  seed_points(const Shape<dim>  &shape,
              const Point<dim>  &grid_lower,
              const double       h,
              const unsigned int points_per_direction)
  {
    const double       hs      = h / points_per_direction;
    const unsigned int samples = 16;
    const Point<dim>   bl      = shape.bounding_box_lower();
    const Point<dim>   bu      = shape.bounding_box_upper();

    // Sub-cells are aligned with the grid's cells.
    std::array<long, dim> first, last;
    for (unsigned int d = 0; d < dim; ++d)
      {
        first[d] = static_cast<long>(std::floor((bl[d] - grid_lower[d]) / hs));
        last[d]  = static_cast<long>(std::ceil((bu[d] - grid_lower[d]) / hs));
      }

    std::vector<SeedPoint<dim>> seeds;
    std::array<long, dim>       s = first;
    while (true)
      {
        Point<dim> lo;
        for (unsigned int d = 0; d < dim; ++d)
          lo[d] = grid_lower[d] + s[d] * hs;

        // Is the sub-cell fully inside? Check its corners (convex shapes).
        bool all_in = true;
        for (unsigned int v = 0; v < (1u << dim); ++v)
          {
            Point<dim> c = lo;
            for (unsigned int d = 0; d < dim; ++d)
              if ((v >> d) & 1u)
                c[d] += hs;
            if (!shape.contains(c))
              {
                all_in = false;
                break;
              }
          }

        const double full = std::pow(hs, dim);
        if (all_in)
          {
            Point<dim> center = lo;
            for (unsigned int d = 0; d < dim; ++d)
              center[d] += hs / 2;
            seeds.push_back({center, full});
          }
        else
          {
            unsigned int n_in = 0, n_total = 1;
            Point<dim>   sum;
            for (unsigned int d = 0; d < dim; ++d)
              n_total *= samples;
            for (unsigned int k = 0; k < n_total; ++k)
              {
                Point<dim>   q   = lo;
                unsigned int rem = k;
                for (unsigned int d = 0; d < dim; ++d)
                  {
                    q[d] += (rem % samples + 0.5) * hs / samples;
                    rem /= samples;
                  }
                if (shape.contains(q))
                  {
                    ++n_in;
                    sum += q;
                  }
              }
            if (n_in > 0 && n_in * 1000 > n_total)
              seeds.push_back(
                {Point<dim>(sum / double(n_in)), full * n_in / n_total});
          }

        // Next sub-cell, lexicographically.
        unsigned int d = 0;
        for (; d < dim; ++d)
          {
            if (++s[d] < last[d])
              break;
            s[d] = first[d];
          }
        if (d == dim)
          break;
      }
    return seeds;
  }



  template class Shape<2>;
  template class Shape<3>;
  template class Disk<2>;
  template class Disk<3>;
  template class Rectangle<2>;
  template class Rectangle<3>;
  template Tensor<1, 2>
  rotate_about_z(const Tensor<1, 2> &, double);
  template Tensor<1, 3>
  rotate_about_z(const Tensor<1, 3> &, double);
  template class RotatedShape<2>;
  template class RotatedShape<3>;
  template std::vector<SeedPoint<2>>
  seed_points(const Shape<2> &, const Point<2> &, double, unsigned int);
  template std::vector<SeedPoint<3>>
  seed_points(const Shape<3> &, const Point<3> &, double, unsigned int);
} // namespace mpmcd
