// Boost.Geometry without the rescaling of the input to an integer grid (the
// results then agree with exact areas to rounding). The macro changes the
// code of some of Boost.Geometry's overlay templates: it is defined in this
// file only, and every geometry handed to Boost here is built on the point
// type BoostPoint of an unnamed namespace, so that these instantiations are
// this file's own and do not clash with any of another translation unit.
#define BOOST_GEOMETRY_NO_ROBUSTNESS

#include <mpmcd/geometry/overlap.h>

#include <deal.II/base/exceptions.h>

#include <boost/geometry/algorithms/area.hpp>
#include <boost/geometry/algorithms/covered_by.hpp>
#include <boost/geometry/algorithms/difference.hpp>
#include <boost/geometry/algorithms/intersection.hpp>
#include <boost/geometry/algorithms/intersects.hpp>
#include <boost/geometry/algorithms/union.hpp>
#include <boost/geometry/core/cs.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/register/point.hpp>
#include <boost/geometry/geometries/ring.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

namespace mpmcd
{
  namespace
  {
    /**
     * A point of the plane as Boost.Geometry sees it.
     */
    struct BoostPoint
    {
      /**
       * The first coordinate.
       */
      double x;

      /**
       * The second coordinate.
       */
      double y;
    };
  } // namespace
} // namespace mpmcd

BOOST_GEOMETRY_REGISTER_POINT_2D(mpmcd::BoostPoint,
                                 double,
                                 boost::geometry::cs::cartesian,
                                 x,
                                 y)

namespace mpmcd
{
  namespace
  {
    namespace bg = boost::geometry;

    /**
     * A counter-clockwise closed ring (the first point repeated at the end),
     * the form Boost.Geometry's algorithms expect here.
     */
    using Ring = bg::model::ring<BoostPoint, false, true>;

    /**
     * A counter-clockwise closed polygon, for the output of the intersection.
     */
    using BoostPolygon = bg::model::polygon<BoostPoint, false, true>;

    /**
     * A simple closed loop of a polygon, counter-clockwise, and whether it
     * ran clockwise in the polygon (sign -1) or not (sign +1).
     */
    struct Loop
    {
      /**
       * The loop, counter-clockwise and closed.
       */
      Ring ring;

      /**
       * +1 or -1, the loop's contribution to the winding number inside it.
       */
      double sign;
    };



    /**
     * The cross product of b - a and c - a: positive if c lies left of the
     * line from a to b.
     */
    inline double
    orientation(const BoostPoint &a, const BoostPoint &b, const BoostPoint &c)
    {
      return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    }



    /**
     * The vertices of @p p relative to @p origin and multiplied by @p scale
     * (a power of two: exact), without consecutive repetitions (also of the
     * last and the first vertex), in reverse order if @p reverse. Open: the
     * first vertex is not repeated.
     */
    std::vector<BoostPoint>
    local_vertices(const std::vector<Point<2>> &p,
                   const Point<2>              &origin,
                   const double                 scale,
                   const bool                   reverse)
    {
      std::vector<BoostPoint> v;
      v.reserve(p.size() + 1);
      for (unsigned int k = 0; k < p.size(); ++k)
        {
          const Point<2>  &x = p[reverse ? p.size() - 1 - k : k];
          const BoostPoint y{(x[0] - origin[0]) * scale,
                             (x[1] - origin[1]) * scale};
          if (v.empty() || y.x != v.back().x || y.y != v.back().y)
            v.push_back(y);
        }
      while (v.size() > 1 && v.back().x == v.front().x &&
             v.back().y == v.front().y)
        v.pop_back();
      return v;
    }



    /**
     * Add the loop through @p v (open) to @p loops: closed, reversed if it
     * runs clockwise, with its sign. Loops with fewer than three vertices or
     * without area are left out.
     */
    void
    add_loop(std::vector<BoostPoint> v, std::vector<Loop> &loops)
    {
      if (v.size() < 3)
        return;
      double twice_area = 0;
      for (unsigned int k = 1; k + 1 < v.size(); ++k)
        twice_area += orientation(v[0], v[k], v[k + 1]);
      if (twice_area == 0)
        return;
      if (twice_area < 0)
        std::reverse(v.begin(), v.end());
      v.push_back(v.front());
      loops.push_back({Ring(v.begin(), v.end()), twice_area < 0 ? -1. : 1.});
    }



    /**
     * Split the closed polyline through @p v (open, no consecutive
     * repetitions) at its proper self-crossings into closed loops, which
     * are added to @p loops. The crossings are found among the pairs of
     * non-adjacent edges whose x ranges overlap (the edges sorted by their
     * smallest x). The polyline is then walked with a stack of the points
     * passed: where it comes back to a crossing still on the stack, the
     * points above it form a loop and are removed. Every crossing so either
     * separates two loops that touch there or lies between two different
     * loops, so that no loop crosses itself, and the winding number of the
     * polyline is the sum of those of the loops.
     */
    void
    split_at_crossings(const std::vector<BoostPoint> &v,
                       std::vector<Loop>             &loops)
    {
      const unsigned int n    = v.size();
      const auto         next = [n](const unsigned int i) {
        return i + 1 == n ? 0u : i + 1;
      };

      // The crossings: their points, and twice per crossing the edge, the
      // parameter along it and the crossing's number.
      std::vector<BoostPoint>                            points;
      std::vector<std::tuple<unsigned int, double, int>> on_edge;
      // The edges sorted by their smallest x, by merging the runs in which
      // it rises or falls (an outline has few of them).
      struct Edge
      {
        double       lo_x, hi_x, lo_y, hi_y;
        unsigned int i;
      };
      std::vector<Edge> edges(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          const BoostPoint &p = v[i], &q = v[next(i)];
          edges[i] = {std::min(p.x, q.x),
                      std::max(p.x, q.x),
                      std::min(p.y, q.y),
                      std::max(p.y, q.y),
                      i};
        }
      std::vector<unsigned int> runs = {0};
      for (unsigned int k = 0; k < n;)
        {
          unsigned int m = k + 1;
          if (m < n && edges[m].lo_x < edges[k].lo_x)
            {
              while (m < n && edges[m].lo_x <= edges[m - 1].lo_x)
                ++m;
              std::reverse(edges.begin() + k, edges.begin() + m);
            }
          else
            while (m < n && edges[m].lo_x >= edges[m - 1].lo_x)
              ++m;
          runs.push_back(m);
          k = m;
        }
      while (runs.size() > 2)
        {
          std::vector<unsigned int> merged = {0};
          for (unsigned int r = 0; r + 2 < runs.size(); r += 2)
            {
              std::inplace_merge(edges.begin() + runs[r],
                                 edges.begin() + runs[r + 1],
                                 edges.begin() + runs[r + 2],
                                 [](const Edge &e, const Edge &f) {
                                   return e.lo_x < f.lo_x;
                                 });
              merged.push_back(runs[r + 2]);
            }
          if (runs.size() % 2 == 0)
            merged.push_back(runs.back());
          runs.swap(merged);
        }

      for (unsigned int k = 0; k < n; ++k)
        {
          const Edge        &e = edges[k];
          const unsigned int i = e.i;
          const BoostPoint  &p = v[i], &q = v[next(i)];
          for (unsigned int l = k + 1; l < n && edges[l].lo_x <= e.hi_x; ++l)
            {
              const Edge        &f = edges[l];
              const unsigned int j = f.i;
              if (j == next(i) || i == next(j) || f.hi_y < e.lo_y ||
                  f.lo_y > e.hi_y)
                continue;
              const BoostPoint &r = v[j], &s = v[next(j)];
              const double      o_r = orientation(p, q, r);
              const double      o_s = orientation(p, q, s);
              const double      o_p = orientation(r, s, p);
              const double      o_q = orientation(r, s, q);
              if (!((o_r > 0 && o_s < 0) || (o_r < 0 && o_s > 0)) ||
                  !((o_p > 0 && o_q < 0) || (o_p < 0 && o_q > 0)))
                continue;
              const double t = o_p / (o_p - o_q), u = o_r / (o_r - o_s);
              const int    id = points.size();
              points.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
              on_edge.emplace_back(i, t, id);
              on_edge.emplace_back(j, u, id);
            }
        }
      if (points.empty())
        {
          add_loop(v, loops);
          return;
        }

      // The walk: stack entries are points with the number of their
      // crossing (-1 for a vertex); where[k] is the position of crossing
      // k on the stack once passed.
      std::vector<std::pair<BoostPoint, int>> stack;
      std::vector<unsigned int>               where(points.size(),
                                      std::numeric_limits<unsigned int>::max());
      const auto pass = [&](const BoostPoint &x, const int id) {
        if (id >= 0 && where[id] < stack.size() &&
            stack[where[id]].second == id)
          {
            std::vector<BoostPoint> loop;
            for (unsigned int k = where[id]; k < stack.size(); ++k)
              loop.push_back(stack[k].first);
            stack.resize(where[id] + 1);
            add_loop(std::move(loop), loops);
          }
        else
          {
            if (id >= 0)
              where[id] = stack.size();
            stack.emplace_back(x, id);
          }
      };
      std::sort(on_edge.begin(), on_edge.end());
      auto crossing = on_edge.begin();
      for (unsigned int i = 0; i < n; ++i)
        {
          pass(v[i], -1);
          for (; crossing != on_edge.end() && std::get<0>(*crossing) == i;
               ++crossing)
            pass(points[std::get<2>(*crossing)], std::get<2>(*crossing));
        }
      std::vector<BoostPoint> rest;
      for (const auto &entry : stack)
        rest.push_back(entry.first);
      add_loop(std::move(rest), loops);
    }



    /**
     * The polygon @p p, relative to @p origin and multiplied by @p scale, as
     * simple counter-clockwise loops with signs (one loop of sign +1 for a
     * polygon that does not cross itself), oriented as a whole by the sign
     * of @p signed_area, the signed area of @p p.
     */
    std::vector<Loop>
    loops_of(const std::vector<Point<2>> &p,
             const Point<2>              &origin,
             const double                 scale,
             const double                 signed_area)
    {
      std::vector<Loop>             loops;
      const std::vector<BoostPoint> v =
        local_vertices(p, origin, scale, signed_area < 0);
      if (v.size() >= 3)
        split_at_crossings(v, loops);
      return loops;
    }



    /**
     * The area of the intersection of the simple counter-clockwise rings
     * @p a and @p b for which boost::geometry::intersection() gave area zero
     * although boost::geometry::intersects() says that they meet (as
     * touching rings do, but also, without rescaling, two nearly identical
     * rings, one with a vertex inserted within an ulp of the other's edge,
     * for which the intersection can come out empty).
     *
     * The area is computed again as area(a) - area(a \\ b) by
     * boost::geometry::difference(). If that is at most 2^-40 area(a)
     * (rounding), it agrees with zero and zero is returned: the
     * intersection's result stands. Otherwise the two routes contradict each
     * other, and a third one decides: area(a) + area(b) - area(a ∪ b) by
     * boost::geometry::union_(). The result is the median of the three
     * (zero, the difference's and the union's), so that any one wrong route
     * is outvoted. Deterministic: no perturbation, only Boost's algorithms on
     * the same rings.
     */
    double
    recheck_zero_intersection(const Ring &a, const Ring &b)
    {
      const double                           area_a = bg::area(a);
      bg::model::multi_polygon<BoostPolygon> rest;
      bg::difference(a, b, rest);
      const double by_difference = area_a - bg::area(rest);
      if (!(by_difference > std::ldexp(area_a, -40)))
        return 0;
      bg::model::multi_polygon<BoostPolygon> both;
      bg::union_(a, b, both);
      const double by_union = area_a + bg::area(b) - bg::area(both);
      return std::max(0., std::min(by_difference, by_union));
    }



    /**
     * The smallest axis-parallel box [lo, hi] about the vertices of @p p
     * (not empty).
     */
    std::array<Point<2>, 2>
    vertex_box(const std::vector<Point<2>> &p)
    {
      std::array<Point<2>, 2> box{{p[0], p[0]}};
      for (const Point<2> &x : p)
        for (unsigned int d = 0; d < 2; ++d)
          {
            box[0][d] = std::min(box[0][d], x[d]);
            box[1][d] = std::max(box[1][d], x[d]);
          }
      return box;
    }



    /**
     * overlap_measure() in 2D: the area of the intersection of the polygons
     * @p a and @p b.
     */
    double
    overlap_area(const std::vector<Point<2>> &a, const std::vector<Point<2>> &b)
    {
      if (a.size() < 3 || b.size() < 3)
        return 0;
      const double area_a = polygon_area(a), area_b = polygon_area(b);
      if (area_a == 0 || area_b == 0)
        return 0;
      const std::array<Point<2>, 2> box_a = vertex_box(a),
                                    box_b = vertex_box(b);
      Point<2> origin;
      for (unsigned int d = 0; d < 2; ++d)
        {
          const double lo = std::max(box_a[0][d], box_b[0][d]);
          const double hi = std::min(box_a[1][d], box_b[1][d]);
          // Also false for NaN.
          if (!(hi > lo))
            return 0;
          origin[d] = 0.5 * (lo + hi);
        }
      // Boost.Geometry is fast only for coordinates of order one (its
      // tolerances are partly absolute: for 1000-gons of radius 5e-4 its
      // intersection took 75 ms instead of 0.1 ms). The coordinates
      // relative to the origin are therefore multiplied by the power of two
      // 2^-e that brings the largest of them into [1, 2), which is exact.
      double extent = 0;
      for (const auto &box : {box_a, box_b})
        for (unsigned int d = 0; d < 2; ++d)
          extent = std::max({extent,
                             std::abs(box[0][d] - origin[d]),
                             std::abs(box[1][d] - origin[d])});
      const int    e     = std::ilogb(extent);
      const double scale = std::ldexp(1., -e);

      const std::vector<Loop> loops_a = loops_of(a, origin, scale, area_a);
      const std::vector<Loop> loops_b = loops_of(b, origin, scale, area_b);
      double                  sum     = 0;
      for (const Loop &la : loops_a)
        for (const Loop &lb : loops_b)
          {
            bg::model::multi_polygon<BoostPolygon> common;
            bg::intersection(la.ring, lb.ring, common);
            double area = bg::area(common);
            // Area zero is checked by other routes if the rings meet.
            if (area == 0 && bg::intersects(la.ring, lb.ring))
              area = recheck_zero_intersection(la.ring, lb.ring);
            sum += la.sign * lb.sign * area;
          }
      sum = std::max(std::ldexp(sum, 2 * e), 0.);
      // Not above the smaller area, for polygons that do not cross
      // themselves (with loops, the integral can exceed the signed area).
      if (loops_a.size() == 1 && loops_b.size() == 1)
        sum = std::min(sum, std::min(std::abs(area_a), std::abs(area_b)));
      return sum;
    }
  } // namespace



  template <int dim>
  double
  overlap_measure(const std::vector<Point<dim>> &a,
                  const std::vector<Point<dim>> &b)
  {
    if constexpr (dim == 2)
      return overlap_area(a, b);
    else
      {
        (void)a;
        (void)b;
        AssertThrow(false, ExcNotImplemented());
        return 0;
      }
  }



  double
  polygon_area(const std::vector<Point<2>> &p)
  {
    if (p.size() < 3)
      return 0;
    double sum = 0;
    for (unsigned int i = 1; i + 1 < p.size(); ++i)
      sum += (p[i][0] - p[0][0]) * (p[i + 1][1] - p[0][1]) -
             (p[i][1] - p[0][1]) * (p[i + 1][0] - p[0][0]);
    return 0.5 * sum;
  }



  bool
  point_in_polygon(const Point<2> &x, const std::vector<Point<2>> &p)
  {
    // Relative to x, which is then the origin.
    const std::vector<BoostPoint> v =
      local_vertices(p, x, 1., polygon_area(p) < 0);
    if (v.size() < 3)
      return false;
    Ring ring(v.begin(), v.end());
    ring.push_back(v.front());
    return bg::covered_by(BoostPoint{0, 0}, ring);
  }



  template double
  overlap_measure<2>(const std::vector<Point<2>> &,
                     const std::vector<Point<2>> &);
  template double
  overlap_measure<3>(const std::vector<Point<3>> &,
                     const std::vector<Point<3>> &);
} // namespace mpmcd
