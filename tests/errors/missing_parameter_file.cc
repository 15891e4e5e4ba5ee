// A parameter file that does not exist, or is a directory, is named in the
// error (and a directory is not read as an empty file, i.e. the default
// scene).

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  deallog << "no such file" << std::endl;
  std::filesystem::remove("nosuch.prm");
  check_failure(run("nosuch.prm"),
                {"Cannot open the parameter file", "'nosuch.prm'"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "a directory" << std::endl;
  std::filesystem::create_directories("adirectory.prm");
  // Only that the message names the file is required of its wording.
  check_failure(run("adirectory.prm"),
                {"adirectory.prm"},
                {"mpmcd: error: ", ""});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));
}
