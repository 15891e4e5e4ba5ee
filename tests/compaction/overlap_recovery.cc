// 'Contact/Overlap recovery speed' on the first 40 us of prm/compaction.prm
// (30 soft disks, frictionless) at the paper's step of 0.1 us. With the gap
// measured at the node only ('Contact/Gap patch = 0') the outlines overlap
// between the nodes, and the gap rule closes an overlap g < 0 within one
// step, a speed of order |g|/dt, which feeds energy into the bodies at every
// step: the largest energy_excess is above 0.05; limited to 0.5 m/s, the
// kinetic plus strain energy stays within 2% of the initial energy plus the
// work done (energy_excess <= 0.02 in every row) and the limit cuts the
// largest excess at least fivefold. With the gap over the node's patch (the
// default 'Gap patch = 0.5') the overlaps are not made in the first place:
// without any limit energy_excess stays <= 0.02 in every row. In all three
// runs the outlines' overlap stays below 1e-3 of the box area
// (overlap_area) in every row.

#include "../tests.h"

namespace
{
  struct Extremes
  {
    double energy_excess = -1, overlap_area = 0;
  };

  Extremes
  run(const std::string &speed, const std::string &patch)
  {
    const mpmcd::Statistics s =
      mpmcd_tests::run_scene(SOURCE_DIR "/../../prm/compaction.prm",
                             {{"Time/End time", "4e-5"},
                              {"Time/Time step", "1e-7"},
                              {"Solver/Tangent update", "when needed"},
                              {"Contact/Overlap recovery speed", speed},
                              {"Contact/Gap patch", patch}});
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
  const Extremes unlimited = run("0", "0");
  const Extremes limited   = run("0.5", "0");
  const Extremes patch     = run("0", "0.5");
  deallog << "gap at the node, no limit: largest energy_excess "
          << (unlimited.energy_excess > 0.05 ? "above" : "below") << " 0.05"
          << std::endl;
  check("gap at the node, limit 0.5 m/s: energy_excess <= 0.02 in every row",
        limited.energy_excess <= 0.02);
  check("the limit cuts the largest energy_excess at least fivefold",
        5 * limited.energy_excess <= unlimited.energy_excess);
  check("gap over the patch, no limit: energy_excess <= 0.02 in every row",
        patch.energy_excess <= 0.02);
  check("overlap_area below 1e-3 in every row, in all three runs",
        unlimited.overlap_area < 1e-3 && limited.overlap_area < 1e-3 &&
          patch.overlap_area < 1e-3);
}
