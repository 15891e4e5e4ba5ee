// The Hertz scene (prm/hertz.prm, coarse and short) on two ranks gives the
// same statistics as on one: rank 0 first runs it alone (MPI_COMM_SELF),
// then both ranks run it together; every column of every row must agree to
// a relative 1e-6 (the disk's spin, round-off here, to an absolute 1e-6
// rad/s), with the same Newton iteration counts, and both ranks must own
// material points.

#include "../tests.h"

namespace
{
  mpmcd::Statistics
  run(const MPI_Comm comm, const std::string &directory, unsigned int &n_local)
  {
    dealii::ParameterHandler prm;
    mpmcd::Parameters<2>     parameters;
    mpmcd::read_parameters<2>(SOURCE_DIR "/../../prm/hertz.prm",
                              {{"Grid/Cell size", "5e-5"},
                               {"Time/Time step", "1e-6"},
                               {"Time/End time", "1e-4"},
                               {"Output/Directory", directory},
                               {"Output/Interval", "0"},
                               {"Output/Progress", "false"},
                               {"Output/Timer summary", "false"}},
                              prm,
                              parameters);
    mpmcd::Simulator<2> simulator(parameters, prm, comm);
    simulator.run();
    n_local = simulator.get_particle_handler().n_locally_owned_particles();
    return simulator.get_statistics();
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;
  const unsigned int                       rank =
    dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);

  mpmcd::Statistics serial;
  unsigned int      n_local = 0;
  if (rank == 0)
    serial = run(MPI_COMM_SELF, "run_serial", n_local);
  MPI_Barrier(MPI_COMM_WORLD);
  const mpmcd::Statistics parallel =
    run(MPI_COMM_WORLD, "run_parallel", n_local);
  const unsigned int min_local =
    dealii::Utilities::MPI::min(n_local, MPI_COMM_WORLD);

  if (rank == 0)
    {
      deallog << "ranks: "
              << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << std::endl;
      mpmcd_tests::check("every rank owns material points", min_local > 0);
      mpmcd_tests::check("same number of steps",
                         serial.n_rows() == parallel.n_rows() &&
                           serial.n_rows() == 101);
      std::string  worst;
      bool         same_newton;
      const double max_difference =
        mpmcd_tests::compare_statistics(serial, parallel, worst, same_newton);
      std::cerr << "largest relative difference " << max_difference << " ("
                << worst << ")" << std::endl;
      mpmcd_tests::check("statistics agree to 1e-6", max_difference < 1e-6);
      mpmcd_tests::check("same Newton iterations", same_newton);
    }
}
