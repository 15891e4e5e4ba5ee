#include <mpmcd/output/checkpoint.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/map.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <fstream>
#include <sstream>

namespace mpmcd
{
  template <int dim>
  bool
  Simulator<dim>::checkpoint_due() const
  {
    if (parameters.checkpoint.interval > 0 &&
        clock.step() % parameters.checkpoint.interval == 0)
      return true;
    if (parameters.checkpoint.wall_time_interval > 0)
      {
        // Rank 0's clock decides, so that every rank agrees.
        const double elapsed =
          Utilities::MPI::broadcast(mpi_communicator,
                                    std::chrono::duration<double>(
                                      std::chrono::steady_clock::now() -
                                      last_checkpoint_time)
                                      .count(),
                                    0);
        return elapsed >= parameters.checkpoint.wall_time_interval;
      }
    return false;
  }



  template <int dim>
  std::map<std::string, std::string>
  Simulator<dim>::fixed_parameter_values() const
  {
    std::map<std::string, std::string> values = parameter_values(prm);
    for (auto it = values.begin(); it != values.end();)
      it = may_change_on_restart(it->first) ? values.erase(it) : std::next(it);
    return values;
  }



  template <int dim>
  template <class Archive>
  void
  Simulator<dim>::serialize_replicated_state(Archive &ar)
  {
    ar                   &clock;
    types::particle_index n_initial          = bodies.n_initial_points();
    double                initial_box_height = walls.initial_box_height();
    ar &n_initial        &initial_box_height;
    bodies.set_n_initial_points(n_initial);
    walls.set_initial_box_height(initial_box_height);
    ar &counters.newton_iterations &counters.newton_halvings &counters
      .max_point_displacement                                &contacts.n_sweeps;

    for (unsigned int w = 0; w < walls.n_walls(); ++w)
      ar &walls.state(w).point &walls.state(w).velocity;

    for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
      ar &bodies.body(b).rigid_state;

    for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
      {
        Outline<dim>                      &outline = bodies.body(b).outline;
        std::vector<Point<dim>>            markers = outline.markers();
        std::vector<types::particle_index> anchors = outline.anchors();
        std::vector<Tensor<1, dim>>        offsets;
        if (outline.has_anchors())
          offsets = outline.offsets();
        ar &markers &anchors &offsets;
        // 3D: the surface's triangles, three marker indices each.
        std::vector<unsigned int> corners;
        if constexpr (dim == 3)
          {
            for (const auto &triangle : outline.facets())
              corners.insert(corners.end(), triangle.begin(), triangle.end());
            ar &corners;
          }
        if (Archive::is_loading::value)
          {
            if constexpr (dim == 3)
              {
                std::vector<std::array<unsigned int, 3>> triangles(
                  corners.size() / 3);
                for (std::size_t i = 0; i < triangles.size(); ++i)
                  for (unsigned int j = 0; j < 3; ++j)
                    triangles[i][j] = corners[3 * i + j];
                outline.reinit(markers, triangles);
              }
            else
              outline.reinit(markers);
            if (!anchors.empty())
              outline.set_anchors(anchors, offsets);
          }
      }

    // The warm start of the contact solver.
    ar &contacts;
    ar &postprocessor;
  }



  template <int dim>
  void
  Simulator<dim>::write_checkpoint()
  {
    TimerOutput::Scope t(*timer, "write_checkpoint");
    using P = PointProperty<dim>;
    // A restart factorises every tangent at its first step; so does the
    // run that goes on ('Solver/Tangent update = when needed').
    bodies.renew_all_tangents();

    // The points of this rank in the order the handler holds them: id,
    // location, properties. Concatenated over the ranks, the order of the
    // points within each cell is the handler's, so that a restart sums in
    // the same order.
    std::vector<double> local;
    local.reserve(bodies.get_particle_handler().n_locally_owned_particles() *
                  (1 + dim + P::n_properties));
    for (const auto &particle : bodies.get_particle_handler())
      {
        local.push_back(particle.get_id());
        for (unsigned int d = 0; d < dim; ++d)
          local.push_back(particle.get_location()[d]);
        const auto props = particle.get_properties();
        local.insert(local.end(), props.begin(), props.end());
      }
    const std::vector<std::vector<double>> all =
      Utilities::MPI::gather(mpi_communicator, local, 0);

    std::string failure;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::ostringstream buffer;
        {
          boost::archive::binary_oarchive    ar(buffer);
          std::map<std::string, std::string> fixed = fixed_parameter_values();
          ar                                &fixed;
          serialize_replicated_state(ar);
          std::vector<double> points;
          for (const auto &from_rank : all)
            points.insert(points.end(), from_rank.begin(), from_rank.end());
          ar &points;
        }
        try
          {
            write_checkpoint_file(checkpoint_filename(
                                    parameters.output.directory),
                                  buffer.str(),
                                  checkpoint_interruption);
          }
        catch (const std::exception &e)
          {
            failure = error_message(e);
          }
      }
    failure = Utilities::MPI::broadcast(mpi_communicator, failure, 0);
    AssertThrow(failure.empty(), ExcMessage(failure));
    last_checkpoint_time = std::chrono::steady_clock::now();
    last_checkpoint_step = clock.step();
    if (parameters.output.progress)
      pcout << "Checkpoint written at step " << clock.step()
            << " (t = " << format_number(clock.time())
            << " s): " << checkpoint_filename(parameters.output.directory)
            << std::endl;
  }



  template <int dim>
  void
  Simulator<dim>::resume(const std::string &directory)
  {
    using P                = PointProperty<dim>;
    const std::string file = checkpoint_filename(directory);
    // Every rank reads the file: all of them fail, or none.
    const std::string   payload = read_checkpoint_file(file);
    std::vector<double> points;
    try
      {
        std::istringstream                       in(payload);
        boost::archive::binary_iarchive          ar(in);
        std::map<std::string, std::string>       saved;
        ar                                      &saved;
        const std::map<std::string, std::string> now = fixed_parameter_values();
        for (const auto &[path, value] : now)
          {
            const auto it = saved.find(path);
            AssertThrow(it != saved.end() && it->second == value,
                        ExcMessage(
                          "Cannot resume from '" + file + "': parameter '" +
                          path + "' is '" + value + "' now but was '" +
                          (it == saved.end() ? std::string("(not set)") :
                                               it->second) +
                          "' in the run that wrote the checkpoint. A restart "
                          "must not change it; only 'Time/End time', "
                          "'Output/...' and 'Checkpoint/...' may differ."));
          }
        serialize_replicated_state(ar);
        ar &points;
      }
    catch (const boost::archive::archive_exception &e)
      {
        AssertThrow(false,
                    ExcMessage("Cannot resume: the checkpoint '" + file +
                               "' cannot be read (" + e.what() +
                               "); was it written by another version of "
                               "mpmcd?"));
      }

    // A run is continued forward only: an end time before the checkpoint
    // would run no step and leave a parameters.prm that does not describe
    // the output.
    AssertThrow(parameters.time.end_time >=
                  clock.time() - 1e-9 * parameters.time.time_step,
                ExcMessage("Cannot resume from '" + file +
                           "': parameter 'Time/End time' = " +
                           format_number(parameters.time.end_time) +
                           " s lies before the time of the checkpoint, t = " +
                           format_number(clock.time()) + " s (step " +
                           std::to_string(clock.step()) +
                           "). Set 'Time/End time' to at least " +
                           format_number(clock.time()) +
                           " s to continue the run."));
    const unsigned int per_point = 1 + dim + P::n_properties;
    AssertThrow(points.size() % per_point == 0 &&
                  points.size() / per_point == bodies.n_initial_points(),
                ExcMessage("Cannot resume: the checkpoint '" + file +
                           "' holds a different number of material points "
                           "than the scene."));
    const std::size_t                  n = points.size() / per_point;
    std::vector<Point<dim>>            positions(n);
    std::vector<types::particle_index> ids(n);
    std::vector<double>                properties(n * P::n_properties);
    for (std::size_t i = 0; i < n; ++i)
      {
        const double *entry = points.data() + i * per_point;
        ids[i]              = static_cast<types::particle_index>(entry[0]);
        for (unsigned int d = 0; d < dim; ++d)
          positions[i][d] = entry[1 + d];
        std::copy(entry + 1 + dim,
                  entry + per_point,
                  properties.begin() + i * P::n_properties);
      }
    bodies.get_particle_handler().clear();
    bodies.insert_points(positions, ids, properties);
    // The partition of the run that wrote the checkpoint (on as many ranks
    // the same one), else a partition by the points.
    if (!partition_weights.empty() &&
        Utilities::MPI::n_mpi_processes(mpi_communicator) > 1)
      {
        repartition();
        --repartitions;
      }
    else
      balance_load(true);
    AssertThrow(bodies.get_particle_handler().n_global_particles() == n,
                ExcMessage("Cannot resume: some material points of '" + file +
                           "' lie outside the grid."));
    last_checkpoint_step = clock.step();

    // The output goes on from the checkpoint's step: statistics.csv holds
    // its rows up to there.
    prepare_output();
    postprocessor.rewrite_statistics_file();
    pcout << "Resumed from " << file << " at step " << clock.step()
          << " (t = " << format_number(clock.time()) << " s)." << std::endl;
  }



  template class Simulator<2>;
  template class Simulator<3>;
} // namespace mpmcd
