// The 3D compaction scene, prm/compaction-3d.prm, on eight spheres read
// from a packing file ('x y z r'): two layers of two by two neo-Hookean
// spheres (radii 0.46-0.5 mm, centres off a lattice by up to 20 um) in the
// box of six walls, the top wall moved onto the packing and then down at
// 5 m/s for 40 us (16 steps), frictionless and with mu = 0.5 on spheres and
// walls. Checked at every step:
// - the box statistics follow from the walls: vertical strain
//   eps = ln(h0 / (h0 - 5 m/s t)) and phi = phi_0 (V_s / V_s0) exp(eps)
//   (relative 1e-9), and top_stress is the top wall's force over the box's
//   cross-section, width times depth (1e-12);
// - the volume covered by two spheres at once (overlap_area, the 3D
//   overlap_volume() over the box) stays below 1e-3 of the box;
// - the energy of the spheres (kinetic plus strain) never exceeds the work
//   the top wall has done on them (2% for the work's quadrature);
// and at the end each upper sphere touches the one below (coordination at
// least 1) and the packing fraction has risen by more than 10%.

#include <mpmcd/base/utilities.h>
#include <mpmcd/scene/packing.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <filesystem>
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

  // Two layers of 2 x 2 spheres, 10 um apart and from the walls.
  const double                       w = 2.04e-3;
  std::vector<mpmcd::PackedGrain<3>> spheres;
  for (unsigned int k = 0; k < 8; ++k)
    {
      const double r  = 5e-4 - 5e-6 * k;
      const double dx = 2e-5 * std::sin(1.0 + k), dy = 2e-5 * std::cos(2.0 * k);
      spheres.push_back(
        {Point<3>((k % 2 == 0 ? 5.1e-4 : 1.53e-3) + (5e-4 - r) * dx / 2e-5,
                  ((k / 2) % 2 == 0 ? 5.1e-4 : 1.53e-3) +
                    (5e-4 - r) * dy / 2e-5,
                  k < 4 ? 5.1e-4 : 1.53e-3),
         r});
    }
  const std::string file =
    (std::filesystem::current_path() / "spheres-8.txt").string();
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    mpmcd::write_packing(file, spheres, "8 spheres in two layers");
  MPI_Barrier(MPI_COMM_WORLD);

  for (const std::string mu : {"0", "0.5"})
    {
      std::vector<std::pair<std::string, std::string>> overrides = {
        {"Time/End time", "4e-5"},
        {"Grid/Upper corner", "2.29e-3, 2.29e-3, 2.29e-3"},
        {"Packing/Source", "file"},
        {"Packing/File", file},
        {"Walls/right/Point", mpmcd::format_number(w) + ", 0, 0"},
        {"Walls/front/Point", "0, " + mpmcd::format_number(w) + ", 0"},
        {"Walls/top/Point", "0, 0, 2.2e-3"},
        {"Contact/Friction coefficient", mu}};
      for (const std::string wall :
           {"left", "right", "bottom", "top", "back", "front"})
        overrides.emplace_back("Walls/" + wall + "/Friction coefficient", mu);
      const mpmcd::Statistics s =
        mpmcd_tests::run_scene<3>(SOURCE_DIR "/../../prm/compaction-3d.prm",
                                  overrides);
      const unsigned int n  = s.n_rows();
      const double       h0 = s.get("box_height", 0);
      double worst_strain = 0, worst_phi = 0, worst_stress = 0, overlap = 0;
      double work = 0, excess = 0;
      for (unsigned int r = 1; r < n; ++r)
        {
          const double t   = s.get("time", r);
          const double eps = std::log(h0 / (h0 - 5 * t));
          worst_strain =
            std::max(worst_strain,
                     std::abs(s.get("vertical_strain", r) / eps - 1));
          const double phi =
            s.get("packing_fraction", 0) * s.get("solid_volume", r) /
            s.get("solid_volume", 0) * std::exp(s.get("vertical_strain", r));
          worst_phi =
            std::max(worst_phi,
                     std::abs(s.get("packing_fraction", r) / phi - 1));
          const double fz = s.get("wall_top_fz", r);
          if (fz != 0)
            worst_stress =
              std::max(worst_stress,
                       std::abs(s.get("top_stress", r) / (fz / (w * w)) - 1));
          overlap = std::max(overlap, s.get("overlap_area", r));
          // The spheres push the top wall up (fz > 0); it moves down at
          // 5 m/s and does the work 5 fz dt on them.
          work += 5 * fz * s.get("dt", r);
          excess = std::max(excess,
                            s.get("kinetic_energy", r) +
                              s.get("strain_energy", r) - 1.02 * work);
        }
      const double phi_0 = s.get("packing_fraction", 0);
      const double phi_1 = s.get("packing_fraction", n - 1);
      std::cerr << "mu = " << mu << ": h0 " << h0 << ", phi " << phi_0 << " -> "
                << phi_1 << ", largest overlap " << overlap << ", coordination "
                << s.get("coordination", n - 1) << ", work " << work
                << ", energy "
                << s.get("kinetic_energy", n - 1) +
                     s.get("strain_energy", n - 1)
                << std::endl;
      deallog << "mu = " << mu << ": " << n - 1 << " steps" << std::endl;
      double top = 0;
      for (const auto &sphere : spheres)
        top = std::max(top, sphere.center[2] + sphere.radius);
      mpmcd_tests::check("the top wall moved onto the packing: h0 = the "
                         "highest sphere's top (1e-12)",
                         std::abs(h0 / top - 1) < 1e-12);
      mpmcd_tests::check("vertical strain = ln(h0/h) of the wall's motion",
                         worst_strain < 1e-9);
      mpmcd_tests::check("phi = phi_0 (V_s/V_s0) exp(eps)", worst_phi < 1e-9);
      mpmcd_tests::check("top stress = top wall force / (width x depth)",
                         worst_stress < 1e-12);
      mpmcd_tests::check("volume covered twice below 1e-3 of the box",
                         overlap < 1e-3);
      mpmcd_tests::check("energy never above the top wall's work", excess <= 0);
      mpmcd_tests::check("the layers touch at the end (coordination at "
                         "least 1)",
                         s.get("coordination", n - 1) >= 1);
      mpmcd_tests::check("the packing fraction has risen by 10% or more",
                         phi_1 > 1.1 * phi_0);
    }
}
