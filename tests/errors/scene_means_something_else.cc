// Inputs that would silently describe another scene are refused before
// anything is written: a wall named in 'Walls/Names' or a body counted by
// 'Bodies/Number of bodies' whose subsection the input never writes (it
// would take the default values), a cell larger than the grid (the grid
// would grow past 'Grid/Upper corner'), two grains of a packing file at
// the same place, and a body too small to hold a material point (NaN in its
// statistics). The near cases run.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  const auto check_refused = [](const std::string              &arguments,
                                const std::vector<std::string> &expected) {
    check_failure(run(arguments), expected);
    mpmcd_tests::check("output directory untouched",
                       marked_directory_intact("out"));
  };

  deallog << "a wall named without its subsection" << std::endl;
  write_file("no_wall.prm",
             replace(base_scene,
                     "set Names = floor",
                     "set Names = floor, top"));
  check_refused("no_wall.prm",
                {"Parameter 'Walls/Names'",
                 "'top'",
                 "'no_wall.prm' has no 'subsection top' in 'subsection "
                 "Walls'",
                 "remove the name"});

  deallog << "the same, named by --set" << std::endl;
  write_file("base.prm", base_scene);
  check_refused("base.prm --set 'Walls/Names=floor, side'",
                {"Parameter 'Walls/Names'", "'side'", "subsection side"});

  deallog << "a body counted without its subsection" << std::endl;
  write_file("no_body.prm",
             replace(base_scene,
                     "set Number of bodies = 1",
                     "set Number of bodies = 2"));
  check_refused("no_body.prm",
                {"Parameter 'Bodies/Number of bodies' = 2",
                 "'Body 1'",
                 "'no_body.prm' has no 'subsection Body 1' in 'subsection "
                 "Bodies'",
                 "lower 'Bodies/Number of bodies'"});

  deallog << "a cell larger than the grid" << std::endl;
  write_file("big_cell.prm",
             replace(base_scene,
                     "set Cell size    = 1e-4",
                     "set Cell size    = 2e-3"));
  check_refused("big_cell.prm",
                {"Parameter 'Grid/Cell size' = 2e-3",
                 "exceeds the extent of the grid",
                 "Grid/Upper corner"});

  deallog << "two grains of a packing file at the same place" << std::endl;
  write_file("grains.txt",
             "# x y r\n"
             "3e-4 6e-4 1e-4\n"
             "8e-4 6e-4 1e-4\n"
             "\n"
             "3e-4 6e-4 1e-4\n");
  write_file("coincident.prm",
             replace(base_scene,
                     "  set Number of bodies = 1\n"
                     "  subsection Body 0\n"
                     "    set Shape  = disk\n"
                     "    set Center = 6e-4, 6e-4\n"
                     "    set Radius = 4e-4\n"
                     "  end\n",
                     "  set Number of bodies = 0\n"
                     "end\n"
                     "subsection Packing\n"
                     "  set Source = file\n"
                     "  set File   = grains.txt\n"));
  check_refused("coincident.prm",
                {"Body 0 (packing file './grains.txt', line 2, "
                 "'Packing/File')",
                 "Body 2 (packing file './grains.txt', line 5, "
                 "'Packing/File')",
                 "overlap at the start",
                 "at the same place"});

  deallog << "a body too small for a material point" << std::endl;
  write_file("tiny.prm",
             replace(base_scene, "set Radius = 4e-4", "set Radius = 1e-6"));
  check_refused("tiny.prm",
                {"Body 0 ('Bodies/Body 0')",
                 "too small to hold a material point",
                 "'Grid/Cell size'",
                 "'Points per cell'"});

  // The near cases: a wall subsection that sets only default values, a
  // wall named and placed by --set, a small body with one point, and the
  // packing without its coincident grain all run.
  std::filesystem::remove_all("out");
  const auto check_runs = [](const std::string &arguments) {
    const Result r = run(arguments);
    mpmcd_tests::check("exit status 0, no error",
                       r.status == 0 &&
                         r.err.find("error") == std::string::npos);
    std::filesystem::remove_all("out");
  };
  deallog << "a wall whose subsection sets only default values" << std::endl;
  write_file("default_wall.prm",
             replace(base_scene,
                     "set Names = floor",
                     "set Names = floor, ground\n"
                     "  subsection ground\n"
                     "    set Point  = 0, 0\n"
                     "    set Normal = 0, 1\n"
                     "  end"));
  check_runs("default_wall.prm");
  deallog << "a wall named and placed by --set" << std::endl;
  check_runs("base.prm --set 'Walls/Names=floor, side' "
             "--set 'Walls/side/Point=0, 0'");
  deallog << "a disk of radius 3e-5 m (sub-cells of 5e-5 m)" << std::endl;
  write_file("small.prm",
             replace(base_scene, "set Radius = 4e-4", "set Radius = 3e-5"));
  check_runs("small.prm");
  deallog << "the packing without the coincident grain" << std::endl;
  write_file("grains.txt",
             "# x y r\n"
             "3e-4 6e-4 1e-4\n"
             "8e-4 6e-4 1e-4\n");
  check_runs("coincident.prm");
}
