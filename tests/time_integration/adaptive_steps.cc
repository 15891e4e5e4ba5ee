// Adaptive time steps ('Time/Adaptive') on the Hertz scene of
// prm/hertz.prm (plane stress, xi = 0.025):
// - easy steps grow by exactly 'Growth factor', the run ends exactly at
//   'End time', and F(d) stays within 5% of Johnson's law with some twenty
//   steps instead of the 422 of a fixed 1 us step;
// - with 'Solver/Max Newton iterations' = 2, steps that need a third
//   iteration are cut by 'Cut factor' and redone (counted in
//   time_step_cuts), and the run still reaches its end;
// - 'Displacement limit' bounds every step's largest point displacement
//   (column max_point_displacement) by limit x h, and is binding;
// - a step that cannot be cut further stops the run with a message naming
//   'Time/Minimum time step'.
// The same on one and two ranks: every decision is taken on global values.

#include "../hertz/hertz_common.h"

namespace
{
  constexpr double end_time = 2 * 0.0211 * hertz::R / 0.05;
  constexpr double h        = 2 * 0.025 * hertz::R;

  mpmcd::Statistics
  run_adaptive(std::vector<std::pair<std::string, std::string>> extra)
  {
    std::vector<std::pair<std::string, std::string>> overrides = {
      {"Grid/Cell size", mpmcd::format_number(h)},
      {"Time/Time step", "1e-6"},
      {"Time/End time", mpmcd::format_number(end_time)},
      {"Time/Adaptive", "true"},
      {"Bodies/Body 0/Linear elastic/Plane", "stress"}};
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    return mpmcd_tests::run_scene(SOURCE_DIR "/../../prm/hertz.prm", overrides);
  }

  /** Plate force at d = f R, interpolated between steps. */
  double
  force_at(const mpmcd::Statistics &s, const double f)
  {
    for (unsigned int r = 1; r < s.n_rows(); ++r)
      {
        const double da = 0.5 * s.get("wall_top_position", r - 1) / hertz::R;
        const double db = 0.5 * s.get("wall_top_position", r) / hertz::R;
        if (da < f && db >= f)
          {
            const double t  = (f - da) / (db - da);
            const auto   Fr = [&](const unsigned int i) {
              return 0.5 *
                     (s.get("wall_top_fy", i) - s.get("wall_bottom_fy", i));
            };
            return (1 - t) * Fr(r - 1) + t * Fr(r);
          }
      }
    return std::numeric_limits<double>::quiet_NaN();
  }

  double
  sum_of(const mpmcd::Statistics &s, const std::string &column)
  {
    double sum = 0;
    for (unsigned int r = 1; r < s.n_rows(); ++r)
      sum += s.get(column, r);
    return sum;
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  {
    deallog << "Growth 1.25 after steps of at most 4 Newton iterations"
            << std::endl;
    const mpmcd::Statistics s     = run_adaptive({});
    const unsigned int      n     = s.n_rows() - 1;
    bool                    grows = true;
    for (unsigned int r = 2; r < n; ++r)
      if (s.get("newton_iterations", r - 1) <= 4)
        grows =
          grows && std::abs(s.get("dt", r) / s.get("dt", r - 1) - 1.25) < 1e-12;
    if (root)
      std::cerr << "steps " << n << ", last dt " << s.get("dt", n) << std::endl;
    mpmcd_tests::check("each easy step makes the next 1.25 times larger",
                       grows);
    mpmcd_tests::check("at most 30 steps (422 at a fixed 1 us)", n <= 30);
    mpmcd_tests::check("no cut", sum_of(s, "time_step_cuts") == 0);
    mpmcd_tests::check("the last step ends at 'End time' (1e-15 s)",
                       std::abs(s.get("time", n) - end_time) < 1e-15);
    for (const double f : {0.005, 0.01, 0.02})
      {
        const double F  = force_at(s, f);
        const double FJ = mpmcd_tests::johnson_force(f * hertz::R,
                                                     hertz::R,
                                                     hertz::e_star("stress"));
        if (root)
          std::cerr << "d = " << f << " R: F/F_J - 1 = " << F / FJ - 1
                    << std::endl;
        deallog << "d = " << f << " R" << std::endl;
        mpmcd_tests::check("  F within 5% of Johnson's law",
                           std::abs(F / FJ - 1) < 0.05);
      }
  }

  {
    deallog << "Max Newton iterations = 2: steps needing more are cut"
            << std::endl;
    const mpmcd::Statistics s =
      run_adaptive({{"Solver/Max Newton iterations", "2"}});
    const unsigned int n       = s.n_rows() - 1;
    bool               halved  = true;
    double             largest = 0;
    for (unsigned int r = 1; r <= n; ++r)
      {
        largest = std::max(largest, s.get("newton_iterations", r));
        // A cut step is half of the size the previous step chose for it
        // (1.25 or 1 times the previous), per cut; the last step is
        // clipped to the end time.
        if (r > 1 && r < n && s.get("time_step_cuts", r) > 0)
          {
            const double ratio = s.get("dt", r) / s.get("dt", r - 1) *
                                 std::pow(2., s.get("time_step_cuts", r));
            halved = halved && (std::abs(ratio - 1.25) < 1e-12 ||
                                std::abs(ratio - 1) < 1e-12);
          }
      }
    if (root)
      std::cerr << "steps " << n << ", cuts " << sum_of(s, "time_step_cuts")
                << std::endl;
    mpmcd_tests::check("some steps were cut", sum_of(s, "time_step_cuts") > 0);
    mpmcd_tests::check("each cut halves the step", halved);
    mpmcd_tests::check("every accepted step converged in 2 iterations",
                       largest <= 2);
    mpmcd_tests::check("the run reaches 'End time'",
                       std::abs(s.get("time", n) - end_time) < 1e-15);
  }

  {
    const double limit = 0.05;
    deallog << "Displacement limit 0.05 cells" << std::endl;
    const mpmcd::Statistics s =
      run_adaptive({{"Time/Displacement limit", mpmcd::format_number(limit)}});
    const unsigned int n       = s.n_rows() - 1;
    double             largest = 0;
    for (unsigned int r = 1; r <= n; ++r)
      largest = std::max(largest, s.get("max_point_displacement", r));
    if (root)
      std::cerr << "steps " << n << ", largest displacement / (limit h) "
                << largest / (limit * h) << std::endl;
    mpmcd_tests::check("every step moves a point by at most limit x h",
                       largest <= limit * h * (1 + 1e-12));
    mpmcd_tests::check("the limit is binding: some step above 0.8 of it",
                       largest >= 0.8 * limit * h);
  }

  {
    deallog << "Minimum time step reached" << std::endl;
    std::string message;
    try
      {
        run_adaptive({{"Solver/Max Newton iterations", "1"},
                      {"Time/Minimum time step", "1e-7"}});
      }
    catch (const std::exception &e)
      {
        message = mpmcd::error_message(e);
      }
    if (root)
      std::cerr << message.substr(0, 300) << std::endl;
    mpmcd_tests::check("the run stops with a message",
                       message.rfind("Numerical failure in step 1 ", 0) == 0);
    mpmcd_tests::check("it names 'Time/Minimum time step'",
                       message.find("'Time/Minimum time step'") !=
                         std::string::npos);
    mpmcd_tests::check("and the last failure's reason",
                       message.find("'Solver/Max Newton iterations'") !=
                         std::string::npos);
  }
}
