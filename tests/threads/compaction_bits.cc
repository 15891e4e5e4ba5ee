// The threads over bodies change no bit: the first 6 us of
// prm/compaction.prm (30 soft disks, the top wall at 5 m/s, dt = 1 us) with
// mu = 0.5 on the grains and the walls and one grain made rigid, run with
// one thread and with two (MultithreadInfo::set_thread_limit()); every
// column of every row of the statistics is the same double, with the
// built-in band Cholesky and with LAPACK's dpbtrf (OpenBLAS, called from
// both threads under the BLAS lock). The same on two ranks (two threads each).
// The scene is checked to do the work the threads share: sticking and sliding
// contacts, more than one Newton iteration a step.

#include <deal.II/base/multithread_info.h>

#include "../tests.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  const auto run = [](const unsigned int n_threads, const std::string &band) {
    MultithreadInfo::set_thread_limit(n_threads);
    std::vector<std::pair<std::string, std::string>> overrides = {
      {"Time/End time", "6e-6"},
      {"Solver/Band factorisation", band},
      {"Contact/Friction coefficient", "0.5"},
      {"Output/Directory", "run"},
      {"Output/Progress", "false"},
      {"Output/Timer summary", "false"},
      {"Output/Interval", "0"}};
    for (const std::string wall : {"left", "right", "bottom", "top"})
      overrides.emplace_back("Walls/" + wall + "/Friction coefficient", "0.5");
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    mpmcd::read_parameters<2>(SOURCE_DIR "/../../prm/compaction.prm",
                              overrides,
                              prm,
                              parameters);
    parameters.bodies[7].rigid = true;
    mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_WORLD);
    simulator.run();
    deallog << band << ", threads per rank: " << MultithreadInfo::n_threads()
            << std::endl;
    return simulator.get_statistics();
  };
  const mpmcd::Statistics one        = run(1, "built-in");
  const mpmcd::Statistics two        = run(2, "built-in");
  const mpmcd::Statistics lapack_one = run(1, "LAPACK");
  const mpmcd::Statistics lapack_two = run(2, "LAPACK");

  double sticking = 0, sliding = 0, newton = 0;
  for (unsigned int r = 1; r < one.n_rows(); ++r)
    {
      sticking += one.get("contacts_sticking", r);
      sliding += one.get("contacts_sliding", r);
      newton += one.get("newton_iterations", r);
    }
  deallog << one.n_rows() - 1 << " steps" << std::endl;
  mpmcd_tests::check("the second run had two threads per rank",
                     MultithreadInfo::n_threads() == 2);
  mpmcd_tests::check("sticking and sliding contacts in the steps",
                     sticking > 0 && sliding > 0);
  mpmcd_tests::check("more than one Newton iteration a step",
                     newton > one.n_rows() - 1);
  mpmcd_tests::check("built-in: every column of every row identical",
                     mpmcd_tests::identical_statistics(one, two));
  mpmcd_tests::check("LAPACK: every column of every row identical",
                     mpmcd_tests::identical_statistics(lapack_one, lapack_two));
}
