// Five soft disks compressed to a vertical strain of 0.3, frictionless and
// with mu = 0.5 between the disks and on the walls (compaction_common.h):
// the packing fraction rises at every step, the outlines do not
// interpenetrate (no marker deeper than h/4 in another body), the mass is
// exact and no step fails; the same on two ranks.

#include "compaction_common.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;
  mpmcd_tests::run_short_compaction(0);
  mpmcd_tests::run_short_compaction(0.5);
}
