// A 3D scene ('Dimension = 3') asking for what 3D does not have yet (issue
// 22): the wall-contact rule 'lines and outline', a 2D point in a 3D
// scene, a box of four walls and a packing file of disks
// ('x y r') are rejected with the parameter's name and the rule;
// the scene without them (with friction at the wall) runs.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

namespace
{
  const std::string scene_3d = R"(
set Dimension = 3
subsection Time
  set End time  = 3e-7
  set Time step = 1e-7
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0, 0
  set Upper corner = 1.2e-3, 1.2e-3, 1.2e-3
end
subsection Physics
  set Gravity = 0, 0, -9.81
end
subsection Bodies
  set Number of bodies = 1
  subsection Body 0
    set Shape  = disk
    set Center = 6e-4, 6e-4, 6e-4
    set Radius = 4e-4
  end
end
subsection Walls
  set Names = floor
  subsection floor
    set Point  = 0, 0, 1e-4
    set Normal = 0, 0, 1
    set Friction coefficient = 0.5
  end
end
subsection Output
  set Directory = out
  set Interval  = 0
  set Progress  = false
  set Timer summary = false
end
)";
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  deallog << "wall contacts on lines and outline in 3D" << std::endl;
  make_marked_directory("out");
  write_file("outline.prm",
             replace(scene_3d,
                     "subsection Output",
                     "subsection Contact\n  set Wall contacts = lines and "
                     "outline\nend\n"
                     "subsection Output"));
  check_failure(run("outline.prm"), {"Contact/Wall contacts", "grid lines"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "a 2D point in a 3D scene" << std::endl;
  write_file("point.prm",
             replace(scene_3d,
                     "set Center = 6e-4, 6e-4, 6e-4",
                     "set Center = 6e-4, 6e-4"));
  check_failure(run("point.prm"), {"point.prm", "Center"});

  deallog << "a box of four walls in 3D" << std::endl;
  write_file("box.prm",
             replace(scene_3d,
                     "subsection Output",
                     "subsection Box\n  set Walls = floor, floor, floor, "
                     "floor\nend\nsubsection Output"));
  check_failure(run("box.prm"), {"Box/Walls", "six walls"});

  deallog << "a 2D packing file in a 3D scene" << std::endl;
  write_file("disks.txt", "# x y r\n6e-4 6e-4 4e-4\n");
  write_file("packing.prm",
             replace(scene_3d,
                     "subsection Output",
                     "subsection Packing\n  set Source = file\n  set File = "
                     "disks.txt\nend\nsubsection Output"));
  check_failure(run("packing.prm"),
                {"Packing/File", "disks.txt", "line 2", "four numbers"});

  deallog << "the 3D scene itself" << std::endl;
  std::filesystem::remove_all("out");
  write_file("ok.prm", scene_3d);
  const Result ok = run("ok.prm");
  mpmcd_tests::check("exit status 0, no error",
                     ok.status == 0 &&
                       ok.err.find("error") == std::string::npos);
}
