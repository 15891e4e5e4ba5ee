// BodySystem without a Simulator: a BackgroundGrid, a TimeStepper and the
// BodySystem of a scene with a deformable (linear elastic) and a rigid disk
// apart from each other, built from the parameters; one step of free
// flight under gravity without contacts, Newton's method as in
// source/simulator/newton.cc without the contact parts:
//  * transfer_to_grid(): each body's nodal mass sums to its points' mass,
//    the same in every component and positive, and its nodal momentum is
//    its points' momentum (1e-12 relative);
//  * Newton's method without contacts converges (the increment of the
//    second iteration is round-off: the motion is rigid);
//  * velocity_response() of unit nodal forces at the converged iterate is
//    symmetric, f1 . r(f2) = f2 . r(f1) (1e-10 relative), and positive,
//    f . r(f) > 0, for both bodies; for the rigid body it is the exact
//    2/dt dt^2/4 (1/m + r_y^2/I) of a unit x-force at a node (1e-12);
//  * transfer_to_points(): every body's centre of mass moved by
//    v dt + g dt^2/2 (1e-9 of it; its gravity part g dt^2/2 to 1e-6) and
//    its velocity changed by g dt (1e-9 of g dt), every point's velocity is
//    v0 + g dt (1e-9 |v0|); the mass is unchanged.
// The same on 2 ranks (the nodal fields are replicated, the point sums over
// the ranks).

#include <mpmcd/body/body_system.h>
#include <mpmcd/body/point_properties.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/newton_monitor.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "component_tests.h"

using namespace dealii;
using component_tests::check;
using component_tests::relative_difference;

namespace
{
  constexpr int dim = 2;
  using P           = mpmcd::PointProperty<dim>;

  const char *scene = R"(
subsection Time
  set Time step = 1e-5
  set End time  = 1e-5
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 2e-3, 2e-3
end
subsection Physics
  set Gravity = 0, -9.81
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Shape    = disk
    set Center   = 0.62e-3, 1.03e-3
    set Radius   = 3e-4
    set Velocity = 0.3, -0.2
    subsection Linear elastic
      set Young's modulus = 1e7
    end
  end
  subsection Body 1
    set Shape    = disk
    set Center   = 1.41e-3, 0.98e-3
    set Radius   = 2.6e-4
    set Velocity = -0.1, 0.25
    set Density  = 2500
    set Rigid    = true
  end
end
subsection Output
  set Interval = 0
end
)";

  // The positions of all points (all ranks), by particle id.
  std::map<types::particle_index, Point<dim>>
  all_positions(const Particles::ParticleHandler<dim> &handler)
  {
    std::vector<std::pair<types::particle_index, Point<dim>>> mine;
    for (const auto &particle : handler)
      mine.emplace_back(particle.get_id(), particle.get_location());
    std::map<types::particle_index, Point<dim>> all;
    for (const auto &from_rank :
         Utilities::MPI::all_gather(MPI_COMM_WORLD, mine))
      for (const auto &entry : from_rank)
        all.insert(entry);
    return all;
  }

  // The mass-weighted mean displacement of body @p body's points since
  // @p old (all ranks), and whether every point was found there.
  Tensor<1, dim>
  mean_displacement(const Particles::ParticleHandler<dim>             &handler,
                    const unsigned int                                 body,
                    const std::map<types::particle_index, Point<dim>> &old,
                    bool                                              &found)
  {
    std::vector<double> s(dim + 2, 0.);
    for (const auto &particle : handler)
      {
        const auto props = particle.get_properties();
        if (static_cast<unsigned int>(props[P::body_id]) != body)
          continue;
        const auto it = old.find(particle.get_id());
        if (it == old.end())
          {
            s[dim + 1] += 1;
            continue;
          }
        s[dim] += props[P::mass];
        for (unsigned int d = 0; d < dim; ++d)
          s[d] += props[P::mass] * (particle.get_location()[d] - it->second[d]);
      }
    Utilities::MPI::sum(ArrayView<const double>(s.data(), s.size()),
                        MPI_COMM_WORLD,
                        ArrayView<double>(s.data(), s.size()));
    found = s[dim + 1] == 0;
    Tensor<1, dim> r;
    for (unsigned int d = 0; d < dim; ++d)
      r[d] = s[d] / s[dim];
    return r;
  }

  // The largest deviation of body @p body's point velocities from @p v.
  double
  velocity_deviation(const Particles::ParticleHandler<dim> &handler,
                     const unsigned int                     body,
                     const Tensor<1, dim>                  &v)
  {
    double deviation = 0;
    for (const auto &particle : handler)
      {
        const auto props = particle.get_properties();
        if (static_cast<unsigned int>(props[P::body_id]) != body)
          continue;
        Tensor<1, dim> vp;
        for (unsigned int d = 0; d < dim; ++d)
          vp[d] = props[P::velocity + d];
        deviation = std::max(deviation, (vp - v).norm());
      }
    return Utilities::MPI::max(deviation, MPI_COMM_WORLD);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  component_tests::Log             log;

  ParameterHandler       prm;
  mpmcd::Parameters<dim> parameters;
  component_tests::read_scene<dim>(scene, prm, parameters);

  // The components, as the Simulator's constructor makes them.
  mpmcd::BackgroundGrid<dim> grid(MPI_COMM_WORLD,
                                  parameters.grid.lower,
                                  parameters.grid.upper,
                                  parameters.grid.cell_size);
  mpmcd::TimeStepper clock(mpmcd::TimeStepper::Settings::from(parameters.time));
  mpmcd::BodySystem<dim> bodies(parameters, grid, clock, MPI_COMM_WORLD);
  bodies.seed();
  bodies.initialize_rigid_bodies();
  const unsigned int   nb = bodies.n_bodies();
  const double         dt = parameters.time.time_step;
  const Tensor<1, dim> g  = parameters.physics.gravity;

  deallog << "bodies: " << nb
          << ", points: " << bodies.get_particle_handler().n_global_particles()
          << ", body 1 rigid: " << parameters.bodies[1].rigid << std::endl;
  check("two bodies, the initial points counted",
        nb == 2 && bodies.n_initial_points() ==
                     bodies.get_particle_handler().n_global_particles());

  std::vector<component_tests::PointSums<dim>> before(nb);
  for (unsigned int b = 0; b < nb; ++b)
    before[b] = component_tests::point_sums(bodies.get_particle_handler(), b);
  const auto x0 = all_positions(bodies.get_particle_handler());

  // 1. The transfer to the grid.
  clock.begin_step();
  clock.begin_attempt(dt);
  bodies.transfer_to_grid();
  unsigned int n_dofs = 0;
  for (unsigned int b = 0; b < nb; ++b)
    {
      const mpmcd::BodyField<dim> &field = bodies.body(b).field;
      double                       mass  = 0;
      Tensor<1, dim>               momentum;
      bool components_equal = true, positive = field.dofs.n_nodes() > 0;
      for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
        {
          mass += field.mass[k * dim];
          positive = positive && field.mass[k * dim] > 0;
          for (unsigned int d = 0; d < dim; ++d)
            {
              components_equal = components_equal &&
                                 field.mass[k * dim + d] == field.mass[k * dim];
              momentum[d] +=
                field.mass[k * dim + d] * field.velocity[k * dim + d];
            }
        }
      n_dofs += field.dofs.n_dofs();
      std::cout << "body " << b << ": owner " << bodies.body(b).owner
                << ", split over ranks " << bodies.body(b).split << std::endl;
      deallog << "body " << b << ": nodes " << field.dofs.n_nodes() << ", mass "
              << before[b].mass << " kg/m" << std::endl;
      check("body " + std::to_string(b) +
              ": nodal mass = the points' mass (1e-12 relative), the same in "
              "every component, positive",
            relative_difference(mass, before[b].mass) < 1e-12 &&
              components_equal && positive);
      check("body " + std::to_string(b) +
              ": nodal momentum = the points' momentum (1e-12 relative)",
            (momentum - before[b].momentum).norm() <
              1e-12 * before[b].momentum.norm());
    }
  check("n_dofs() = the sum of the bodies' dofs", bodies.n_dofs() == n_dofs);

  // 4. Newton's method without contacts (source/simulator/newton.cc).
  const mpmcd::ContactSet<dim> no_contacts;
  mpmcd::NewtonMonitor         monitor;
  monitor.reset(parameters.solver.displacement_tolerance,
                parameters.solver.energy_tolerance);
  bodies.predict();
  std::vector<Vector<double>> free_increment(nb), increment(nb);
  bool                        converged    = false;
  unsigned int                n_iterations = 0;
  for (unsigned int k = 1; k <= parameters.solver.max_newton_iterations; ++k)
    {
      bodies.select_tangents_to_renew(k);
      bodies.assemble_residual();
      bodies.assemble_and_factorise();
      bodies.solve_free(free_increment);
      bodies.set_contact_forces(no_contacts, true);
      const auto norms = bodies.correct(free_increment, true, increment);
      n_iterations     = k;
      if (monitor.add_iteration(std::sqrt(norms.increment_square),
                                std::sqrt(norms.displacement_square),
                                norms.energy,
                                true))
        {
          converged = true;
          break;
        }
    }
  deallog << "Newton iterations: " << n_iterations << std::endl;
  check("Newton's method converges, in at most 3 iterations",
        converged && n_iterations <= 3);

  // The velocity response of unit nodal forces, at the converged iterate.
  for (unsigned int b = 0; b < nb; ++b)
    {
      const mpmcd::BodyField<dim> &field = bodies.body(b).field;
      const unsigned int           n     = field.dofs.n_dofs();
      // Two dofs well inside the body: x at a node near the middle, y at
      // a node a few further on.
      const unsigned int          i = (n / 2 / dim) * dim, j = i + 3 * dim + 1;
      std::vector<Vector<double>> f1(nb), f2(nb);
      for (unsigned int c = 0; c < nb; ++c)
        {
          f1[c].reinit(bodies.body(c).field.dofs.n_dofs());
          f2[c].reinit(bodies.body(c).field.dofs.n_dofs());
        }
      f1[b][i]        = 1;
      f2[b][j]        = 1;
      const auto   r1 = bodies.velocity_response(f1);
      const auto   r2 = bodies.velocity_response(f2);
      const double a = f1[b] * r2[b], c = f2[b] * r1[b];
      const double s1 = f1[b] * r1[b], s2 = f2[b] * r2[b];
      check("body " + std::to_string(b) +
              ": velocity response symmetric (1e-10 relative)",
            std::abs(a - c) <= 1e-10 * std::max(std::abs(a), std::abs(c)) &&
              std::abs(a) > 0);
      check("body " + std::to_string(b) + ": f . r(f) > 0", s1 > 0 && s2 > 0);
      bool others_zero = true;
      for (unsigned int o = 0; o < nb; ++o)
        if (o != b)
          others_zero = others_zero && r1[o].linfty_norm() == 0;
      check("body " + std::to_string(b) + ": a force on it moves no other body",
            others_zero);
      if (parameters.bodies[b].rigid)
        {
          const auto          &state = bodies.body(b).rigid_state;
          const Tensor<1, dim> r =
            grid.node_location(field.dofs.global_node(i / dim)) - state.center;
          const double expected =
            2 / dt * dt * dt / 4 *
            (1 / state.mass + r[1] * r[1] / state.inertia[0][0]);
          check("rigid body: r(f) . f = dt/2 (1/m + r_y^2/I) for a unit "
                "x-force (1e-12 relative)",
                relative_difference(s1, expected) < 1e-12);
        }
    }

  // The outline markers' moves of the converged iterate, as solve_newton()
  // ends (transfer_to_points() applies them).
  const auto [marker_body, marker_move] = bodies.compute_marker_moves();
  (void)marker_body;
  check("the outline markers move by less than a cell",
        marker_move < parameters.grid.cell_size);

  // 5. The transfer to the points.
  bodies.transfer_to_points();
  clock.complete_attempt();
  clock.end_step();
  for (unsigned int b = 0; b < nb; ++b)
    {
      const auto after =
        component_tests::point_sums(bodies.get_particle_handler(), b);
      bool                 found = false;
      const Tensor<1, dim> moved =
        mean_displacement(bodies.get_particle_handler(), b, x0, found);
      const Tensor<1, dim> v0       = before[b].velocity();
      const Tensor<1, dim> expected = v0 * dt + 0.5 * g * dt * dt;
      const Tensor<1, dim> fall     = moved - v0 * dt;
      const Tensor<1, dim> dv       = after.velocity() - v0;
      const std::string    name     = "body " + std::to_string(b);
      // The measured deviations, on stdout (not compared).
      std::cout << name << ": centre "
                << (moved - expected).norm() / expected.norm() << ", fall "
                << (fall - 0.5 * g * dt * dt).norm() /
                     (0.5 * g.norm() * dt * dt)
                << ", velocity " << (dv - g * dt).norm() / (g.norm() * dt)
                << std::endl;
      check(name + ": every point found, the mass unchanged (1e-14)",
            found && relative_difference(after.mass, before[b].mass) < 1e-14);
      check(name + ": centre of mass moved by v dt + g dt^2/2 (1e-9 of it)",
            (moved - expected).norm() < 1e-9 * expected.norm());
      check(name + ": of which g dt^2/2 by gravity (1e-6 of it)",
            (fall - 0.5 * g * dt * dt).norm() <
              1e-6 * 0.5 * g.norm() * dt * dt);
      check(name + ": velocity changed by g dt (1e-9 of it)",
            (dv - g * dt).norm() < 1e-9 * g.norm() * dt);
      check(name + ": every point has v = v0 + g dt (1e-9 |v0|)",
            velocity_deviation(bodies.get_particle_handler(), b, v0 + g * dt) <
              1e-9 * v0.norm());
    }
  check("the clock advanced to t = dt, step 1",
        clock.time() == dt && clock.step() == 1);
}
