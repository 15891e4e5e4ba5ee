// Output that cannot be written stops the run naming the file, on a full
// disk (files that are links to /dev/full) as anywhere: statistics.csv, a
// VTU frame and its .pvtu record, the outlines, a body table and a .pvd
// record. 'Packing/Write file' is checked before the run (naming the
// parameter; an earlier output directory left as it was) and an absolute
// path is honoured. A new run into the directory of an earlier one first
// removes that run's files (frames, records, body tables, statistics,
// checkpoint), so that the directory never mixes two runs; other files
// stay, a packing file too; --resume keeps them all.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  // Two bodies, so that body tables are written.
  const std::string scene = replace(
    replace(base_scene, "set Number of bodies = 1", "set Number of bodies = 2"),
    "  end\nend\nsubsection Walls",
    "  end\n  subsection Body 1\n    set Shape  = disk\n"
    "    set Center = 6e-4, 1.1e-3\n    set Radius = 5e-5\n"
    "  end\nend\nsubsection Walls");
  write_file("good.prm", scene);

  for (const std::string file : {"statistics.csv",
                                 "particles-00000.0000.vtu",
                                 "particles-00000.pvtu",
                                 "outlines-00000.vtu",
                                 "bodies-00001.csv",
                                 "grid.pvd"})
    {
      deallog << "out/" << file << " on a full disk" << std::endl;
      make_marked_directory("out");
      std::filesystem::create_symlink("/dev/full", "out/" + file);
      const Result r = run("good.prm --set Output/Interval=1");
      check_failure(r,
                    {"Cannot write the output file 'out/" + file + "'",
                     "No space left on device",
                     "'Output/Directory'"});
      mpmcd_tests::check("no 'Output written'",
                         r.out.find("Output written") == std::string::npos);
    }

  deallog << "'Packing/Write file' in a directory that does not exist"
          << std::endl;
  make_marked_directory("out");
  Result r = run("good.prm --set 'Packing/Write file=nodir/packing.txt'");
  check_failure(r,
                {"'Packing/Write file'",
                 "'out/nodir/packing.txt'",
                 "No such file or directory",
                 "must exist"});
  mpmcd_tests::check("the earlier output directory is untouched",
                     marked_directory_intact("out"));
  std::filesystem::remove_all("out");
  r = run("good.prm --set 'Packing/Write file=nodir/packing.txt'");
  mpmcd_tests::check("a new output directory is not left behind",
                     r.status == 1 && !std::filesystem::exists("out"));

  deallog << "'Packing/Write file' an absolute path" << std::endl;
  const std::string absolute =
    (std::filesystem::current_path() / "packing.txt").string();
  r = run("good.prm --set 'Packing/Write file=" + absolute + "'");
  mpmcd_tests::check("it runs and writes the packing there, not in out/",
                     r.status == 0 && r.err.empty() &&
                       read_file("packing.txt").rfind("# mpmcd packing", 0) ==
                         0 &&
                       !std::filesystem::exists("out/packing.txt") &&
                       !std::filesystem::exists("out" + absolute));
  std::filesystem::remove("packing.txt");

  deallog << "a shorter run into the directory of a longer one" << std::endl;
  std::filesystem::remove_all("out");
  r = run("good.prm --set Output/Interval=1 --set 'Packing/Write file=p.txt'");
  write_file("out/checkpoint.bin", "a checkpoint of the earlier run\n");
  write_file("out/notes.txt", "the user's notes\n");
  const bool earlier = r.status == 0 &&
                       std::filesystem::exists("out/particles-00003.pvtu") &&
                       std::filesystem::exists("out/bodies-00003.csv") &&
                       std::filesystem::exists("out/p.txt");
  mpmcd_tests::check("the earlier run wrote frames 0 to 3", earlier);
  r = run("good.prm --set Output/Interval=1 --set 'Time/End time=1e-7'");
  mpmcd_tests::check("the new run says it removed the earlier run's files",
                     r.status == 0 && r.err.empty() &&
                       r.out.find("Removed ") != std::string::npos &&
                       r.out.find("files of an earlier run from out/") !=
                         std::string::npos);
  std::set<std::string> names;
  for (const auto &entry : std::filesystem::directory_iterator("out"))
    names.insert(entry.path().filename().string());
  for (const auto &name : names)
    deallog << "  out/" << name << std::endl;
  mpmcd_tests::check("only the new run's frames 0 and 1, no checkpoint",
                     names.count("particles-00001.pvtu") == 1 &&
                       names.count("particles-00002.pvtu") == 0 &&
                       names.count("outlines-00002.vtu") == 0 &&
                       names.count("bodies-00002.csv") == 0 &&
                       names.count("checkpoint.bin") == 0);
  // A packing is named by the scene and may be another scene's input: it
  // stays (a run that writes one replaces it at its end).
  mpmcd_tests::check("the user's file and the packing of another name stay",
                     read_file("out/notes.txt") == "the user's notes\n" &&
                       names.count("p.txt") == 1);
  mpmcd_tests::check("statistics.csv holds steps 0 and 1",
                     lines(read_file("out/statistics.csv")).size() == 3);

  deallog << "--resume keeps the directory" << std::endl;
  std::filesystem::remove_all("out");
  r = run("good.prm --set Output/Interval=1 --set Checkpoint/Interval=2 "
          "--set 'Time/End time=2e-7'");
  r = run("good.prm --set Output/Interval=1 --set Checkpoint/Interval=2 "
          "--resume out");
  mpmcd_tests::check("it resumes, removes nothing: frames 0 to 2 and the new 3",
                     r.status == 0 && r.err.empty() &&
                       r.out.find("Removed ") == std::string::npos &&
                       std::filesystem::exists("out/particles-00000.pvtu") &&
                       std::filesystem::exists("out/particles-00003.pvtu") &&
                       lines(read_file("out/statistics.csv")).size() == 5);
}
