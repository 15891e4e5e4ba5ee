// Values that do not match their pattern, in the file and through --set,
// are rejected with the entry, the value and the pattern.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  deallog << "Time step = abc" << std::endl;
  write_file("abc.prm",
             replace(base_scene,
                     "set Time step = 1e-7",
                     "set Time step = abc"));
  check_failure(run("abc.prm"),
                {"abc.prm", "Time step", "abc", "does not match", "Double"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "Center with one coordinate" << std::endl;
  write_file("center.prm",
             replace(base_scene,
                     "set Center = 6e-4, 6e-4",
                     "set Center = 6e-4"));
  check_failure(run("center.prm"),
                {"center.prm", "Center", "6e-4", "does not match", "length 2"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "Shape = square" << std::endl;
  write_file("shape.prm",
             replace(base_scene, "set Shape  = disk", "set Shape  = square"));
  check_failure(run("shape.prm"),
                {"shape.prm", "Shape", "square", "disk|rectangle"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "--set Time/Time step=abc" << std::endl;
  write_file("good.prm", base_scene);
  check_failure(run("good.prm --set 'Time/Time step=abc'"),
                {"--set", "Time/Time step=abc", "does not match", "Double"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));
}
