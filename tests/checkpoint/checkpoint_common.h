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
    /**
     * Whether the run in one piece writes a checkpoint where the other run
     * is split: with 'Solver/Tangent update = when needed' a checkpoint
     * renews the kept tangents, so a run equals its restart from any of its
     * checkpoints (a run without them differs by the Newton tolerance).
     */
    bool checkpoint_in_one_piece = false;
    /**
     * Whether the scene sums exactly ('Solver/Reproducible sums'): then its
     * runs give the same bits on any number of ranks.
     */
    bool reproducible = true;
  };

  /**
   * The scenes, small so that the runs on two ranks stay short: five soft
   * disks of prm/compaction.prm's material compressed by the top wall
   * (tests/checkpoint/five-disks.txt) with friction (mu = 0.5, fixed step),
   * the same with the tangents kept over the steps ('Solver/Tangent update
   * = when needed', 0.2 us steps, 'Tangent drift' 0.05 so that they are
   * kept; the run in one piece also writes a checkpoint after step 6:
   * without the renewal of the tangents at a checkpoint this scene fails),
   * the same without friction on adaptive steps, and prm/packing-30.prm's
   * preparation with 8 rigid disks (servo-controlled top wall), all with
   * 'Solver/Reproducible sums'; last, the first scene with the default
   * floating-point sums.
   */
  inline std::vector<RestartScene>
  restart_scenes()
  {
    const std::string prm = SOURCE_DIR "/../../prm/";
    const std::vector<std::pair<std::string, std::string>> five_disks = {
      {"Packing/File", SOURCE_DIR "/five-disks.txt"},
      {"Grid/Upper corner", "2.3e-3, 3.1e-3"},
      {"Walls/right/Point", "2e-3, 0"},
      {"Walls/top/Point", "0, 2.9e-3"}};
    std::vector<std::pair<std::string, std::string>> friction = five_disks;
    friction.emplace_back("Contact/Friction coefficient", "0.5");
    for (const std::string wall : {"left", "right", "bottom", "top"})
      friction.emplace_back("Walls/" + wall + "/Friction coefficient", "0.5");
    std::vector<std::pair<std::string, std::string>> kept = friction;
    kept.emplace_back("Solver/Tangent update", "when needed");
    kept.emplace_back("Time/Time step", "2e-7");
    kept.emplace_back("Solver/Tangent drift", "0.05");
    std::vector<std::pair<std::string, std::string>> adaptive = five_disks;
    adaptive.emplace_back("Time/Adaptive", "true");
    adaptive.emplace_back("Time/Time step", "2e-6");
    const std::pair<std::string, std::string> exact = {
      "Solver/Reproducible sums", "true"};
    auto floating_point = friction;
    for (auto *overrides : {&friction, &kept, &adaptive})
      overrides->push_back(exact);
    return {{"soft disks, mu = 0.5", prm + "compaction.prm", friction},
            {"soft disks, adaptive steps", prm + "compaction.prm", adaptive},
            {"soft disks, mu = 0.5, tangents kept over steps",
             prm + "compaction.prm",
             kept,
             true},
            {"rigid disks, servo wall",
             prm + "packing-30.prm",
             {{"Packing/Number of disks", "8"}, exact}},
            {"soft disks, mu = 0.5, floating-point sums",
             prm + "compaction.prm",
             floating_point,
             false,
             false}};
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
    read_restart_scene(scene,
                       directory,
                       scene.checkpoint_in_one_piece ? n_steps / 2 : 0,
                       prm,
                       parameters);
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
   * row to a relative @p tolerance (and has as many rows and the same Newton
   * iterations); name the column and row of the largest difference if it is
   * above 1e-12.
   */
  inline void
  check_equal_runs(const std::string       &what,
                   const mpmcd::Statistics &reference,
                   const mpmcd::Statistics &restarted,
                   const double             tolerance = 1e-12)
  {
    std::string  worst = "none";
    bool         same_newton;
    const double difference =
      compare_statistics(reference, restarted, worst, same_newton);
    std::ostringstream bound;
    bound << tolerance;
    check(what + ": " + std::to_string(restarted.n_rows()) +
            (tolerance == 0 ?
               " rows, every column the same bits as the run in one piece's" :
               " rows, every column within a relative " + bound.str() +
                 " of the run in one piece"),
          (tolerance == 0 ? identical_statistics(reference, restarted) :
                            difference <= tolerance) &&
            same_newton && restarted.n_rows() == reference.n_rows());
    if (difference > 1e-12)
      deallog << "  above 1e-12: " << worst << std::endl;
  }
} // namespace mpmcd_tests

#endif
