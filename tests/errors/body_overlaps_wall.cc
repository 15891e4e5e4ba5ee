// A body that starts behind a wall is rejected before anything is written,
// naming the body, the wall, the depth and the parameter to change.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  deallog << "disk 1e-4 m behind the floor" << std::endl;
  write_file("overlap.prm",
             replace(base_scene,
                     "set Point  = 0, 1e-4",
                     "set Point  = 0, 3e-4"));
  const Result r = run("overlap.prm");
  check_failure(r,
                {"Body 0",
                 "overlaps the wall 'floor'",
                 "behind the plane",
                 "Walls/floor/Point"},
                {"lies ", " m behind"});
  // The depth it states: the disk's lowest point is at 2e-4, the floor at
  // 3e-4 (the outline is a polygon, so up to 2e-7 less).
  const auto   p = r.err.find("its outline lies ");
  const double depth =
    p == std::string::npos ? 0 : std::atof(r.err.c_str() + p + 17);
  mpmcd_tests::check("the stated depth is 1e-4 m (1%)",
                     std::abs(depth - 1e-4) < 1e-6);
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "a disk touching the floor is fine" << std::endl;
  write_file("touching.prm",
             replace(base_scene,
                     "set Point  = 0, 1e-4",
                     "set Point  = 0, 2e-4"));
  std::filesystem::remove_all("out");
  const Result ok = run("touching.prm");
  mpmcd_tests::check("exit status 0, no error",
                     ok.status == 0 &&
                       ok.err.find("error") == std::string::npos);
}
