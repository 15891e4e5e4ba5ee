// A misspelt parameter, an entry that does not exist, and a subsection that
// does not exist are rejected with the file, the line and the name.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  deallog << "misspelt entry 'Tme step'" << std::endl;
  make_marked_directory("out");
  write_file("misspelt.prm",
             replace(base_scene, "set Time step", "set Tme step"));
  check_failure(run("misspelt.prm"),
                {"misspelt.prm", "Line <4>", "Tme step", "No entry"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "entry 'Colour' in a body" << std::endl;
  write_file("colour.prm",
             replace(base_scene,
                     "set Radius = 4e-4",
                     "set Radius = 4e-4\n    set Colour = red"));
  check_failure(run("colour.prm"), {"colour.prm", "Colour", "No entry"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));

  deallog << "subsection 'Physiks'" << std::endl;
  write_file("section.prm",
             replace(base_scene, "subsection Physics", "subsection Physiks"));
  check_failure(run("section.prm"),
                {"section.prm", "Physiks", "no such subsection"});
  mpmcd_tests::check("output directory untouched",
                     marked_directory_intact("out"));
}
