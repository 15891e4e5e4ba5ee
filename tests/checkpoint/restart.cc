// Checkpoint and restart: a run of 12 steps equals, in every column of
// statistics.csv to a relative 1e-12, a run of 6 steps that writes a
// checkpoint followed by a restart for the other 6 (four scenes: five soft
// disks compressed with friction, the same with the tangents kept over the
// steps, the same on adaptive steps, eight rigid disks under a
// servo-controlled wall; with the tangents kept the run in one piece writes
// a checkpoint after step 6 too, since a checkpoint renews them; all four
// with 'Solver/Reproducible sums', and a fifth, the first with the default
// floating-point sums). On two ranks also across a change of the rank count:
// checkpoint on 2 and restart on 1, checkpoint on 1 and restart on 2, each
// against the run in one piece on the rank count it finished on. With exact
// sums the runs on 1 and 2 ranks, and so these, are the same bits. With
// floating-point sums they differ by round-off, which the first part carries
// into the second: asserted to a relative 1e-10 (4.0e-12 measured in a
// spin). A restart that changes a parameter it must not change, a damaged
// checkpoint and a missing one are refused with a message, and the output
// directory is left as it was.

#include <filesystem>
#include <sstream>

#include "checkpoint_common.h"

namespace
{
  std::string
  file_contents(const std::string &filename)
  {
    std::ifstream      in(filename, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;
  using namespace mpmcd_tests;
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const bool root      = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const unsigned int K = 12;

  const auto                     scenes = restart_scenes();
  std::vector<mpmcd::Statistics> references;
  for (unsigned int s = 0; s < scenes.size(); ++s)
    {
      const auto       &scene = scenes[s];
      const std::string tag   = "run-" + std::to_string(s);
      deallog << scene.name << ", " << n_ranks << " rank(s):" << std::endl;
      const mpmcd::Statistics reference =
        run_in_one_piece(scene, tag + "-whole", K, MPI_COMM_WORLD);
      references.push_back(reference);

      run_first_part(scene, tag + "-split", K / 2, MPI_COMM_WORLD);
      const mpmcd::Statistics restarted =
        run_second_part(scene, tag + "-split", K / 2, MPI_COMM_WORLD);
      check_equal_runs("  6 + 6 steps", reference, restarted);

      if (n_ranks == 2)
        {
          // With exact sums the runs on 1 and 2 ranks are the same bits.
          // With floating-point sums they differ by the order of the sums:
          // round-off, which grows in small quantities such as the spins of
          // frictionless disks. A run split across a change of the rank
          // count carries the round-off of its first part into the second:
          // it is compared with the run in one piece on the rank count it
          // finished on.
          const double      tolerance = scene.reproducible ? 0. : 1e-10;
          mpmcd::Statistics one_rank;
          if (root)
            {
              one_rank =
                run_in_one_piece(scene, tag + "-whole-1", K, MPI_COMM_SELF);
              std::string  worst;
              bool         same_newton;
              const double difference =
                compare_statistics(reference, one_rank, worst, same_newton);
              check(scene.reproducible ?
                      "  the runs in one piece on 1 and 2 ranks are the same "
                      "bits" :
                      "  the runs in one piece on 1 and 2 ranks agree to a "
                      "relative 1e-10",
                    (scene.reproducible ?
                       identical_statistics(reference, one_rank) :
                       difference <= tolerance) &&
                      same_newton);
            }
          // Checkpoint on 2 ranks, restart on 1.
          run_first_part(scene, tag + "-2to1", K / 2, MPI_COMM_WORLD);
          if (root)
            check_equal_runs(
              "  6 steps on 2 ranks + 6 on 1 (against 1 rank)",
              one_rank,
              run_second_part(scene, tag + "-2to1", K / 2, MPI_COMM_SELF),
              tolerance);
          MPI_Barrier(MPI_COMM_WORLD);
          // Checkpoint on 1 rank, restart on 2.
          if (root)
            run_first_part(scene, tag + "-1to2", K / 2, MPI_COMM_SELF);
          MPI_Barrier(MPI_COMM_WORLD);
          check_equal_runs(
            "  6 steps on 1 rank + 6 on 2 (against 2 ranks)",
            reference,
            run_second_part(scene, tag + "-1to2", K / 2, MPI_COMM_WORLD),
            tolerance);
        }
    }

  // The first scene with exact sums against the same with floating-point
  // sums (the last one): they differ by the round-off of the floating-point
  // sums, which grows most in a spin at its onset (measured: 1.3e-10 of
  // body 3's spin of 0.004 rad/s in step 7, every other column below 6e-11).
  {
    std::string  worst;
    bool         same_newton;
    const double difference = compare_statistics(references.front(),
                                                 references.back(),
                                                 worst,
                                                 same_newton);
    check("Exact sums agree with floating-point sums to a relative 1e-9",
          difference <= 1e-9 && same_newton);
  }

  // Refusals. The checkpoint of the first scene's split run is at step 6.
  const auto       &scene     = scenes[0];
  const std::string directory = "run-0-split";
  const std::string csv       = file_contents(directory + "/statistics.csv");
  const auto        refused =
    [&](const std::string                               &what,
        const std::string                               &resume_from,
        std::vector<std::pair<std::string, std::string>> more) {
      ParameterHandler     prm;
      mpmcd::Parameters<2> parameters;
      read_restart_scene(scene, directory, 0, prm, parameters, more);
      mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_WORLD);
      std::string         message;
      try
        {
          simulator.resume(resume_from);
        }
      catch (const std::exception &e)
        {
          message = mpmcd::error_message(e);
        }
      deallog << what << ": " << message << std::endl;
      check("  refused, the output directory unchanged",
            !message.empty() &&
              file_contents(directory + "/statistics.csv") == csv);
    };
  refused("Changed cell size", directory, {{"Grid/Cell size", "5e-5"}});
  refused("Changed friction",
          directory,
          {{"Contact/Friction coefficient", "0.4"}});
  if (root)
    {
      std::filesystem::create_directories("damaged");
      const std::string whole = file_contents(directory + "/checkpoint.bin");
      std::ofstream("damaged/checkpoint.bin", std::ios::binary)
        << whole.substr(0, whole.size() - 100);
      std::filesystem::create_directories("empty");
    }
  MPI_Barrier(MPI_COMM_WORLD);
  refused("Truncated checkpoint", "damaged", {});
  refused("No checkpoint", "empty", {});

  // What may change: the end time and the output settings.
  {
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    read_restart_scene(scene,
                       directory,
                       0,
                       prm,
                       parameters,
                       {{"Time/End time", "1"}, {"Output/Interval", "7"}});
    mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_WORLD);
    simulator.resume(directory);
    simulator.run_steps(1);
    check("A restart with another end time and output interval continues "
          "at step 7",
          simulator.get_statistics().n_rows() == K / 2 + 2 &&
            simulator.get_statistics().get("step", K / 2 + 1) == K / 2 + 1);
  }
}
