// Two soft disks (prm/two-disks.prm) thrown at each other at 1000 m/s,
// ten times their wave speed, are crushed: the step in which a material
// point would reach a tenth of its volume (det F < 0.1) fails, naming the
// step, the time, the body and det F and what to change; an adaptive run
// redoes the step smaller (each cut on the screen) and stops when the cut
// would go below 'Time/Minimum time step'. Before, the run exited 0 with
// points at det F = 1e-14. At 1 m/s the same scene runs.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

namespace
{
  const std::string scene = R"(
subsection Time
  set End time  = 3e-7
  set Time step = 1e-8
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 2.4e-3, 1.8e-3
end
subsection Solver
  set Displacement tolerance = 0.1
  set Energy tolerance       = 1e-3
  set Max Newton iterations  = 30
end
subsection Contact
  set Tolerance            = 1e-8
  set Max sweeps           = 100000
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Shape    = disk
    set Center   = 6e-4, 6e-4
    set Radius   = 5e-4
    set Velocity = 1000, 0
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
  subsection Body 1
    set Shape    = disk
    set Center   = 1.8e-3, 6e-4
    set Radius   = 5e-4
    set Velocity = -1000, 0
    set Density  = 990
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
end
subsection Output
  set Directory = out
  set Interval  = 0
  set Progress  = false
  set Timer summary = false
end
)";
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  write_file("crush.prm", scene);
  deallog << "fixed steps of 1e-8 s" << std::endl;
  make_marked_directory("out");
  const Result r = run("crush.prm");
  check_failure(r,
                {"Numerical failure in step 23 (t = 2.2e-07 s to 2.3e-07 s)",
                 "material points of body 0",
                 "crushed to a volume ratio det F",
                 "below 0.1",
                 "'Time/Time step'",
                 "'Time/Adaptive = true'"},
                {"V0 of ", ","});
  mpmcd_tests::check("no 'Output written'",
                     r.out.find("Output written") == std::string::npos);
  // The statistics end with the last good step, 22.
  const auto rows = lines(read_file("out/statistics.csv"));
  mpmcd_tests::check("statistics.csv holds steps 0 to 22",
                     rows.size() == 24 && rows.back().rfind("22,", 0) == 0);
  mpmcd_tests::check("the marker of the directory is still there",
                     marked_directory_intact("out", true));

  deallog << "adaptive" << std::endl;
  const Result a = run("crush.prm --set 'Time/Adaptive=true'");
  check_failure(a,
                {"the time step would have to be cut to",
                 "below 'Time/Minimum time step'",
                 "crushed to a volume ratio det F",
                 "'Time/Time step'"},
                {"Numerical failure in step ", ""});
  mpmcd_tests::check("the adaptive run cut steps that crush",
                     a.out.find("time step cut from") != std::string::npos &&
                       a.out.find("would be crushed") != std::string::npos);

  deallog << "1 m/s" << std::endl;
  const Result ok = run("crush.prm --set 'Bodies/Body 0/Velocity=1,0' --set "
                        "'Bodies/Body 1/Velocity=-1,0'");
  mpmcd_tests::check("exit status 0, no error",
                     ok.status == 0 && ok.err.empty());
}
