// The 3D outline of a body, a closed triangulated surface
// (mpmcd::Outline<3>), and the surfaces of the 3D shapes:
// - the geodesic sphere of mpmcd::Disk<3> (R = 1 mm, spacings h/2 for
//   h = R/5, R/10, R/20): closed and consistently oriented (every directed
//   edge once, its reverse once, Euler characteristic 2), no edge longer
//   than the spacing, the enclosed volume converging to 4/3 pi R^3 at
//   second order, the crossings from the centre within the chordal bound
//   (exact through the six points on the axes);
// - the box of mpmcd::Rectangle<3>: closed and oriented, its volume exact,
//   its crossings exact, through a corner, along a face and missing it;
// - Outline<3>::refine(): a stretched sphere and a coarse box refined to a
//   spacing: every edge within it, still closed and oriented, the volume
//   unchanged (a midpoint on an edge does not move the surface), the old
//   markers kept, the inserted ones anchored to an end of their edge;
// - mpmcd::OutlineSearch<3>: random queries near a sphere and a wrinkled
//   (non-convex) one, from the facets near the origin and from those kept
//   in the cylinder, exactly as Outline<3>::nearest_crossing() over the
//   whole surface where that crossing is within the guaranteed distance,
//   and +infinity where it is not; keep_in_strip() keeps every facet a
//   line of the cylinder crosses.
// deallog gets what was checked and robust numbers; how many queries had no
// crossing within the guarantee goes to std::cerr.

#include <mpmcd/body/shape.h>
#include <mpmcd/geometry/outline.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../tests_base.h"

using namespace dealii;
using mpmcd_tests::check;
using mpmcd_tests::relative_difference;

namespace
{
  using Triangles = std::vector<std::array<unsigned int, 3>>;


  // @p x with @p digits significant digits, in scientific notation.
  std::string
  scientific(const double x, const unsigned int digits)
  {
    std::ostringstream s;
    s << std::scientific << std::setprecision(digits - 1) << x;
    return s.str();
  }


  // Every directed edge in exactly one triangle and its reverse in exactly
  // one, every point a vertex, no triangle with a repeated vertex, and
  // V - E + F = 2: a closed, consistently oriented surface of a ball's
  // topology.
  bool
  closed_and_oriented(const unsigned int n_points, const Triangles &triangles)
  {
    std::map<std::pair<unsigned int, unsigned int>, unsigned int> count;
    std::set<unsigned int>                                        used;
    for (const auto &t : triangles)
      for (unsigned int k = 0; k < 3; ++k)
        {
          if (t[k] == t[(k + 1) % 3] || t[k] >= n_points)
            return false;
          ++count[{t[k], t[(k + 1) % 3]}];
          used.insert(t[k]);
        }
    for (const auto &[edge, n] : count)
      {
        const auto reverse = count.find({edge.second, edge.first});
        if (n != 1 || reverse == count.end() || reverse->second != 1)
          return false;
      }
    const long n_edges = count.size() / 2;
    return used.size() == n_points &&
           long(n_points) - n_edges + long(triangles.size()) == 2;
  }


  // The longest edge of the surface.
  double
  longest_edge(const std::vector<Point<3>> &p, const Triangles &triangles)
  {
    double longest = 0;
    for (const auto &t : triangles)
      for (unsigned int k = 0; k < 3; ++k)
        longest = std::max(longest, p[t[k]].distance(p[t[(k + 1) % 3]]));
    return longest;
  }


  Tensor<1, 3>
  unit(const double x, const double y, const double z)
  {
    Tensor<1, 3> d;
    d[0] = x;
    d[1] = y;
    d[2] = z;
    return d / d.norm();
  }


  // A uniformly random unit vector.
  Tensor<1, 3>
  random_unit(std::mt19937 &rng)
  {
    std::normal_distribution<double> normal(0, 1);
    while (true)
      {
        const Tensor<1, 3> d = unit(normal(rng), normal(rng), normal(rng));
        if (std::isfinite(d.norm()))
          return d;
      }
  }


  // Same double, or both NaN.
  bool
  same(const double a, const double b)
  {
    return a == b || (std::isnan(a) && std::isnan(b));
  }


  // The geodesic spheres of a ball at three spacings.
  void
  check_sphere()
  {
    const double        R = 1e-3;
    const Point<3>      c(0.3e-3, -0.2e-3, 0.1e-3);
    const double        exact = 4. / 3. * M_PI * R * R * R;
    mpmcd::Disk<3>      ball(c, R);
    std::vector<double> errors, n;
    for (const unsigned int parts : {5, 10, 20})
      {
        const double                h       = R / parts;
        const double                spacing = h / 2;
        const std::vector<Point<3>> p       = ball.outline(spacing);
        const Triangles             t       = ball.surface_triangles(spacing);
        mpmcd::Outline<3>           surface;
        surface.reinit(p, t);
        deallog << "sphere, h = R/" << parts << ", spacing h/2: " << p.size()
                << " points, " << t.size() << " triangles" << std::endl;
        check("  closed and oriented", closed_and_oriented(p.size(), t));
        check("  every edge at most the spacing",
              longest_edge(p, t) <= spacing);
        bool on_sphere = true;
        for (const auto &x : p)
          on_sphere =
            on_sphere && relative_difference(x.distance(c), R) < 1e-14;
        check("  every point on the sphere", on_sphere);
        const double error =
          relative_difference(surface.enclosed_volume(), exact);
        errors.push_back(error);
        n.push_back(std::sqrt((p.size() - 2) / 10.));
        deallog << "  enclosed volume: relative error " << scientific(error, 2)
                << std::endl;

        // A point x of a triangle with corners on the sphere and edges up to
        // l has |x|^2 >= R^2 - l^2/3: R - |x| <= l^2 / (3 R).
        const double bound  = spacing * spacing / (3 * R);
        bool         within = true, axes_exact = true;
        std::mt19937 rng(7 + parts);
        for (unsigned int q = 0; q < 60; ++q)
          {
            Tensor<1, 3> d;
            if (q < 6)
              d[q / 2] = q % 2 == 0 ? 1 : -1;
            else if (q < 14)
              d = unit(q & 1 ? 1 : -1, q & 2 ? 1 : -1, q & 4 ? 1 : -1);
            else
              d = random_unit(rng);
            const double s = surface.nearest_crossing(c, d);
            within         = within && std::abs(s) <= R * (1 + 1e-12) &&
                     std::abs(s) >= R - bound * (1 + 1e-9);
            if (q < 6)
              axes_exact =
                axes_exact && relative_difference(std::abs(s), R) < 1e-14;
          }
        check("  crossings from the centre within the chordal bound", within);
        check("  crossings along the axes at R (points of the surface)",
              axes_exact);
        // Off the centre: the nearer crossing is ahead.
        const double ahead =
          surface.nearest_crossing(c + Tensor<1, 3>(R / 2 * unit(1, 0, 0)),
                                   unit(1, 0, 0));
        check("  from R/2 off the centre: the crossing R/2 ahead",
              relative_difference(ahead, R / 2) < 1e-12);
      }
    // In h, and in 1/n for the n^2 triangles per face of the icosahedron
    // (10 n^2 + 2 points), which the spacing sets to the next even number.
    const double order = std::log(errors[0] / errors[2]) / std::log(4.);
    const double order_n =
      std::log(errors[0] / errors[2]) / std::log(n[2] / n[0]);
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << order << " in h (" << order_n
      << " in 1/n, n = " << std::lround(n[0]) << ", " << std::lround(n[1])
      << ", " << std::lround(n[2]) << ")";
    deallog << "sphere volume: observed order " << o.str() << std::endl;
    check("order about 2",
          std::abs(order - 2) < 0.3 && std::abs(order_n - 2) < 0.2);
  }


  // The surface of a box: exact volume and crossings.
  void
  check_box()
  {
    const Point<3>      lower(0.1e-3, -0.2e-3, 0.3e-3);
    const Point<3>      upper(1.1e-3, 0.35e-3, 0.55e-3);
    const double        spacing = 0.15e-3;
    mpmcd::Rectangle<3> box(lower, upper);
    const auto          p = box.outline(spacing);
    const Triangles     t = box.surface_triangles(spacing);
    mpmcd::Outline<3>   surface;
    surface.reinit(p, t);
    deallog << "box 1 x 0.55 x 0.25 mm, spacing 0.15 mm: " << p.size()
            << " points, " << t.size() << " triangles" << std::endl;
    check("  closed and oriented", closed_and_oriented(p.size(), t));
    bool grid = true;
    for (const auto &x : t)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int d = 0; d < 3; ++d)
          grid = grid && std::abs(p[x[k]][d] - p[x[(k + 1) % 3]][d]) <= spacing;
    check("  every edge at most the spacing along each axis", grid);
    check("  volume exact to 1e-12",
          relative_difference(surface.enclosed_volume(), box.measure()) <
            1e-12);

    // From inside along random directions: the nearer of the exits ahead
    // and behind.
    std::mt19937                           rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    bool                                   exact = true;
    for (unsigned int q = 0; q < 200; ++q)
      {
        Point<3> x;
        for (unsigned int d = 0; d < 3; ++d)
          x[d] = lower[d] + (0.05 + 0.9 * u(rng)) * (upper[d] - lower[d]);
        const Tensor<1, 3> n      = random_unit(rng);
        double             ahead  = std::numeric_limits<double>::infinity();
        double             behind = ahead;
        for (unsigned int d = 0; d < 3; ++d)
          {
            const double a = (lower[d] - x[d]) / n[d];
            const double b = (upper[d] - x[d]) / n[d];
            ahead          = std::min(ahead, std::max(a, b));
            behind         = std::min(behind, -std::min(a, b));
          }
        const double expected = ahead <= behind ? ahead : -behind;
        const double s        = surface.nearest_crossing(x, n);
        exact                 = exact && std::abs(s - expected) <= 1e-12 * 1e-3;
      }
    check("  crossings from inside exact", exact);
    const Point<3>     centre = lower + 0.5 * (upper - lower);
    const Tensor<1, 3> corner = upper - centre;
    const double       s_corner =
      surface.nearest_crossing(centre, corner / corner.norm());
    check("  through a corner: half the diagonal",
          relative_difference(s_corner, corner.norm()) < 1e-12);
    // In the plane of the bottom face: on it the line meets the edges of
    // its triangles, beside it the box is missed.
    const double along =
      surface.nearest_crossing(Point<3>(0.53e-3, 0.01e-3, lower[2]),
                               unit(1, 0, 0));
    const double miss =
      surface.nearest_crossing(Point<3>(0.53e-3, 0.4e-3, lower[2]),
                               unit(1, 0, 0));
    check("  along the bottom face: a crossing within the spacing",
          std::abs(along) <= spacing);
    check("  in its plane beside the box: no crossing", std::isinf(miss));
  }


  // refine() on a stretched sphere and a coarse box.
  void
  check_refine()
  {
    const double   R = 1e-3;
    const Point<3> c(0.3e-3, -0.2e-3, 0.1e-3);
    const double   spacing = R / 8;
    mpmcd::Disk<3> ball(c, R);
    auto           p = ball.outline(spacing);
    for (auto &x : p)
      x[0] = c[0] + 2 * (x[0] - c[0]);
    const Triangles   t = ball.surface_triangles(spacing);
    mpmcd::Outline<3> surface;
    surface.reinit(p, t);
    std::vector<types::particle_index> ids(p.size());
    for (unsigned int i = 0; i < p.size(); ++i)
      ids[i] = 1000 + i;
    surface.set_anchors(ids, std::vector<Tensor<1, 3>>(p.size()));
    const double volume  = surface.enclosed_volume();
    const double longest = longest_edge(p, t);
    surface.refine(spacing);
    const auto        &q = surface.markers();
    std::ostringstream ratio;
    ratio << std::fixed << std::setprecision(1) << longest / spacing;
    deallog << "sphere stretched by 2 along x, longest edge " << ratio.str()
            << " spacings, refined: " << q.size() - p.size()
            << " markers inserted" << std::endl;
    check("  every edge at most the spacing",
          longest_edge(q, surface.facets()) <= spacing);
    check("  closed and oriented",
          closed_and_oriented(q.size(), surface.facets()));
    check("  volume unchanged to 1e-12",
          relative_difference(surface.enclosed_volume(), volume) < 1e-12);
    bool kept = true, anchored = surface.has_anchors();
    for (unsigned int i = 0; i < p.size(); ++i)
      kept = kept && q[i] == p[i] && surface.anchors()[i] == ids[i] &&
             std::isfinite(surface.offsets()[i][0]);
    for (unsigned int i = p.size(); i < q.size() && anchored; ++i)
      {
        const types::particle_index a = surface.anchors()[i];
        anchored                      = a >= 1000 && a < 1000 + p.size() &&
                   q[i].distance(p[a - 1000]) <= longest * (1 + 1e-12) &&
                   std::isnan(surface.offsets()[i][0]);
      }
    check("  old markers kept", kept);
    check("  inserted markers anchored to an end of their edge, offset NaN",
          anchored);
    const unsigned int n = surface.n_markers();
    surface.refine(spacing);
    check("  refining again changes nothing", surface.n_markers() == n);

    const Point<3>      lower(0.1e-3, -0.2e-3, 0.3e-3);
    const Point<3>      upper(1.1e-3, 0.35e-3, 0.55e-3);
    mpmcd::Rectangle<3> box(lower, upper);
    mpmcd::Outline<3>   coarse;
    coarse.reinit(box.outline(1e-3), box.surface_triangles(1e-3));
    const unsigned int n_coarse = coarse.n_markers();
    coarse.refine(0.1e-3);
    deallog << "box with one square per face (" << n_coarse
            << " markers), refined to 0.1 mm: " << coarse.n_facets()
            << " triangles" << std::endl;
    check("  every edge at most the spacing",
          longest_edge(coarse.markers(), coarse.facets()) <= 0.1e-3);
    check("  closed and oriented",
          closed_and_oriented(coarse.n_markers(), coarse.facets()));
    check("  volume unchanged to 1e-12",
          relative_difference(coarse.enclosed_volume(), box.measure()) < 1e-12);
  }


  // Random queries from the facets near an origin and from those kept in
  // the cylinder, against the whole surface: the same crossing where it is
  // within the guarantee, +infinity beyond it; radius 2 h,
  // guarantee 2 h on the central line and 1.5 h on lines up to 0.5 h off
  // it.
  void
  check_search(const double    h,
               const Point<3> &c,
               const double    wrinkle,
               std::mt19937   &rng)
  {
    const double   R = 5 * h;
    mpmcd::Disk<3> ball(c, R);
    auto           p = ball.outline(h / 2);
    for (auto &x : p)
      {
        const Tensor<1, 3> r = (x - c) / R;
        x = c + (1 + wrinkle * std::sin(7 * r[0]) * std::sin(5 * r[1] + 1)) *
                  (x - c);
      }
    mpmcd::Outline<3> surface;
    surface.reinit(p, ball.surface_triangles(h / 2));
    const mpmcd::OutlineSearch<3> search(surface, h);

    std::uniform_real_distribution<double> radial(0, 1.6 * R);
    std::uniform_real_distribution<double> band(R - 1.5 * h, R + 1.5 * h);
    std::uniform_real_distribution<double> offset(-0.5, 0.5);
    unsigned int n_queries = 0, n_agree = 0, n_strip_agree = 0, n_full = 0;
    unsigned int n_crossed = 0, n_lost = 0;
    std::vector<unsigned int> near, strip;
    for (unsigned int q = 0; q < 400; ++q)
      {
        const double       rho = q % 2 == 0 ? band(rng) : radial(rng);
        const Point<3>     x   = c + rho * random_unit(rng);
        const Tensor<1, 3> n   = random_unit(rng);
        // Two unit vectors across the line.
        Tensor<1, 3> t1 = cross_product_3d(n, random_unit(rng));
        t1 /= t1.norm();
        const Tensor<1, 3> t2 = cross_product_3d(n, t1);
        search.segments_near(x, 2 * h, near);
        strip = near;
        search.keep_in_strip(x, n, 0.5 * h, strip);
        for (unsigned int k = 0; k < 6; ++k)
          {
            // The central line, two on the cylinder (0.5 h off) and three
            // within it.
            const double   phi = 2 * M_PI * (offset(rng) + 0.5);
            const double   s   = k == 0 ? 0 : k < 3 ? 1 : offset(rng) + 0.5;
            const Point<3> y =
              x + s * 0.5 * h * (std::cos(phi) * t1 + std::sin(phi) * t2);
            const double sure  = k == 0 ? 2 * h : 1.5 * h;
            const double full  = surface.nearest_crossing(y, n);
            const double fast  = search.nearest_crossing(y, n, near, sure);
            const double fast2 = search.nearest_crossing(y, n, strip, sure);
            ++n_queries;
            // Within the guarantee, the nearest crossing of all; beyond it
            // (3D does not search the whole surface), +infinity.
            const bool within = std::abs(full) <= sure;
            n_full += within ? 0 : 1;
            n_agree += (within ? same(full, fast) : fast == HUGE_VAL) ? 1 : 0;
            n_strip_agree +=
              (within ? same(full, fast2) : fast2 == HUGE_VAL) ? 1 : 0;
            // Every facet this line crosses within the guarantee is kept.
            for (unsigned int i = 0; i < surface.n_facets(); ++i)
              if (std::abs(surface.nearest_crossing(y, n, {i})) <= sure)
                {
                  ++n_crossed;
                  if (!std::binary_search(strip.begin(), strip.end(), i))
                    ++n_lost;
                }
          }
      }
    deallog << "search, sphere R = 5 h, h = " << h << ", wrinkle " << wrinkle
            << ", centre (" << c << "): " << n_queries
            << " queries; near facets "
            << (n_agree == n_queries ? "OK" : "FAILED") << ", cylinder "
            << (n_strip_agree == n_queries ? "OK" : "FAILED")
            << "; every facet crossed within the guarantee kept (more than "
               "500) "
            << (n_lost == 0 && n_crossed > 500 ? "OK" : "FAILED") << std::endl;
    std::cerr << "  " << n_full << " of " << n_queries
              << " queries found no crossing within the guarantee; "
              << n_crossed << " crossed facets, " << n_lost << " not kept"
              << std::endl;
  }


  // No markers: no facets, no crossing.
  void
  check_empty()
  {
    mpmcd::Outline<3> empty;
    empty.reinit({}, {});
    const mpmcd::OutlineSearch<3> none(empty, 1.);
    std::vector<unsigned int>     near;
    none.segments_near(Point<3>(), 2., near);
    const double t = none.nearest_crossing(Point<3>(), unit(1, 0, 0), near, 1.);
    check("no markers: no facets, no crossing", near.empty() && std::isinf(t));
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  check_sphere();
  check_box();
  check_refine();
  std::mt19937 rng(20261219);
  check_search(1e-4, Point<3>(2.5e-3, 3.1e-3, -0.7e-3), 0, rng);
  check_search(1e-4, Point<3>(-1.3e-3, 7.7e-3, 0.4e-3), 0.1, rng);
  check_search(1., Point<3>(1e4, -3e4, 2e4), 0.1, rng);
  check_empty();
}
