#include <mpmcd/scene/parameters.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/parameter_handler.h>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace
{
  const char *usage =
    "Usage: mpmcd FILE.prm [--set Section/Parameter=value]... [--resume DIR]\n"
    "                      [--threads N]\n"
    "       mpmcd --print-parameters [prm|json]\n"
    "       mpmcd --help\n"
    "\n"
    "Runs the scene in FILE.prm: soft bodies on a background grid, implicit\n"
    "Material Point Method, contact by nodal Contact Dynamics. Output goes\n"
    "to 'Output/Directory'. --set overrides a value of the file (repeatable),\n"
    "e.g. --set \"Time/Time step=1e-6\". --print-parameters prints every\n"
    "parameter with its documentation and default value. --resume DIR\n"
    "continues the run whose checkpoint (see 'Checkpoint/Interval') is in\n"
    "the output directory DIR, on any number of ranks.\n"
    "--threads N runs the bodies' work on N threads per MPI rank; without\n"
    "it, the cores of the node divided among its ranks (mpirun -np 2 on 2\n"
    "cores: one each). The environment variable DEAL_II_NUM_THREADS caps\n"
    "either. The results do not depend on the number of threads, to the\n"
    "bit.\n";



  /**
   * Read the @p dim-dimensional scene @p filename with @p overrides and run
   * it (from the checkpoint in @p resume unless that is empty). A failure of
   * the run is returned as its message, caught while the simulator still
   * exists so that its destruction does not happen during stack unwinding;
   * an error in the input throws.
   */
  template <int dim>
  std::string
  run_scene(const std::string                                      &filename,
            const std::vector<std::pair<std::string, std::string>> &overrides,
            const std::string                                      &resume)
  {
    dealii::ParameterHandler prm;
    mpmcd::Parameters<dim>   parameters;
    mpmcd::read_parameters(filename, overrides, prm, parameters);
    std::string           failure;
    mpmcd::Simulator<dim> simulator(parameters, prm, MPI_COMM_WORLD);
    try
      {
        if (!resume.empty())
          simulator.resume(resume);
        simulator.run();
      }
    catch (const std::exception &e)
      {
        failure = mpmcd::error_message(e);
      }
    return failure;
  }
} // namespace



int
main(int argc, char *argv[])
{
  using namespace mpmcd;
  // Started without mpirun, Open MPI spawns a daemon for the one process
  // (about 0.2 s of every run); nothing here needs it. (Without effect under
  // mpirun and for other MPI libraries; a value set by the user is kept.)
  setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
  // The threads per rank: the node's cores divided among its ranks (capped
  // by DEAL_II_NUM_THREADS), unless --threads says otherwise.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(
    argc, argv, dealii::numbers::invalid_unsigned_int);
  const bool root =
    dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  try
    {
      std::string                                      filename;
      std::string                                      resume;
      std::vector<std::pair<std::string, std::string>> overrides;
      for (int i = 1; i < argc; ++i)
        {
          const std::string arg = argv[i];
          if (arg == "--help" || arg == "-h")
            {
              if (root)
                std::cout << usage;
              return 0;
            }
          else if (arg == "--print-parameters")
            {
              const std::string style =
                (i + 1 < argc && argv[i + 1][0] != '-') ? argv[++i] : "prm";
              AssertThrow(style == "prm" || style == "json",
                          dealii::ExcMessage("--print-parameters: unknown "
                                             "format '" +
                                             style + "' (use prm or json)."));
              dealii::ParameterHandler prm;
              Parameters<2>::declare_parameters(prm, 1, {"bottom"});
              prm.enter_subsection("Walls");
              prm.set("Names", "bottom");
              prm.leave_subsection();
              if (root)
                prm.print_parameters(std::cout,
                                     style == "json" ?
                                       dealii::ParameterHandler::JSON :
                                       dealii::ParameterHandler::PRM);
              return 0;
            }
          else if (arg == "--resume")
            {
              AssertThrow(i + 1 < argc,
                          dealii::ExcMessage("--resume needs the output "
                                             "directory of the run to "
                                             "continue."));
              resume = argv[++i];
            }
          else if (arg == "--threads")
            {
              const std::string value = i + 1 < argc ? argv[++i] : "";
              std::size_t       end   = 0;
              int               n     = 0;
              try
                {
                  n = std::stoi(value, &end);
                }
              catch (const std::exception &)
                {
                  end = 0;
                }
              AssertThrow(!value.empty() && end == value.size() && n >= 1,
                          dealii::ExcMessage("--threads needs a number of "
                                             "threads of at least 1, not '" +
                                             value + "'."));
              dealii::MultithreadInfo::set_thread_limit(n);
            }
          else if (arg == "--set")
            {
              AssertThrow(i + 1 < argc,
                          dealii::ExcMessage("--set needs an argument "
                                             "Section/Parameter=value."));
              const std::string setting = argv[++i];
              const auto        eq      = setting.find('=');
              AssertThrow(eq != std::string::npos,
                          dealii::ExcMessage("--set '" + setting +
                                             "': expected "
                                             "Section/Parameter=value."));
              overrides.emplace_back(setting.substr(0, eq),
                                     setting.substr(eq + 1));
            }
          else if (!arg.empty() && arg[0] == '-')
            AssertThrow(false,
                        dealii::ExcMessage("Unknown option '" + arg +
                                           "'; see mpmcd --help.")) else
            {
              AssertThrow(filename.empty(),
                          dealii::ExcMessage("More than one parameter file "
                                             "given ('" +
                                             filename + "', '" + arg + "')."));
              filename = arg;
            }
        }
      AssertThrow(!filename.empty(),
                  dealii::ExcMessage("No parameter file given; see mpmcd "
                                     "--help."));

      const std::string failure = read_dimension(filename, overrides) == 3 ?
                                    run_scene<3>(filename, overrides, resume) :
                                    run_scene<2>(filename, overrides, resume);
      AssertThrow(failure.empty(), dealii::ExcMessage(failure));
    }
  catch (const std::exception &e)
    {
      if (root)
        std::cerr << "mpmcd: error: " << error_message(e) << std::endl;
      return 1;
    }
  return 0;
}
