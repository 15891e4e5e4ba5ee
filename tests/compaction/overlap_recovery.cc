// 'Contact/Overlap recovery speed' on the first 40 us of prm/compaction.prm
// (30 soft disks, frictionless) at the paper's step of 0.1 us: the gap rule
// closes an overlap of the outlines g < 0 within one step, a speed of order
// |g|/dt, which feeds energy into the bodies at every step; limited to
// 0.5 m/s, the kinetic plus strain energy stays within 2% of the energy
// exchanged with the walls of the initial energy plus the work done
// (energy_excess <= 0.02 in every row), the limit cuts the largest excess at
// least fivefold, and the outlines' overlap stays below 1e-3 of the box area
// (overlap_area) in every row.

#include "../tests.h"

namespace
{
  struct Extremes
  {
    double energy_excess = -1, overlap_area = 0;
  };

  Extremes
  run(const std::string &speed)
  {
    const mpmcd::Statistics s =
      mpmcd_tests::run_scene(SOURCE_DIR "/../../prm/compaction.prm",
                             {{"Time/End time", "4e-5"},
                              {"Time/Time step", "1e-7"},
                              {"Solver/Tangent update", "when needed"},
                              {"Contact/Overlap recovery speed", speed}});
    Extremes e;
    for (unsigned int r = 0; r < s.n_rows(); ++r)
      {
        e.energy_excess = std::max(e.energy_excess, s.get("energy_excess", r));
        e.overlap_area  = std::max(e.overlap_area, s.get("overlap_area", r));
      }
    return e;
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;
  using mpmcd_tests::check;
  const Extremes unlimited = run("0");
  const Extremes limited   = run("0.5");
  deallog << "no limit: largest energy_excess "
          << (unlimited.energy_excess > 0.05 ? "above" : "below") << " 0.05"
          << std::endl;
  check("limit 0.5 m/s: energy_excess <= 0.02 in every row",
        limited.energy_excess <= 0.02);
  check("the limit cuts the largest energy_excess at least fivefold",
        5 * limited.energy_excess <= unlimited.energy_excess);
  check("overlap_area below 1e-3 in every row, without and with the limit",
        unlimited.overlap_area < 1e-3 && limited.overlap_area < 1e-3);
}
