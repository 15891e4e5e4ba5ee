// The disk of prm/rolling.prm on a frictionless incline slides without
// turning: s = (x_cm - x_0) / (g t^2 sin(theta)) within 2% of 1/2 at
// xi = 0.05, for both incline methods (inclined wall, turned gravity), and
// the spin stays below 1e-3 of v / R.

#include "rolling_common.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);
  for (const std::string method : {"rotate geometry", "rotate gravity"})
    {
      const rolling::Result r = rolling::run(0.05, method, 0, 0.01);
      deallog << method << ", mu = 0:" << std::endl;
      mpmcd_tests::check("  s within 2% of 1/2",
                         std::abs(r.s / 0.5 - 1) < 0.02);
      mpmcd_tests::check("  |omega R / v| below 1e-3", std::abs(r.spin) < 1e-3);
    }
}
