// Shared helpers of the error tests: each runs the mpmcd executable on a
// bad input written into the test's run directory (with relative paths
// only, so that the messages do not depend on where the build is) and
// checks that mpmcd fails cleanly: a non-zero exit status without a crash,
// exactly one line "mpmcd: error: ..." on stderr and nothing else there, a
// message that names the parameter or file and the rule, and an existing
// output directory left as it was.

#ifndef mpmcd_tests_errors_error_test_h
#define mpmcd_tests_errors_error_test_h

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../tests_base.h"

#ifndef MPMCD_EXECUTABLE
#  error "MPMCD_EXECUTABLE must be defined by tests/errors/CMakeLists.txt"
#endif

namespace error_test
{
  /**
   * A base scene that runs: one disk above a floor, under gravity, three
   * steps. Tests change one line of it.
   */
  inline const std::string base_scene = R"(
subsection Time
  set End time  = 3e-7
  set Time step = 1e-7
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0
  set Upper corner = 1.2e-3, 1.2e-3
end
subsection Physics
  set Gravity = 0, -9.81
end
subsection Bodies
  set Number of bodies = 1
  subsection Body 0
    set Shape  = disk
    set Center = 6e-4, 6e-4
    set Radius = 4e-4
  end
end
subsection Walls
  set Names = floor
  subsection floor
    set Point  = 0, 1e-4
    set Normal = 0, 1
  end
end
subsection Output
  set Directory = out
  set Interval  = 0
  set Progress  = false
  set Timer summary = false
end
)";

  /**
   * @p text with the first occurrence of @p from replaced by @p to (which
   * must exist: otherwise the test would silently check the base scene).
   */
  inline std::string
  replace(const std::string &text,
          const std::string &from,
          const std::string &to)
  {
    const auto p = text.find(from);
    AssertThrow(p != std::string::npos,
                dealii::ExcMessage("test error: '" + from + "' not found"));
    return text.substr(0, p) + to + text.substr(p + from.size());
  }

  inline void
  write_file(const std::string &name, const std::string &text)
  {
    std::ofstream out(name);
    out << text;
  }

  inline std::string
  read_file(const std::string &name)
  {
    std::ifstream      in(name);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  inline std::vector<std::string>
  lines(const std::string &text)
  {
    std::vector<std::string> result;
    std::istringstream       in(text);
    std::string              line;
    while (std::getline(in, line))
      result.push_back(line);
    return result;
  }

  /**
   * What a run of mpmcd did.
   */
  struct Result
  {
    /** Exit status of the shell: 128 + n for a signal n. */
    int         status = -1;
    std::string out;
    std::string err;
    /** Files and directories the run created in the current directory. */
    std::vector<std::string> new_entries;
  };

  /**
   * The names in the current directory, without the files of the test
   * itself.
   */
  inline std::set<std::string>
  listing()
  {
    std::set<std::string> names;
    for (const auto &entry : std::filesystem::directory_iterator("."))
      {
        const std::string name = entry.path().filename().string();
        if (name != "output" && name != "run_stdout.txt" &&
            name != "run_stderr.txt")
          names.insert(name);
      }
    return names;
  }

  /**
   * Run `mpmcd <arguments>` in the current directory.
   */
  inline Result
  run(const std::string &arguments)
  {
    Result r;
    if (!std::filesystem::exists(MPMCD_EXECUTABLE))
      {
        r.err = "the executable " + std::string(MPMCD_EXECUTABLE) +
                " does not exist (build the mpmcd target)";
        return r;
      }
    const std::string command = std::string(MPMCD_EXECUTABLE) + " " +
                                arguments +
                                " > run_stdout.txt 2> run_stderr.txt";
    const std::set<std::string> before = listing();
    const int                   raw    = std::system(command.c_str());
    for (const auto &name : listing())
      if (before.count(name) == 0)
        r.new_entries.push_back(name);
    r.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
    r.out    = read_file("run_stdout.txt");
    r.err    = read_file("run_stderr.txt");
    return r;
  }

  /**
   * An output directory with a marker file, to see that a failed run
   * leaves it alone.
   */
  inline void
  make_marked_directory(const std::string &directory)
  {
    std::filesystem::remove_all(directory);
    std::filesystem::create_directories(directory);
    write_file(directory + "/marker.txt", "results of an earlier run\n");
  }

  /**
   * Whether @p directory holds exactly the marker file, unchanged (or, if
   * @p others_allowed, at least the unchanged marker).
   */
  inline bool
  marked_directory_intact(const std::string &directory,
                          const bool         others_allowed = false)
  {
    if (!std::filesystem::is_directory(directory) ||
        read_file(directory + "/marker.txt") != "results of an earlier run\n")
      return false;
    unsigned int n = 0;
    for (const auto &entry : std::filesystem::directory_iterator(directory))
      {
        (void)entry;
        ++n;
      }
    return others_allowed || n == 1;
  }

  /**
   * Check that @p r is a clean failure whose message contains every string
   * of @p expected (the parameter or file, the rule) and that created
   * nothing in the current directory, and log the message (with the text
   * between the markers of @p masked -- or from the first to the end if the
   * second is empty -- replaced by "...", for a measured number that a test
   * checks separately, or a wording that is not fixed).
   */
  inline void
  check_failure(const Result                              &r,
                const std::vector<std::string>            &expected,
                const std::pair<std::string, std::string> &masked = {})
  {
    mpmcd_tests::check("exit status non-zero, no crash (1..127)",
                       r.status >= 1 && r.status <= 127);
    std::string  message;
    unsigned int n_error_lines = 0, n_other_lines = 0;
    for (const auto &line : lines(r.err))
      if (line.rfind("mpmcd: error: ", 0) == 0)
        {
          ++n_error_lines;
          message = line;
        }
      else if (line.find_first_not_of(" \t") != std::string::npos)
        ++n_other_lines;
    std::string logged = message;
    if (!masked.first.empty())
      {
        const auto a = logged.find(masked.first);
        const auto b = a == std::string::npos ?
                         a :
                       masked.second.empty() ?
                         logged.size() :
                         logged.find(masked.second, a + masked.first.size());
        if (b != std::string::npos)
          logged.replace(a + masked.first.size(),
                         b - a - masked.first.size(),
                         "...");
      }
    dealii::deallog << "message: " << logged << std::endl;
    mpmcd_tests::check("exactly one line 'mpmcd: error: ...' on stderr",
                       n_error_lines == 1);
    mpmcd_tests::check("nothing else on stderr", n_other_lines == 0);
    bool names_all = !message.empty();
    for (const auto &e : expected)
      names_all = names_all && message.find(e) != std::string::npos;
    mpmcd_tests::check("the message names the parameter or file and the rule",
                       names_all);
    const std::string cwd = std::filesystem::current_path().string();
    mpmcd_tests::check(
      "no absolute path, source location or stack trace in the message",
      message.find(cwd) == std::string::npos &&
        message.find("/work/") == std::string::npos &&
        message.find("/tmp/") == std::string::npos &&
        message.find("Stacktrace") == std::string::npos &&
        message.find("An error occurred") == std::string::npos &&
        message.find(".cc") == std::string::npos);
    mpmcd_tests::check("nothing created in the run directory",
                       r.new_entries.empty());
  }
} // namespace error_test

#endif
