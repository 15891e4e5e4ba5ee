// ContactDetector with 'Contact/Wall contacts = lines and outline' (the
// diagnostic of doc/design.md, "One wall-contact rule"), on the first step
// of a disk 0.01 h above a wall along no grid line:
//  * with the disk's lowest point half-way between two grid lines and
//    'Wall sag allowance = 0': the contacts are those of 'grid lines' (the
//    same points and gaps, to the bit) and, between those two lines, one
//    more, at the marker closest to the wall, with that marker's distance
//    to the wall as its gap (1e-12 h) and weights summing to 1;
//  * the same with 'Wall sag allowance = 1': the 'grid lines' contacts
//    only (the outline's sagitta between the lines, h^2/(8R) = 0.0125 h, is
//    all allowed inside the wall).

#include <mpmcd/contact/contact_detector.h>
#include <mpmcd/contact/contact_set.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <cmath>
#include <string>
#include <vector>

#include "contact_tests.h"

using namespace dealii;
using namespace contact_tests;

namespace
{
  constexpr double h = 5e-5;
  constexpr double R = 5e-4;

  std::string
  number(const double x)
  {
    std::ostringstream s;
    s << std::setprecision(12) << x;
    return s.str();
  }

  // A disk with its lowest point at (x, y0 + g), a wall at y0 = 1.3 h.
  std::string
  scene(const double x, const double g)
  {
    const double y0 = 1.3 * h;
    return R"(
subsection Time
  set End time  = 1e-5
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 1.3e-3, 1.3e-3
end
subsection Bodies
  subsection Body 0
    set Shape    = disk
    set Center   = )" +
           number(x) + ", " + number(y0 + g + R) + R"(
    set Radius   = 5e-4
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
    end
  end
end
subsection Walls
  set Names = bottom
  subsection bottom
    set Point  = 0, )" +
           number(y0) + R"(
    set Normal = 0, 1
  end
end
)";
  }

  std::vector<mpmcd::ContactPoint<dim>>
  detect(const std::string &mode, const std::string &allowance)
  {
    Scene                       scene_(scene(12.5 * h, 0.01 * h),
                 {{"Contact/Wall contacts", mode},
                                        {"Contact/Wall sag allowance", allowance}});
    mpmcd::ContactDetector<dim> detector(scene_.parameters, *scene_.grid);
    mpmcd::ContactSet<dim>      contacts;
    detector.detect(*scene_.bodies, *scene_.walls, contacts);
    // The closest marker's distance to the wall, as the last entry's gap.
    double closest = 1e300;
    for (const auto &m : scene_.bodies->body(0).outline.markers())
      closest = std::min(closest, m[1] - 1.3 * h);
    std::vector<mpmcd::ContactPoint<dim>> points = contacts.points();
    mpmcd::ContactPoint<dim>              marker;
    marker.gap = closest;
    points.push_back(marker);
    return points;
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  Log                              log;

  auto lines = detect("grid lines", "0");
  lines.pop_back();
  for (const std::string allowance : {"0", "1"})
    {
      auto         both    = detect("lines and outline", allowance);
      const double closest = both.back().gap;
      both.pop_back();
      const std::string name = "allowance " + allowance;
      bool              same = both.size() >= lines.size();
      for (unsigned int c = 0; same && c < lines.size(); ++c)
        same = both[c].location == lines[c].location &&
               both[c].gap == lines[c].gap && both[c].key == lines[c].key &&
               both[c].nodes_a == lines[c].nodes_a;
      deallog << name << ": " << lines.size() << " line contacts, "
              << both.size() - lines.size() << " more" << std::endl;
      check(name + ": the 'grid lines' contacts, to the bit", same);
      if (allowance == "0")
        {
          // Markers within a marker spacing of a line may lie below the
          // line's crossing of the outline's chord by round-off or by the
          // chord's own sagitta: only the strip of the lowest point counts.
          unsigned int n_between = 0;
          bool         right     = true;
          for (unsigned int c = lines.size(); c < both.size(); ++c)
            if (both[c].location[0] > 12 * h && both[c].location[0] < 13 * h)
              {
                ++n_between;
                double sum = 0;
                for (const auto &[k, w] : both[c].nodes_a)
                  sum += w;
                right = right && std::abs(both[c].gap - closest) < 1e-12 * h &&
                        std::abs(both[c].location[1] - 1.3 * h - both[c].gap) <
                          1e-12 * h &&
                        std::abs(sum - 1) < 1e-14 && both[c].wall == 0 &&
                        both[c].body_a == 0;
              }
          check(name + ": one more between the two lines, at the closest "
                       "marker, its distance as the gap, weights sum to 1",
                n_between == 1 && right);
        }
      else
        check(name + ": no more", both.size() == lines.size());
    }
}
