// 'Solver/Tangent update' on the first 6 us of prm/compaction.prm (30 soft
// neo-Hookean disks, mu = 0.5, steps of 0.1 us, the scene's Newton
// tolerances): Newton's method ('every iteration') factorises every body's
// tangent in every iteration, 'every step' once a step (exact counts);
// 'when needed' keeps the factorisations over the steps and must need at
// most a quarter of the factorisations of 'every step' with at most 25% more
// Newton iterations. All three stop on the same criteria, so their
// statistics agree to the Newton tolerance: within eps1 = 1e-3 (the scene's
// 'Solver/Displacement tolerance') of each column's largest value, in every
// row; the order of magnitude found is printed.

#include "../tests.h"

namespace
{
  struct Result
  {
    mpmcd::Statistics statistics;
    unsigned long int factorisations;
  };

  Result
  run(const std::string &mode)
  {
    std::vector<std::pair<std::string, std::string>> overrides = {
      {"Time/End time", "6e-6"},
      {"Time/Time step", "1e-7"},
      {"Solver/Tangent update", mode},
      {"Contact/Friction coefficient", "0.5"},
      {"Output/Directory", "run-" + mode.substr(0, mode.find(' '))},
      {"Output/Progress", "false"},
      {"Output/Timer summary", "false"},
      {"Output/Interval", "0"}};
    for (const std::string wall : {"left", "right", "bottom", "top"})
      overrides.emplace_back("Walls/" + wall + "/Friction coefficient", "0.5");
    dealii::ParameterHandler prm;
    mpmcd::Parameters<2>     parameters;
    mpmcd::read_parameters<2>(SOURCE_DIR "/../../prm/compaction.prm",
                              overrides,
                              prm,
                              parameters);
    mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_WORLD);
    simulator.run();
    return {simulator.get_statistics(), simulator.n_tangent_factorisations()};
  }

  double
  sum(const mpmcd::Statistics &s, const std::string &column)
  {
    double total = 0;
    for (unsigned int r = 1; r < s.n_rows(); ++r)
      total += s.get(column, r);
    return total;
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;
  using mpmcd_tests::check;

  const unsigned int n_bodies = 30;
  const Result       newton   = run("every iteration");
  const Result       step     = run("every step");
  const Result       kept     = run("when needed");
  const unsigned int n_steps  = newton.statistics.n_rows() - 1;
  deallog << n_steps << " steps" << std::endl;

  const double iterations_newton = sum(newton.statistics, "newton_iterations");
  const double iterations_kept   = sum(kept.statistics, "newton_iterations");
  deallog << "every iteration: " << iterations_newton / n_steps
          << " Newton iterations a step, " << newton.factorisations
          << " factorisations" << std::endl;
  check("  one factorisation per body and Newton iteration",
        newton.factorisations == n_bodies * iterations_newton);
  deallog << "every step: "
          << sum(step.statistics, "newton_iterations") / n_steps
          << " Newton iterations a step, " << step.factorisations
          << " factorisations" << std::endl;
  check("  one factorisation per body and step",
        step.factorisations == n_bodies * n_steps);
  deallog << "when needed: " << iterations_kept / n_steps
          << " Newton iterations a step, " << kept.factorisations
          << " factorisations" << std::endl;
  check("  at most a quarter of the factorisations of 'every step'",
        4 * kept.factorisations <= step.factorisations);
  check("  at most 25% more Newton iterations than Newton's method",
        iterations_kept <= 1.25 * iterations_newton);

  for (const auto *other : {&step, &kept})
    {
      const mpmcd::Statistics &a = newton.statistics, &b = other->statistics;
      double                   worst = 0;
      std::string              where;
      for (const std::string column : {"kinetic_energy",
                                       "strain_energy",
                                       "top_stress",
                                       "packing_fraction",
                                       "overlap_area",
                                       "wall_top_fy",
                                       "wall_left_fx"})
        {
          double largest = 0;
          for (unsigned int r = 0; r < a.n_rows(); ++r)
            largest = std::max(largest, std::abs(a.get(column, r)));
          for (unsigned int r = 0; r < a.n_rows(); ++r)
            {
              const double d =
                std::abs(a.get(column, r) - b.get(column, r)) / largest;
              if (d > worst)
                {
                  worst = d;
                  where = column;
                }
            }
        }
      deallog << (other == &step ? "every step" : "when needed")
              << " against every iteration: largest difference in " << where
              << ", below 1e"
              << static_cast<int>(
                   std::ceil(std::log10(std::max(worst, 1e-300))))
              << " of its largest value" << std::endl;
      check("  statistics within eps1 = 1e-3 (the Newton tolerance) of "
            "Newton's method's",
            worst < 1e-3);
    }
}
