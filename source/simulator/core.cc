#include <mpmcd/body/shape.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>

#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/grid/grid_tools.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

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
                     parameters.timer_summary)
    , grid(mpi_communicator,
           parameters.grid_lower,
           parameters.grid_upper,
           parameters.cell_size)
    , particle_handler(grid.get_triangulation(),
                       grid.get_mapping(),
                       PointProperty<dim>::n_properties)
    , time(0)
    , dt(parameters.time_step)
    , step(0)
    , newton_iterations(0)
    , contact_sweeps(0)
    , newton_halvings(0)
    , n_substeps(0)
    , n_time_step_cuts(0)
    , max_point_displacement(0)
    , next_time_step(parameters.time_step)
    , output_index(0)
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
    seed_bodies();
    balance_load(true);
    initialize_rigid_bodies();
    for (const auto &wall : parameters.walls)
      wall_states.push_back({wall.point,
                             wall.control == "stress" ?
                               wall.max_speed * wall.normal :
                               wall.velocity});
    initial_box_height = parameters.box_walls.empty() ? 0. : box_height();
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
    const double h = parameters.cell_size;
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
  }



  template <int dim>
  void
  Simulator<dim>::seed_bodies()
  {
    using P        = PointProperty<dim>;
    const double h = parameters.cell_size;

    std::vector<Point<dim>>          positions;
    std::vector<std::vector<double>> properties;

    outlines.resize(parameters.bodies.size());
    for (unsigned int b = 0; b < parameters.bodies.size(); ++b)
      {
        const auto                       &body  = parameters.bodies[b];
        const std::unique_ptr<Shape<dim>> shape = body.create_shape();

        const auto seeds = seed_points(*shape,
                                       grid.lower_corner(),
                                       h,
                                       body.points_per_direction);
        // The centre of the seeds, for the initial rotation.
        Point<dim> center;
        double     volume = 0;
        for (const auto &seed : seeds)
          {
            center += seed.volume * seed.location;
            volume += seed.volume;
          }
        if (volume > 0)
          center /= volume;
        for (const auto &seed : seeds)
          {
            std::vector<double> prop(P::n_properties, 0.);
            prop[P::mass]           = body.density * seed.volume;
            prop[P::volume]         = seed.volume;
            prop[P::initial_volume] = seed.volume;
            prop[P::body_id]        = b;
            for (unsigned int d = 0; d < dim; ++d)
              {
                prop[P::velocity + d] = body.velocity[d];
                if (dim == 2)
                  prop[P::velocity + d] +=
                    body.angular_velocity * (d == 0 ?
                                               -(seed.location[1] - center[1]) :
                                               seed.location[0] - center[0]);
                // The initial acceleration of the stress-free state, so that
                // the trapezoidal rule starts consistently.
                prop[P::acceleration + d] = parameters.gravity_at(0)[d];
                prop[P::deformation_gradient + d * dim + d] = 1;
              }
            positions.push_back(seed.location);
            properties.push_back(prop);
          }
        outlines[b].reinit(shape->outline(parameters.outline_spacing * h));
        if (parameters.outline_motion == "points" && !body.rigid &&
            !seeds.empty())
          {
            // Every rank has every seed: the nearest one needs no
            // communication. The ids are the indices in 'positions'.
            const std::size_t first = positions.size() - seeds.size();
            std::vector<types::particle_index> ids;
            std::vector<Tensor<1, dim>>        offsets;
            for (const auto &marker : outlines[b].markers())
              {
                std::size_t best = first;
                for (std::size_t i = first; i < positions.size(); ++i)
                  if (positions[i].distance_square(marker) <
                      positions[best].distance_square(marker))
                    best = i;
                ids.push_back(best);
                offsets.push_back(marker - positions[best]);
              }
            outlines[b].set_anchors(ids, offsets);
          }
      }

    // Every rank seeds every body the same way and inserts the points that
    // lie in its own cells.
    std::vector<types::particle_index> ids(positions.size());
    std::vector<double>                flat;
    flat.reserve(positions.size() * P::n_properties);
    for (unsigned int i = 0; i < positions.size(); ++i)
      {
        ids[i] = i;
        flat.insert(flat.end(), properties[i].begin(), properties[i].end());
      }
    insert_points(positions, ids, flat);
    n_initial_particles = particle_handler.n_global_particles();
    AssertThrow(n_initial_particles > 0,
                ExcMessage("The bodies have no material points: is 'Grid/"
                           "Cell size' larger than the bodies?"));
  }



  template <int dim>
  void
  Simulator<dim>::insert_points(const std::vector<Point<dim>> &positions,
                                const std::vector<types::particle_index> &ids,
                                const std::vector<double> &properties)
  {
    const unsigned int n_properties = PointProperty<dim>::n_properties;
    AssertDimension(ids.size(), positions.size());
    AssertDimension(properties.size(), positions.size() * n_properties);
    // The owner of a point is found arithmetically on the uniform grid.
    std::map<std::uint64_t, typename Triangulation<dim>::active_cell_iterator>
      owned_cells;
    for (const auto &cell : grid.get_triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        owned_cells.emplace(
          grid.cell_index(grid.cell_coordinates(cell->center())), cell);
    for (unsigned int i = 0; i < positions.size(); ++i)
      {
        const auto it = owned_cells.find(
          grid.cell_index(grid.cell_coordinates(positions[i])));
        if (it == owned_cells.end())
          continue;
        const Point<dim> reference =
          grid.get_mapping().transform_real_to_unit_cell(it->second,
                                                         positions[i]);
        particle_handler.insert_particle(
          positions[i],
          reference,
          ids[i],
          it->second,
          ArrayView<const double>(properties.data() + i * n_properties,
                                  n_properties));
      }
    particle_handler.update_cached_numbers();
  }



  template <int dim>
  void
  Simulator<dim>::prepare_output()
  {
    const std::string &dir = parameters.output_directory;
    bool               ok  = true;
    std::string        why;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::error_code error;
        std::filesystem::create_directories(dir, error);
        if (error)
          {
            ok  = false;
            why = error.message();
          }
        else
          {
            std::ofstream out(dir + "/parameters.prm");
            prm.print_parameters(out, ParameterHandler::PRM);
            if (!out.good())
              {
                ok  = false;
                why = "cannot write files there";
              }
          }
      }
    ok = Utilities::MPI::min(ok ? 1 : 0, mpi_communicator) == 1;
    AssertThrow(ok,
                ExcMessage("Parameter 'Output/Directory': cannot use '" + dir +
                           "' as output directory (" + why +
                           "); it must be a writable directory."));
  }



  template <int dim>
  void
  Simulator<dim>::run()
  {
    if (parameters.adaptive_time_step)
      run_steps(std::numeric_limits<unsigned int>::max());
    else
      {
        // A resumed run goes on from its step to the same total.
        const unsigned int total = static_cast<unsigned int>(
          std::ceil(parameters.end_time / parameters.time_step - 1e-9));
        run_steps(total > step ? total - step : 0);
      }
  }



  template <int dim>
  void
  Simulator<dim>::attempt_step(const double step_size)
  {
    dt = step_size;
    {
      TimerOutput::Scope t(*timer, "1 transfer to grid");
      setup_body_dofs();
      compute_point_cache();
      particles_to_grid();
    }
    {
      TimerOutput::Scope t(*timer, "2 contact detection");
      find_contacts();
    }
    solve_time_step();
  }



  template <int dim>
  void
  Simulator<dim>::complete_step()
  {
    try
      {
        TimerOutput::Scope t(*timer, "5 transfer to points");
        grid_to_particles();
      }
    catch (const ExceptionBase &e)
      {
        const std::string what = error_message(e);
        AssertThrow(false,
                    ExcMessage(
                      what.rfind("Numerical failure", 0) == 0 ?
                        what :
                        failure_message(0, "moving the points: " + what)));
      }
    time += dt;
    move_walls();
    ++n_substeps;
  }



  template <int dim>
  void
  Simulator<dim>::advance(const double step_size, const unsigned int level)
  {
    const auto saved_rigid_states = rigid_states;
    try
      {
        attempt_step(step_size);
      }
    catch (const ExceptionBase &e)
      {
        // Nothing of the points has changed yet: redo the step in halves.
        if (level >= parameters.max_step_halvings)
          throw;
        rigid_states = saved_rigid_states;
        advance(step_size / 2, level + 1);
        advance(step_size / 2, level + 1);
        return;
      }
    complete_step();
  }



  template <int dim>
  void
  Simulator<dim>::advance_adaptive()
  {
    const double remaining = parameters.end_time - time;
    double       size      = std::min(next_time_step, remaining);
    // No sliver of a step at the end: stretch the last one a little.
    if (remaining - size < 0.1 * size)
      size = remaining;
    const double limit = parameters.displacement_limit * grid.cell_size();
    const auto   saved_rigid_states = rigid_states;
    n_time_step_cuts                = 0;
    double moved                    = 0;
    // The displacement of the last attempt rejected for the limit; whether
    // the accepted step exceeds the limit whatever its size.
    double rejected_moved   = 0;
    bool   beyond_the_limit = false;
    while (true)
      {
        std::string why, full_message;
        double      factor = parameters.time_step_cut;
        try
          {
            attempt_step(size);
            moved = limit > 0 ? max_point_displacement : 0;
            // A displacement that does not shrink with the step is not the
            // motion over the step but a correction (a gap closed at once,
            // see 'Contact/Gap rule'): no smaller step would remove it.
            beyond_the_limit = moved > limit && rejected_moved > 0 &&
                               moved > 0.75 * rejected_moved;
            if (beyond_the_limit)
              pcout << "Step " << step + 1 << " (t = " << format_number(time)
                    << " s): a material point moved "
                    << format_number(moved / grid.cell_size())
                    << " cells whatever the step size (a contact "
                       "correction); accepted above 'Time/Displacement "
                       "limit'."
                    << std::endl;
            else if (moved > limit)
              {
                rejected_moved = moved;
                why            = "a material point moved " +
                      format_number(moved / grid.cell_size()) +
                      " cells, more than 'Time/Displacement limit' = " +
                      format_number(parameters.displacement_limit);
                full_message = why;
                factor       = std::max(0.1, 0.9 * limit / moved);
              }
          }
        catch (const ExceptionBase &e)
          {
            // For the log: the failure without this step's prefix and
            // without the residual history.
            full_message         = error_message(e);
            const std::string at = failure_message(0, "");
            why                  = full_message;
            if (why.rfind(at.substr(0, at.size() - 2), 0) == 0)
              why = why.substr(at.size() - 2);
            if (why.rfind(": ", 0) == 0 || why.rfind(", ", 0) == 0)
              why = why.substr(2);
            why = why.substr(0, why.find(" Residual history:"));
          }
        if (why.empty())
          break;

        const double smaller = factor * size;
        AssertThrow(smaller >= parameters.minimum_time_step,
                    ExcMessage(
                      "Numerical failure in step " + std::to_string(step + 1) +
                      " (t = " + format_number(time) +
                      " s): the time step would have to be cut to " +
                      format_number(smaller) +
                      " s, below 'Time/Minimum time step' = " +
                      format_number(parameters.minimum_time_step) +
                      " s. The last failure, at dt = " + format_number(size) +
                      " s:\n" + full_message));
        pcout << "Step " << step + 1 << " (t = " << format_number(time)
              << " s): time step cut from " << format_number(size) << " to "
              << format_number(smaller) << " s: " << why << std::endl;
        rigid_states = saved_rigid_states;
        ++n_time_step_cuts;
        size = smaller;
      }
    complete_step();

    double next = size;
    if (n_time_step_cuts == 0 &&
        newton_iterations <= parameters.easy_newton_iterations)
      next *= parameters.time_step_growth;
    // The displacement grows with the step: keep the next one below the
    // limit.
    if (limit > 0 && moved > 0 && !beyond_the_limit)
      next = std::min(next, size * 0.9 * limit / moved);
    if (parameters.maximum_time_step > 0)
      next = std::min(next, parameters.maximum_time_step);
    next_time_step = std::max(next, parameters.minimum_time_step);
  }



  template <int dim>
  bool
  Simulator<dim>::steps_may_be_redone() const
  {
    return parameters.adaptive_time_step || parameters.max_step_halvings > 0;
  }



  template <int dim>
  std::string
  Simulator<dim>::failure_message(const unsigned int iteration,
                                  const std::string &what) const
  {
    return "Numerical failure in step " + std::to_string(step + 1) +
           " (t = " + format_number(time) + " s to " +
           format_number(time + dt) + " s)" +
           (iteration > 0 ? ", Newton iteration " + std::to_string(iteration) :
                            std::string()) +
           ": " + what;
  }



  template <int dim>
  void
  Simulator<dim>::run_steps(const unsigned int n_steps)
  {
    start_wall_time = last_progress = last_checkpoint_time =
      std::chrono::steady_clock::now();
    if (step == 0)
      {
        prepare_output();
        setup_body_dofs();
        compute_point_cache();
        particles_to_grid();
        record_statistics();
        if (parameters.output_interval > 0)
          write_fields();
      }

    const unsigned int last_step =
      n_steps > std::numeric_limits<unsigned int>::max() - step ?
        std::numeric_limits<unsigned int>::max() :
        step + n_steps;
    while (step < last_step)
      {
        n_substeps = 0;
        if (parameters.adaptive_time_step)
          {
            if (time >= parameters.end_time * (1 - 1e-12))
              break;
            advance_adaptive();
          }
        else
          advance(parameters.time_step, 0);
        ++step;
        {
          TimerOutput::Scope t(*timer, "6 output");
          record_statistics();
          if (parameters.output_interval > 0 &&
              step % parameters.output_interval == 0)
            write_fields();
        }
        report_progress(step == last_step ||
                        (parameters.adaptive_time_step &&
                         time >= parameters.end_time * (1 - 1e-12)));
        // Before the checkpoint, so that it holds the partition's weights.
        if (step % parameters.load_balance_interval == 0)
          balance_load(false);
        if (checkpoint_due())
          write_checkpoint();
      }
    // A run that writes checkpoints ends with one, so that it can be
    // continued to a later end time.
    if ((parameters.checkpoint_interval > 0 ||
         parameters.checkpoint_wall_time_interval > 0) &&
        last_checkpoint_step != step)
      write_checkpoint();
    if (parameters.output_interval > 0 &&
        step % parameters.output_interval != 0)
      write_fields();
    if (!parameters.packing_output_file.empty())
      write_final_packing();
    pcout << "Output written to " << parameters.output_directory << "/"
          << std::endl;
    if (parameters.timer_summary)
      {
        pcout << "Tangent factorisations: " << n_factorisations << " in "
              << step << " steps" << std::endl;
        timer->print_summary();
      }
  }



  template <int dim>
  const Statistics &
  Simulator<dim>::get_statistics() const
  {
    return statistics;
  }



  template <int dim>
  unsigned long int
  Simulator<dim>::n_tangent_factorisations() const
  {
    return n_factorisations;
  }



  template <int dim>
  const Particles::ParticleHandler<dim> &
  Simulator<dim>::get_particle_handler() const
  {
    return particle_handler;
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
    return parameters.bodies.size();
  }



  template <int dim>
  const BodyField<dim> &
  Simulator<dim>::get_body_field(const unsigned int b) const
  {
    return fields[b];
  }



  template <int dim>
  unsigned int
  Simulator<dim>::body_owner(const unsigned int b) const
  {
    AssertIndexRange(b, owner_rank.size());
    return owner_rank[b];
  }



  template <int dim>
  const Outline<dim> &
  Simulator<dim>::get_outline(const unsigned int b) const
  {
    AssertIndexRange(b, outlines.size());
    return outlines[b];
  }



  template <int dim>
  const std::vector<ContactPoint<dim>> &
  Simulator<dim>::get_contacts() const
  {
    return contacts;
  }



  template <int dim>
  const Vector<double> &
  Simulator<dim>::get_contact_forces() const
  {
    return contact_forces;
  }



  template <int dim>
  const Vector<double> &
  Simulator<dim>::get_contact_impulses() const
  {
    return contact_impulses;
  }



  template <int dim>
  const NewtonMonitor &
  Simulator<dim>::get_newton_monitor() const
  {
    return monitor;
  }



  template <int dim>
  const ContactProblem &
  Simulator<dim>::get_contact_problem() const
  {
    return contact_problem;
  }



  template class Simulator<2>;
} // namespace mpmcd
