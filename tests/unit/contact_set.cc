// ContactSet (contact/contact_set.h), the only code applying the contact
// operator H (relative contact velocities of nodal velocities) and H^T
// (nodal forces of contact forces), built without a Simulator. On the
// contacts of a real detection (a disk resting on a wall, pressed by a
// second disk) and on hand-made ones (ContactPoint::set + add, random
// bodies, walls, normals, nodes and weights, repeated nodes and negative
// weights included), asserted:
//  * the frame of every contact is orthonormal, the tangent the normal
//    turned by +90 degrees;
//  * H and H^T are adjoint: for random nodal velocities v (one vector per
//    body, walls at rest) and random contact forces f,
//    f . relative_velocities(v) = sum_b nodal_forces(b, f) . v_b
//    (relative 1e-12); a wall's velocity V enters as -V;
//  * every unit_force(b, c, r) of a body b of contact c is nodal_forces(b)
//    of the unit vector e_(2c+r), and nodal_forces(b) of e_(2c+r) is zero
//    for the bodies that c does not touch;
//  * set_bounds(): the bound -max(g,0)/dt ('Contact/Gap rule = clipped'),
//    -g/dt ('full'), -2g/dt - v_n ('displacement', and 'inelastic', whose
//    v_n is the start velocity after the impacts), with g clipped to
//    -V dt from below by 'Contact/Overlap recovery speed' V > 0, and the
//    friction coefficients;
//  * warm_start() / keep_for_warm_start(): a force with a positive normal
//    part is carried (both parts) to the contact of the same key in the next
//    set (whatever its position); non-positive ones and new keys start at
//    zero.

#include <mpmcd/contact/contact_detector.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/walls.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <deal.II/lac/vector.h>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "contact_tests.h"

using namespace dealii;
using namespace contact_tests;

namespace
{
  const char *scene_text = R"(
subsection Time
  set End time  = 1e-5
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 2.4e-3, 1.2e-3
end
subsection Contact
  set Friction coefficient = 0.3
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Shape    = disk
    set Center   = 6e-4, 5.7e-4
    set Radius   = 5e-4
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
  subsection Body 1
    set Shape    = disk
    set Center   = 1.59e-3, 5.7e-4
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
  set Names = bottom
  subsection bottom
    set Point    = 0, 6e-5
    set Normal   = 0, 1
    set Friction coefficient = 0.5
  end
end
)";

  std::mt19937 rng(17);

  double
  uniform(const double a, const double b)
  {
    return std::uniform_real_distribution<double>(a, b)(rng);
  }

  unsigned int
  integer(const unsigned int a, const unsigned int b)
  {
    return std::uniform_int_distribution<unsigned int>(a, b)(rng);
  }

  using Nodal = std::vector<Vector<double>>;

  Nodal
  random_nodal(const std::vector<unsigned int> &n_dofs)
  {
    Nodal v(n_dofs.size());
    for (unsigned int b = 0; b < n_dofs.size(); ++b)
      {
        v[b].reinit(n_dofs[b]);
        for (auto &x : v[b])
          x = uniform(-1, 1);
      }
    return v;
  }

  // The checks of H and H^T on the contacts of @p contacts, of bodies with
  // @p n_dofs dofs each, against the walls @p walls (at rest).
  void
  check_operator(const std::string               &name,
                 const mpmcd::ContactSet<dim>    &contacts,
                 const std::vector<unsigned int> &n_dofs,
                 mpmcd::Walls<dim>               &walls)
  {
    const unsigned int n  = contacts.n_contacts();
    const unsigned int nb = n_dofs.size();

    // The frames.
    double frame_error = 0;
    for (const auto &c : contacts.points())
      {
        Tensor<1, dim> turned;
        turned[0]   = -c.normal[1];
        turned[1]   = c.normal[0];
        frame_error = std::max({frame_error,
                                std::abs(c.normal.norm() - 1),
                                std::abs(c.tangent.norm() - 1),
                                std::abs(c.normal * c.tangent),
                                (c.tangent - turned).norm(),
                                (c.direction(0) - c.normal).norm(),
                                (c.direction(1) - c.tangent).norm()});
      }
    check(name + ": every frame is orthonormal, tangent = normal turned "
                 "+90 degrees (1e-14)",
          frame_error < 1e-14);

    // Adjointness, for a few random pairs (v, f).
    double adjoint_error = 0;
    for (unsigned int trial = 0; trial < 5; ++trial)
      {
        const Nodal    v = random_nodal(n_dofs);
        Vector<double> f(2 * n);
        for (auto &x : f)
          x = uniform(-1, 1);
        const Vector<double> Hv  = contacts.relative_velocities(v, walls);
        double               lhs = 0, scale = 0;
        for (unsigned int i = 0; i < 2 * n; ++i)
          {
            lhs += f[i] * Hv[i];
            scale += std::abs(f[i] * Hv[i]);
          }
        double rhs = 0;
        for (unsigned int b = 0; b < nb; ++b)
          {
            Vector<double> nodal;
            contacts.nodal_forces(b, n_dofs[b], f, nodal);
            AssertThrow(nodal.size() == n_dofs[b], ExcInternalError());
            rhs += nodal * v[b];
          }
        adjoint_error = std::max(adjoint_error,
                                 std::abs(lhs - rhs) / std::max(scale, 1e-300));
      }
    deallog << name << ": " << n << " contacts" << std::endl;
    check(name + ": f . H v = sum_b (H^T f)_b . v_b (relative 1e-12)",
          adjoint_error < 1e-12);

    // A wall's velocity V enters H v as -V.
    {
      const Nodal          v       = random_nodal(n_dofs);
      const Vector<double> at_rest = contacts.relative_velocities(v, walls);
      std::vector<Tensor<1, dim>> saved;
      for (unsigned int w = 0; w < walls.n_walls(); ++w)
        {
          saved.push_back(walls.state(w).velocity);
          walls.state(w).velocity[0] = 0.3 + w;
          walls.state(w).velocity[1] = -0.7;
        }
      const Vector<double> moving = contacts.relative_velocities(v, walls);
      double               error  = 0;
      for (unsigned int c = 0; c < n; ++c)
        for (unsigned int r = 0; r < 2; ++r)
          {
            const Tensor<1, dim> V =
              contacts[c].wall == numbers::invalid_unsigned_int ?
                Tensor<1, dim>() :
                walls.state(contacts[c].wall).velocity;
            error = std::max(error,
                             std::abs(moving[2 * c + r] -
                                      (at_rest[2 * c + r] -
                                       V * contacts[c].direction(r))));
          }
      for (unsigned int w = 0; w < walls.n_walls(); ++w)
        walls.state(w).velocity = saved[w];
      check(name + ": a wall's velocity V enters H v as -V (1e-14)",
            error < 1e-14);
    }

    // The columns of H^T.
    double       column_error = 0;
    unsigned int n_columns    = 0;
    for (unsigned int c = 0; c < n; ++c)
      for (unsigned int r = 0; r < 2; ++r)
        {
          Vector<double> e(2 * n);
          e[2 * c + r] = 1;
          for (unsigned int b = 0; b < nb; ++b)
            {
              Vector<double> nodal;
              contacts.nodal_forces(b, n_dofs[b], e, nodal);
              const bool touches =
                contacts[c].body_a == b || contacts[c].body_b == b;
              if (!touches)
                {
                  column_error = std::max(column_error, nodal.linfty_norm());
                  continue;
                }
              Vector<double> column(n_dofs[b]);
              for (const auto &[dof, value] : contacts.unit_force(b, c, r))
                column[dof] += value;
              column -= nodal;
              column_error = std::max(column_error, column.linfty_norm());
              ++n_columns;
            }
        }
    check(name + ": " + std::to_string(n_columns) +
            " unit_force(b, c, r) = nodal_forces(b, e_(2c+r)), zero on the "
            "other bodies (1e-15)",
          column_error < 1e-15 && n_columns > 0);
  }



  // A hand-made set: @p n contacts between the bodies of @p n_nodes nodes
  // and the wall 0, with keys (a, b or n_bodies + wall, key_offset + c).
  mpmcd::ContactSet<dim>
  hand_made(const std::vector<unsigned int> &n_nodes,
            const unsigned int               n,
            const unsigned int               key_offset)
  {
    const unsigned int     nb = n_nodes.size();
    mpmcd::ContactSet<dim> contacts;
    for (unsigned int c = 0; c < n; ++c)
      {
        mpmcd::ContactPoint<dim> contact;
        const unsigned int       a       = integer(0, nb - 1);
        const bool               on_wall = c % 3 == 0;
        unsigned int             b       = numbers::invalid_unsigned_int;
        if (!on_wall)
          b = (a + integer(1, nb - 1)) % nb;
        const double   angle = uniform(0, 2 * M_PI);
        Tensor<1, dim> normal;
        normal[0] = std::cos(angle);
        normal[1] = std::sin(angle);
        Point<dim> x;
        x[0]             = uniform(0, 1);
        x[1]             = uniform(0, 1);
        const double gap = uniform(-2, 2), mu = uniform(0, 1);
        contact.set(a,
                    b,
                    on_wall ? 0 : numbers::invalid_unsigned_int,
                    x,
                    normal,
                    gap,
                    mu,
                    std::make_tuple(a,
                                    on_wall ? nb : b,
                                    mpmcd::NodeIndex(key_offset + c)));
        for (unsigned int side = 0; side < (on_wall ? 1 : 2); ++side)
          {
            auto &nodes = side == 0 ? contact.nodes_a : contact.nodes_b;
            const unsigned int body = side == 0 ? a : b;
            const unsigned int m    = integer(1, 4);
            for (unsigned int i = 0; i < m; ++i)
              {
                const unsigned int k = integer(0, n_nodes[body] - 1);
                nodes.emplace_back(k, uniform(-0.3, 1));
              }
            // A repeated node.
            if (m > 2)
              nodes.push_back(nodes.front());
          }
        contacts.add(contact);
      }
    return contacts;
  }



  void
  check_bounds(mpmcd::ContactSet<dim>       &contacts,
               const mpmcd::Parameters<dim> &scene_parameters,
               const double                  h)
  {
    const unsigned int n  = contacts.n_contacts();
    const double       dt = 1e-6;
    Vector<double>     v_start(2 * n);
    for (auto &x : v_start)
      x = uniform(-0.05, 0.05);
    // Gaps of either sign, of up to two cells.
    std::vector<double> gaps(n);
    for (unsigned int c = 0; c < n; ++c)
      gaps[c] = contacts[c].gap;

    mpmcd::Parameters<dim> parameters = scene_parameters;
    // An overlap pushed out at most V dt = h/2 per step.
    const double V         = 0.5 * h / dt;
    unsigned int n_clipped = 0, n_open = 0;
    for (const double g : gaps)
      {
        n_clipped += g < -V * dt;
        n_open += g > 0;
      }
    deallog << "bounds: " << n << " contacts, " << n_open << " open, "
            << n_clipped << " overlapping more than V dt" << std::endl;
    for (const std::string rule :
         {"clipped", "full", "displacement", "inelastic"})
      for (const double speed : {0., V})
        {
          parameters.contact.gap_rule =
            rule == "clipped"      ? mpmcd::GapRule::clipped :
            rule == "full"         ? mpmcd::GapRule::full :
            rule == "displacement" ? mpmcd::GapRule::displacement :
                                     mpmcd::GapRule::inelastic;
          parameters.contact.overlap_recovery_speed = speed;
          contacts.set_bounds(v_start, parameters, dt);
          const auto &problem = contacts.problem();
          double      error = 0, scale = 0, friction_error = 0;
          for (unsigned int c = 0; c < n; ++c)
            {
              const double g =
                speed > 0 ? std::max(gaps[c], -speed * dt) : gaps[c];
              const double expected =
                rule == "clipped" ? -std::max(g, 0.) / dt :
                rule == "full"    ? -g / dt :
                                    -2 * g / dt - v_start[2 * c];
              error =
                std::max(error, std::abs(problem.lower_bound[c] - expected));
              scale = std::max(scale, std::abs(expected));
              friction_error =
                std::max(friction_error,
                         std::abs(problem.friction[c] - contacts[c].friction));
            }
          const std::string formula = rule == "clipped" ? "-max(g,0)/dt" :
                                      rule == "full"    ? "-g/dt" :
                                                          "-2g/dt - v_n";
          check("set_bounds, gap rule " + rule +
                  (speed > 0 ? ", overlap recovery speed h/(2 dt)" : "") +
                  ": bound = " + formula +
                  (speed > 0 ? " with g >= -V dt" : "") +
                  ", friction copied (1e-14)",
                problem.n_contacts() == n && error <= 1e-14 * scale &&
                  friction_error == 0);
        }
  }



  void
  check_warm_start(const std::vector<unsigned int> &n_nodes)
  {
    const unsigned int     n     = 30;
    mpmcd::ContactSet<dim> first = hand_made(n_nodes, n, 0);
    first.warm_start();
    check("warm start without a previous step: every force zero, 2 per "
          "contact",
          first.forces().size() == 2 * n && first.forces().linfty_norm() == 0);
    // Forces with positive, zero and negative normal parts.
    std::map<mpmcd::ContactPoint<dim>::Key, std::pair<double, double>> kept;
    for (unsigned int c = 0; c < n; ++c)
      {
        const double f_n          = c % 3 == 0 ? uniform(0.1, 1) :
                                    c % 3 == 1 ? 0. :
                                                 -uniform(0.1, 1);
        const double f_t          = uniform(-1, 1);
        first.forces()[2 * c]     = f_n;
        first.forces()[2 * c + 1] = f_t;
        if (f_n > 0)
          kept[first[c].key] = {f_n, f_t};
      }
    first.keep_for_warm_start();

    // The next step, in the same set (cleared by a new detection): new
    // contacts, then the same ones in reverse order.
    const std::vector<mpmcd::ContactPoint<dim>> old = first.points();
    const mpmcd::ContactSet<dim> fresh  = hand_made(n_nodes, 10, 1000);
    mpmcd::ContactSet<dim>      &second = first;
    second.clear();
    for (const auto &c : fresh.points())
      second.add(c);
    for (unsigned int c = n; c-- > 0;)
      second.add(old[c]);
    second.warm_start();
    unsigned int carried = 0, zero = 0;
    bool         right = second.forces().size() == 2 * second.n_contacts();
    for (unsigned int c = 0; c < second.n_contacts() && right; ++c)
      {
        const auto   it  = kept.find(second[c].key);
        const double f_n = second.forces()[2 * c],
                     f_t = second.forces()[2 * c + 1];
        if (it != kept.end())
          {
            right =
              right && f_n == it->second.first && f_t == it->second.second;
            ++carried;
          }
        else
          {
            right = right && f_n == 0 && f_t == 0;
            ++zero;
          }
      }
    deallog << "warm start: " << carried << " forces carried, " << zero
            << " contacts start at zero" << std::endl;
    check("warm start carries the positive forces (normal and tangential) "
          "to the same keys, drops the non-positive ones, new keys at zero",
          right && carried == kept.size() && carried > 0 && zero > 10);

    // What is kept is the last kept set: after keeping an all-zero set,
    // nothing is carried.
    second.forces() = 0;
    second.keep_for_warm_start();
    second.warm_start();
    check("after keeping zero forces, warm start gives zero",
          second.forces().linfty_norm() == 0);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  Log                              log;

  Scene                       scene(scene_text);
  mpmcd::ContactDetector<dim> detector(scene.parameters, *scene.grid);
  mpmcd::ContactSet<dim>      contacts;
  detector.detect(*scene.bodies, *scene.walls, contacts);
  std::vector<unsigned int> n_dofs;
  for (unsigned int b = 0; b < scene.bodies->n_bodies(); ++b)
    n_dofs.push_back(scene.bodies->body(b).field.dofs.n_dofs());
  unsigned int n_wall = 0, n_pair = 0;
  for (const auto &c : contacts.points())
    (c.wall != numbers::invalid_unsigned_int ? n_wall : n_pair) += 1;
  deallog << "detected: " << n_wall << " wall contacts, " << n_pair
          << " body contacts" << std::endl;
  check("the detection finds wall and body contacts", n_wall > 0 && n_pair > 0);
  check_operator("detected", contacts, n_dofs, *scene.walls);

  // Hand-made contacts between three bodies and the scene's wall.
  const std::vector<unsigned int> n_nodes = {7, 9, 5};
  std::vector<unsigned int>       hand_dofs;
  for (const unsigned int k : n_nodes)
    hand_dofs.push_back(k * dim);
  mpmcd::ContactSet<dim> made = hand_made(n_nodes, 40, 0);
  check_operator("hand-made", made, hand_dofs, *scene.walls);
  {
    // Gaps from the cell size: either sign, up to two cells.
    mpmcd::ContactSet<dim> with_gaps;
    for (const auto &c : made.points())
      {
        mpmcd::ContactPoint<dim> contact = c;
        contact.gap *= scene.h();
        with_gaps.add(contact);
      }
    check_bounds(with_gaps, scene.parameters, scene.h());
  }
  check_warm_start(n_nodes);
}
