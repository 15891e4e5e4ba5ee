// A run killed (SIGKILL) while writing a checkpoint restarts from the last
// good one. A child process runs the five-disk compaction with a checkpoint
// every 4 steps and kills itself when half of its second checkpoint (step
// 8) is written. Then: the child died of SIGKILL; checkpoint.bin is the
// complete checkpoint of step 4 and the half-written checkpoint.bin.new is
// refused as incomplete; the run resumed from the directory continues from
// step 4, rewrites statistics.csv (which the child had written up to step 8)
// with its rows up to there, and reaches step 12 equal to an uninterrupted
// run of 12 steps to a relative 1e-12. Then the wall-clock trigger.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "checkpoint_common.h"

int
main(int argc, char *argv[])
{
  using namespace mpmcd_tests;
  const auto         scene     = restart_scenes()[0];
  const std::string  directory = "killed";
  const unsigned int K         = 12;

  // Fork before MPI starts: the child is a run of its own.
  std::filesystem::remove_all(directory);
  const pid_t child = fork();
  if (child == 0)
    {
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      ParameterHandler                         prm;
      mpmcd::Parameters<2>                     parameters;
      read_restart_scene(scene, directory, 4, prm, parameters);
      mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_SELF);
      unsigned int        n_checkpoints = 0;
      simulator.checkpoint_interruption = [&]() {
        if (++n_checkpoints == 2)
          kill(getpid(), SIGKILL);
      };
      simulator.run_steps(K);
      std::_Exit(0);
    }
  int status = 0;
  waitpid(child, &status, 0);

  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  Log                                      log;
  check("The run died of SIGKILL while writing its second checkpoint",
        WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  const std::string file        = mpmcd::checkpoint_filename(directory);
  const auto        rows_in_csv = [&]() {
    std::ifstream in(directory + "/statistics.csv");
    std::string   line;
    unsigned int  n = 0;
    while (std::getline(in, line))
      ++n;
    return n - 1;
  };
  deallog << "statistics.csv of the killed run: " << rows_in_csv() << " rows"
          << std::endl;
  check("checkpoint.bin is complete",
        !mpmcd::read_checkpoint_file(file).empty());
  std::string message;
  try
    {
      mpmcd::read_checkpoint_file(file + ".new");
    }
  catch (const std::exception &e)
    {
      message = mpmcd::error_message(e);
    }
  check("checkpoint.bin.new, half written, is refused as incomplete",
        message.find("incomplete or damaged") != std::string::npos);

  const mpmcd::Statistics reference =
    run_in_one_piece(scene, "uninterrupted", K, MPI_COMM_WORLD);
  ParameterHandler     prm;
  mpmcd::Parameters<2> parameters;
  read_restart_scene(scene, directory, 4, prm, parameters);
  mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_WORLD);
  simulator.resume(directory);
  deallog << "Resumed at step " << simulator.get_statistics().n_rows() - 1
          << "; statistics.csv rewritten to " << rows_in_csv() << " rows"
          << std::endl;
  simulator.run_steps(K - 4);
  check_equal_runs("Resumed and run to step 12",
                   reference,
                   simulator.get_statistics());
  check("statistics.csv holds the rows of steps 0 to 12 once",
        rows_in_csv() == K + 1);

  // The wall-clock trigger: a checkpoint whenever 'Checkpoint/Wall time
  // interval' has passed since the last one, and one at the end of a run.
  for (const std::string interval : {"1e-9", "1e4"})
    {
      ParameterHandler     prm_w;
      mpmcd::Parameters<2> parameters_w;
      read_restart_scene(scene,
                         "wall-time",
                         0,
                         prm_w,
                         parameters_w,
                         {{"Checkpoint/Wall time interval", interval}});
      mpmcd::Simulator<2> run(parameters_w, prm_w, MPI_COMM_WORLD);
      unsigned int        n_written = 0;
      run.checkpoint_interruption   = [&]() { ++n_written; };
      run.run_steps(3);
      deallog << "Wall time interval " << interval
              << " s, 3 steps: " << n_written << " checkpoint(s)" << std::endl;
      check("  as many as expected (3 with 1e-9 s, the final one with 1e4 s)",
            n_written == (interval == "1e-9" ? 3u : 1u));
    }
}
