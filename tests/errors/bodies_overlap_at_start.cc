// Bodies whose outlines overlap at the start (more than touching) are
// refused before anything is written, naming both bodies and where the
// input gives them: two listed disks overlapping by a cell, a rectangle
// over a disk, and two grains of a packing file. Touching disks run.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

namespace
{
  /**
   * The base scene with its one body replaced by @p bodies (the lines of
   * the subsection 'Bodies' after 'Number of bodies').
   */
  std::string
  scene_with(const std::string &bodies)
  {
    return replace(base_scene,
                   "  set Number of bodies = 1\n"
                   "  subsection Body 0\n"
                   "    set Shape  = disk\n"
                   "    set Center = 6e-4, 6e-4\n"
                   "    set Radius = 4e-4\n"
                   "  end\n",
                   bodies);
  }

  /** Two disks of radius 3e-4 m, the second at @p x1. */
  std::string
  two_disks(const std::string &x1)
  {
    return scene_with("  set Number of bodies = 2\n"
                      "  subsection Body 0\n"
                      "    set Center = 3e-4, 6e-4\n"
                      "    set Radius = 3e-4\n"
                      "  end\n"
                      "  subsection Body 1\n"
                      "    set Center = " +
                      x1 +
                      ", 6e-4\n"
                      "    set Radius = 3e-4\n"
                      "  end\n");
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");

  deallog << "two disks overlapping by a cell (1e-4 m)" << std::endl;
  write_file("disks.prm", two_disks("8e-4"));
  const Result r = run("disks.prm");
  check_failure(r,
                {"Body 0 ('Bodies/Body 0') and Body 1 ('Bodies/Body 1') "
                 "overlap at the start by ",
                 "centres 0.0005 m apart",
                 "at most touching"},
                {"start by ", " m (radii"});
  const auto   p = r.err.find("start by ");
  const double depth =
    p == std::string::npos ? 0 : std::atof(r.err.c_str() + p + 9);
  mpmcd_tests::check("the stated depth is 1e-4 m (1e-9 relative)",
                     std::abs(depth - 1e-4) < 1e-13);
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "a rectangle over a disk" << std::endl;
  write_file("rectangle.prm",
             scene_with("  set Number of bodies = 2\n"
                        "  subsection Body 0\n"
                        "    set Center = 3e-4, 6e-4\n"
                        "    set Radius = 2e-4\n"
                        "  end\n"
                        "  subsection Body 1\n"
                        "    set Shape        = rectangle\n"
                        "    set Lower corner = 4e-4, 3e-4\n"
                        "    set Upper corner = 9e-4, 9e-4\n"
                        "  end\n"));
  check_failure(run("rectangle.prm"),
                {"Body 0 ('Bodies/Body 0') and Body 1 ('Bodies/Body 1') "
                 "overlap at the start by an area of ",
                 "m^2"},
                {"area of ", " m^2"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "two grains of a packing file, among others" << std::endl;
  std::string grains = "# x y r\n";
  for (unsigned int i = 0; i < 5; ++i)
    for (unsigned int j = 0; j < 5; ++j)
      grains += std::to_string(2e-4 + 2e-4 * i) + " " +
                std::to_string(3e-4 + 2e-4 * j) + " 8e-5\n";
  grains += "1.5e-4 3e-4 8e-5\n";
  write_file("grains.txt", grains);
  write_file("packing.prm",
             scene_with("  set Number of bodies = 0\n"
                        "end\n"
                        "subsection Packing\n"
                        "  set Source = file\n"
                        "  set File   = grains.txt\n"));
  check_failure(run("packing.prm"),
                {"Body 0 (packing file './grains.txt', line 2, "
                 "'Packing/File') and Body 25 (packing file './grains.txt', "
                 "line 27, 'Packing/File') overlap at the start by ",
                 "centres 5e-05 m apart"},
                {"start by ", " m (radii"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "touching disks run" << std::endl;
  std::filesystem::remove_all("out");
  write_file("touching.prm", two_disks("9e-4"));
  const Result ok = run("touching.prm");
  mpmcd_tests::check("exit status 0, no error",
                     ok.status == 0 &&
                       ok.err.find("error") == std::string::npos);
  deallog << "the packing file without the extra grain runs" << std::endl;
  std::filesystem::remove_all("out");
  write_file("grains.txt", grains.substr(0, grains.rfind("1.5e-4")));
  const Result ok2 = run("packing.prm");
  mpmcd_tests::check("exit status 0, no error",
                     ok2.status == 0 &&
                       ok2.err.find("error") == std::string::npos);
}
