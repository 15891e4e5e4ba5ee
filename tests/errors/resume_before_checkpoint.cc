// --resume with a 'Time/End time' before the time of the checkpoint is
// refused, naming the parameter and both times, and leaves the output
// directory of the earlier run as it was. An end time at or after the
// checkpoint resumes.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

namespace
{
  /**
   * The names and contents of the files in @p directory.
   */
  std::map<std::string, std::string>
  contents(const std::string &directory)
  {
    std::map<std::string, std::string> files;
    for (const auto &entry : std::filesystem::directory_iterator(directory))
      files[entry.path().filename().string()] =
        read_file(entry.path().string());
    return files;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  // The earlier run: 3 steps to t = 3e-7 s, ending with a checkpoint.
  std::filesystem::remove_all("out");
  write_file("run.prm",
             base_scene + "subsection Checkpoint\n  set Interval = 2\nend\n");
  const Result first = run("run.prm");
  mpmcd_tests::check("the first run succeeds with a checkpoint",
                     first.status == 0 &&
                       std::filesystem::exists("out/checkpoint.bin"));
  write_file("out/marker.txt", "results of an earlier run\n");
  const std::map<std::string, std::string> before = contents("out");

  deallog << "End time 1e-7 s before the checkpoint's 3e-7 s" << std::endl;
  check_failure(run("run.prm --set 'Time/End time=1e-7' --resume out"),
                {"Cannot resume from 'out/checkpoint.bin'",
                 "parameter 'Time/End time' = 1e-07 s lies before the time "
                 "of the checkpoint, t = 3e-07 s (step 3)",
                 "at least 3e-07 s"});
  mpmcd_tests::check("output directory untouched", contents("out") == before);

  deallog << "End time 0" << std::endl;
  check_failure(run("run.prm --set 'Time/End time=0' --resume out"),
                {"'Time/End time' = 0 s lies before"});
  mpmcd_tests::check("output directory untouched", contents("out") == before);

  deallog << "End time at the checkpoint, and after it" << std::endl;
  const Result same = run("run.prm --resume out");
  mpmcd_tests::check("exit status 0, no error",
                     same.status == 0 &&
                       same.err.find("error") == std::string::npos);
  const Result later = run("run.prm --set 'Time/End time=5e-7' --resume out");
  mpmcd_tests::check("exit status 0, no error",
                     later.status == 0 &&
                       later.err.find("error") == std::string::npos);
  mpmcd_tests::check("it went on to step 5",
                     later.out.find("at step 3") != std::string::npos &&
                       lines(read_file("out/statistics.csv")).size() == 7);
}
