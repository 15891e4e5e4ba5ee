#include <mpmcd/body/shape.h>
#include <mpmcd/scene/initial_overlap.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace mpmcd
{
  template <int dim>
  Simulator<dim>::Simulator(const Parameters<dim>  &parameters,
                            const ParameterHandler &prm,
                            const MPI_Comm          mpi_communicator)
    : parameters(parameters)
    , prm(prm)
    , mpi_communicator(mpi_communicator)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
    , timer_stream(std::cout,
                   Utilities::MPI::this_mpi_process(mpi_communicator) == 0 &&
                     parameters.output.timer_summary)
    , grid(mpi_communicator,
           parameters.grid.lower,
           parameters.grid.upper,
           parameters.grid.cell_size)
    , clock(TimeStepper::Settings::from(parameters.time))
    , bodies(parameters, grid, clock, mpi_communicator)
    , walls(parameters)
    , detector(parameters, grid)
    , compliance(parameters, mpi_communicator)
    , postprocessor(parameters, mpi_communicator)
  {
    validate_scene();
    // The partition by weight: each cell weighs what partition_weights says
    // (every cell the same before the first partition).
    grid.get_triangulation().signals.weight.connect(
      [this](const typename Triangulation<dim>::cell_iterator &cell,
             const typename Triangulation<dim>::CellStatus) -> unsigned int {
        return partition_weights.empty() ?
                 1 :
                 partition_weights[grid.cell_index(
                   grid.cell_coordinates(cell->center()))];
      });
    bodies.set_walls(walls);
    bodies.seed();
    balance_load(true);
    bodies.initialize_rigid_bodies();
    // Created last, so that a scene rejected above leaves no timer to
    // report during the unwinding.
    timer = std::make_unique<TimerOutput>(mpi_communicator,
                                          timer_stream,
                                          TimerOutput::never,
                                          TimerOutput::wall_times);
  }



  template <int dim>
  void
  Simulator<dim>::validate_scene() const
  {
    const double h = parameters.grid.cell_size;
    for (unsigned int b = 0; b < parameters.bodies.size(); ++b)
      {
        const auto       &body    = parameters.bodies[b];
        const std::string section = "Bodies/Body " + std::to_string(b);
        const std::unique_ptr<Shape<dim>> shape = body.create_shape();

        const Point<dim> lo = shape->bounding_box_lower();
        const Point<dim> hi = shape->bounding_box_upper();
        for (unsigned int d = 0; d < dim; ++d)
          AssertThrow(lo[d] >= grid.lower_corner()[d] &&
                        hi[d] <= grid.upper_corner()[d],
                      ExcMessage("Body " + std::to_string(b) + " ('" + section +
                                 "') does not lie inside the grid "
                                 "('Grid/Lower corner', 'Grid/Upper "
                                 "corner'): every body must start inside "
                                 "the background grid."));

        for (const auto &wall : parameters.walls)
          {
            double depth = 0;
            for (const auto &p : shape->outline(h / 4))
              depth = std::max(depth, -((p - wall.point) * wall.normal));
            AssertThrow(depth <= 1e-9 * h,
                        ExcMessage(
                          "Body " + std::to_string(b) + " ('" + section +
                          "') overlaps the wall '" + wall.name +
                          "' at the start: its outline lies " +
                          format_number(depth) +
                          " m behind the plane. Move the body or the wall "
                          "('Walls/" +
                          wall.name + "/Point') so that they at most touch."));
          }
        AssertThrow(body.points_per_direction >= 1, ExcInternalError());
      }
    AssertThrow(parameters.bodies.size() > 0,
                ExcMessage("Parameter 'Bodies/Number of bodies' must be at "
                           "least 1."));
    check_initial_overlaps(parameters);
  }



  template <int dim>
  void
  Simulator<dim>::prepare_output()
  {
    const std::string &dir     = parameters.output.directory;
    bool               ok      = true;
    bool               existed = true;
    std::string        why;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::error_code error;
        existed = std::filesystem::exists(dir);
        std::filesystem::create_directories(dir, error);
        if (error)
          {
            ok  = false;
            why = error.message();
          }
      }
    ok = Utilities::MPI::min(ok ? 1 : 0, mpi_communicator) == 1;
    AssertThrow(ok,
                ExcMessage("Parameter 'Output/Directory': cannot use '" + dir +
                           "' as output directory (" + why +
                           "); it must be a writable directory."));
    // The packing file checked (a directory this run created is removed
    // again if it fails), an earlier run's files removed, unless resuming
    // (then the output goes on from the checkpoint's step).
    try
      {
        postprocessor.prepare_directory(clock.step() == 0);
      }
    catch (const ExceptionBase &)
      {
        if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0 && !existed)
          {
            std::error_code ignored;
            std::filesystem::remove(dir, ignored);
          }
        throw;
      }
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::ofstream out(dir + "/parameters.prm");
        prm.print_parameters(out, ParameterHandler::PRM);
        out.close();
        ok = !out.fail();
      }
    ok = Utilities::MPI::min(ok ? 1 : 0, mpi_communicator) == 1;
    AssertThrow(ok,
                ExcMessage("Parameter 'Output/Directory': cannot use '" + dir +
                           "' as output directory (cannot write files "
                           "there); it must be a writable directory."));
  }



  template <int dim>
  void
  Simulator<dim>::run()
  {
    run_steps(parameters.time.adaptive ?
                std::numeric_limits<unsigned int>::max() :
                clock.n_fixed_steps_left());
  }



  template <int dim>
  void
  Simulator<dim>::run_steps(const unsigned int n_steps)
  {
    const auto now       = std::chrono::steady_clock::now();
    last_checkpoint_time = now;
    postprocessor.start_clock(now);
    if (clock.step() == 0)
      {
        prepare_output();
        bodies.transfer_to_grid();
        postprocessor.record_statistics(
          clock, bodies, contacts, walls, counters);
        if (parameters.output.interval > 0)
          postprocessor.write_fields(clock, grid, bodies, contacts);
      }

    const unsigned int last_step =
      n_steps > std::numeric_limits<unsigned int>::max() - clock.step() ?
        std::numeric_limits<unsigned int>::max() :
        clock.step() + n_steps;
    while (clock.step() < last_step)
      {
        clock.begin_step();
        if (parameters.time.adaptive)
          {
            if (clock.at_end())
              break;
            advance_adaptive();
          }
        else
          advance(parameters.time.time_step, 0);
        clock.end_step();
        record_output();
        postprocessor.report_progress(clock.step() == last_step ||
                                        (parameters.time.adaptive &&
                                         clock.at_end()),
                                      clock,
                                      contacts,
                                      counters);
        // Before the checkpoint, so that it holds the partition's weights.
        if (clock.step() % parameters.load_balance.interval == 0)
          balance_load(false);
        if (checkpoint_due())
          write_checkpoint();
      }
    // A run that writes checkpoints ends with one, so that it can be
    // continued to a later end time.
    if ((parameters.checkpoint.interval > 0 ||
         parameters.checkpoint.wall_time_interval > 0) &&
        last_checkpoint_step != clock.step())
      write_checkpoint();
    if (parameters.output.interval > 0 &&
        clock.step() % parameters.output.interval != 0)
      postprocessor.write_fields(clock, grid, bodies, contacts);
    if (!parameters.packing.output_file.empty())
      postprocessor.write_final_packing(clock, bodies, walls);
    pcout << "Output written to " << parameters.output.directory << "/"
          << std::endl;
    if (parameters.output.timer_summary)
      {
        pcout << "Tangent factorisations: " << bodies.n_tangent_factorisations()
              << " in " << clock.step() << " steps" << std::endl;
        pcout << "Threads per rank: " << MultithreadInfo::n_threads()
              << std::endl;
        const unsigned int n_ranks =
          Utilities::MPI::n_mpi_processes(mpi_communicator);
        const double grid_imbalance = load_imbalance();
        if (n_ranks > 1)
          pcout << "Balance over " << n_ranks
                << " ranks (the largest rank's share over the mean): "
                << "the grid's cells + 'Load balance/Point weight' x points "
                << format_number(grid_imbalance)
                << " at the end; the owned bodies' dofs "
                << format_number(bodies.mean_owner_imbalance())
                << " on average, at most "
                << format_number(bodies.max_owner_imbalance()) << std::endl;
        timer->print_summary();
      }
  }



  template <int dim>
  const BodySystem<dim> &
  Simulator<dim>::get_bodies() const
  {
    return bodies;
  }



  template <int dim>
  const ContactSet<dim> &
  Simulator<dim>::get_contact_set() const
  {
    return contacts;
  }



  template <int dim>
  const Statistics &
  Simulator<dim>::get_statistics() const
  {
    return postprocessor.get_statistics();
  }



  template <int dim>
  unsigned long int
  Simulator<dim>::n_tangent_factorisations() const
  {
    return bodies.n_tangent_factorisations();
  }



  template <int dim>
  const Particles::ParticleHandler<dim> &
  Simulator<dim>::get_particle_handler() const
  {
    return bodies.get_particle_handler();
  }



  template <int dim>
  const BackgroundGrid<dim> &
  Simulator<dim>::get_grid() const
  {
    return grid;
  }



  template <int dim>
  unsigned int
  Simulator<dim>::n_bodies() const
  {
    return bodies.n_bodies();
  }



  template <int dim>
  const BodyField<dim> &
  Simulator<dim>::get_body_field(const unsigned int b) const
  {
    return bodies.body(b).field;
  }



  template <int dim>
  unsigned int
  Simulator<dim>::body_owner(const unsigned int b) const
  {
    return bodies.body(b).owner;
  }



  template <int dim>
  const Outline<dim> &
  Simulator<dim>::get_outline(const unsigned int b) const
  {
    return bodies.body(b).outline;
  }



  template <int dim>
  const std::vector<ContactPoint<dim>> &
  Simulator<dim>::get_contacts() const
  {
    return contacts.points();
  }



  template <int dim>
  const Vector<double> &
  Simulator<dim>::get_contact_forces() const
  {
    return contacts.forces();
  }



  template <int dim>
  const Vector<double> &
  Simulator<dim>::get_contact_impulses() const
  {
    return contacts.impulses();
  }



  template <int dim>
  const NewtonMonitor &
  Simulator<dim>::get_newton_monitor() const
  {
    return monitor;
  }



  template <int dim>
  const ContactProblem<dim> &
  Simulator<dim>::get_contact_problem() const
  {
    return contacts.problem();
  }



  template <int dim>
  std::vector<Vector<double>>
  Simulator<dim>::velocity_response(const std::vector<Vector<double>> &f) const
  {
    return bodies.velocity_response(f);
  }



  template class Simulator<2>;
  template class Simulator<3>;
} // namespace mpmcd
