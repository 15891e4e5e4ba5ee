// The command line of mpmcd where it succeeds: --help and
// --print-parameters (prm and json) exit 0 and print the documented
// parameters; --set overrides values of the file (the parameters.prm of the
// run has them, and the run uses them); the parameters.prm of a run can be
// run again, as can the listing of --print-parameters.

#include <mpmcd/scene/parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <limits>

#include "error_test.h"

using namespace dealii;
using namespace error_test;

namespace
{
  // The statistics.csv of @p directory: the header's columns and the rows.
  std::pair<std::vector<std::string>, std::vector<std::vector<double>>>
  read_statistics(const std::string &directory)
  {
    const auto text = lines(read_file(directory + "/statistics.csv"));
    std::pair<std::vector<std::string>, std::vector<std::vector<double>>> r;
    if (text.empty())
      return r;
    r.first = Utilities::split_string_list(text[0], ',');
    for (unsigned int i = 1; i < text.size(); ++i)
      r.second.push_back(Utilities::string_to_double(
        Utilities::split_string_list(text[i], ',')));
    return r;
  }

  double
  column(const std::pair<std::vector<std::string>,
                         std::vector<std::vector<double>>> &s,
         const std::string                                 &name,
         const unsigned int                                 row)
  {
    for (unsigned int c = 0; c < s.first.size(); ++c)
      if (s.first[c] == name && row < s.second.size() &&
          c < s.second[row].size())
        return s.second[row][c];
    return std::numeric_limits<double>::quiet_NaN();
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  {
    deallog << "mpmcd --help" << std::endl;
    const Result r = run("--help");
    mpmcd_tests::check("exit status 0, nothing on stderr",
                       r.status == 0 && r.err.empty());
    bool all = true;
    for (const std::string s : {"Usage: mpmcd FILE.prm",
                                "--set Section/Parameter=value",
                                "--print-parameters [prm|json]",
                                "--help"})
      all = all && r.out.find(s) != std::string::npos;
    mpmcd_tests::check("the usage names the file, --set, --print-parameters",
                       all);
  }

  // The documented parameters, with their documentation.
  const std::vector<std::string> documented = {"End time",
                                               "Time step",
                                               "Cell size",
                                               "Displacement tolerance",
                                               "Energy tolerance",
                                               "Max Newton iterations",
                                               "Gap rule",
                                               "Gravity",
                                               "Number of bodies",
                                               "Young's modulus",
                                               "Friction coefficient",
                                               "Directory"};
  {
    deallog << "mpmcd --print-parameters" << std::endl;
    const Result r = run("--print-parameters");
    mpmcd_tests::check("exit status 0, nothing on stderr",
                       r.status == 0 && r.err.empty());
    bool all = true;
    for (const auto &name : documented)
      all = all && r.out.find("set " + name) != std::string::npos;
    mpmcd_tests::check("it lists Time step, Cell size, Displacement "
                       "tolerance and the other parameters",
                       all);
    mpmcd_tests::check("with their documentation",
                       r.out.find("# Time step dt [s]; must be positive.") !=
                           std::string::npos &&
                         r.out.find("eps1 of the Newton criterion C1") !=
                           std::string::npos);
    mpmcd_tests::check("the same as with 'prm'",
                       run("--print-parameters prm").out == r.out);

    // The listing as a parameter file, with a body that fits the default
    // grid and a short run.
    write_file("listing.prm", r.out);
    std::filesystem::remove_all("listing_run");
    const Result again =
      run("listing.prm --set 'Bodies/Body 0/Center=5e-4, 5e-4' --set "
          "'Bodies/Body 0/Radius=4e-4' --set 'Time/End time=2e-7' --set "
          "'Output/Directory=listing_run' --set 'Output/Progress=false' "
          "--set 'Output/Timer summary=false'");
    std::cout << "listing as a parameter file: status " << again.status << ", "
              << again.err << std::endl;
    mpmcd_tests::check("the listing is a parameter file that runs",
                       again.status == 0 && again.err.empty());
  }

  {
    deallog << "mpmcd --print-parameters json" << std::endl;
    const Result r = run("--print-parameters json");
    mpmcd_tests::check("exit status 0, nothing on stderr",
                       r.status == 0 && r.err.empty());
    write_file("parameters.json", r.out);
    // Valid JSON with the entries at their places.
    const int valid = std::system(
      "/usr/bin/python3 -c \"import json; d = json.load(open('parameters.json'));"
      " assert d['Time']['Time step']['default_value'] == '1e-7';"
      " assert 'must be positive' in d['Grid']['Cell size']['documentation'];"
      " assert 'Displacement tolerance' in d['Solver']\" > /dev/null 2>&1");
    mpmcd_tests::check("valid JSON with Time/Time step, Grid/Cell size, "
                       "Solver/Displacement tolerance",
                       valid == 0);
    bool all = true;
    for (const auto &name : documented)
      all = all && r.out.find("\"" + name + "\"") != std::string::npos;
    mpmcd_tests::check("it lists the documented parameters", all);
  }

  {
    deallog << "--set Time/Time step=1e-6, Bodies/Body 0/Density=500"
            << std::endl;
    write_file("tiny.prm",
               replace(base_scene,
                       "set End time  = 3e-7",
                       "set End time  = 3e-6"));
    std::filesystem::remove_all("out");
    std::filesystem::remove_all("reference");
    const Result r = run(
      "tiny.prm --set 'Time/Time step=1e-6' --set 'Bodies/Body 0/Density=500'");
    mpmcd_tests::check("exit status 0, nothing on stderr",
                       r.status == 0 && r.err.empty());

    // parameters.prm of the run has the values.
    ParameterHandler prm;
    mpmcd::Parameters<2>::declare_parameters(prm, 1, {"floor"});
    bool parsed = true;
    try
      {
        prm.parse_input("out/parameters.prm");
      }
    catch (...)
      {
        parsed = false;
      }
    mpmcd_tests::check(
      "out/parameters.prm has Time step = 1e-6 and Density = 500",
      parsed && prm.get_double({"Time"}, "Time step") == 1e-6 &&
        prm.get_double({"Bodies", "Body 0"}, "Density") == 500 &&
        prm.get_double({"Time"}, "End time") == 3e-6);

    // The run used them: steps of 1e-6 to 3e-6, and the mass of the same
    // disk at density 990 (a reference run) times 500/990.
    const auto s = read_statistics("out");
    mpmcd_tests::check("the run made 3 steps of dt = 1e-6",
                       s.second.size() == 4 &&
                         std::abs(column(s, "time", 3) - 3e-6) < 1e-18 &&
                         column(s, "dt", 1) == 1e-6);
    const Result reference = run("tiny.prm --set 'Time/End time=1e-7' --set "
                                 "'Output/Directory=reference'");
    const auto   s0        = read_statistics("reference");
    const double ratio =
      column(s, "body_0_mass", 0) / column(s0, "body_0_mass", 0) * 990. / 500.;
    mpmcd_tests::check("the body's mass is that at density 500 (1e-12)",
                       reference.status == 0 && std::abs(ratio - 1) < 1e-12);

    // The run's parameters.prm runs again, the same way.
    std::filesystem::remove_all("rerun");
    std::filesystem::copy_file(
      "out/parameters.prm",
      "rerun.prm",
      std::filesystem::copy_options::overwrite_existing);
    const Result rerun = run("rerun.prm --set Output/Directory=rerun");
    const auto   s1    = read_statistics("rerun");
    mpmcd_tests::check(
      "out/parameters.prm runs again with the same statistics (1e-12)",
      rerun.status == 0 && s1.second.size() == 4 &&
        std::abs(column(s1, "body_0_cy", 3) / column(s, "body_0_cy", 3) - 1) <
          1e-12);
  }
}
