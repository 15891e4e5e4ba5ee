// The threads over bodies change no bit in 3D, where the bodies' sparse
// factorisations call BLAS (CHOLMOD, under the BLAS lock): two linear
// elastic balls colliding obliquely with mu = 0.5 (tests/three_d/
// two_balls' scene with the balls 0.6 h apart, h = R/5, dt = 2 us), 40
// steps (the balls touch from step 15), run with one thread and with two
// (MultithreadInfo::set_thread_limit()); every column of every row of the
// statistics is the same double. The same on two ranks (two threads each).
// The scene is checked to do the work the threads share: contacts with
// friction, more than one Newton iteration a step.

#include <deal.II/base/multithread_info.h>

#include "../tests.h"

namespace
{
  const std::string scene = R"(
set Dimension = 3
subsection Time
  set End time  = 8e-5
  set Time step = 2e-6
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0, 0
  set Upper corner = 2.4e-3, 1.6e-3, 1.2e-3
end
subsection Contact
  set Tolerance            = 1e-8
  set Max sweeps           = 100000
  set Friction coefficient = 0.5
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Center   = 6e-4, 6e-4, 6e-4
    set Radius   = 5e-4
    set Velocity = 1, 0, 0
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.3
    end
  end
  subsection Body 1
    set Center   = 1.66e-3, 8e-4, 6e-4
    set Radius   = 5e-4
    set Velocity = -1, 0, 0
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.3
    end
  end
end
subsection Output
  set Interval = 0
end
)";
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  const auto run = [](const unsigned int n_threads) {
    MultithreadInfo::set_thread_limit(n_threads);
    ParameterHandler     prm;
    mpmcd::Parameters<3> parameters;
    mpmcd_tests::read_scene<3>(scene, prm, parameters);
    mpmcd::Simulator<3> simulator(parameters, prm, MPI_COMM_WORLD);
    simulator.run();
    deallog << "threads per rank: " << MultithreadInfo::n_threads()
            << std::endl;
    return simulator.get_statistics();
  };
  const mpmcd::Statistics one = run(1);
  const mpmcd::Statistics two = run(2);

  double in_contact = 0, newton = 0;
  for (unsigned int r = 1; r < one.n_rows(); ++r)
    {
      in_contact +=
        one.get("contacts_sticking", r) + one.get("contacts_sliding", r);
      newton += one.get("newton_iterations", r);
    }
  deallog << one.n_rows() - 1 << " steps" << std::endl;
  mpmcd_tests::check("the second run had two threads per rank",
                     MultithreadInfo::n_threads() == 2);
  mpmcd_tests::check("frictional contacts with a force in the steps",
                     in_contact > 0);
  mpmcd_tests::check("more than one Newton iteration a step",
                     newton > one.n_rows() - 1);
  mpmcd_tests::check("every column of every row identical",
                     mpmcd_tests::identical_statistics(one, two));
}
