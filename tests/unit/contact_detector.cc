// ContactDetector (contact/contact_detector.h), built without a Simulator,
// on the first step of small scenes:
//  * a disk resting near two walls (a bottom and a left one, between grid
//    lines), with 'Contact/Wall contacts = grid lines' (1 and 2 points per
//    cell) and 'outline': every contact is the body's against a wall, its
//    normal is the wall's, the weights of its nodes sum to 1; with grid
//    lines the contact lies on the wall plane and its gap is the distance
//    from there along the normal to the outline (a brute-force crossing of
//    all outline segments, to round-off; within twice the largest sagitta
//    of the outline's chords of the exact circle), and with one point per
//    cell every grid line where the outline is within the activation
//    distance of the wall has a contact; with 'outline' it lies at a
//    marker, its gap is the marker's distance from the plane, the
//    smallest of the markers of its cell, and there is one contact per cell
//    with markers within the activation distance, whose nodes are those of
//    that cell;
//  * the same disk 1.5 cells from both walls (activation distance 1):
//    no contacts in either mode;
//  * two disks touching: every candidate lies at a grid node where both
//    bodies have mass, with one node of each of weight 1, its normal points
//    from b into a (n . (center_a - center_b) > 0), its gap is the
//    smallest of the outlines' separations along the normal over the lines
//    of the gap patch (brute force, to round-off), there is a candidate at
//    every node of both bodies with a gap below the activation distance,
//    and the gaps are small near the touching point;
//  * one body and no walls: no candidates.

#include <mpmcd/contact/contact_detector.h>
#include <mpmcd/contact/contact_set.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <cmath>
#include <map>
#include <set>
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

  // A disk of radius R at (x0 + g + R, y0 + g + R) with a bottom wall at
  // y0 = 1.3 h and a left wall at x0 = 0.7 h (between grid lines): the gap to
  // both is g.
  std::string
  wall_scene(const double g)
  {
    const double x0 = 0.7 * h, y0 = 1.3 * h;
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
           number(x0 + g + R) + ", " + number(y0 + g + R) +
           R"(
    set Radius   = 5e-4
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
end
subsection Walls
  set Names = bottom, left
  subsection bottom
    set Point    = 0, )" +
           number(y0) + R"(
    set Normal   = 0, 1
    set Friction coefficient = 0.3
  end
  subsection left
    set Point    = )" +
           number(x0) + R"(, 0
    set Normal   = 1, 0
  end
end
)";
  }

  // The exact circle's nearest crossing of the line x + t n.
  double
  circle_crossing(const Point<dim>     &center,
                  const double          radius,
                  const Point<dim>     &x,
                  const Tensor<1, dim> &n)
  {
    // |x - center + t n|^2 = radius^2.
    const Tensor<1, dim> d    = x - center;
    const double         p    = d * n;
    const double         disc = p * p - (d * d - radius * radius);
    if (disc < 0)
      return std::numeric_limits<double>::infinity();
    const double t1 = -p - std::sqrt(disc), t2 = -p + std::sqrt(disc);
    return std::abs(t1) < std::abs(t2) ? t1 : t2;
  }

  double
  weight_sum_error(const std::vector<std::pair<unsigned int, double>> &nodes)
  {
    double sum = 0;
    for (const auto &[k, w] : nodes)
      sum += w;
    return std::abs(sum - 1);
  }



  void
  disk_on_walls(const std::string &mode, const unsigned int per_cell)
  {
    const double      g0 = 0.1 * h;
    Scene             scene(wall_scene(g0),
                {{"Contact/Wall contacts", mode},
                             {"Contact/Wall points per cell", std::to_string(per_cell)}});
    const std::string name =
      "disk on walls, " + mode +
      (mode == "grid lines" ? ", " + std::to_string(per_cell) + " per cell" :
                              "");
    const auto                 &parameters = scene.parameters;
    const auto                 &body       = scene.bodies->body(0);
    const auto                 &markers    = body.outline.markers();
    const auto                 &grid       = *scene.grid;
    mpmcd::ContactDetector<dim> detector(parameters, grid);
    mpmcd::ContactSet<dim>      contacts;
    detector.detect(*scene.bodies, *scene.walls, contacts);

    // The largest sagitta of the outline's chords of the circle.
    double sagitta = 0;
    for (unsigned int i = 0; i < markers.size(); ++i)
      {
        const double s = markers[i].distance(markers[(i + 1) % markers.size()]);
        sagitta        = std::max(sagitta, s * s / (8 * R));
      }

    const Point<dim> center        = parameters.bodies[0].center;
    unsigned int     n_per_wall[2] = {0, 0};
    bool             structure = true, normals = true, within_activation = true;
    double           weight_error = 0, plane_error = 0, outline_error = 0,
           circle_error = 0, smallest_gap[2] = {1e300, 1e300};
    // 'outline': the closest marker of each cell near each wall.
    std::map<std::pair<unsigned int, std::array<unsigned int, dim>>, double>
      closest;
    if (mode == "outline")
      for (unsigned int w = 0; w < 2; ++w)
        for (const auto &m : markers)
          {
            const double gap =
              (m - parameters.walls[w].point) * parameters.walls[w].normal;
            if (gap > parameters.contact.activation_distance * h)
              continue;
            std::array<unsigned int, dim> cell;
            for (unsigned int d = 0; d < dim; ++d)
              cell[d] = static_cast<unsigned int>(std::floor(m[d] / h));
            auto it = closest.find({w, cell});
            if (it == closest.end())
              closest[{w, cell}] = gap;
            else
              it->second = std::min(it->second, gap);
          }
    std::set<std::pair<unsigned int, std::array<unsigned int, dim>>> seen;
    bool at_markers = true, cell_nodes = true;

    for (const auto &c : contacts.points())
      {
        structure = structure && c.body_a == 0 &&
                    c.body_b == numbers::invalid_unsigned_int && c.wall < 2 &&
                    c.nodes_b.empty() && !c.nodes_a.empty();
        if (!structure)
          break;
        const auto &wall = parameters.walls[c.wall];
        ++n_per_wall[c.wall];
        normals           = normals && c.normal == wall.normal;
        weight_error      = std::max(weight_error, weight_sum_error(c.nodes_a));
        within_activation = within_activation &&
                            c.gap <= parameters.contact.activation_distance * h;
        smallest_gap[c.wall] = std::min(smallest_gap[c.wall], c.gap);
        if (mode == "grid lines")
          {
            plane_error =
              std::max(plane_error,
                       std::abs((c.location - wall.point) * wall.normal));
            outline_error =
              std::max(outline_error,
                       std::abs(c.gap - brute_force_crossing(markers,
                                                             c.location,
                                                             c.normal)));
            circle_error =
              std::max(circle_error,
                       std::abs(
                         c.gap -
                         circle_crossing(center, R, c.location, c.normal)));
          }
        else
          {
            at_markers = at_markers && std::find(markers.begin(),
                                                 markers.end(),
                                                 c.location) != markers.end();
            outline_error =
              std::max(outline_error,
                       std::abs(c.gap -
                                (c.location - wall.point) * wall.normal));
            std::array<unsigned int, dim> cell;
            for (unsigned int d = 0; d < dim; ++d)
              cell[d] =
                static_cast<unsigned int>(std::floor(c.location[d] / h));
            const auto it = closest.find({c.wall, cell});
            at_markers    = at_markers && it != closest.end() &&
                         it->second == c.gap &&
                         seen.insert({c.wall, cell}).second;
            for (const auto &[k, weight] : c.nodes_a)
              {
                const Point<dim> x =
                  grid.node_location(body.field.dofs.global_node(k));
                for (unsigned int d = 0; d < dim; ++d)
                  cell_nodes =
                    cell_nodes && weight >= 0 &&
                    std::abs(x[d] - (cell[d] + 0.5) * h) < 0.5 * h * (1 + 1e-9);
              }
          }
      }
    deallog << name << ": " << n_per_wall[0] << " + " << n_per_wall[1]
            << " contacts, smallest gaps / h "
            << rounded(smallest_gap[0] / h, 4) << ", "
            << rounded(smallest_gap[1] / h, 4) << std::endl;
    check(name + ": contacts with both walls, body 0 against a wall, "
                 "normal = the wall's",
          structure && normals && n_per_wall[0] > 0 && n_per_wall[1] > 0);
    check(name + ": the weights of each contact sum to 1 (1e-14)",
          weight_error < 1e-14);
    // The smallest gap: the disk's g0 at a marker ('outline'); with grid
    // lines, at a contact within h / (2 per cell) of the lowest point along
    // the wall, where the circle is at most (h / (2 per cell))^2 / (2R)
    // higher.
    const double rise =
      mode == "grid lines" ? std::pow(h / (2 * per_cell), 2) / (2 * R) : 0.;
    bool smallest_right = true;
    for (unsigned int w = 0; w < 2; ++w)
      smallest_right = smallest_right && smallest_gap[w] >= g0 - 2 * sagitta &&
                       smallest_gap[w] <= g0 + rise + 2 * sagitta;
    check(name +
            ": every gap within the activation distance, the smallest "
            "the disk's 0.1 h (within the sagitta" +
            (mode == "grid lines" ? " and the spacing of the contacts" : "") +
            ")",
          within_activation && smallest_right);
    // Completeness with one point per cell: a contact at every grid line
    // crossing of the wall where the outline is within the activation
    // distance (brute force).
    if (mode == "grid lines" && per_cell == 1)
      {
        bool complete = true;
        for (unsigned int w = 0; w < 2; ++w)
          {
            const auto        &wall     = parameters.walls[w];
            const unsigned int a        = w == 0 ? 0 : 1;
            unsigned int       expected = 0;
            for (unsigned int i = 0; i <= grid.n_cells(a); ++i)
              {
                Point<dim> x = wall.point;
                x[a]         = i * h;
                expected += brute_force_crossing(markers, x, wall.normal) <=
                            parameters.contact.activation_distance * h;
              }
            complete = complete && expected == n_per_wall[w];
          }
        check(name + ": a contact at every grid line where the outline is "
                     "within the activation distance of the wall",
              complete);
      }
    if (mode == "grid lines")
      {
        check(name + ": contacts on the wall plane (1e-12 h)",
              plane_error < 1e-12 * h);
        check(name + ": gap = outline's distance from the contact along the "
                     "normal (brute force over the segments, 1e-10 h)",
              outline_error < 1e-10 * h);
        check(name + ": ... = the circle's within twice the largest "
                     "sagitta",
              circle_error <= 2 * sagitta);
      }
    else
      {
        check(name + ": gap = the contact's marker's distance from the wall "
                     "(1e-12 h)",
              outline_error < 1e-12 * h);
        check(name + ": one contact per cell with markers within the "
                     "activation distance, at its closest marker",
              at_markers && seen.size() == closest.size());
        check(name + ": the nodes of a contact are its cell's, weights >= 0",
              cell_nodes);
      }
  }



  void
  disk_far_from_walls()
  {
    for (const std::string mode : {"grid lines", "outline"})
      {
        Scene scene(wall_scene(1.5 * h), {{"Contact/Wall contacts", mode}});
        mpmcd::ContactDetector<dim> detector(scene.parameters, *scene.grid);
        mpmcd::ContactSet<dim>      contacts;
        // A stale contact is removed by the detection.
        contacts.add(mpmcd::ContactPoint<dim>());
        detector.detect(*scene.bodies, *scene.walls, contacts);
        check("disk 1.5 h from the walls (activation distance 1), " + mode +
                ": no contacts",
              contacts.n_contacts() == 0);
      }
  }



  const char *two_disks_scene = R"(
subsection Time
  set End time  = 1e-5
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 2.2e-3, 1.2e-3
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Shape    = disk
    set Center   = 6e-4, 6.2e-4
    set Radius   = 5e-4
    set Velocity = 1, 0
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
  subsection Body 1
    set Shape    = disk
    set Center   = 1.6e-3, 6.2e-4
    set Radius   = 5e-4
    set Velocity = -1, 0
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
end
)";



  void
  two_disks()
  {
    Scene                       scene(two_disks_scene);
    const auto                 &parameters = scene.parameters;
    const auto                 &grid       = *scene.grid;
    const auto                 &bodies     = *scene.bodies;
    mpmcd::ContactDetector<dim> detector(parameters, grid);
    mpmcd::ContactSet<dim>      contacts;
    detector.detect(bodies, *scene.walls, contacts);
    const Point<dim> touching(1.1e-3, 6.2e-4);

    // The brute-force gap of the pair (a, b) at x along n over the lines of
    // the gap patch.
    const double       half_width = parameters.contact.gap_patch * h;
    const unsigned int n_side     = static_cast<unsigned int>(
      std::ceil(parameters.contact.gap_patch / 0.25 - 1e-9));
    const auto patch_gap = [&](const unsigned int    a,
                               const unsigned int    b,
                               const Point<dim>     &x,
                               const Tensor<1, dim> &n) {
      Tensor<1, dim> t;
      t[0]       = -n[1];
      t[1]       = n[0];
      double gap = std::numeric_limits<double>::infinity();
      for (int k = -int(n_side); k <= int(n_side); ++k)
        {
          const Point<dim> y =
            x + (n_side > 0 ? double(k) / n_side * half_width : 0.) * t;
          const double t_a =
            brute_force_crossing(bodies.body(a).outline.markers(), y, n);
          const double t_b =
            brute_force_crossing(bodies.body(b).outline.markers(), y, n);
          if (std::isfinite(t_a) && std::isfinite(t_b))
            gap = std::min(gap, t_a - t_b);
          else if (k == 0)
            return std::numeric_limits<double>::infinity();
        }
      return gap;
    };

    bool   structure = true, at_shared_nodes = true;
    double worst_cosine = 1, gap_error = 0, near_gap = 0,
           nearest_distance = 1e300, nearest_gap = 0;
    std::set<mpmcd::NodeIndex> contact_nodes;
    for (const auto &c : contacts.points())
      {
        structure = structure && c.body_a < 2 && c.body_b < 2 &&
                    c.body_a != c.body_b &&
                    c.wall == numbers::invalid_unsigned_int &&
                    c.nodes_a.size() == 1 && c.nodes_b.size() == 1 &&
                    c.nodes_a[0].second == 1 && c.nodes_b[0].second == 1;
        if (!structure)
          break;
        const auto            &field_a = bodies.body(c.body_a).field;
        const auto            &field_b = bodies.body(c.body_b).field;
        const mpmcd::NodeIndex node =
          field_a.dofs.global_node(c.nodes_a[0].first);
        at_shared_nodes =
          at_shared_nodes &&
          field_b.dofs.global_node(c.nodes_b[0].first) == node &&
          field_a.mass[c.nodes_a[0].first * dim] > 0 &&
          field_b.mass[c.nodes_b[0].first * dim] > 0 &&
          c.location.distance(grid.node_location(node)) < 1e-12 * h;
        contact_nodes.insert(node);
        Tensor<1, dim> ab = parameters.bodies[c.body_a].center -
                            parameters.bodies[c.body_b].center;
        ab /= ab.norm();
        worst_cosine = std::min(worst_cosine, c.normal * ab);
        gap_error =
          std::max(gap_error,
                   std::abs(
                     c.gap -
                     patch_gap(c.body_a, c.body_b, c.location, c.normal)));
        const double distance = c.location.distance(touching);
        if (distance <= h * (1 + 1e-9))
          near_gap = std::max(near_gap, std::abs(c.gap));
        if (distance < nearest_distance)
          {
            nearest_distance = distance;
            nearest_gap      = c.gap;
          }
      }

    // Completeness: every node where both bodies have mass whose gap along
    // the detector's normal is within the activation distance is a
    // candidate. The normal is recomputed from the mass gradients.
    unsigned int n_shared = 0, n_missing = 0;
    const auto  &field_0 = bodies.body(0).field;
    const auto  &field_1 = bodies.body(1).field;
    for (unsigned int k = 0; k < field_0.dofs.n_nodes(); ++k)
      {
        const mpmcd::NodeIndex node = field_0.dofs.global_node(k);
        const unsigned int     k1   = field_1.dofs.node(node);
        if (k1 == numbers::invalid_unsigned_int ||
            !(field_0.mass[k * dim] > 0) || !(field_1.mass[k1 * dim] > 0))
          continue;
        ++n_shared;
        Tensor<1, dim> g0, g1;
        for (unsigned int d = 0; d < dim; ++d)
          {
            g0[d] = field_0.mass_gradient[k * dim + d];
            g1[d] = field_1.mass_gradient[k1 * dim + d];
          }
        Tensor<1, dim> n = g1 / g1.norm() - g0 / g0.norm();
        n /= n.norm();
        const double gap = patch_gap(0, 1, grid.node_location(node), n);
        if (gap <= parameters.contact.activation_distance * h &&
            contact_nodes.count(node) == 0)
          ++n_missing;
      }

    deallog << "two disks: " << contacts.n_contacts() << " candidates at "
            << n_shared << " nodes where both have mass, smallest cosine "
            << "of the normal with the centres' direction "
            << rounded(worst_cosine, 3) << ", largest |gap| within h of the "
            << "touching point / h " << rounded(near_gap / h, 3) << std::endl;
    check("two disks: every candidate between the two bodies, at one node "
          "of each with weight 1",
          structure && contacts.n_contacts() > 0);
    check("two disks: at grid nodes where both bodies have mass",
          at_shared_nodes);
    check("two disks: normals from b into a: n . (center_a - center_b) > 0",
          worst_cosine > 0);
    check("two disks: gap = smallest outline separation along n over the "
          "gap patch (brute force, 1e-10 h)",
          gap_error < 1e-10 * h);
    check("two disks: a candidate at every shared node with a gap within "
          "the activation distance",
          n_missing == 0);
    check("two disks: gaps small near the touching point (nearest |gap| < "
          "0.01 h, all within h of it < 0.12 h)",
          std::abs(nearest_gap) < 0.01 * h && near_gap < 0.12 * h);
  }



  void
  one_body()
  {
    std::string text = two_disks_scene;
    text.replace(text.find("set Number of bodies = 2"),
                 24,
                 "set Number of bodies = 1");
    text = text.substr(0, text.find("  subsection Body 1")) + "end\n";
    Scene                       scene(text);
    mpmcd::ContactDetector<dim> detector(scene.parameters, *scene.grid);
    mpmcd::ContactSet<dim>      contacts;
    detector.detect(*scene.bodies, *scene.walls, contacts);
    check("one body, no walls: no candidates",
          scene.bodies->n_bodies() == 1 && scene.walls->n_walls() == 0 &&
            contacts.n_contacts() == 0);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  Log                              log;
  disk_on_walls("grid lines", 1);
  disk_on_walls("grid lines", 2);
  disk_on_walls("outline", 1);
  disk_far_from_walls();
  two_disks();
  one_body();
}
