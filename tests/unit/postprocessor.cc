// Postprocessor without a Simulator: the components of a small scene (a
// BackgroundGrid, a TimeStepper, a BodySystem with two disks, Walls, an
// empty ContactSet) built from the parameters; record_statistics() before
// the first step and after one step of free fall (Newton's method without
// contacts, as in tests/unit/body_system.cc):
//  * two rows; the step, time and dt columns (0, 0, dt and 1, dt, dt), the
//    Newton iterations of the StepCounters after the step (0 before);
//  * kinetic_energy = sum 1/2 m v^2 of the points (1e-12 relative) in both
//    rows, dofs = BodySystem::n_dofs(), contact_candidates = 0;
//  * per body: body_k_mass, body_k_cx, cy, vx, vy from the points' sums
//    (1e-12 relative), body_k_omega = 0 (1e-12 of v/R);
//  * the wall columns of the scene's wall: zero force, its min_distance
//    the points' smallest distance to it;
//  * energy_excess: the kinetic energy gained equals the work of gravity
//    (trapezoidal rule), to 1e-9 of the energy;
//  * statistics.csv in the output directory (below the run directory):
//    its header has the columns of the statistics, then one line per row.
// The same on 2 ranks (the sums over the points over the ranks).

#include <mpmcd/body/body_system.h>
#include <mpmcd/body/point_properties.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/output/postprocessor.h>
#include <mpmcd/output/statistics.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/newton_monitor.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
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
  set Cell size    = 1e-4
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
    set Center   = 0.6e-3, 1.0e-3
    set Radius   = 3e-4
    set Velocity = 0.3, -0.2
    subsection Linear elastic
      set Young's modulus = 1e7
    end
  end
  subsection Body 1
    set Shape    = disk
    set Center   = 1.4e-3, 1.1e-3
    set Radius   = 2.5e-4
    set Velocity = -0.1, 0.25
    subsection Linear elastic
      set Young's modulus = 1e7
    end
  end
end
subsection Walls
  set Names = floor
  subsection floor
    set Point  = 0, 1e-4
    set Normal = 0, 1
  end
end
subsection Output
  set Interval = 0
end
)";

  // The smallest distance of a point to the plane through @p x with
  // normal @p n (all ranks).
  double
  smallest_distance(const Particles::ParticleHandler<dim> &handler,
                    const Point<dim>                      &x,
                    const Tensor<1, dim>                  &n)
  {
    double d = std::numeric_limits<double>::max();
    for (const auto &particle : handler)
      d = std::min(d, (particle.get_location() - x) * n);
    return Utilities::MPI::min(d, MPI_COMM_WORLD);
  }

  // One step of free flight without contacts: Newton's method as in
  // source/simulator/newton.cc without its contact parts; returns the
  // number of iterations (0: not converged).
  unsigned int
  free_step(mpmcd::BodySystem<dim>       &bodies,
            mpmcd::TimeStepper           &clock,
            const mpmcd::Parameters<dim> &parameters)
  {
    const mpmcd::ContactSet<dim> no_contacts;
    const unsigned int           nb = bodies.n_bodies();
    clock.begin_step();
    clock.begin_attempt(parameters.time.time_step);
    bodies.transfer_to_grid();
    mpmcd::NewtonMonitor monitor;
    monitor.reset(parameters.solver.displacement_tolerance,
                  parameters.solver.energy_tolerance);
    bodies.predict();
    std::vector<Vector<double>> free_increment(nb), increment(nb);
    unsigned int                iterations = 0;
    for (unsigned int k = 1; k <= parameters.solver.max_newton_iterations; ++k)
      {
        bodies.select_tangents_to_renew(k);
        bodies.assemble_residual();
        bodies.assemble_and_factorise();
        bodies.solve_free(free_increment);
        bodies.set_contact_forces(no_contacts, true);
        const auto norms = bodies.correct(free_increment, true, increment);
        if (monitor.add_iteration(std::sqrt(norms.increment_square),
                                  std::sqrt(norms.displacement_square),
                                  norms.energy,
                                  true))
          {
            iterations = k;
            break;
          }
      }
    // As solve_newton() ends: the outline markers' moves, which
    // transfer_to_points() applies.
    bodies.compute_marker_moves();
    bodies.transfer_to_points();
    clock.complete_attempt();
    clock.end_step();
    return iterations;
  }

  // Check row @p row of @p stats against the state of @p bodies.
  void
  check_row(const mpmcd::Statistics      &stats,
            const unsigned int            row,
            const mpmcd::BodySystem<dim> &bodies,
            const mpmcd::Walls<dim>      &walls,
            const mpmcd::Parameters<dim> &parameters)
  {
    const std::string in_row = " (row " + std::to_string(row) + ")";
    const auto all = component_tests::point_sums(bodies.get_particle_handler());
    deallog << "row " << row << ": kinetic energy "
            << stats.get("kinetic_energy", row) << " J/m, dofs "
            << stats.get("dofs", row) << std::endl;
    check("kinetic_energy = sum 1/2 m v^2 of the points (1e-12)" + in_row,
          relative_difference(stats.get("kinetic_energy", row),
                              all.kinetic_energy) < 1e-12);
    check("dofs = BodySystem::n_dofs(), no contact candidates" + in_row,
          stats.get("dofs", row) == bodies.n_dofs() &&
            stats.get("contact_candidates", row) == 0);
    bool per_body = true, spin = true;
    for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
      {
        const auto s =
          component_tests::point_sums(bodies.get_particle_handler(), b);
        const std::string p = "body_" + std::to_string(b) + "_";
        per_body =
          per_body &&
          relative_difference(stats.get(p + "mass", row), s.mass) < 1e-12 &&
          relative_difference(stats.get(p + "cx", row), s.center()[0]) <
            1e-12 &&
          relative_difference(stats.get(p + "cy", row), s.center()[1]) <
            1e-12 &&
          relative_difference(stats.get(p + "vx", row), s.velocity()[0]) <
            1e-12 &&
          relative_difference(stats.get(p + "vy", row), s.velocity()[1]) <
            1e-12;
        spin =
          spin && std::abs(stats.get(p + "omega", row)) <
                    1e-12 * s.velocity().norm() / parameters.bodies[b].radius;
      }
    check("body_k_mass, cx, cy, vx, vy = the points' sums (1e-12)" + in_row,
          per_body);
    check("body_k_omega = 0 (1e-12 v/R)" + in_row, spin);
    const double d = smallest_distance(bodies.get_particle_handler(),
                                       walls.state(0).point,
                                       parameters.walls[0].normal);
    check("wall_floor: no force, min_distance = the points' (1e-12)" + in_row,
          stats.get("wall_floor_fx", row) == 0 &&
            stats.get("wall_floor_fy", row) == 0 &&
            relative_difference(stats.get("wall_floor_min_distance", row), d) <
              1e-12);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  component_tests::Log             log;

  ParameterHandler       prm;
  mpmcd::Parameters<dim> parameters;
  component_tests::read_scene<dim>(scene, prm, parameters, "run/output");
  // The Simulator creates the output directory (prepare_output()), the
  // Postprocessor only writes into it.
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::filesystem::create_directories(parameters.output.directory);
  MPI_Barrier(MPI_COMM_WORLD);

  mpmcd::BackgroundGrid<dim> grid(MPI_COMM_WORLD,
                                  parameters.grid.lower,
                                  parameters.grid.upper,
                                  parameters.grid.cell_size);
  mpmcd::TimeStepper clock(mpmcd::TimeStepper::Settings::from(parameters.time));
  mpmcd::BodySystem<dim> bodies(parameters, grid, clock, MPI_COMM_WORLD);
  bodies.seed();
  bodies.initialize_rigid_bodies();
  const mpmcd::Walls<dim>      walls(parameters);
  const mpmcd::ContactSet<dim> contacts;
  mpmcd::Postprocessor<dim>    postprocessor(parameters, MPI_COMM_WORLD);
  mpmcd::StepCounters          counters;
  const double                 dt = parameters.time.time_step;

  // Before the first step, as Simulator::run_steps() does.
  bodies.transfer_to_grid();
  counters.newton_iterations = 7; // not recorded at step 0
  postprocessor.record_statistics(clock, bodies, contacts, walls, counters);
  check_row(postprocessor.get_statistics(), 0, bodies, walls, parameters);

  const unsigned int iterations = free_step(bodies, clock, parameters);
  check("the step converges", iterations > 0);
  counters.newton_iterations      = iterations;
  counters.max_point_displacement = 1.5e-6;
  postprocessor.record_statistics(clock, bodies, contacts, walls, counters);
  check_row(postprocessor.get_statistics(), 1, bodies, walls, parameters);

  const mpmcd::Statistics &stats = postprocessor.get_statistics();
  deallog << "rows: " << stats.n_rows() << std::endl;
  check("two rows", stats.n_rows() == 2);
  check("row 0: step 0, time 0, dt, no Newton iterations nor displacement",
        stats.get("step", 0) == 0 && stats.get("time", 0) == 0 &&
          stats.get("dt", 0) == dt && stats.get("newton_iterations", 0) == 0 &&
          stats.get("max_point_displacement", 0) == 0);
  check("row 1: step 1, time dt, dt, the counters' Newton iterations and "
        "displacement",
        stats.get("step", 1) == 1 && stats.get("time", 1) == dt &&
          stats.get("dt", 1) == dt &&
          stats.get("newton_iterations", 1) == iterations &&
          stats.get("max_point_displacement", 1) == 1.5e-6 &&
          stats.get("substeps", 1) == 1 && stats.get("time_step_cuts", 1) == 0);
  check("the kinetic energy changed in the step",
        stats.get("kinetic_energy", 1) != stats.get("kinetic_energy", 0));
  check("energy gained = work of gravity (energy_excess < 1e-9)",
        std::abs(stats.get("energy_excess", 1)) < 1e-9 &&
          stats.get("energy_excess", 0) == 0);

  // statistics.csv.
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    {
      std::ifstream in(parameters.output.directory + "/statistics.csv");
      std::vector<std::string> lines;
      for (std::string line; std::getline(in, line);)
        lines.push_back(line);
      std::ostringstream header;
      stats.write_header(header);
      std::ostringstream row_1;
      stats.write_row(row_1, 1);
      check("statistics.csv: the header and two rows",
            lines.size() == 3 && lines[0] + "\n" == header.str() &&
              lines[2] + "\n" == row_1.str());
      deallog << "columns: " << stats.column_names().size() << std::endl;
    }
}
