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
      double      max_difference = 0;
      bool        same_newton    = true;
      std::string worst;
      for (unsigned int r = 0; r < std::min(serial.n_rows(), parallel.n_rows());
           ++r)
        {
          for (const auto &name : serial.column_names())
            {
              const double a = serial.get(name, r), b = parallel.get(name, r);
              const double scale = std::max(std::abs(a), 1e-30);
              // The spin of the symmetric disk is round-off, compared with
              // an absolute 1e-6 rad/s.
              const double floor =
                name.find("_omega") != std::string::npos ? 1e-6 : 1e-14;
              if ((std::abs(a) > floor || std::abs(b) > floor) &&
                  std::abs(a - b) / scale > max_difference)
                {
                  max_difference = std::abs(a - b) / scale;
                  worst = name + " in row " + std::to_string(r) + ": " +
                          std::to_string(a) + " and " + std::to_string(b);
                }
            }
          same_newton = same_newton && serial.get("newton_iterations", r) ==
                                         parallel.get("newton_iterations", r);
        }
      std::cerr << "largest relative difference " << max_difference << " ("
                << worst << ")" << std::endl;
      mpmcd_tests::check("statistics agree to 1e-6", max_difference < 1e-6);
      mpmcd_tests::check("same Newton iterations", same_newton);
    }
}
