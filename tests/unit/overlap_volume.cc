// mpmcd::overlap_volume(), the volume covered by two closed triangulated
// surfaces at once, by columns exact along their length:
// - geodesic spheres in contact (radii 1 and 1, edges 1/40: 0.2, 0.1 and
//   0.05 deep along x, 0.1 deep along (1, 1, 1); radii 1 and 0.3, 0.2 deep
//   along a skew direction; radii 1 and 1 with edges 1/10, 0.01 deep, as
//   in the simulations) against the exact volume of the intersection of
//   the two (convex) polyhedra, computed here by clipping the triangles of
//   each by the planes of the other: the errors at four column spacings,
//   each within 0.4 (spacing / lens radius)^2 and falling as the spacing
//   is refined;
// - spheres apart (boxes apart, or overlapping at a corner), spheres and
//   boxes that touch: exactly 0;
// - a sphere inside a bigger one: its enclosed volume;
// - boxes overlapping in a slab 0.05 and 1e-6 thick: exactly the slab
//   (faces normal to the columns), and a film 1e-6 thick between a flat
//   face and a wrinkled one;
// - the order of the arguments does not matter (bit for bit), the result
//   does not change when called again, far from the origin it is the same
//   to rounding; no column is dropped for these closed surfaces, but some
//   are for a sphere with a hole.
// deallog gets the checks and the measured errors (two digits); the time per
// call for spheres as the simulations use them goes to std::cerr.

#include <mpmcd/geometry/overlap_volume.h>
#include <mpmcd/geometry/surface.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "../tests_base.h"

using namespace dealii;
using mpmcd_tests::check;
using mpmcd_tests::relative_difference;

namespace
{
  using Triangles = std::vector<std::array<unsigned int, 3>>;

  // A closed surface: its points and triangles.
  struct Surface
  {
    std::vector<Point<3>> points;
    Triangles             triangles;
  };


  // The columns dropped by all calls of overlap() (should stay 0), and
  // whether all of them gave the same bits with the arguments swapped.
  std::size_t n_dropped         = 0;
  bool        same_bits_swapped = true;


  // @p x with @p digits significant digits, in scientific notation.
  std::string
  scientific(const double x, const unsigned int digits)
  {
    std::ostringstream s;
    s << std::scientific << std::setprecision(digits - 1) << x;
    return s.str();
  }


  // @p x in the stream's default format (6 digits, no trailing zeros).
  std::string
  plain(const double x)
  {
    std::ostringstream s;
    s << x;
    return s.str();
  }


  Surface
  sphere(const Point<3> &center, const double radius, const double spacing)
  {
    Surface s;
    mpmcd::geodesic_sphere(center, radius, spacing, s.points, s.triangles);
    return s;
  }


  Surface
  box(const Point<3> &lower, const Point<3> &upper, const double spacing)
  {
    Surface s;
    mpmcd::box_surface(lower, upper, spacing, s.points, s.triangles);
    return s;
  }


  // overlap_volume() of @p a and @p b, also with the two swapped (the same
  // to 1e-12 relative checked into @p symmetric, the same bits into
  // same_bits_swapped); the dropped columns counted, the number of columns
  // into @p n_columns.
  double
  overlap(const Surface &a,
          const Surface &b,
          const double   spacing,
          bool          &symmetric,
          std::size_t   *n_columns = nullptr)
  {
    mpmcd::OverlapVolumeStatistics ab, ba;
    const double                   v = mpmcd::overlap_volume(
      a.points, a.triangles, b.points, b.triangles, spacing, &ab);
    const double w = mpmcd::overlap_volume(
      b.points, b.triangles, a.points, a.triangles, spacing, &ba);
    symmetric = symmetric && relative_difference(w, v) <= 1e-12 &&
                ab.n_columns == ba.n_columns;
    same_bits_swapped = same_bits_swapped && w == v;
    n_dropped += ab.n_dropped_columns + ba.n_dropped_columns;
    if (n_columns)
      *n_columns = ab.n_columns;
    return v;
  }


  // The volume of the intersection of balls of radii r and s whose centres
  // are d apart (|r - s| < d < r + s).
  double
  lens_volume(const double r, const double s, const double d)
  {
    return M_PI * (r + s - d) * (r + s - d) *
           (d * d + 2 * d * (r + s) - 3 * (r - s) * (r - s)) / (12 * d);
  }


  // The radius of the circle in which those spheres meet.
  double
  lens_radius(const double r, const double s, const double d)
  {
    const double q = d * d - s * s + r * r;
    return std::sqrt(4 * d * d * r * r - q * q) / (2 * d);
  }


  // Clip the convex polygon @p polygon to the side of the plane through
  // @p p with the normal @p n that the normal points away from.
  void
  clip(std::vector<Point<3>> &polygon, const Tensor<1, 3> &n, const Point<3> &p)
  {
    std::vector<Point<3>> kept;
    for (unsigned int i = 0; i < polygon.size(); ++i)
      {
        const Point<3> &x = polygon[i], &y = polygon[(i + 1) % polygon.size()];
        const double    s = n * (x - p), t = n * (y - p);
        if (s <= 0)
          kept.push_back(x);
        if ((s < 0 && t > 0) || (s > 0 && t < 0))
          kept.push_back(x + (s / (s - t)) * (y - x));
      }
    polygon.swap(kept);
  }


  // The part of the volume of the intersection of the convex polyhedra
  // @p s and @p c that the parts of the triangles of @p s inside @p c
  // contribute by the divergence theorem (signed volumes of the cones from
  // @p origin). Each triangle is clipped by the planes of the triangles of
  // @p c whose bounding boxes meet its own (which gives its part inside
  // @p c if that is not empty: a point of it outside @p c is cut off by a
  // face of @p c between it and the part inside); the result is kept if
  // its centroid lies inside @p c.
  double
  volume_part_inside(const Surface &s, const Surface &c, const Point<3> &origin)
  {
    struct Face
    {
      Tensor<1, 3> normal;
      Point<3>     point, lower, upper;
    };
    std::vector<Face> faces;
    Point<3>          center;
    for (const Point<3> &p : c.points)
      center += p / double(c.points.size());
    double r_out = 0;
    for (const Point<3> &p : c.points)
      r_out = std::max(r_out, center.distance(p));
    const double tolerance = 1e-12 * r_out;
    double       r_in      = r_out;
    double       max_width = 0;
    for (const auto &t : c.triangles)
      {
        Face f;
        f.normal = cross_product_3d(c.points[t[1]] - c.points[t[0]],
                                    c.points[t[2]] - c.points[t[0]]);
        f.normal /= f.normal.norm();
        f.point = f.lower = f.upper = c.points[t[0]];
        for (const unsigned int i : t)
          for (unsigned int d = 0; d < 3; ++d)
            {
              f.lower[d] = std::min(f.lower[d], c.points[i][d] - tolerance);
              f.upper[d] = std::max(f.upper[d], c.points[i][d] + tolerance);
            }
        r_in      = std::min(r_in, f.normal * (f.point - center));
        max_width = std::max(max_width, f.upper[0] - f.lower[0]);
        faces.push_back(f);
      }
    std::sort(faces.begin(), faces.end(), [](const Face &f, const Face &g) {
      return f.lower[0] < g.lower[0];
    });
    const auto inside = [&](const Point<3> &x) {
      const double r = center.distance(x);
      if (r < r_in * (1 - 1e-9))
        return true;
      if (r > r_out * (1 + 1e-9))
        return false;
      for (const Face &f : faces)
        if (f.normal * (x - f.point) > tolerance)
          return false;
      return true;
    };

    double                volume = 0;
    std::vector<Point<3>> polygon;
    for (const auto &t : s.triangles)
      {
        polygon        = {s.points[t[0]], s.points[t[1]], s.points[t[2]]};
        Point<3> lower = polygon[0], upper = polygon[0];
        for (const Point<3> &x : polygon)
          for (unsigned int d = 0; d < 3; ++d)
            {
              lower[d] = std::min(lower[d], x[d]);
              upper[d] = std::max(upper[d], x[d]);
            }
        auto f = std::lower_bound(faces.begin(),
                                  faces.end(),
                                  lower[0] - max_width,
                                  [](const Face &f, const double x) {
                                    return f.lower[0] < x;
                                  });
        for (; f != faces.end() && f->lower[0] <= upper[0]; ++f)
          if (f->upper[0] >= lower[0] && f->lower[1] <= upper[1] &&
              f->upper[1] >= lower[1] && f->lower[2] <= upper[2] &&
              f->upper[2] >= lower[2])
            clip(polygon, f->normal, f->point);
        if (polygon.size() < 3)
          continue;
        Point<3> centroid;
        for (const Point<3> &x : polygon)
          centroid += x / double(polygon.size());
        if (!inside(centroid))
          continue;
        for (unsigned int i = 1; i + 1 < polygon.size(); ++i)
          volume +=
            (polygon[0] - origin) *
            cross_product_3d(polygon[i] - origin, polygon[i + 1] - origin) / 6;
      }
    return volume;
  }


  // The volume of the intersection of the convex polyhedra @p a and @p b.
  double
  convex_overlap(const Surface &a, const Surface &b, const Point<3> &origin)
  {
    return volume_part_inside(a, b, origin) + volume_part_inside(b, a, origin);
  }


  // Geodesic spheres of radii @p r_a and @p r_b (edges @p edge) whose
  // centres are r_a + r_b - @p depth apart along the unit vector
  // @p direction, at the column spacings 1/m for m in @p n: the errors
  // relative to the volume of the intersection of the polyhedra. Checked:
  // every error within 0.4 (spacing / a)^2, a the radius of the lens (the
  // sampling error at the kinks of the thickness, of second order; the
  // constant measured at most 0.22 here, and 0.37 for 180 random
  // placements of spheres with edges R/10, 0.005 R to 0.2 R deep, at three
  // spacings, the lenses 4 to 70 spacings wide; 0.17 for edges R/20), a
  // fall by 8 or more from the coarsest to the finest, the symmetry.
  void
  check_lens(const double               r_a,
             const double               r_b,
             const double               edge,
             const double               depth,
             const Tensor<1, 3>        &direction,
             const std::string         &name,
             const std::vector<double> &n)
  {
    const double   d = r_a + r_b - depth;
    const Point<3> c_a(0.1, -0.2, 0.3);
    const Point<3> c_b    = c_a + d * direction;
    const Surface  a      = sphere(c_a, r_a, edge);
    const Surface  b      = sphere(c_b, r_b, edge);
    const Point<3> middle = c_a + (r_a - 0.5 * depth) * direction;
    const double   exact  = convex_overlap(a, b, middle);
    const double   radius = lens_radius(r_a, r_b, d);
    deallog << "spheres of radii " << plain(r_a) << " and " << plain(r_b)
            << " (edges " << plain(edge) << ") " << plain(depth)
            << " deep along " << name << ", lens radius "
            << scientific(radius, 2) << ", polyhedral lens vs the balls' "
            << scientific(relative_difference(exact, lens_volume(r_a, r_b, d)),
                          2)
            << std::endl;
    bool                symmetric = true;
    std::vector<double> errors;
    double              worst = 0;
    for (const double m : n)
      {
        std::size_t  n_columns = 0;
        const double v         = overlap(a, b, 1. / m, symmetric, &n_columns);
        errors.push_back(relative_difference(v, exact));
        worst = std::max(worst, errors.back() * std::pow(m * radius, 2));
        deallog << "  column spacing 1/" << plain(m) << " (" << n_columns
                << " columns): relative error " << scientific(errors.back(), 2)
                << std::endl;
      }
    check("  every error within 0.4 (spacing / lens radius)^2 (at most " +
            scientific(worst, 2) + " times that)",
          worst <= 0.4);
    check("  falling by 8 or more", errors.back() * 8 <= errors.front());
    check("  overlap(a, b) = overlap(b, a)", symmetric);
  }


  void
  check_lenses()
  {
    Tensor<1, 3> x;
    x[0]                           = 1;
    const Tensor<1, 3>        skew = Point<3>(0.3, -0.5, 0.8);
    const std::vector<double> n    = {50, 100, 200, 400};
    check_lens(1, 1, 1. / 40, 0.2, x, "x", n);
    check_lens(1, 1, 1. / 40, 0.1, x, "x", n);
    check_lens(1, 1, 1. / 40, 0.05, x, "x", n);
    check_lens(
      1, 1, 1. / 40, 0.1, Point<3>(1, 1, 1) / std::sqrt(3.), "(1, 1, 1)", n);
    check_lens(1, 0.3, 1. / 40, 0.2, skew / skew.norm(), "(3, -5, 8)", n);
    // As in the simulations: h = R/5, edges h/2, columns h/16 = R/80.
    check_lens(1, 1, 1. / 10, 0.01, x, "x", {40, 80, 160, 320});
  }


  // Overlaps that are exactly zero.
  void
  check_zero()
  {
    bool          symmetric = true;
    const Surface a         = sphere(Point<3>(), 1, 0.1);
    const Surface apart     = sphere(Point<3>(2.1, 0, 0), 1, 0.1);
    check("spheres apart (boxes apart): 0",
          overlap(a, apart, 0.01, symmetric) == 0);
    // Along the diagonal 0.05 apart: the boxes overlap, the spheres not.
    const Surface corner =
      sphere(Point<3>(1, 1, 1) * (2.05 / std::sqrt(3.)), 1, 0.1);
    std::size_t  n_columns = 0;
    const double v         = overlap(a, corner, 0.01, symmetric, &n_columns);
    check("spheres 0.05 apart along (1, 1, 1) (boxes overlapping, " +
            std::to_string(n_columns) + " columns): 0",
          v == 0 && n_columns > 1000);
    // The sphere's extreme points on the axes are exact: its box ends at 1.
    const Surface touching = sphere(Point<3>(2, 0, 0), 1, 0.1);
    check("spheres touching (boxes touching): 0",
          overlap(a, touching, 0.01, symmetric, &n_columns) == 0 &&
            n_columns == 0);
    const Surface box_a = box(Point<3>(0, 0, 0), Point<3>(1, 1, 1), 0.25);
    const Surface box_b = box(Point<3>(1, 0.5, 0), Point<3>(2, 2, 1), 0.25);
    check("boxes touching along a face: 0",
          overlap(box_a, box_b, 0.01, symmetric) == 0);
    check("  overlap(a, b) = overlap(b, a)", symmetric);
  }


  // A sphere inside a bigger one.
  void
  check_nested()
  {
    const Surface big   = sphere(Point<3>(0.01, 0.02, -0.03), 1, 1. / 20);
    const Surface small = sphere(Point<3>(0.2, -0.1, 0.15), 0.5, 0.5 / 40);
    const double  exact = mpmcd::enclosed_volume(small.points, small.triangles);
    bool          symmetric = true;
    std::ostringstream  list;
    std::vector<double> errors;
    for (const double n : {100., 200.})
      {
        errors.push_back(
          relative_difference(overlap(big, small, 0.5 / n, symmetric), exact));
        list << (n > 100 ? ", " : "") << "r/" << n << " "
             << scientific(errors.back(), 2);
      }
    deallog << "sphere r = 0.5 (edges r/40) inside one of R = 1: relative "
               "errors at column spacings "
            << list.str() << std::endl;
    check("  enclosed volume of the small one within 1e-4 at r/100",
          errors.front() <= 1e-4);
    check("  overlap(a, b) = overlap(b, a)", symmetric);
  }


  // Boxes overlapping in a slab of thickness t along z.
  void
  check_slab(const double t, const double tolerance)
  {
    const Surface a = box(Point<3>(0, 0, 0), Point<3>(1, 0.8, 0.6), 0.1);
    const Surface b =
      box(Point<3>(-0.3, -0.1, 0.6 - t), Point<3>(1.2, 0.9, 1.5), 0.1);
    bool         symmetric = true;
    const double v         = overlap(a, b, 1. / 64, symmetric);
    // The slab of the rounded coordinates, and the one intended.
    const double slab = (0.6 - (0.6 - t)) * 0.8;
    deallog << "boxes overlapping in a slab " << plain(t)
            << " thick: relative error "
            << scientific(relative_difference(v, slab), 1)
            << ", to the intended slab "
            << scientific(relative_difference(v, t * 0.8), 1) << std::endl;
    check("  the slab t * area to 1e-12",
          relative_difference(v, slab) <= 1e-12);
    check("  the intended slab within " + scientific(tolerance, 1),
          relative_difference(v, t * 0.8) <= tolerance);
    check("  overlap(a, b) = overlap(b, a)", symmetric);
  }


  // A film t thick between the flat top of a box and the bottom of another
  // whose inner points are moved by up to 0.3 t along z (a nearly flat,
  // wrinkled face); the second box's lattice has lines along the first's
  // edges, so that the exact volume is the sum over the wrinkled face's
  // triangles over the first box of their projected area times their mean
  // distance from its top.
  void
  check_wrinkled_film(const double t)
  {
    const Surface a = box(Point<3>(0, 0, 0), Point<3>(1, 0.75, 0.6), 0.125);
    Surface       b =
      box(Point<3>(-0.25, -0.25, 0.6 - t), Point<3>(1.25, 1, 1.5), 0.125);
    for (Point<3> &x : b.points)
      if (x[2] == 0.6 - t && x[0] > -0.25 && x[0] < 1.25 && x[1] > -0.25 &&
          x[1] < 1)
        x[2] += 0.3 * t * std::sin(7 * x[0] + 1) * std::sin(5 * x[1] + 2);
    double exact = 0;
    for (const auto &tri : b.triangles)
      {
        const Point<3> &p = b.points[tri[0]], &q = b.points[tri[1]],
                       &r       = b.points[tri[2]];
        const Point<3> centroid = (p + q + r) / 3.;
        if (std::abs(centroid[2] - 0.6) < 2 * t && centroid[0] > 0 &&
            centroid[0] < 1 && centroid[1] > 0 && centroid[1] < 0.75)
          exact += 0.5 *
                   std::abs((q[0] - p[0]) * (r[1] - p[1]) -
                            (q[1] - p[1]) * (r[0] - p[0])) *
                   (0.6 - centroid[2]);
      }
    bool         symmetric = true;
    const double v         = overlap(a, b, 1. / 64, symmetric);
    const double error     = relative_difference(v, exact);
    deallog << "a film " << plain(t) << " thick between a flat and a "
            << "wrinkled face: relative error " << scientific(error, 1)
            << std::endl;
    check("  within 1e-5", error <= 1e-5);
    check("  overlap(a, b) = overlap(b, a)", symmetric);
  }


  // A sphere with a hole (one triangle removed): the columns through the
  // hole cross it once and are dropped, the others are not; the volume is
  // that of the closed sphere less at most the dropped columns.
  void
  check_open()
  {
    const Surface a         = sphere(Point<3>(), 1, 0.1);
    Surface       b         = sphere(Point<3>(1.8, 0, 0), 1, 0.1);
    const double  spacing   = 1. / 80;
    bool          symmetric = true;
    const double  closed    = overlap(a, b, spacing, symmetric);
    // The triangle nearest to the lens's centre on b's side facing a.
    unsigned int nearest = 0;
    double       best    = 1e300;
    for (unsigned int t = 0; t < b.triangles.size(); ++t)
      {
        Point<3> c;
        for (const unsigned int i : b.triangles[t])
          c += b.points[i] / 3.;
        if (c.distance(Point<3>(0.8, 0, 0)) < best)
          {
            best    = c.distance(Point<3>(0.8, 0, 0));
            nearest = t;
          }
      }
    b.triangles.erase(b.triangles.begin() + nearest);
    mpmcd::OverlapVolumeStatistics statistics;
    const double                   open = mpmcd::overlap_volume(
      a.points, a.triangles, b.points, b.triangles, spacing, &statistics);
    // The hole's projection (a triangle with edges of about 0.1, of the
    // area 0.004) covers about 25 columns' cells of 1/80 by 1/80.
    deallog << "sphere with a hole: " << statistics.n_dropped_columns
            << " columns dropped" << std::endl;
    check("  some columns dropped, the volume less by at most them",
          statistics.n_dropped_columns > 10 && open < closed &&
            open >
              closed - statistics.n_dropped_columns * spacing * spacing * 0.2);
  }


  // The same bits again; the same lens far from the origin.
  void
  check_repeat_and_far()
  {
    Surface        a         = sphere(Point<3>(), 1, 0.1);
    Surface        b         = sphere(Point<3>(1.9, 0.05, -0.02), 1, 0.1);
    bool           symmetric = true;
    const double   v         = overlap(a, b, 1. / 80, symmetric);
    const double   again     = overlap(a, b, 1. / 80, symmetric);
    const Point<3> shift(1e3, -2e3, 5e2);
    for (Point<3> &p : a.points)
      p += shift;
    for (Point<3> &p : b.points)
      p += shift;
    const double far = overlap(a, b, 1. / 80, symmetric);
    check("the same bits when called again", v == again);
    check("moved by (1000, -2000, 500): the same to 1e-9",
          relative_difference(far, v) <= 1e-9);
    check("  overlap(a, b) = overlap(b, a)", symmetric);
  }


  // One call for spheres as the simulations use them: h = R/5, edges h/2,
  // 0.01 R deep, columns R/80.
  void
  time_call()
  {
    const double                   R = 1;
    const Surface                  a = sphere(Point<3>(), R, R / 10);
    const Surface                  b = sphere(Point<3>(1.99, 0, 0), R, R / 10);
    mpmcd::OverlapVolumeStatistics statistics;
    double                         v       = 0;
    const unsigned int             n_calls = 2000;
    const auto                     start   = std::chrono::steady_clock::now();
    for (unsigned int i = 0; i < n_calls; ++i)
      v += mpmcd::overlap_volume(
        a.points, a.triangles, b.points, b.triangles, R / 80, &statistics);
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
        .count();
    std::cerr << "spheres with " << a.points.size() << " points, "
              << a.triangles.size() << " triangles, 0.01 R deep, columns R/80: "
              << statistics.n_columns << " columns, " << statistics.n_triangles
              << " triangles kept, " << 1e6 * seconds / n_calls
              << " microseconds per call; volume " << v / n_calls << " (balls "
              << lens_volume(R, R, 1.99) << ")" << std::endl;
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  check_lenses();
  check_zero();
  check_nested();
  check_slab(0.05, 1e-12);
  check_slab(1e-6, 1e-9);
  check_wrinkled_film(1e-6);
  check_repeat_and_far();
  check_open();
  check("no column dropped", n_dropped == 0);
  check("the same bits with the arguments swapped", same_bits_swapped);
  time_call();
}
