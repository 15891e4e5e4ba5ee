// --set with an entry or a section that does not exist, or without a
// value, is rejected, naming the setting.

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
  for (const std::string setting :
       {"Time/Tme step=1e-7", "Tyme/Time step=1e-7", "Time step=1e-7"})
    {
      deallog << "--set '" << setting << "'" << std::endl;
      check_failure(run("good.prm --set '" + setting + "'"),
                    {"--set '" + setting + "'", "not yet declared"});
      mpmcd_tests::check("output directory untouched",
                         marked_directory_intact("out"));
    }
  deallog << "--set 'Time/Time step'" << std::endl;
  check_failure(run("good.prm --set 'Time/Time step'"),
                {"--set 'Time/Time step'", "Section/Parameter=value"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));
}
