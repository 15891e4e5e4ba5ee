// The paper's rolling disk (prm/rolling.prm) on an inclined wall that cuts
// the grid's cells ('Physics/Incline method = rotate geometry'): s tends to
// the rigid 1/3 as xi decreases, within 5% at xi = 0.05 and 2% at 0.025; the
// disk rolls without slipping (omega R / v within 5% of 1) and neither lifts
// off nor sinks by 1e-3 R.

#include "rolling_common.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log(false, 3);
  rolling::check_rolling("rotate geometry");
}
