// mpmcd::OutlineSearch, the bucket index of an outline's segments that the
// contact detection asks for gaps, against Outline::nearest_crossing() over
// the whole outline. Its queries must give exactly the same numbers:
// - wrinkled (non-convex) outlines of 120 to 2000 markers, queried from
//   random origins inside, outside and on them along random unit
//   directions, with the radius and guarantee of find_contacts() (2 h) and
//   of its patch lines (origin up to 0.5 h off the centre, guarantee 1.5 h);
// - keep_in_strip(): lines within the strip find the same crossing from the
//   kept segments alone, and every segment a line of the strip crosses is
//   kept;
// - lines along an outline's segments and through its markers (the
//   tolerances of add_crossing()), an outline far from the origin, a
//   query missing the outline (infinity) and an outline without markers.
// deallog gets the number of queries and whether all agreed bit for bit;
// how many needed the whole outline goes to std::cerr.

#include <mpmcd/geometry/outline.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  // A closed star-shaped outline about c of mean radius r whose radius
  // wrinkles by 'amplitude' r with 'lobes' lobes, counter-clockwise.
  std::vector<Point<2>>
  wrinkled(const unsigned int n,
           const Point<2>    &c,
           const double       r,
           const double       amplitude,
           const unsigned int lobes)
  {
    std::vector<Point<2>> p(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        const double a = 2 * M_PI * k / n;
        const double s = r * (1 + amplitude * std::sin(lobes * a));
        p[k]           = c + s * Point<2>(std::cos(a), std::sin(a));
      }
    return p;
  }


  Tensor<1, 2>
  unit(const double angle)
  {
    Tensor<1, 2> d;
    d[0] = std::cos(angle);
    d[1] = std::sin(angle);
    return d;
  }


  // Same double, or both infinite with the same sign.
  bool
  same(const double a, const double b)
  {
    return a == b || (std::isnan(a) && std::isnan(b));
  }


  // Random queries against an outline as the contact detection makes them:
  // the segments within 2 h of a centre, the central line with guarantee
  // 2 h and lines up to 0.5 h off it along the tangent with 1.5 h, from
  // the segments near the centre and from those kept in the strip.
  void
  check_random(const unsigned int n_markers,
               const double       amplitude,
               const unsigned int lobes,
               const double       h,
               const Point<2>    &c,
               std::mt19937      &rng)
  {
    mpmcd::Outline<2> outline;
    const double      r = 5 * h;
    outline.reinit(wrinkled(n_markers, c, r, amplitude, lobes));
    const mpmcd::OutlineSearch<2> search(outline, h);

    // Every other origin within 1.5 h of the mean radius, where the
    // segments near the centre hold the nearest crossing.
    std::uniform_real_distribution<double> radial(0, 1.6 * r);
    std::uniform_real_distribution<double> band(r - 1.5 * h, r + 1.5 * h);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI);
    std::uniform_real_distribution<double> offset(-0.5, 0.5);
    unsigned int              n_queries = 0, n_agree = 0, n_strip_agree = 0;
    std::vector<unsigned int> near, strip;
    unsigned int              n_full = 0;
    for (unsigned int q = 0; q < 4000; ++q)
      {
        const double       rho = q % 2 == 0 ? band(rng) : radial(rng);
        const Point<2>     x   = c + rho * Point<2>(unit(angle(rng)));
        const Tensor<1, 2> n   = unit(angle(rng));
        Tensor<1, 2>       t;
        t[0] = -n[1];
        t[1] = n[0];
        search.segments_near(x, 2 * h, near);
        strip = near;
        search.keep_in_strip(x, n, 0.5 * h, strip);
        for (const double s : {0., -0.5, -0.25, 0.25, 0.5, offset(rng)})
          {
            const Point<2> y     = x + s * h * t;
            const double   sure  = s == 0 ? 2 * h : 1.5 * h;
            const double   full  = outline.nearest_crossing(y, n);
            const double   fast  = search.nearest_crossing(y, n, near, sure);
            const double   fast2 = search.nearest_crossing(y, n, strip, sure);
            ++n_queries;
            n_full += std::abs(fast) > sure ? 1 : 0;
            n_agree += same(full, fast) ? 1 : 0;
            n_strip_agree += same(full, fast2) ? 1 : 0;
          }
      }
    deallog << n_markers << " markers, wrinkle " << amplitude << " x " << lobes
            << ", h = " << h << ", centre (" << c << "): " << n_queries
            << " queries; near segments "
            << (n_agree == n_queries ? "OK" : "FAILED") << ", strip "
            << (n_strip_agree == n_queries ? "OK" : "FAILED") << std::endl;
    std::cerr << "  " << n_full << " of " << n_queries
              << " queries searched the whole outline" << std::endl;
    if (n_agree != n_queries || n_strip_agree != n_queries)
      std::cerr << "  disagreeing: " << n_queries - n_agree << " near, "
                << n_queries - n_strip_agree << " strip" << std::endl;
  }


  // Every segment that a line within the strip crosses is kept.
  void
  check_strip_keeps_crossed(std::mt19937 &rng)
  {
    const double      h = 1;
    mpmcd::Outline<2> outline;
    outline.reinit(wrinkled(400, Point<2>(0.3, -0.2), 5 * h, 0.05, 37));
    const mpmcd::OutlineSearch<2> search(outline, h);
    const auto                   &p = outline.markers();

    std::uniform_int_distribution<unsigned int> marker(0, p.size() - 1);
    std::uniform_real_distribution<double>      angle(0, 2 * M_PI);
    std::uniform_real_distribution<double>      offset(-1, 1);
    unsigned int                                n_lost = 0, n_crossed = 0;
    std::vector<unsigned int>                   strip;
    for (unsigned int q = 0; q < 2000; ++q)
      {
        // Near the outline, as a contact node is.
        const Point<2> x =
          p[marker(rng)] + Point<2>(offset(rng) * h, offset(rng) * h);
        const Tensor<1, 2> n = unit(angle(rng));
        Tensor<1, 2>       t;
        t[0] = -n[1];
        t[1] = n[0];
        search.segments_near(x, 2 * h, strip);
        search.keep_in_strip(x, n, 0.5 * h, strip);
        const Point<2> y = x + 0.5 * offset(rng) * h * t;
        // The segments within 2 h that the line through y crosses.
        for (unsigned int i = 0; i < p.size(); ++i)
          {
            const Point<2> &a  = p[i];
            const Point<2> &b  = p[(i + 1) % p.size()];
            const double    sa = (a - y)[0] * n[1] - (a - y)[1] * n[0];
            const double    sb = (b - y)[0] * n[1] - (b - y)[1] * n[0];
            const bool      in =
              std::max(std::abs(a[0] - x[0]), std::abs(a[1] - x[1])) < h &&
              std::max(std::abs(b[0] - x[0]), std::abs(b[1] - x[1])) < h;
            if (in && sa * sb <= 0)
              {
                ++n_crossed;
                if (std::find(strip.begin(), strip.end(), i) == strip.end())
                  ++n_lost;
              }
          }
      }
    std::cerr << "  keep_in_strip: " << n_crossed << " crossed segments"
              << std::endl;
    deallog << "keep_in_strip keeps every segment a line of the strip "
               "crosses ("
            << (n_crossed > 1000 ? "more than 1000" : "too few")
            << " crossed segments): " << (n_lost == 0 ? "OK" : "FAILED")
            << std::endl;
  }


  // Lines along segments and through markers, a far outline, a miss, no
  // markers.
  void
  check_special()
  {
    const double      h = 0.25;
    mpmcd::Outline<2> square;
    square.reinit({Point<2>(0, 0),
                   Point<2>(0.5, 0),
                   Point<2>(1, 0),
                   Point<2>(1, 1),
                   Point<2>(0, 1)});
    const mpmcd::OutlineSearch<2> search(square, h);
    std::vector<unsigned int>     near;
    unsigned int                  n_queries = 0, n_agree = 0;
    const auto query = [&](const Point<2> &x, const Tensor<1, 2> &n) {
      search.segments_near(x, 2 * h, near);
      const double full = square.nearest_crossing(x, n);
      const double fast = search.nearest_crossing(x, n, near, 2 * h);
      ++n_queries;
      n_agree += same(full, fast) ? 1 : 0;
      return fast;
    };
    // Along the bottom edge from a point on it: its ends are crossings.
    const double along = query(Point<2>(0.2, 0), unit(0));
    // Through a marker, at 45 degrees.
    const double corner = query(Point<2>(0.9, -0.1), unit(M_PI / 4));
    // From far away: the whole outline is searched.
    const double far = query(Point<2>(40, 0.5), unit(M_PI));
    // A miss.
    const double miss = query(Point<2>(3, 3), unit(0));
    deallog << "square: along an edge " << along << ", through a corner "
            << corner << ", from far away " << far << ", a miss " << miss
            << "; " << n_queries << " queries agree with the whole outline: "
            << (n_agree == n_queries ? "OK" : "FAILED") << std::endl;

    mpmcd::Outline<2> empty;
    empty.reinit({});
    const mpmcd::OutlineSearch<2> none(empty, h);
    none.segments_near(Point<2>(0, 0), 2 * h, near);
    const double t = none.nearest_crossing(Point<2>(0, 0), unit(0), near, h);
    deallog << "no markers: no segments, crossing " << t << ": "
            << (near.empty() && std::isinf(t) ? "OK" : "FAILED") << std::endl;
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  std::mt19937 rng(20261218);
  check_random(120, 0.02, 11, 1e-4, Point<2>(2.5e-3, 3.1e-3), rng);
  check_random(400, 0.05, 37, 1e-4, Point<2>(-1.3e-3, 7.7e-3), rng);
  check_random(2000, 0.01, 301, 2.5e-5, Point<2>(0.6e-3, 0.2e-3), rng);
  check_random(400, 0.05, 37, 1., Point<2>(1e4, -3e4), rng);
  check_strip_keeps_crossed(rng);
  check_special();
}
