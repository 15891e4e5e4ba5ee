// Command lines that mpmcd cannot use: an unknown option, no parameter
// file, two files, --set without its argument, an unknown format for
// --print-parameters, --threads without a number of at least 1.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  make_marked_directory("out");
  write_file("good.prm", base_scene);
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
    {"--frobnicate good.prm", {"Unknown option '--frobnicate'", "--help"}},
    {"", {"No parameter file given", "--help"}},
    {"good.prm other.prm",
     {"More than one parameter file", "'good.prm'", "'other.prm'"}},
    {"good.prm --set", {"--set needs an argument", "Section/Parameter=value"}},
    {"--print-parameters xml", {"--print-parameters", "'xml'", "prm or json"}},
    {"good.prm --threads 0", {"--threads", "at least 1", "'0'"}},
    {"good.prm --threads two", {"--threads", "at least 1", "'two'"}}};
  for (const auto &[arguments, expected] : cases)
    {
      deallog << "mpmcd " << arguments << std::endl;
      check_failure(run(arguments), expected);
      mpmcd_tests::check("output directory untouched",
                         marked_directory_intact("out"));
    }
}
