// Compliance (contact/compliance.h) and apply_impacts() (contact/impacts.h),
// built without a Simulator on the first step of small scenes, with the
// calls in the simulator's order (detection, bounds, predictor, warm start,
// residual and factorisation, Compliance::renew(), free velocities,
// Compliance::solve()).
//  * Two disks stacked between a bottom wall (friction 0.3) and a
//    frictionless top wall moving down, friction 0.3 between the disks,
//    each overlapping the next by 0.2 cells, all moving down;
//    'Contact/Compliance = all candidates': G (the contact problem's
//    compliance) equals (2/dt) H K^-1 H^T computed column by column with
//    ContactSet::nodal_forces() (H^T), BodySystem::velocity_response()
//    (2/dt K^-1) and ContactSet::relative_velocities() (H), relative 1e-10
//    of max |G|, over the normal and the frictional tangential directions;
//    the tangential rows and columns of frictionless contacts are zero; G is
//    symmetric with a positive diagonal; the solve converges and satisfies
//    Signorini and Coulomb for v = v_free + G f.
//  * The same with 'as needed': after Compliance::solve() every contact
//    satisfies Signorini (f_n >= 0, v_n >= b - tol, f_n (v_n - b) ~ 0) and
//    Coulomb for v = v_free + G f, the contacts outside G have no force,
//    some contacts are outside G, G's stored columns are those of 'all
//    candidates', and both modes give the same forces within the contact
//    tolerance (100 times it, relative to the largest force).
//  * apply_impacts(): a disk touching a wall and moving towards it at
//    10 m/s (and along it at 2 m/s) under 'Contact/Gap rule = inelastic'
//    (a caller's duty, as in the simulator: impulses() sized 2 n first):
//    the normal impulses are non-negative and some positive, the tangential
//    ones within the Coulomb cone, the relative normal start velocity after
//    the impulses is at least -2 max(g, 0)/dt (less 1e-8 |v|) at every
//    contact and at the bound where the impulse is positive, and the
//    bodies' momentum changes by the sum of the impulses.
// The measured errors go to std::cerr only.

#include <mpmcd/contact/compliance.h>
#include <mpmcd/contact/contact_detector.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/impacts.h>
#include <mpmcd/contact/walls.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>
#include <deal.II/base/timer.h>

#include <deal.II/lac/vector.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "contact_tests.h"

using namespace dealii;
using namespace contact_tests;

namespace
{
  const char *stack_scene = R"(
subsection Time
  set End time  = 1e-5
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 6e-4, 1.1e-3
end
subsection Contact
  set Friction coefficient = 0.3
  set Gap rule             = clipped
  set Tolerance            = 1e-12
  set Max sweeps           = 100000
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Shape    = disk
    set Center   = 3.05e-4, 2.66e-4
    set Radius   = 2.5e-4
    set Velocity = 0.01, -0.02
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
  subsection Body 1
    set Shape    = disk
    set Center   = 2.95e-4, 7.56e-4
    set Radius   = 2.5e-4
    set Velocity = 0, -0.06
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
end
subsection Walls
  set Names = bottom, top
  subsection bottom
    set Point    = 0, 2.6e-5
    set Normal   = 0, 1
    set Friction coefficient = 0.3
  end
  subsection top
    set Point    = 0, 9.96e-4
    set Normal   = 0, -1
    set Velocity = 0, -0.1
  end
end
)";

  // One Newton iteration's contact problem and solve of the first step, as
  // the simulator makes them.
  struct Step
  {
    explicit Step(const std::string &compliance_mode)
      : scene(stack_scene, {{"Contact/Compliance", compliance_mode}})
      , compliance(scene.parameters, MPI_COMM_WORLD)
    {
      const double                dt     = scene.dt();
      auto                       &bodies = *scene.bodies;
      mpmcd::ContactDetector<dim> detector(scene.parameters, *scene.grid);
      detector.detect(bodies, *scene.walls, contacts);
      contacts.impulses().reinit(2 * contacts.n_contacts());
      contacts.set_bounds(contacts.relative_velocities(scene.velocities(),
                                                       *scene.walls),
                          scene.parameters,
                          dt);
      bodies.predict();
      contacts.warm_start();
      bodies.select_tangents_to_renew(1);
      bodies.assemble_residual();
      bodies.assemble_and_factorise();
      compliance.renew(bodies, contacts, dt);
      std::vector<Vector<double>> free_increment(bodies.n_bodies());
      bodies.solve_free(free_increment);
      contacts.problem().free_velocity =
        contacts.relative_velocities(bodies.end_velocities(free_increment),
                                     *scene.walls);
      std::ostringstream silent;
      TimerOutput timer(silent, TimerOutput::never, TimerOutput::wall_times);
      result = compliance.solve(bodies, contacts, dt, timer);
    }

    Scene                      scene;
    mpmcd::ContactSet<dim>     contacts;
    mpmcd::Compliance<dim>     compliance;
    mpmcd::ContactSolverResult result;
  };

  // Whether direction r of contact c is in G's layout.
  bool
  in_layout(const mpmcd::ContactSet<dim> &contacts,
            const unsigned int            c,
            const unsigned int            r)
  {
    return r == 0 || contacts[c].friction != 0;
  }

  // Signorini and Coulomb for v = v_free + G f: the largest violation
  // relative to the velocity and force scales.
  double
  signorini_violation(const mpmcd::ContactSet<dim> &contacts,
                      double                       &velocity_scale)
  {
    const auto           &problem = contacts.problem();
    const Vector<double> &f       = contacts.forces();
    Vector<double>        v(problem.free_velocity);
    problem.compliance.vmult_add(v, f);
    velocity_scale = problem.free_velocity.linfty_norm();
    for (unsigned int c = 0; c < contacts.n_contacts(); ++c)
      velocity_scale =
        std::max(velocity_scale, std::abs(problem.lower_bound[c]));
    const double force_scale = std::max(f.linfty_norm(), 1e-300);
    double       violation   = 0;
    for (unsigned int c = 0; c < contacts.n_contacts(); ++c)
      {
        const double f_n = f[2 * c], f_t = f[2 * c + 1];
        const double s = v[2 * c] - problem.lower_bound[c];
        violation =
          std::max({violation,
                    -f_n / force_scale,
                    -s / velocity_scale,
                    f_n * std::abs(s) / force_scale / velocity_scale,
                    (std::abs(f_t) - problem.friction[c] * f_n) / force_scale});
      }
    return violation;
  }



  void
  all_candidates(const Step &step)
  {
    const auto        &contacts = step.contacts;
    const auto        &bodies   = *step.scene.bodies;
    const auto        &walls    = *step.scene.walls;
    const auto        &G        = contacts.problem().compliance;
    const unsigned int n        = contacts.n_contacts();
    const unsigned int nb       = bodies.n_bodies();

    unsigned int n_wall = 0, n_pair = 0, n_frictionless = 0;
    for (const auto &c : contacts.points())
      {
        (c.wall == numbers::invalid_unsigned_int ? n_pair : n_wall) += 1;
        n_frictionless += c.friction == 0;
      }
    deallog << "all candidates: " << n_wall << " wall and " << n_pair
            << " body contacts, " << n_frictionless << " frictionless"
            << std::endl;
    check("all candidates: wall, body and frictionless contacts; G is 2n x 2n; "
          "every contact in G",
          n_wall > 0 && n_pair > 0 && n_frictionless > 0 && G.m() == 2 * n &&
            G.n() == 2 * n &&
            contacts.in_compliance == std::vector<bool>(n, true));

    double max_G = 0;
    for (unsigned int i = 0; i < 2 * n; ++i)
      for (unsigned int j = 0; j < 2 * n; ++j)
        max_G = std::max(max_G, std::abs(G(i, j)));

    // (2/dt) H K^-1 H^T, column by column.
    const std::vector<Vector<double>> zero = step.scene.zero_nodal();
    const Vector<double> H0 = contacts.relative_velocities(zero, walls);
    double error = 0, outside_layout = 0, smallest_diagonal = 1e300;
    for (unsigned int j = 0; j < 2 * n; ++j)
      {
        if (!in_layout(contacts, j / 2, j % 2))
          {
            for (unsigned int i = 0; i < 2 * n; ++i)
              outside_layout = std::max(
                {outside_layout, std::abs(G(i, j)), std::abs(G(j, i))});
            continue;
          }
        Vector<double> e(2 * n);
        e[j] = 1;
        std::vector<Vector<double>> f(nb);
        for (unsigned int b = 0; b < nb; ++b)
          contacts.nodal_forces(b, bodies.body(b).field.dofs.n_dofs(), e, f[b]);
        Vector<double> column =
          contacts.relative_velocities(bodies.velocity_response(f), walls);
        column -= H0;
        for (unsigned int i = 0; i < 2 * n; ++i)
          if (in_layout(contacts, i / 2, i % 2))
            error = std::max(error, std::abs(G(i, j) - column[i]));
        smallest_diagonal = std::min(smallest_diagonal, G(j, j));
      }
    double asymmetry = 0;
    for (unsigned int i = 0; i < 2 * n; ++i)
      for (unsigned int j = 0; j < i; ++j)
        asymmetry = std::max(asymmetry, std::abs(G(i, j) - G(j, i)));
    deallog << "all candidates: max |G| = " << rounded(max_G, 3) << std::endl;
    std::cerr << "all candidates: |G - (2/dt) H K^-1 H^T| / max |G| = "
              << error / max_G
              << ", asymmetry / max |G| = " << asymmetry / max_G << std::endl;
    check("all candidates: G = (2/dt) H K^-1 H^T from nodal_forces, "
          "velocity_response, relative_velocities (1e-10 max |G|)",
          error < 1e-10 * max_G && max_G > 0);
    check("all candidates: tangential rows and columns of frictionless "
          "contacts zero",
          outside_layout == 0);
    check("all candidates: G symmetric (1e-12 max |G|), diagonal positive",
          asymmetry < 1e-12 * max_G && smallest_diagonal > 0);

    double       scale;
    const double violation = signorini_violation(contacts, scale);
    unsigned int n_active  = 0;
    for (unsigned int c = 0; c < n; ++c)
      n_active += contacts.forces()[2 * c] > 0;
    deallog << "all candidates: " << n_active << " contacts with a force"
            << std::endl;
    std::cerr << "all candidates: " << step.result.sweeps
              << " sweeps, Signorini violation " << violation << std::endl;
    check("all candidates: the solve converges, some contacts push, "
          "Signorini and Coulomb for v_free + G f (1e-8)",
          step.result.converged && n_active > 0 && violation < 1e-8);
  }



  void
  as_needed(const Step &step, const Step &all)
  {
    const auto        &contacts = step.contacts;
    const auto        &G        = contacts.problem().compliance;
    const auto        &G_all    = all.contacts.problem().compliance;
    const unsigned int n        = contacts.n_contacts();

    bool         same_contacts = n == all.contacts.n_contacts();
    unsigned int n_in = 0, n_active = 0;
    bool         outside_free = true;
    for (unsigned int c = 0; c < n && same_contacts; ++c)
      {
        same_contacts = same_contacts &&
                        contacts[c].key == all.contacts[c].key &&
                        contacts[c].gap == all.contacts[c].gap;
        n_active += contacts.forces()[2 * c] > 0;
        if (contacts.in_compliance[c])
          ++n_in;
        else
          outside_free = outside_free && contacts.forces()[2 * c] == 0 &&
                         contacts.forces()[2 * c + 1] == 0;
      }
    deallog << "as needed: " << n_in << " of " << n << " contacts in G, "
            << n_active << " with a force" << std::endl;
    check("as needed: the same candidates as 'all candidates'; some, not "
          "all, in G",
          same_contacts && n_in > 0 && n_in < n);
    check("as needed: the contacts outside G have no force", outside_free);

    // G's stored columns are those of 'all candidates', all rows.
    double max_G = 0, column_error = 0, outside = 0;
    for (unsigned int i = 0; i < 2 * n; ++i)
      for (unsigned int j = 0; j < 2 * n; ++j)
        max_G = std::max(max_G, std::abs(G_all(i, j)));
    for (unsigned int j = 0; j < 2 * n; ++j)
      for (unsigned int i = 0; i < 2 * n; ++i)
        if (contacts.in_compliance[j / 2])
          column_error =
            std::max(column_error, std::abs(G(i, j) - G_all(i, j)));
        else
          outside = std::max(outside, std::abs(G(i, j)));
    check("as needed: the columns in G are those of 'all candidates' "
          "(1e-12 max |G|), the others empty",
          column_error < 1e-12 * max_G && outside == 0);

    double       scale;
    const double violation = signorini_violation(contacts, scale);
    check("as needed: the solve converges; every contact satisfies "
          "Signorini and Coulomb for v_free + G f (1e-8)",
          step.result.converged && violation < 1e-8 && n_active > 0);

    Vector<double> difference(contacts.forces());
    difference -= all.contacts.forces();
    const double relative =
      difference.linfty_norm() / all.contacts.forces().linfty_norm();
    const double tolerance = step.scene.parameters.contact.tolerance;
    std::cerr << "as needed: " << step.result.sweeps
              << " sweeps, Signorini violation " << violation
              << ", |f - f_all| / max |f_all| = " << relative << std::endl;
    check("as needed: the forces of 'all candidates' within 100 times the "
          "contact tolerance (relative to the largest force)",
          relative < 100 * tolerance);
  }



  const char *impact_scene = R"(
subsection Time
  set End time  = 1e-5
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 6e-4, 6e-4
end
subsection Contact
  set Gap rule  = inelastic
  set Tolerance = 1e-12
end
subsection Bodies
  subsection Body 0
    set Shape    = disk
    set Center   = 3.05e-4, 2.76e-4
    set Radius   = 2.5e-4
    set Velocity = 2, -10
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
    set Point    = 0, 2.6e-5
    set Normal   = 0, 1
    set Friction coefficient = 0.3
  end
end
)";



  void
  impacts()
  {
    Scene                       scene(impact_scene);
    auto                       &bodies = *scene.bodies;
    const auto                 &walls  = *scene.walls;
    const double                dt     = scene.dt();
    mpmcd::ContactDetector<dim> detector(scene.parameters, *scene.grid);
    mpmcd::ContactSet<dim>      contacts;
    detector.detect(bodies, walls, contacts);
    const unsigned int n = contacts.n_contacts();
    contacts.impulses().reinit(2 * n);

    const std::vector<Vector<double>> before = scene.velocities();
    const Vector<double> v_before = contacts.relative_velocities(before, walls);
    mpmcd::apply_impacts(scene.parameters, walls, dt, bodies, contacts);
    const std::vector<Vector<double>> after = scene.velocities();
    const Vector<double>  v_after  = contacts.relative_velocities(after, walls);
    const Vector<double> &impulses = contacts.impulses();

    unsigned int n_approaching = 0, n_positive = 0;
    bool         non_negative = true, coulomb = true;
    double       below = 0, off_bound = 0;
    const double tolerance = 1e-8 * v_before.linfty_norm();
    for (unsigned int c = 0; c < n; ++c)
      {
        const double bound = -2 * std::max(contacts[c].gap, 0.) / dt;
        n_approaching += v_before[2 * c] < bound;
        non_negative = non_negative && impulses[2 * c] >= 0;
        coulomb =
          coulomb && std::abs(impulses[2 * c + 1]) <=
                       contacts[c].friction * impulses[2 * c] * (1 + 1e-12);
        below = std::max(below, bound - v_after[2 * c]);
        if (impulses[2 * c] > 0)
          {
            ++n_positive;
            off_bound = std::max(off_bound, std::abs(v_after[2 * c] - bound));
          }
      }

    // Momentum: sum_k m_k (v_after - v_before) = sum_c impulse_c.
    Tensor<1, dim> momentum, impulse;
    for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
      {
        const auto &mass = bodies.body(b).field.mass;
        for (unsigned int i = 0; i < mass.size(); ++i)
          momentum[i % dim] += mass[i] * (after[b][i] - before[b][i]);
      }
    for (unsigned int c = 0; c < n; ++c)
      impulse += impulses[2 * c] * contacts[c].normal +
                 impulses[2 * c + 1] * contacts[c].tangent;
    std::cerr << "impacts: below the bound by " << below << ", off it by "
              << off_bound << " (|v| " << v_before.linfty_norm()
              << "), momentum error " << (momentum - impulse).norm() << " of "
              << impulse.norm() << std::endl;
    deallog << "impacts: " << n << " contacts, " << n_approaching
            << " approaching faster than the gap allows, " << n_positive
            << " with a positive impulse" << std::endl;
    check("impacts: normal impulses >= 0, some positive, tangential ones "
          "within the Coulomb cone",
          n_approaching > 0 && non_negative && n_positive > 0 && coulomb);
    check("impacts: relative normal velocity after the impulses >= "
          "-2 max(g,0)/dt - 1e-8 |v|, at the bound where the impulse is "
          "positive",
          below <= tolerance && off_bound <= tolerance);
    check("impacts: the bodies' momentum changes by the sum of the impulses "
          "(1e-12)",
          (momentum - impulse).norm() <= 1e-12 * impulse.norm() &&
            impulse.norm() > 0);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  Log                              log;
  const Step                       all("all candidates");
  all_candidates(all);
  const Step needed("as needed");
  as_needed(needed, all);
  impacts();
}
