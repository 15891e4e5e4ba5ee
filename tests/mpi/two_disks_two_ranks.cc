// The two-disk collision of prm/two-disks.prm, turned vertical (one disk
// above the other, approaching at 2 m/s each, oblique by R/4, friction 0.3)
// on a grid that p4est splits between the two ranks so that, at the start,
// each rank owns all material points of one disk: the run on two ranks gives
// the statistics of the run on one (rank 0 alone on MPI_COMM_SELF first), every
// column of every row to a relative 1e-6 (spins to an absolute 1e-6 rad/s),
// with the same Newton iterations, and the disks do collide (contact forces).

#include <mpmcd/body/point_properties.h>

#include "../tests.h"

namespace
{
  mpmcd::Statistics
  run(const MPI_Comm             comm,
      const std::string         &directory,
      std::vector<unsigned int> &local_per_body)
  {
    dealii::ParameterHandler prm;
    mpmcd::Parameters<2>     parameters;
    mpmcd::read_parameters<2>(SOURCE_DIR "/../../prm/two-disks.prm",
                              {{"Grid/Upper corner", "1.4e-3, 3.2e-3"},
                               {"Bodies/Body 0/Center", "6e-4, 6e-4"},
                               {"Bodies/Body 0/Velocity", "0, 2"},
                               {"Bodies/Body 1/Center", "7.25e-4, 2.6e-3"},
                               {"Bodies/Body 1/Velocity", "0, -2"},
                               {"Contact/Friction coefficient", "0.3"},
                               {"Time/End time", "4e-4"},
                               {"Output/Directory", directory},
                               {"Output/Interval", "0"},
                               {"Output/Progress", "false"},
                               {"Output/Timer summary", "false"}},
                              prm,
                              parameters);
    mpmcd::Simulator<2> simulator(parameters, prm, comm);
    local_per_body.assign(2, 0);
    for (const auto &particle : simulator.get_particle_handler())
      ++local_per_body[static_cast<unsigned int>(
        particle.get_properties()[mpmcd::PointProperty<2>::body_id])];
    simulator.run();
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

  mpmcd::Statistics         serial;
  std::vector<unsigned int> local;
  if (rank == 0)
    serial = run(MPI_COMM_SELF, "run_serial", local);
  MPI_Barrier(MPI_COMM_WORLD);
  const mpmcd::Statistics parallel = run(MPI_COMM_WORLD, "run_parallel", local);

  std::cerr << "rank " << rank << " owns " << local[0] << " and " << local[1]
            << " points of the disks" << std::endl;
  // Each rank owns the points of exactly one disk, a different one.
  const bool         one_body = (local[0] > 0) != (local[1] > 0);
  const unsigned int mine     = local[0] > 0 ? 0 : 1;
  const auto         all =
    dealii::Utilities::MPI::gather(MPI_COMM_WORLD,
                                   std::make_pair(one_body, mine));

  if (rank == 0)
    {
      deallog << "ranks: "
              << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
              << std::endl;
      mpmcd_tests::check("each rank owns the points of one disk, a different "
                         "one",
                         all.size() == 2 && all[0].first && all[1].first &&
                           all[0].second != all[1].second);
      mpmcd_tests::check("same number of steps",
                         serial.n_rows() == parallel.n_rows() &&
                           serial.n_rows() == 401);
      std::string  worst;
      bool         same_newton;
      const double max_difference =
        mpmcd_tests::compare_statistics(serial, parallel, worst, same_newton);
      double max_force = 0;
      for (unsigned int r = 0; r < serial.n_rows(); ++r)
        max_force = std::max(max_force, serial.get("contact_nodes", r));
      std::cerr << "largest relative difference " << max_difference << " ("
                << worst << ")" << std::endl;
      mpmcd_tests::check("the disks collide", max_force > 0);
      mpmcd_tests::check("statistics agree to 1e-6", max_difference < 1e-6);
      mpmcd_tests::check("same Newton iterations", same_newton);
    }
}
