// An output directory that cannot be created (a path below a regular file:
// the tests run as root, so permission bits would not stop them) is
// rejected, naming the parameter and the path; the file is left alone.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  write_file("afile", "not a directory\n");
  for (const std::string directory : {"afile/sub", "afile"})
    {
      deallog << "Directory = " << directory << std::endl;
      write_file("bad.prm",
                 replace(base_scene,
                         "set Directory = out",
                         "set Directory = " + directory));
      check_failure(run("bad.prm"),
                    {"'Output/Directory'",
                     "'" + directory + "'",
                     "writable directory"});
      mpmcd_tests::check("the file is unchanged",
                         std::filesystem::is_regular_file("afile") &&
                           read_file("afile") == "not a directory\n");
    }
}
