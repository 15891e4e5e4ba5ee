// Step-3's scene as a test, so that it does not rot: the first 20 us of
// prm/compaction.prm (30 soft disks from prm/packings/compaction-30.txt,
// the top wall at 5 m/s, dt = 1 us), frictionless and with mu = 0.5. The
// packing file is found next to the scene; the box height, packing
// fraction and vertical strain follow from the wall's motion:
// phi / phi_0 = (V_s / V_s0) exp(eps) and eps = ln(h0 / (h0 - 5 m/s t))
// (relative 1e-9), and the packing fraction rises.

#include "../tests.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;
  for (const std::string mu : {"0", "0.5"})
    {
      std::vector<std::pair<std::string, std::string>> overrides = {
        {"Time/End time", "2e-5"}, {"Contact/Friction coefficient", mu}};
      for (const std::string wall : {"left", "right", "bottom", "top"})
        overrides.emplace_back("Walls/" + wall + "/Friction coefficient", mu);
      const mpmcd::Statistics s =
        mpmcd_tests::run_scene(SOURCE_DIR "/../../prm/compaction.prm",
                               overrides);
      const unsigned int n            = s.n_rows();
      const double       h0           = s.get("box_height", 0);
      double             worst_strain = 0, worst_phi = 0;
      bool               rising = true;
      for (unsigned int r = 1; r < n; ++r)
        {
          const double eps = std::log(h0 / (h0 - 5 * s.get("time", r)));
          worst_strain =
            std::max(worst_strain,
                     std::abs(s.get("vertical_strain", r) / eps - 1));
          const double phi =
            s.get("packing_fraction", 0) * s.get("solid_volume", r) /
            s.get("solid_volume", 0) * std::exp(s.get("vertical_strain", r));
          worst_phi =
            std::max(worst_phi,
                     std::abs(s.get("packing_fraction", r) / phi - 1));
          rising = rising && s.get("packing_fraction", r) >
                               s.get("packing_fraction", r - 1);
        }
      deallog << "mu = " << mu << ": " << n - 1 << " steps" << std::endl;
      mpmcd_tests::check("the packing's box height h0 in (5.8, 5.9) mm",
                         h0 > 5.8e-3 && h0 < 5.9e-3);
      mpmcd_tests::check("vertical strain = ln(h0/h) of the wall's motion",
                         worst_strain < 1e-9);
      mpmcd_tests::check("phi = phi_0 (V_s/V_s0) exp(eps)", worst_phi < 1e-9);
      mpmcd_tests::check("packing fraction rises at every step", rising);
    }
}
