// Hertz contact of one disk between two plates in plane stress at
// xi = 0.025 and dt = 1 us (GIMP shape functions): the plate force F(d) is
// within 2.5% of Johnson's law for 0.005 R <= d <= 0.02 R (2.02% measured
// after issue 23), no material point
// passes a plate, and the run needs few Newton iterations.

#include "hertz_common.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);
  const std::string                        plane = "stress";
  const mpmcd::Statistics s = hertz::run(plane, 0.025, 1e-6, 0.0211);

  for (const double f : {0.005, 0.01, 0.015, 0.02})
    {
      const double F  = hertz::force_at(s, f);
      const double FJ = mpmcd_tests::johnson_force(f * hertz::R,
                                                   hertz::R,
                                                   hertz::e_star(plane));
      deallog << "d = " << f << " R: F/F_Johnson - 1 within 2.5%" << std::endl;
      std::cerr << f << ' ' << F / FJ - 1 << std::endl;
      mpmcd_tests::check("  F", std::abs(F / FJ - 1) < 0.025);
    }
  double min_distance = 1, max_newton = 0;
  for (unsigned int r = 0; r < s.n_rows(); ++r)
    {
      min_distance = std::min({min_distance,
                               s.get("wall_bottom_min_distance", r),
                               s.get("wall_top_min_distance", r)});
      max_newton   = std::max(max_newton, s.get("newton_iterations", r));
    }
  mpmcd_tests::check("no material point passes a plate", min_distance > 0);
  mpmcd_tests::check("at most 3 Newton iterations per step", max_newton <= 3);
}
