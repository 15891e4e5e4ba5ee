// The paper's rolling disk (prm/rolling.prm) on a wall along a grid line
// with gravity turned by the incline angle ('Physics/Incline method =
// rotate gravity'): the same physics as the inclined wall without a wall
// that cuts cells. s tends to the rigid 1/3 as xi decreases, within 5% at
// xi = 0.05 and 2% at 0.025; omega R / v within 5% of 1; the centre neither
// lifts off nor sinks by 1e-3 R.

#include "rolling_common.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);
  rolling::check_rolling("rotate gravity");
}
