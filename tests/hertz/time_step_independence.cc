// Hertz contact at xi = 0.05, plane stress: the plate force F(d) is the same
// within 0.1% (0.045% measured after issue 23) for dt = 0.1 us (the paper's
// step), 1 us and 10 us, for
// 0.005 R <= d <= 0.02 R. The gap rule must not make the contact force
// depend on the time step.

#include "hertz_common.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);
  const std::vector<double>                steps = {1e-7, 1e-6, 1e-5};
  std::vector<mpmcd::Statistics>           runs;
  for (const double dt : steps)
    runs.push_back(hertz::run("stress", 0.05, dt, 0.0211));

  for (const double f : {0.005, 0.01, 0.02})
    {
      double lo = 1e300, hi = 0;
      for (const auto &s : runs)
        {
          const double F = hertz::force_at(s, f);
          lo             = std::min(lo, F);
          hi             = std::max(hi, F);
        }
      std::cerr << f << ' ' << hi / lo - 1 << std::endl;
      deallog << "d = " << f << " R: max F / min F - 1 over dt within 0.1%"
              << std::endl;
      mpmcd_tests::check("  F", hi / lo - 1 < 1e-3);
    }
}
