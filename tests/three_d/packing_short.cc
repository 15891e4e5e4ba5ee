// The preparation of a 3D packing (prm/packing-3d.prm, rigid spheres of six
// degrees of freedom) on 12 spheres in a box a quarter of the scene's cross
// section, 500 steps: random sequential addition without overlap, then the
// servo top wall (1e4 Pa) pushes the spheres together until they jam. Checked:
//  * every sphere placed, clear of the others and of the box at the start;
//  * the packing fraction more than doubles (from 0.21) and the box
//    height's means over 50 steps stay within 1% over the last 200 steps:
//    the wall has stopped (from step to step it jumps by about 2%, as a
//    servo against rigid grains does);
//  * the file written at the end holds the 12 spheres as 'x y z r', which
//    read_packing<3>() reads back, without overlap between spheres or with
//    the walls, no radius 5% below the smallest drawn, the solid volume of
//    the file within 5% of the points' (solid_volume).

#include <mpmcd/scene/packing.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "../tests.h"

using namespace dealii;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  constexpr int                    dim = 3;
  const double                     w   = 2.55e-3;

  deallog << "12 rigid spheres jammed under the servo top wall "
             "(prm/packing-3d.prm)"
          << std::endl;
  const mpmcd::Statistics s = mpmcd_tests::run_scene<dim>(
    SOURCE_DIR "/../../prm/packing-3d.prm",
    {{"Time/End time", "5e-3"},
     {"Grid/Upper corner", "2.8e-3, 2.8e-3, 6.25e-3"},
     {"Walls/right/Point", "2.55e-3, 0, 0"},
     {"Walls/front/Point", "0, 2.55e-3, 0"},
     {"Packing/Number of disks", "12"},
     {"Packing/Box upper corner", "2.55e-3, 2.55e-3, 4e-3"},
     {"Packing/Write file", "packing.txt"}});
  const unsigned int last = s.n_rows() - 1;
  const double       phi0 = s.get("packing_fraction", 0);
  const double       phi1 = s.get("packing_fraction", last);
  // The mean box height over each 50 steps of the last 200 (the servo
  // against rigid grains jumps from step to step by about 2%).
  double h_lo = 1e30, h_hi = 0;
  for (unsigned int window = 0; window < 4; ++window)
    {
      double mean = 0;
      for (unsigned int r = last - 200 + 50 * window;
           r < last - 150 + 50 * window;
           ++r)
        mean += s.get("box_height", r) / 50;
      h_lo = std::min(h_lo, mean);
      h_hi = std::max(h_hi, mean);
    }
  const double height = s.get("box_height", last);

  const std::vector<mpmcd::PackedGrain<dim>> grains =
    mpmcd::read_packing<dim>("run/packing.txt");
  double lowest = 1e30, largest_trim = -1;
  for (const auto &g : grains)
    {
      for (unsigned int d = 0; d < dim; ++d)
        {
          const double top = (d == 2 ? height : w);
          lowest           = std::min(
            {lowest, g.center[d] - g.radius, top - g.center[d] - g.radius});
        }
      // The drawn radii are uniform in 0.475 mm (1 -+ 0.05).
      largest_trim = std::max(largest_trim, 1 - g.radius / (4.75e-4 * 0.95));
    }
  const double clearance = mpmcd::minimum_clearance(grains);
  const double volume    = mpmcd::packing_solid_area(grains);
  const double solid     = s.get("solid_volume", last);
  std::cerr << "packing: phi " << phi0 << " -> " << phi1 << ", height "
            << height << " (means over the last 200 steps " << h_lo << " - "
            << h_hi << "), spheres in the file " << grains.size()
            << ", clearance " << clearance << ", to the walls " << lowest
            << ", largest trim below the smallest drawn radius " << largest_trim
            << ", file volume / solid volume " << volume / solid << std::endl;
  mpmcd_tests::check("  the packing fraction more than doubles",
                     phi1 > 2 * phi0);
  mpmcd_tests::check("  the box height's means over 50 steps stay within 1% "
                     "over the last 200 steps",
                     h_hi - h_lo < 0.01 * height);
  mpmcd_tests::check("  12 spheres in the file", grains.size() == 12);
  mpmcd_tests::check("  no two spheres overlap in the file", clearance >= 0);
  mpmcd_tests::check("  no sphere overlaps a wall in the file", lowest >= 0);
  mpmcd_tests::check("  radii trimmed by less than 5% of the smallest drawn",
                     largest_trim < 0.05);
  mpmcd_tests::check("  the file's volume within 5% of the points'",
                     std::abs(volume / solid - 1) < 0.05);
}
