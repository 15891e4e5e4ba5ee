// Load balance on two ranks: a disk flies at 20 m/s along a grid 8 mm long
// into a second disk at rest near the far end (oblique by R/4, friction
// 0.3, so that the disks spin). Partitioned by cells alone,
// each rank first holds one disk, and at the end one rank holds both;
// partitioned by weight (each
// point 100 times an empty cell) the ranks hold the same weight to within
// 'Load balance/Imbalance threshold' = 1.1 from the start, and as the disk
// flies the grid is repartitioned in mid-run (checked every 5 steps), the
// points with all their properties travelling with their cells: the mass
// and the number of points stay exact, and the statistics equal those of
// the run that keeps the partition by cells to round-off, with the same
// Newton iterations: every column to a relative 1e-10 (spins to an absolute
// 1e-6 rad/s). Not to 1e-12: another partition sums the points' shares of a
// node in another order over the ranks, and the spin in the first step of
// contact differs by a relative 4.4e-12 (logged below when above 1e-12).
// With 'Solver/Reproducible sums' (exact sums) the two runs are the same
// bits, and they agree with the floating-point runs to a relative 1e-10.
// The balance of the bodies' own work (the dofs of the bodies each rank
// owns): partitioned by cells, each rank owns a disk at the start and one
// rank owns both at the end (imbalance 2).

#include <mpmcd/body/point_properties.h>

#include "../tests.h"

namespace
{
  struct Run
  {
    mpmcd::Statistics statistics;
    double            initial_imbalance;
    double            final_imbalance;
    unsigned int      n_repartitions;
    double            mass_change;
    bool              all_points;
    double            owner_imbalance;
    double            mean_owner_imbalance;
    double            max_owner_imbalance;
  };

  Run
  run(const std::string &threshold,
      const std::string &directory,
      const bool         exact = false)
  {
    dealii::ParameterHandler prm;
    mpmcd::Parameters<2>     parameters;
    mpmcd::read_parameters<2>(SOURCE_DIR "/../../prm/two-disks.prm",
                              {{"Grid/Upper corner", "8e-3, 1.4e-3"},
                               {"Bodies/Body 0/Center", "6e-4, 6e-4"},
                               {"Bodies/Body 0/Velocity", "20, 0"},
                               {"Bodies/Body 1/Center", "6.8e-3, 7.25e-4"},
                               {"Contact/Friction coefficient", "0.3"},
                               {"Bodies/Body 1/Velocity", "0, 0"},
                               {"Time/End time", "2.8e-4"},
                               {"Time/Time step", "2e-6"},
                               {"Load balance/Imbalance threshold", threshold},
                               {"Load balance/Interval", "5"},
                               {"Output/Directory", directory},
                               {"Output/Interval", "0"},
                               {"Output/Progress", "false"},
                               {"Output/Timer summary", "false"},
                               {"Solver/Reproducible sums",
                                exact ? "true" : "false"}},
                              prm,
                              parameters);
    mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_WORLD);
    const auto          mass = [&]() {
      double m = 0;
      for (const auto &particle : simulator.get_particle_handler())
        m += particle.get_properties()[mpmcd::PointProperty<2>::mass];
      return dealii::Utilities::MPI::sum(m, MPI_COMM_WORLD);
    };
    const double      m0 = mass();
    const std::size_t n0 =
      simulator.get_particle_handler().n_global_particles();
    Run result;
    result.initial_imbalance = simulator.load_imbalance();
    simulator.run();
    result.final_imbalance = simulator.load_imbalance();
    result.n_repartitions  = simulator.n_repartitions();
    result.statistics      = simulator.get_statistics();
    result.mass_change     = std::abs(mass() - m0) / m0;
    result.all_points =
      simulator.get_particle_handler().n_global_particles() == n0;
    result.owner_imbalance      = simulator.get_bodies().owner_imbalance();
    result.mean_owner_imbalance = simulator.get_bodies().mean_owner_imbalance();
    result.max_owner_imbalance  = simulator.get_bodies().max_owner_imbalance();
    return result;
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  const Run by_cells  = run("0", "run_by_cells");
  const Run by_weight = run("1.1", "run_by_weight");

  deallog << "Partition by cells: imbalance " << std::setprecision(2)
          << by_cells.initial_imbalance << " at the start, "
          << by_cells.final_imbalance << " at the end" << std::endl;
  mpmcd_tests::check("Partition by cells: imbalanced (above 1.5) once both "
                     "disks are in one rank's half",
                     by_cells.final_imbalance > 1.5);
  deallog << "Owned bodies' dofs, partition by cells: imbalance "
          << by_cells.owner_imbalance << " at the end, "
          << by_cells.mean_owner_imbalance << " on average" << std::endl;
  mpmcd_tests::check("Owned bodies' dofs, partition by cells: imbalance 2 "
                     "(one rank owns both disks) at the end, the largest",
                     by_cells.owner_imbalance == 2 &&
                       by_cells.max_owner_imbalance == 2);
  mpmcd_tests::check("Owned bodies' dofs, partition by cells: below 2 on "
                     "average (each rank owns a disk at the start)",
                     by_cells.mean_owner_imbalance > 1 &&
                       by_cells.mean_owner_imbalance < 2);
  mpmcd_tests::check("Partition by weight: imbalance at most 1.1 at the start",
                     by_weight.initial_imbalance <= 1.1);
  mpmcd_tests::check("Partition by weight: repartitioned in mid-run",
                     by_weight.n_repartitions >= 2);
  mpmcd_tests::check("Partition by weight: imbalance at most 1.3 at the end",
                     by_weight.final_imbalance <= 1.3);
  mpmcd_tests::check("Mass exact and every point kept after repartitions",
                     by_weight.mass_change < 1e-14 && by_weight.all_points);

  std::string  worst = "none";
  bool         same_newton;
  const double difference = mpmcd_tests::compare_statistics(
    by_cells.statistics, by_weight.statistics, worst, same_newton);
  mpmcd_tests::check(
    "Statistics with repartitions equal those without, to a relative 1e-10",
    difference <= 1e-10 && same_newton &&
      by_cells.statistics.n_rows() == by_weight.statistics.n_rows());
  if (difference > 1e-12)
    deallog << "  above 1e-12: " << worst << std::endl;
  {
    const Run    exact_by_cells  = run("0", "run_by_cells_exact", true);
    const Run    exact_by_weight = run("1.1", "run_by_weight_exact", true);
    std::string  exact_worst     = "none";
    const double exact_against_floating_point = mpmcd_tests::compare_statistics(
      by_cells.statistics, exact_by_cells.statistics, exact_worst, same_newton);
    mpmcd_tests::check(
      "Exact sums agree with floating-point sums to a relative 1e-10",
      exact_against_floating_point <= 1e-10 && same_newton);
    mpmcd_tests::check(
      "With exact sums: repartitioned in mid-run, and the statistics the same "
      "bits as without repartitions",
      exact_by_weight.n_repartitions >= 2 &&
        mpmcd_tests::identical_statistics(exact_by_cells.statistics,
                                          exact_by_weight.statistics));
  }
  double largest_force = 0;
  for (unsigned int r = 0; r < by_weight.statistics.n_rows(); ++r)
    largest_force =
      std::max(largest_force, by_weight.statistics.get("contact_nodes", r));
  mpmcd_tests::check("The disks collide (contact nodes with a force)",
                     largest_force > 0);
}
