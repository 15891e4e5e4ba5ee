// mpmcd::overlap_measure<2>, the area covered by two polygons at once (by
// Boost.Geometry), and the helpers polygon_area and point_in_polygon:
// - squares by hand: offset, disjoint, nested; the order of the arguments
//   and a clockwise argument do not matter;
// - regular 4096-gons against the circle-circle lens area and against
//   Sutherland-Hodgman clipping of the two (convex) polygons;
// - an L-shaped hexagon against an axis-parallel square and a diamond
//   (whose vertices lie on the L's edges) covering its notch, by hand;
// - degenerate contacts: a shared edge from outside, identical polygons, a
//   partly shared edge, a square filling the notch, a repeated vertex;
// - random non-convex (star-shaped) polygons against convex ones and
//   against each other, with references by Sutherland-Hodgman clipping of
//   fan triangles;
// - random x-monotone lattice polygons shifted by multiples of 1/2 (full
//   of collinear edges in both directions and vertices on vertices and
//   edges), against the exact area from their cells;
// - wrinkled 1000-gons (star-shaped, like pressed outlines) against clipped
//   fan triangles;
// - nearly degenerate pairs (vertices within ulps of the other's edges,
//   moved by 1e-17 to 1e-10, rotated by tiny angles) against clipping,
//   every one of 3000 within 1e-13;
// - self-crossing polygons (a bow tie by hand, wrinkles that loop over
//   themselves in either direction) against the integral of the product of
//   the winding numbers by fine scanlines (exact along each line, midpoint
//   rule across).
// deallog gets only OK/FAILED; the measured errors and the time per
// evaluation go to std::cerr.

#include <mpmcd/geometry/overlap.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <tuple>
#include <vector>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  using Polygon = std::vector<Point<2>>;

  // The axis-parallel rectangle [x0, x1] x [y0, y1], counter-clockwise.
  Polygon
  rectangle(const double x0, const double y0, const double x1, const double y1)
  {
    return {Point<2>(x0, y0),
            Point<2>(x1, y0),
            Point<2>(x1, y1),
            Point<2>(x0, y1)};
  }


  // The regular n-gon inscribed in the circle of radius r about c.
  Polygon
  regular(const unsigned int n,
          const double       r,
          const Point<2>    &c,
          const double       phase = 0)
  {
    Polygon p(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        const double phi = phase + 2 * M_PI * k / n;
        p[k]             = c + r * Point<2>(std::cos(phi), std::sin(phi));
      }
    return p;
  }


  // The area of the lens of two circles of radius r at distance d.
  double
  lens_area(const double r, const double d)
  {
    return 2 * r * r * std::acos(d / (2 * r)) -
           d / 2 * std::sqrt(4 * r * r - d * d);
  }


  // Sutherland-Hodgman: the polygon @p subject clipped by the convex
  // counter-clockwise polygon @p clip (its area is the area of the
  // intersection, also for a non-convex subject).
  Polygon
  clip_convex(const Polygon &subject, const Polygon &clip)
  {
    Polygon result = subject;
    for (unsigned int i = 0; i < clip.size() && !result.empty(); ++i)
      {
        const Point<2> &c0 = clip[i], &c1 = clip[(i + 1) % clip.size()];
        const auto      side = [&](const Point<2> &x) {
          return (c1[0] - c0[0]) * (x[1] - c0[1]) -
                 (c1[1] - c0[1]) * (x[0] - c0[0]);
        };
        Polygon input;
        input.swap(result);
        for (unsigned int k = 0; k < input.size(); ++k)
          {
            const Point<2> &x0 = input[k], &x1 = input[(k + 1) % input.size()];
            const double    s0 = side(x0), s1 = side(x1);
            if (s0 >= 0)
              result.push_back(x0);
            if ((s0 >= 0) != (s1 >= 0))
              result.push_back(x0 + s0 / (s0 - s1) * (x1 - x0));
          }
      }
    return result;
  }


  // A random star-shaped (non-convex) polygon of n vertices about c.
  Polygon
  random_star(const unsigned int n,
              const Point<2>    &c,
              const double       r,
              std::mt19937      &rng)
  {
    std::uniform_real_distribution<double> u(0, 1);
    const double a = 0.4 * u(rng), phase = 2 * M_PI * u(rng);
    const int    lobes = 2 + static_cast<int>(5 * u(rng));
    Polygon      p(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        const double phi = 2 * M_PI * (k + 0.3 * u(rng)) / n;
        const double rho =
          r * (1 + a * std::sin(lobes * phi + phase) + 0.1 * u(rng));
        p[k] = c + rho * Point<2>(std::cos(phi), std::sin(phi));
      }
    return p;
  }


  // The overlap area of two polygons star-shaped about ca and cb, by
  // clipping every pair of their fan triangles.
  double
  fan_reference(const Polygon  &a,
                const Point<2> &ca,
                const Polygon  &b,
                const Point<2> &cb)
  {
    const auto triangles = [](const Polygon &p, const Point<2> &c) {
      std::vector<Polygon> result;
      for (unsigned int k = 0; k < p.size(); ++k)
        result.push_back({c, p[k], p[(k + 1) % p.size()]});
      return result;
    };
    const auto ta = triangles(a, ca), tb = triangles(b, cb);
    double     sum = 0;
    for (const Polygon &s : ta)
      {
        const BoundingBox<2> bs(s);
        for (const Polygon &t : tb)
          if (bs.get_neighbor_type(BoundingBox<2>(t)) !=
              NeighborType::not_neighbors)
            sum += mpmcd::polygon_area(clip_convex(s, t));
      }
    return sum;
  }


  // A random x-monotone lattice polygon: the cells [x, x+1] x [y, y+1] for
  // x < w and lo[x] <= y < hi[x], with the intervals of neighbouring
  // columns overlapping (so that the boundary is simple). When @p steps,
  // every lattice point on the boundary is a vertex (collinear vertices).
  Polygon
  lattice_polygon(const unsigned int w,
                  std::vector<int>  &lo,
                  std::vector<int>  &hi,
                  const bool         steps,
                  std::mt19937      &rng)
  {
    std::uniform_int_distribution<int> u(0, 6);
    lo.resize(w);
    hi.resize(w);
    for (unsigned int x = 0; x < w; ++x)
      {
        do
          {
            lo[x] = u(rng);
            hi[x] = lo[x] + 1 + u(rng);
        } while (x > 0 && !(lo[x] < hi[x - 1] && hi[x] > lo[x - 1]));
      }
    // The corners: along the bottom left to right, the top right to left.
    std::vector<std::pair<int, int>> corners;
    for (unsigned int x = 0; x < w; ++x)
      {
        corners.emplace_back(x, lo[x]);
        corners.emplace_back(x + 1, lo[x]);
      }
    for (unsigned int x = w; x-- > 0;)
      {
        corners.emplace_back(x + 1, hi[x]);
        corners.emplace_back(x, hi[x]);
      }
    Polygon p;
    for (unsigned int k = 0; k < corners.size(); ++k)
      {
        const auto &c0 = corners[k], &c1 = corners[(k + 1) % corners.size()];
        if (c0 == c1)
          continue;
        const int n = steps ? std::abs(c1.first - c0.first) +
                                std::abs(c1.second - c0.second) :
                              1;
        for (int m = 0; m < n; ++m)
          p.emplace_back(c0.first + (c1.first - c0.first) * double(m) / n,
                         c0.second + (c1.second - c0.second) * double(m) / n);
      }
    // Drop vertices where the boundary goes straight on unless wanted.
    if (!steps)
      {
        Polygon q;
        for (unsigned int k = 0; k < p.size(); ++k)
          {
            const Point<2> &x0 = p[(k + p.size() - 1) % p.size()], &x1 = p[k],
                           &x2 = p[(k + 1) % p.size()];
            const double cross = (x1[0] - x0[0]) * (x2[1] - x1[1]) -
                                 (x1[1] - x0[1]) * (x2[0] - x1[0]);
            if (cross != 0)
              q.push_back(x1);
          }
        p.swap(q);
      }
    return p;
  }


  // The exact overlap of two lattice polygons (columns lo, hi), the second
  // shifted by (dx, dy): the sum of the overlaps of their cells.
  double
  lattice_reference(const std::vector<int> &lo_a,
                    const std::vector<int> &hi_a,
                    const std::vector<int> &lo_b,
                    const std::vector<int> &hi_b,
                    const double            dx,
                    const double            dy)
  {
    const auto overlap_1d =
      [](const double a0, const double a1, const double b0, const double b1) {
        return std::max(0., std::min(a1, b1) - std::max(a0, b0));
      };
    double sum = 0;
    for (unsigned int x = 0; x < lo_a.size(); ++x)
      for (unsigned int y = 0; y < lo_b.size(); ++y)
        sum += overlap_1d(x, x + 1, y + dx, y + 1 + dx) *
               overlap_1d(lo_a[x], hi_a[x], lo_b[y] + dy, hi_b[y] + dy);
    return sum;
  }


  // The integral of w_a w_b over the plane, w_p the winding number of the
  // polygon p oriented by its signed area (reversed if negative), by the
  // midpoint rule over @p rows horizontal lines across the common y range,
  // exact along each line (w_a w_b is constant between crossings).
  double
  winding_reference(const Polygon &a, const Polygon &b, const unsigned int rows)
  {
    const BoundingBox<2> box_a(a), box_b(b);
    const double y0 = std::max(box_a.lower_bound(1), box_b.lower_bound(1));
    const double y1 = std::min(box_a.upper_bound(1), box_b.upper_bound(1));
    if (!(y1 > y0))
      return 0;
    const double sign_a = mpmcd::polygon_area(a) < 0 ? -1 : 1;
    const double sign_b = mpmcd::polygon_area(b) < 0 ? -1 : 1;
    const double h      = (y1 - y0) / rows;
    double       sum    = 0;
    // Crossings: x, the change of the winding number of a, of b.
    std::vector<std::array<double, 3>> crossings;
    for (unsigned int r = 0; r < rows; ++r)
      {
        const double y = y0 + (r + 0.5) * h;
        crossings.clear();
        for (const auto &[p, sign, which] :
             {std::make_tuple(&a, sign_a, 0), std::make_tuple(&b, sign_b, 1)})
          for (unsigned int k = 0; k < p->size(); ++k)
            {
              const Point<2> &x0 = (*p)[k], &x1 = (*p)[(k + 1) % p->size()];
              if ((x0[1] > y) == (x1[1] > y))
                continue;
              const double x =
                x0[0] + (y - x0[1]) / (x1[1] - x0[1]) * (x1[0] - x0[0]);
              // w(x) counts the edges to the right of x, +1 upwards.
              const double change = (x1[1] > x0[1] ? -1 : 1) * sign;
              crossings.push_back(
                {{x, which == 0 ? change : 0., which == 1 ? change : 0.}});
            }
        std::sort(crossings.begin(), crossings.end());
        double w_a = 0, w_b = 0, line = 0;
        for (unsigned int k = 0; k < crossings.size(); ++k)
          {
            if (k > 0)
              line += w_a * w_b * (crossings[k][0] - crossings[k - 1][0]);
            w_a += crossings[k][1];
            w_b += crossings[k][2];
          }
        sum += line * h;
      }
    return sum;
  }


  // The closed curve c + r (cos phi, sin phi) + rho (cos(k phi + theta),
  // sin(k phi + theta)) at n values of phi, also shaken by @p noise times
  // rho: for |k| rho > r its wrinkles loop over themselves (in the curve's
  // direction for k > 0, against it for k < 0).
  Polygon
  looping(const unsigned int n,
          const Point<2>    &c,
          const double       r,
          const double       rho,
          const int          k,
          const double       theta,
          const double       noise,
          std::mt19937      &rng)
  {
    std::uniform_real_distribution<double> u(-1, 1);
    Polygon                                p(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        const double phi = 2 * M_PI * i / n;
        p[i]             = c + r * Point<2>(std::cos(phi), std::sin(phi)) +
               rho * Point<2>(std::cos(k * phi + theta) + noise * u(rng),
                              std::sin(k * phi + theta) + noise * u(rng));
      }
    return p;
  }


  // The polygon @p p moved by @p shift.
  Polygon
  shifted(Polygon p, const Tensor<1, 2> &shift)
  {
    for (Point<2> &x : p)
      x += shift;
    return p;
  }


  // The polygon @p p with its orientation reversed.
  Polygon
  reversed(Polygon p)
  {
    std::reverse(p.begin(), p.end());
    return p;
  }


  // Squares and the helpers.
  void
  check_squares()
  {
    const Polygon unit = rectangle(0, 0, 1, 1);
    const Polygon moved =
      shifted(unit, Tensor<1, 2>({0.3, 0.4})); // overlap 0.7 x 0.6
    const double offset = mpmcd::overlap_measure<2>(unit, moved);
    const double disjoint =
      mpmcd::overlap_measure<2>(unit, rectangle(1.5, 0, 2, 1));
    const Polygon inner          = rectangle(0.25, 0.125, 0.75, 0.625);
    const double  nested         = mpmcd::overlap_measure<2>(unit, inner);
    const double  nested_swapped = mpmcd::overlap_measure<2>(inner, unit);
    const double  clockwise = mpmcd::overlap_measure<2>(reversed(unit), moved);
    const double  both_clockwise =
      mpmcd::overlap_measure<2>(reversed(moved), reversed(unit));
    std::cerr << "squares: offset " << offset - 0.42 << ", disjoint "
              << disjoint << ", nested " << nested - 0.25 << " / "
              << nested_swapped - 0.25 << ", clockwise " << clockwise - 0.42
              << " / " << both_clockwise - 0.42 << std::endl;
    mpmcd_tests::check("unit squares offset by (0.3, 0.4): 0.42 (1e-14)",
                       std::abs(offset - 0.42) < 1e-14 &&
                         std::abs(mpmcd::overlap_measure<2>(moved, unit) -
                                  0.42) < 1e-14);
    mpmcd_tests::check("disjoint squares: 0", disjoint == 0);
    mpmcd_tests::check("square inside a square: its area (1e-14)",
                       std::abs(nested - 0.25) < 1e-14 &&
                         std::abs(nested_swapped - 0.25) < 1e-14);
    mpmcd_tests::check("clockwise polygons are reoriented (1e-14)",
                       std::abs(clockwise - 0.42) < 1e-14 &&
                         std::abs(both_clockwise - 0.42) < 1e-14);

    // The helpers.
    mpmcd_tests::check("polygon_area: +1 counter-clockwise, -1 clockwise",
                       mpmcd::polygon_area(unit) == 1 &&
                         mpmcd::polygon_area(reversed(unit)) == -1);
    const Polygon l     = {Point<2>(0, 0),
                           Point<2>(2, 0),
                           Point<2>(2, 1),
                           Point<2>(1, 1),
                           Point<2>(1, 2),
                           Point<2>(0, 2)};
    bool          in_ok = true;
    for (const Polygon &p : {l, reversed(l)})
      in_ok = in_ok && mpmcd::point_in_polygon(Point<2>(0.5, 0.5), p) &&
              mpmcd::point_in_polygon(Point<2>(1.5, 0.5), p) &&
              mpmcd::point_in_polygon(Point<2>(0.5, 1.5), p) &&
              !mpmcd::point_in_polygon(Point<2>(1.5, 1.5), p) &&
              !mpmcd::point_in_polygon(Point<2>(-0.5, 1), p) &&
              !mpmcd::point_in_polygon(Point<2>(2.5, 1), p) &&
              !mpmcd::point_in_polygon(Point<2>(3, 0), p) &&
              // On the boundary: edges and vertices, the reflex one too.
              mpmcd::point_in_polygon(Point<2>(1.5, 1), p) &&
              mpmcd::point_in_polygon(Point<2>(1, 1.5), p) &&
              mpmcd::point_in_polygon(Point<2>(1, 1), p) &&
              mpmcd::point_in_polygon(Point<2>(2, 0), p) &&
              mpmcd::point_in_polygon(Point<2>(0, 1), p);
    mpmcd_tests::check("point_in_polygon on the L (boundary counts inside)",
                       in_ok);
  }


  // Lenses of regular 4096-gons of radius 1.
  void
  check_lenses()
  {
    const unsigned int n          = 4096;
    const double       r          = 1;
    const Polygon      a          = regular(n, r, Point<2>(0, 0));
    double             lens_error = 0, symmetry = 0, clipping = 0, far_away = 0;
    for (const double d : {0.2, 1.0, 1.9})
      {
        const Polygon b       = regular(n, r, Point<2>(d, 0));
        const double  ab      = mpmcd::overlap_measure<2>(a, b);
        const double  ba      = mpmcd::overlap_measure<2>(b, a);
        const double  exact   = lens_area(r, d);
        const double  clipped = mpmcd::polygon_area(clip_convex(a, b));
        const double  shift_ab =
          mpmcd::overlap_measure<2>(shifted(a, Tensor<1, 2>({1000., -500.})),
                                    shifted(b, Tensor<1, 2>({1000., -500.})));
        std::cerr << "lens d = " << d << ": " << ab << ", circle lens " << exact
                  << ", relative error "
                  << mpmcd_tests::relative_difference(ab, exact)
                  << "; (a,b) - (b,a) relative "
                  << mpmcd_tests::relative_difference(ab, ba)
                  << "; against clipping "
                  << mpmcd_tests::relative_difference(ab, clipped)
                  << "; moved by (1000, -500) "
                  << mpmcd_tests::relative_difference(shift_ab, ab)
                  << std::endl;
        lens_error =
          std::max(lens_error, mpmcd_tests::relative_difference(ab, exact));
        symmetry = std::max(symmetry, mpmcd_tests::relative_difference(ab, ba));
        clipping =
          std::max(clipping, mpmcd_tests::relative_difference(ab, clipped));
        far_away =
          std::max(far_away, mpmcd_tests::relative_difference(shift_ab, ab));
      }
    mpmcd_tests::check("4096-gon lenses d = 0.2, 1, 1.9: circle lens area "
                       "(relative 1e-5)",
                       lens_error < 1e-5);
    mpmcd_tests::check("4096-gon lenses: overlap(a, b) = overlap(b, a) "
                       "(relative 1e-14)",
                       symmetry < 1e-14);
    mpmcd_tests::check("4096-gon lenses: Sutherland-Hodgman clipping "
                       "(relative 1e-12)",
                       clipping < 1e-12);
    mpmcd_tests::check("4096-gon lenses moved by (1000, -500) (relative 1e-9)",
                       far_away < 1e-9);

    // Identical polygons: every edge coincides.
    const double same = mpmcd::overlap_measure<2>(a, a);
    const double tiny =
      mpmcd::overlap_measure<2>(a, shifted(a, Tensor<1, 2>({1e-9, 0.})));
    // Touching at the vertex at 45 degrees (up to rounding).
    const double touching =
      mpmcd::overlap_measure<2>(a,
                                regular(n,
                                        r,
                                        Point<2>(2 * std::cos(M_PI / 4),
                                                 2 * std::sin(M_PI / 4)),
                                        5 * M_PI / 4));
    std::cerr << "4096-gon with itself: relative "
              << mpmcd_tests::relative_difference(same, mpmcd::polygon_area(a))
              << "; moved by 1e-9: " << tiny - (mpmcd::polygon_area(a) - 2e-9)
              << "; touching at a vertex: " << touching << std::endl;
    mpmcd_tests::check(
      "4096-gon with itself: its area (relative 1e-14)",
      mpmcd_tests::relative_difference(same, mpmcd::polygon_area(a)) < 1e-14);
    mpmcd_tests::check("4096-gon and itself moved by 1e-9: area - 2e-9 "
                       "(1e-13)",
                       std::abs(tiny - (mpmcd::polygon_area(a) - 2e-9)) <
                         1e-13);
    mpmcd_tests::check("4096-gons touching at a vertex: 0 (1e-14)",
                       std::abs(touching) < 1e-14);
  }


  // The L-shaped hexagon against squares covering its notch.
  void
  check_l_shape()
  {
    const Polygon l = {Point<2>(0, 0),
                       Point<2>(2, 0),
                       Point<2>(2, 1),
                       Point<2>(1, 1),
                       Point<2>(1, 2),
                       Point<2>(0, 2)};
    // [0.4, 1.6] x [0.3, 1.5]: 1.44 minus its part [1, 1.6] x [1, 1.5] in
    // the notch.
    const Polygon square = rectangle(0.4, 0.3, 1.6, 1.5);
    // The diamond of half diagonal 0.8 about the reflex corner (1, 1): 1.28
    // minus its quarter in the notch; its right and top vertices lie on the
    // L's edges.
    const Polygon diamond   = {Point<2>(1.8, 1),
                               Point<2>(1, 1.8),
                               Point<2>(0.2, 1),
                               Point<2>(1, 0.2)};
    const double  s         = mpmcd::overlap_measure<2>(l, square);
    const double  s_swapped = mpmcd::overlap_measure<2>(square, l);
    const double  d         = mpmcd::overlap_measure<2>(l, diamond);
    const double  d_swapped = mpmcd::overlap_measure<2>(diamond, l);
    std::cerr << "L: square " << s - 1.14 << " / " << s_swapped - 1.14
              << ", diamond " << d - 0.96 << " / " << d_swapped - 0.96
              << std::endl;
    mpmcd_tests::check("L-shape and a square over its notch: 1.14 (1e-14)",
                       std::abs(s - 1.14) < 1e-14 &&
                         std::abs(s_swapped - 1.14) < 1e-14);
    mpmcd_tests::check("L-shape and a diamond with vertices on its edges: "
                       "0.96 (1e-14)",
                       std::abs(d - 0.96) < 1e-14 &&
                         std::abs(d_swapped - 0.96) < 1e-14);

    // The square filling the notch touches the L along two edges (in
    // opposite directions): zero, though the boxes overlap.
    const Polygon notch = rectangle(1, 1, 2, 2);
    const double  n0    = mpmcd::overlap_measure<2>(l, notch);
    const double  n1    = mpmcd::overlap_measure<2>(notch, l);
    std::cerr << "L and its notch: " << n0 << " / " << n1 << std::endl;
    mpmcd_tests::check("L-shape and the square filling its notch: 0 (1e-14)",
                       std::abs(n0) < 1e-14 && std::abs(n1) < 1e-14);
  }


  // Degenerate contacts of squares.
  void
  check_degenerate()
  {
    const Polygon unit = rectangle(0, 0, 1, 1);
    const double  shared =
      mpmcd::overlap_measure<2>(unit, rectangle(1, 0, 2, 1));
    const double same = mpmcd::overlap_measure<2>(unit, unit);
    const double same_reversed =
      mpmcd::overlap_measure<2>(unit, reversed(unit));
    const double tiny =
      mpmcd::overlap_measure<2>(unit, shifted(unit, Tensor<1, 2>({1e-9, 0.})));
    const double half =
      mpmcd::overlap_measure<2>(unit, rectangle(0.5, 0, 1.5, 1));
    const double half_swapped =
      mpmcd::overlap_measure<2>(rectangle(0.5, 0, 1.5, 1), unit);
    // A corner in common and two partly shared edges.
    const double corner =
      mpmcd::overlap_measure<2>(unit, rectangle(0, 0, 0.5, 0.25));
    // A partly shared edge in opposite directions with an overlap elsewhere
    // impossible for squares; here a triangle standing on the top edge
    // from outside, its base on the edge, and one pointing into the square
    // with its tip on the bottom edge.
    const double standing = mpmcd::overlap_measure<2>(
      unit, {Point<2>(0.2, 1), Point<2>(0.8, 1), Point<2>(0.5, 1.5)});
    const double tip = mpmcd::overlap_measure<2>(
      unit, {Point<2>(0.5, 0), Point<2>(0.8, 1.5), Point<2>(0.2, 1.5)});
    // A repeated vertex and collinear vertices.
    const Polygon repeated = {Point<2>(0, 0),
                              Point<2>(0.5, 0),
                              Point<2>(1, 0),
                              Point<2>(1, 0),
                              Point<2>(1, 1),
                              Point<2>(0, 1),
                              Point<2>(0, 0.5)};
    const double  rep =
      mpmcd::overlap_measure<2>(repeated,
                                shifted(unit, Tensor<1, 2>({0.3, 0.4})));
    const double few =
      mpmcd::overlap_measure<2>(unit, {Point<2>(0, 0), Point<2>(1, 1)});
    std::cerr << "degenerate: shared edge " << shared << ", identical "
              << same - 1 << " (reversed " << same_reversed - 1
              << "), moved by 1e-9 " << tiny - (1 - 1e-9) << ", half "
              << half - 0.5 << " / " << half_swapped - 0.5 << ", corner "
              << corner - 0.125 << ", standing triangle " << standing
              << ", tip " << tip - 0.2 << ", repeated " << rep - 0.42
              << std::endl;
    mpmcd_tests::check("squares sharing an edge: 0 (1e-14)",
                       std::abs(shared) < 1e-14);
    mpmcd_tests::check("identical squares: 1 (1e-14), also reversed",
                       std::abs(same - 1) < 1e-14 &&
                         std::abs(same_reversed - 1) < 1e-14);
    mpmcd_tests::check("squares 1e-9 apart: 1 - 1e-9 (1e-14)",
                       std::abs(tiny - (1 - 1e-9)) < 1e-14);
    mpmcd_tests::check("squares sharing half of two edges: 0.5 (1e-14)",
                       std::abs(half - 0.5) < 1e-14 &&
                         std::abs(half_swapped - 0.5) < 1e-14);
    mpmcd_tests::check("rectangle in a corner: 0.125 (1e-14)",
                       std::abs(corner - 0.125) < 1e-14);
    mpmcd_tests::check("triangle standing on an edge from outside: 0 (1e-14)",
                       std::abs(standing) < 1e-14);
    // The triangle's part below y = 1: similar, with height 1 of 1.5.
    mpmcd_tests::check("triangle with its tip on an edge (1e-14)",
                       std::abs(tip - 0.5 * 0.4 * 1) < 1e-14);
    mpmcd_tests::check("repeated and collinear vertices (1e-14)",
                       std::abs(rep - 0.42) < 1e-14);
    mpmcd_tests::check("fewer than three vertices: 0", few == 0);
  }


  // Random non-convex polygons.
  void
  check_random()
  {
    std::mt19937                           rng(20240612);
    std::uniform_real_distribution<double> u(-1, 1);

    // Star-shaped against convex (an ellipse-like 200-gon).
    double convex_error = 0, convex_symmetry = 0;
    for (unsigned int k = 0; k < 100; ++k)
      {
        const Polygon  a  = random_star(300, Point<2>(0, 0), 1, rng);
        Polygon        b  = regular(200, 1, Point<2>(0, 0), u(rng));
        const double   sx = 0.3 + 0.7 * std::abs(u(rng)), angle = M_PI * u(rng);
        const Point<2> c(1.6 * u(rng), 1.6 * u(rng));
        for (Point<2> &x : b)
          x =
            c + Point<2>(std::cos(angle) * sx * x[0] - std::sin(angle) * x[1],
                         std::sin(angle) * sx * x[0] + std::cos(angle) * x[1]);
        const double ab        = mpmcd::overlap_measure<2>(a, b);
        const double reference = mpmcd::polygon_area(clip_convex(a, b));
        convex_error = std::max(convex_error, std::abs(ab - reference));
        convex_symmetry =
          std::max(convex_symmetry,
                   std::abs(ab - mpmcd::overlap_measure<2>(b, a)));
      }

    // Star-shaped against star-shaped.
    double star_error = 0, star_symmetry = 0;
    for (unsigned int k = 0; k < 30; ++k)
      {
        const Point<2> ca(0, 0), cb(1.5 * u(rng), 1.5 * u(rng));
        const Polygon  a  = random_star(80, ca, 1, rng);
        const Polygon  b  = random_star(60, cb, 0.3 + std::abs(u(rng)), rng);
        const double   ab = mpmcd::overlap_measure<2>(a, b);
        star_error =
          std::max(star_error, std::abs(ab - fan_reference(a, ca, b, cb)));
        star_symmetry =
          std::max(star_symmetry,
                   std::abs(ab - mpmcd::overlap_measure<2>(b, a)));
      }

    // Lattice polygons shifted by multiples of 1/2, and mapped by the
    // integer matrices (1 -1; 1 1) and (3 -4; 4 3) (exact in floating point,
    // determinants 2 and 25), so that collinear edges are not axis-parallel.
    double                                     lattice_error = 0;
    std::uniform_int_distribution<int>         shift(-12, 12);
    const std::array<std::array<double, 4>, 3> maps = {
      {{{1, 0, 0, 1}}, {{1, -1, 1, 1}}, {{3, -4, 4, 3}}}};
    for (unsigned int k = 0; k < 300; ++k)
      {
        std::vector<int> lo_a, hi_a, lo_b, hi_b;
        const Polygon    a  = lattice_polygon(8, lo_a, hi_a, k % 2 == 0, rng);
        const Polygon    b  = lattice_polygon(7, lo_b, hi_b, k % 3 == 0, rng);
        const double     dx = 0.5 * shift(rng), dy = 0.5 * shift(rng);
        const Polygon    moved = shifted(b, Tensor<1, 2>({dx, dy}));
        const auto      &m     = maps[k % 3];
        const auto       map   = [&m](Polygon p) {
          for (Point<2> &x : p)
            x = Point<2>(m[0] * x[0] + m[1] * x[1], m[2] * x[0] + m[3] * x[1]);
          return p;
        };
        const double reference =
          (m[0] * m[3] - m[1] * m[2]) *
          lattice_reference(lo_a, hi_a, lo_b, hi_b, dx, dy);
        const Polygon ma = map(a), mb = map(moved);
        lattice_error = std::max(
          {lattice_error,
           std::abs(mpmcd::overlap_measure<2>(ma, mb) - reference),
           std::abs(mpmcd::overlap_measure<2>(mb, ma) - reference),
           std::abs(mpmcd::overlap_measure<2>(reversed(ma), mb) - reference)});
      }

    // A small polygon whose box lies inside the box of a large one (the
    // rays of the inside test run through the extended grid): crossing the
    // boundary, inside it, and just outside.
    double        inner_error = 0;
    const Polygon large       = regular(1000, 10, Point<2>(0, 0), 0.3);
    for (const double distance : {10.5, 5., 11.2})
      for (const double angle : {0.7, 2.5, 4.0})
        {
          const Polygon small = regular(100,
                                        1,
                                        Point<2>(distance * std::cos(angle),
                                                 distance * std::sin(angle)));
          const double  reference =
            mpmcd::polygon_area(clip_convex(small, large));
          inner_error = std::max(
            {inner_error,
             std::abs(mpmcd::overlap_measure<2>(small, large) - reference),
             std::abs(mpmcd::overlap_measure<2>(large, small) - reference)});
        }
    // Nearly degenerate: a convex polygon against a copy with vertices moved
    // by 1e-17 to 1e-10 (many by zero or one ulp), or with vertices
    // inserted on its edges (rounded: within an ulp of the edges), or
    // rotated by a tiny angle.
    double       near_error    = 0;
    unsigned int near_failures = 0;
    for (unsigned int k = 0; k < 3000; ++k)
      {
        const unsigned int n = 3 + k % 30;
        Polygon            a(n);
        for (unsigned int i = 0; i < n; ++i)
          {
            const double phi = 2 * M_PI * (i + 0.4 * std::abs(u(rng))) / n;
            a[i]             = Point<2>(std::cos(phi), std::sin(phi));
          }
        const double eps = std::pow(10., -10 - 7 * std::abs(u(rng)));
        Polygon      b;
        for (unsigned int i = 0; i < n; ++i)
          if (k % 3 == 0)
            b.push_back(u(rng) < 0 ?
                          a[i] :
                          a[i] + Tensor<1, 2>({eps * u(rng), eps * u(rng)}));
          else if (k % 3 == 1)
            {
              b.push_back(a[i]);
              if (u(rng) < 0)
                b.push_back(a[i] + std::abs(u(rng)) * (a[(i + 1) % n] - a[i]));
            }
          else
            b.push_back(
              Point<2>(std::cos(eps) * a[i][0] - std::sin(eps) * a[i][1],
                       std::sin(eps) * a[i][0] + std::cos(eps) * a[i][1]));
        const double reference = mpmcd::polygon_area(clip_convex(b, a));
        const double error =
          std::max(std::abs(mpmcd::overlap_measure<2>(a, b) - reference),
                   std::abs(mpmcd::overlap_measure<2>(b, a) - reference));
        near_error = std::max(near_error, error);
        // Every pair that misses the tolerance is reported (none should).
        if (error >= 1e-13)
          {
            ++near_failures;
            std::cerr << "nearly degenerate pair " << k << " (case " << k % 3
                      << ", " << n << " vertices, eps " << eps << "): error "
                      << error << " of " << reference << std::endl;
          }
      }

    std::cerr << "random: star vs convex " << convex_error << " (symmetry "
              << convex_symmetry << "), star vs star " << star_error
              << " (symmetry " << star_symmetry << "), lattice "
              << lattice_error << ", small in the box of a large "
              << inner_error << ", nearly degenerate " << near_error << " ("
              << near_failures << " failures)" << std::endl;
    mpmcd_tests::check("100 random non-convex vs convex polygons: clipping "
                       "(1e-12)",
                       convex_error < 1e-12 && convex_symmetry < 1e-13);
    mpmcd_tests::check("30 random non-convex pairs: clipped fan triangles "
                       "(1e-12)",
                       star_error < 1e-12 && star_symmetry < 1e-13);
    mpmcd_tests::check("300 lattice polygon pairs shifted by k/2, mapped by "
                       "integer matrices: exact area (1e-12)",
                       lattice_error < 1e-12);
    mpmcd_tests::check("small polygons in the box of a large one: clipping "
                       "(1e-12)",
                       inner_error < 1e-12);
    mpmcd_tests::check("3000 nearly degenerate pairs (vertices within ulps of "
                       "the other's edges): clipping (1e-13)",
                       near_error < 1e-13 && near_failures == 0);
  }


  // Wrinkled outlines: star-shaped 1000-gons, and polygons that cross
  // themselves.
  void
  check_wrinkled()
  {
    std::mt19937                           rng(20240613);
    std::uniform_real_distribution<double> u(-1, 1);

    // Star-shaped wrinkled 1000-gons (radius 1 + 0.01 sin(37 phi) + noise
    // 0.003) at distances 1.0 to 1.99, in both orientations.
    const auto wrinkled = [&](const Point<2> &c) {
      Polygon      p(1000);
      const double phase = M_PI * u(rng);
      for (unsigned int i = 0; i < p.size(); ++i)
        {
          const double phi = 2 * M_PI * (i + 0.3 * u(rng)) / p.size();
          const double rho =
            1 + 0.01 * std::sin(37 * phi + phase) + 0.003 * u(rng);
          p[i] = c + rho * Point<2>(std::cos(phi), std::sin(phi));
        }
      return p;
    };
    double star_error = 0, star_symmetry = 0, star_orientation = 0;
    for (unsigned int k = 0; k < 8; ++k)
      {
        const double   d = 1 + 0.99 * std::abs(u(rng)), angle = M_PI * u(rng);
        const Point<2> ca(0, 0), cb(d * std::cos(angle), d * std::sin(angle));
        const Polygon  a = wrinkled(ca), b = wrinkled(cb);
        const double   ab        = mpmcd::overlap_measure<2>(a, b);
        const double   reference = fan_reference(a, ca, b, cb);
        star_error = std::max(star_error, std::abs(ab - reference) / reference);
        star_symmetry =
          std::max(star_symmetry,
                   std::abs(ab - mpmcd::overlap_measure<2>(b, a)) / reference);
        star_orientation = std::max(
          {star_orientation,
           std::abs(ab - mpmcd::overlap_measure<2>(reversed(a), b)) / reference,
           std::abs(ab - mpmcd::overlap_measure<2>(b, reversed(a))) /
             reference});
      }

    // The bow tie (0, 0), (3, 1.5), (3, 0), (0, 1): it crosses itself at
    // (1.2, 0.6) into a counter-clockwise lobe of area 0.6 on the left and
    // a clockwise one of 1.35 on the right; its signed area is -0.75, so
    // it is reversed, and the right lobe counts +1, the left one -1.
    const Polygon bow = {Point<2>(0, 0),
                         Point<2>(3, 1.5),
                         Point<2>(3, 0),
                         Point<2>(0, 1)};
    const double  all = mpmcd::overlap_measure<2>(bow, rectangle(-1, -1, 4, 2));
    // The part of the right lobe with x > 2: the lobe less the similar
    // triangle with x < 2 (0.8 of its height 1.8): 1.35 (1 - 16/81) = 13/12,
    // more than the signed area (no clipping to it for self-crossings).
    const double right = mpmcd::overlap_measure<2>(rectangle(2, -1, 4, 2), bow);
    // The part of the left lobe with x < 1 counts negative: clipped to 0.
    const double left = mpmcd::overlap_measure<2>(bow, rectangle(-1, -1, 1, 2));
    std::cerr << "bow tie: whole " << all - 0.75 << ", right part "
              << right - 13. / 12 << ", left part " << left << std::endl;

    // Wrinkles looping over themselves: k rho > r, both directions, with
    // noise, against each other and against simple polygons.
    double loop_error = 0, loop_symmetry = 0, loop_orientation = 0;
    for (unsigned int m = 0; m < 12; ++m)
      {
        const int     k_a = (m % 2 == 0 ? 1 : -1) * (9 + m);
        const int     k_b = (m % 3 == 0 ? -1 : 1) * (14 + m);
        const double  d = 1.2 + 0.6 * std::abs(u(rng)), angle = M_PI * u(rng);
        const Polygon a = looping(
          400, Point<2>(0, 0), 1, 1.5 / (9 + m), k_a, M_PI * u(rng), 0.02, rng);
        const Polygon b =
          m % 4 == 3 ?
            regular(300,
                    0.8,
                    Point<2>(d * std::cos(angle), d * std::sin(angle))) :
            looping(300,
                    Point<2>(d * std::cos(angle), d * std::sin(angle)),
                    0.8,
                    1.3 * 0.8 / (14 + m),
                    k_b,
                    M_PI * u(rng),
                    0.02,
                    rng);
        const double ab        = mpmcd::overlap_measure<2>(a, b);
        const double reference = winding_reference(a, b, 80000);
        loop_error = std::max(loop_error, std::abs(ab - reference) / reference);
        loop_symmetry =
          std::max(loop_symmetry,
                   std::abs(ab - mpmcd::overlap_measure<2>(b, a)) / reference);
        loop_orientation =
          std::max(loop_orientation,
                   std::abs(
                     ab - mpmcd::overlap_measure<2>(reversed(b), reversed(a))) /
                     reference);
      }
    // The scanline reference itself on a simple pair (the lens of unit
    // 1000-gons at d = 1): against the overlap.
    const Polygon disk  = regular(1000, 1, Point<2>(0, 0));
    const Polygon moved = regular(1000, 1, Point<2>(1, 0.1), 0.2);
    const double  reference_check =
      std::abs(winding_reference(disk, moved, 20000) -
               mpmcd::overlap_measure<2>(disk, moved)) /
      mpmcd::overlap_measure<2>(disk, moved);

    std::cerr << "wrinkled: star-shaped 1000-gons relative " << star_error
              << " (symmetry " << star_symmetry << ", reversed "
              << star_orientation << "); looping wrinkles relative "
              << loop_error << " (symmetry " << loop_symmetry << ", reversed "
              << loop_orientation << "); scanlines on a simple lens "
              << reference_check << std::endl;
    mpmcd_tests::check("8 wrinkled star-shaped 1000-gon pairs: clipped fan "
                       "triangles, symmetric, either orientation "
                       "(relative 1e-12)",
                       star_error < 1e-12 && star_symmetry < 1e-12 &&
                         star_orientation < 1e-12);
    mpmcd_tests::check("bow tie: its signed area 0.75 in a large square, the "
                       "positive lobe's part 13/12, the negative lobe's part "
                       "clipped to 0 (1e-14)",
                       std::abs(all - 0.75) < 1e-14 &&
                         std::abs(right - 13. / 12) < 1e-14 && left == 0);
    mpmcd_tests::check("scanline reference on a simple 1000-gon lens "
                       "(relative 1e-7)",
                       reference_check < 1e-7);
    mpmcd_tests::check("12 pairs with wrinkles looping over themselves: the "
                       "integral of the product of the winding numbers "
                       "(relative 1e-7), symmetric, either orientation "
                       "(relative 1e-12)",
                       loop_error < 1e-7 && loop_symmetry < 1e-12 &&
                         loop_orientation < 1e-12);
  }


  // The time of 1000 lens evaluations of 1000-gons (for information).
  void
  time_lenses()
  {
    const Polygon a = regular(1000, 1, Point<2>(0, 0));
    for (const double d : {1.0, 1.9, 1.999})
      {
        const Polygon b   = regular(1000, 1, Point<2>(d, 0.01), 0.1);
        double        sum = 0;
        const auto    t0  = std::chrono::steady_clock::now();
        for (unsigned int k = 0; k < 1000; ++k)
          sum += mpmcd::overlap_measure<2>(a, b);
        const auto t1 = std::chrono::steady_clock::now();
        std::cerr << "1000 evaluations of 1000-gon lenses at d = " << d << ": "
                  << std::chrono::duration<double>(t1 - t0).count()
                  << " s (area " << sum / 1000 << ")" << std::endl;
      }
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  check_squares();
  check_lenses();
  check_l_shape();
  check_degenerate();
  check_random();
  check_wrinkled();
  time_lenses();
}
