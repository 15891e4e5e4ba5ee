// 'Output/Fields' selects what a field output writes: two colliding disks
// (prm/two-disks.prm, 6 steps, fields every 3 steps) with the default (all)
// write the particle, grid, contact and outline files with their .pvd
// collections and the body table; with "particles, outlines" only those
// two kinds of file are written; with Output/Interval = 0 none. The
// statistics do not depend on what is written.

#include <filesystem>

#include "../tests.h"

namespace
{
  /**
   * Run the scene with 'Output/Fields' = @p fields into @p directory and
   * log which kinds of file it wrote.
   */
  mpmcd::Statistics
  run(const std::string &fields,
      const std::string &interval,
      const std::string &directory)
  {
    dealii::ParameterHandler                         prm;
    mpmcd::Parameters<2>                             parameters;
    std::vector<std::pair<std::string, std::string>> overrides = {
      {"Time/End time", "6e-6"},
      {"Output/Directory", directory},
      {"Output/Interval", interval},
      {"Output/Progress", "false"},
      {"Output/Timer summary", "false"}};
    if (!fields.empty())
      overrides.emplace_back("Output/Fields", fields);
    mpmcd::read_parameters<2>(SOURCE_DIR "/../../prm/two-disks.prm",
                              overrides,
                              prm,
                              parameters);
    mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_WORLD);
    simulator.run();
    MPI_Barrier(MPI_COMM_WORLD);

    std::map<std::string, unsigned int> kinds;
    for (const auto &entry : std::filesystem::directory_iterator(directory))
      {
        const std::string name = entry.path().filename().string();
        const auto        dash = name.find_first_of("-.");
        const std::string kind =
          name.substr(0, dash) +
          (name.find(".pvd") != std::string::npos ? ".pvd" : "");
        ++kinds[kind];
      }
    deallog << "Output/Fields = '"
            << (fields.empty() ? std::string("(default)") : fields)
            << "', Interval " << interval << ":";
    for (const auto &[kind, n] : kinds)
      deallog << ' ' << kind;
    deallog << std::endl;
    return simulator.get_statistics();
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;
  const mpmcd::Statistics                  all = run("", "3", "run-all");
  const mpmcd::Statistics some = run("particles, outlines", "3", "run-some");
  const mpmcd::Statistics none = run("", "0", "run-none");
  std::string             worst;
  bool                    same_newton;
  mpmcd_tests::check(
    "The statistics do not depend on what is written",
    mpmcd_tests::compare_statistics(all, some, worst, same_newton) == 0 &&
      mpmcd_tests::compare_statistics(all, none, worst, same_newton) == 0 &&
      same_newton);
}
