// A step whose Newton iteration does not converge within
// 'Solver/Max Newton iterations' stops the run with the step, its time
// interval and the residual history; what was written so far may stay.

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
  const Result r = run("good.prm --set 'Solver/Max Newton iterations=1'");
  check_failure(r,
                {"Newton",
                 "did not converge",
                 "step 1 ",
                 "'Solver/Max Newton iterations'",
                 "iteration 1: C1 = ",
                 "C2 = "});
  // The time interval of the step: t = 0 s to dt = 1e-7 s.
  const auto p  = r.err.find("(t = ");
  double     t0 = -1, t1 = -1;
  if (p != std::string::npos)
    {
      std::istringstream in(r.err.substr(p + 5));
      std::string        s, to;
      in >> t0 >> s >> to >> t1;
    }
  mpmcd_tests::check("it states the step's interval t = 0 to 1e-7 s (1e-6 dt)",
                     std::abs(t0) < 1e-13 && std::abs(t1 - 1e-7) < 1e-13);
  mpmcd_tests::check("the marker of the directory is still there",
                     marked_directory_intact("out", true));

  // With enough iterations the same scene runs.
  std::filesystem::remove_all("out");
  const Result ok = run("good.prm");
  mpmcd_tests::check("with the default iterations it runs (exit status 0)",
                     ok.status == 0 && ok.err.empty());
}
