// The scenes and runs shared by the checkpoint tests: a run of K steps in
// one piece, and the same run stopped after a checkpoint and resumed.

#ifndef mpmcd_tests_checkpoint_common_h
#define mpmcd_tests_checkpoint_common_h

#include <mpmcd/output/checkpoint.h>

#include "../tests.h"

namespace mpmcd_tests
{
  /**
   * One of the scenes restarted: a file of prm/ with overrides.
   */
  struct RestartScene
  {
    /** What the scene exercises, for the log. */
    std::string name;
    /** The scene file. */
    std::string filename;
    /** Overrides of its parameters. */
    std::vector<std::pair<std::string, std::string>> overrides;
  };

  /**
   * The scenes: the 30 soft disks of step-3 with friction (mu = 0.5, fixed
   * step), the same without friction on adaptive steps, and the rigid
   * packing preparation (servo-controlled top wall, rigid bodies).
   */
  inline std::vector<RestartScene>
  restart_scenes()
  {
    const std::string prm = SOURCE_DIR "/../../prm/";
    std::vector<std::pair<std::string, std::string>> friction = {
      {"Contact/Friction coefficient", "0.5"}};
    for (const std::string wall : {"left", "right", "bottom", "top"})
      friction.emplace_back("Walls/" + wall + "/Friction coefficient", "0.5");
    return {{"soft disks, mu = 0.5", prm + "compaction.prm", friction},
            {"soft disks, adaptive steps",
             prm + "compaction.prm",
             {{"Time/Adaptive", "true"}, {"Time/Time step", "2e-6"}}},
            {"rigid disks, servo wall", prm + "packing-30.prm", {}}};
  }

  /**
   * Read @p scene into @p prm and @p parameters with output into
   * @p directory (fields every 4 steps) and a checkpoint every
   * @p checkpoint_interval steps, plus @p more overrides.
   */
  inline void
  read_restart_scene(const RestartScene   &scene,
                     const std::string    &directory,
                     const unsigned int    checkpoint_interval,
                     ParameterHandler     &prm,
                     mpmcd::Parameters<2> &parameters,
                     std::vector<std::pair<std::string, std::string>> more = {})
  {
    auto overrides = scene.overrides;
    overrides.insert(overrides.end(), more.begin(), more.end());
    overrides.emplace_back("Output/Directory", directory);
    overrides.emplace_back("Output/Progress", "false");
    overrides.emplace_back("Output/Timer summary", "false");
    overrides.emplace_back("Output/Interval", "4");
    overrides.emplace_back("Checkpoint/Interval",
                           std::to_string(checkpoint_interval));
    mpmcd::read_parameters<2>(scene.filename, overrides, prm, parameters);
  }

  /**
   * Run @p scene for @p n_steps steps on @p comm into @p directory, in one
   * piece, and return the statistics.
   */
  inline mpmcd::Statistics
  run_in_one_piece(const RestartScene &scene,
                   const std::string  &directory,
                   const unsigned int  n_steps,
                   const MPI_Comm      comm)
  {
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    read_restart_scene(scene, directory, 0, prm, parameters);
    mpmcd::Simulator<2> simulator(parameters, prm, comm);
    simulator.run_steps(n_steps);
    return simulator.get_statistics();
  }

  /**
   * Run @p scene for @p n_steps steps on @p comm into @p directory, with a
   * checkpoint at the end.
   */
  inline void
  run_first_part(const RestartScene &scene,
                 const std::string  &directory,
                 const unsigned int  n_steps,
                 const MPI_Comm      comm)
  {
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    read_restart_scene(scene, directory, n_steps, prm, parameters);
    mpmcd::Simulator<2> simulator(parameters, prm, comm);
    simulator.run_steps(n_steps);
  }

  /**
   * Resume @p scene from the checkpoint in @p directory on @p comm, run
   * @p n_steps more steps and return the statistics (all rows, from step
   * 0).
   */
  inline mpmcd::Statistics
  run_second_part(const RestartScene &scene,
                  const std::string  &directory,
                  const unsigned int  n_steps,
                  const MPI_Comm      comm)
  {
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    read_restart_scene(scene, directory, 0, prm, parameters);
    mpmcd::Simulator<2> simulator(parameters, prm, comm);
    simulator.resume(directory);
    simulator.run_steps(n_steps);
    return simulator.get_statistics();
  }

  /**
   * Log whether @p restarted equals @p reference in every column of every
   * row to a relative 1e-12 (and has as many rows).
   */
  inline void
  check_equal_runs(const std::string       &what,
                   const mpmcd::Statistics &reference,
                   const mpmcd::Statistics &restarted)
  {
    std::string  worst = "none";
    bool         same_newton;
    const double difference =
      compare_statistics(reference, restarted, worst, same_newton);
    check(what + ": " + std::to_string(restarted.n_rows()) +
            " rows, every column within a relative 1e-12 of the run in one "
            "piece",
          difference <= 1e-12 && same_newton &&
            restarted.n_rows() == reference.n_rows());
    if (difference > 1e-12)
      deallog << "  largest difference " << difference << " in " << worst
              << std::endl;
  }
} // namespace mpmcd_tests

#endif
