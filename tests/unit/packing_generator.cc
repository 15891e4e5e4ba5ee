// mpmcd's random disk packings (scene/packing.h): a packing of 200 disks
// by random sequential addition keeps every disk in the box and apart from
// the others by the minimum gap, draws radii with the requested mean and
// spread, is reproduced bit for bit by its seed, and survives a round trip
// through a packing file. read_packing() accepts comments, blank lines, tabs
// and commas and rejects malformed files with a message naming the file and
// line; too dense a packing and invalid parameters throw. The measured
// numbers go to std::cerr, only the verdicts to the output.

#include <mpmcd/scene/packing.h>

#include <deal.II/base/point.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  /**
   * Whether two lists of disks are the same to the last bit.
   */
  bool
  identical(const std::vector<mpmcd::PackedDisk> &a,
            const std::vector<mpmcd::PackedDisk> &b)
  {
    if (a.size() != b.size())
      return false;
    for (unsigned int k = 0; k < a.size(); ++k)
      if (a[k].center[0] != b[k].center[0] ||
          a[k].center[1] != b[k].center[1] || a[k].radius != b[k].radius)
        return false;
    return true;
  }


  /**
   * Write @p text to the file @p filename.
   */
  void
  write_file(const std::string &filename, const std::string &text)
  {
    std::ofstream out(filename);
    out << text;
  }


  /**
   * The message of the exception that read_packing(@p filename) throws, or
   * "" if it does not throw.
   */
  std::string
  read_error(const std::string &filename)
  {
    try
      {
        mpmcd::read_packing(filename);
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return "";
  }


  /**
   * The message of the exception that generate_random_packing(@p p) throws,
   * or "" if it does not throw.
   */
  std::string
  generate_error(const mpmcd::PackingParameters &p)
  {
    try
      {
        mpmcd::generate_random_packing(p);
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return "";
  }


  /**
   * Whether @p text contains @p part.
   */
  bool
  contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  std::cerr << std::setprecision(8);

  mpmcd::PackingParameters parameters;
  parameters.n_disks        = 200;
  parameters.mean_radius    = 0.5e-3;
  parameters.polydispersity = 0.1;
  parameters.lower          = Point<2>(0, 0);
  parameters.upper          = Point<2>(20e-3, 20e-3);
  parameters.minimum_gap    = 1e-6;
  parameters.seed           = 7;
  const double r = parameters.mean_radius, p = parameters.polydispersity;
  const double gap = parameters.minimum_gap;

  const auto                           start = std::chrono::steady_clock::now();
  const std::vector<mpmcd::PackedDisk> disks =
    mpmcd::generate_random_packing(parameters);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
  deallog << "disks requested: " << parameters.n_disks << std::endl;
  mpmcd_tests::check("all disks placed", disks.size() == parameters.n_disks);

  // Geometry: inside the box with the gap, apart by the gap.
  bool inside = true;
  for (const auto &disk : disks)
    for (unsigned int d = 0; d < 2; ++d)
      inside = inside &&
               (disk.center[d] - parameters.lower[d]) - disk.radius >=
                 gap * (1 - 1e-12) &&
               (parameters.upper[d] - disk.center[d]) - disk.radius >=
                 gap * (1 - 1e-12);
  mpmcd_tests::check("every disk inside the box, the gap from its sides",
                     inside);
  const double clearance = mpmcd::minimum_clearance(disks);
  double       brute     = std::numeric_limits<double>::infinity();
  for (unsigned int i = 0; i < disks.size(); ++i)
    for (unsigned int j = i + 1; j < disks.size(); ++j)
      brute = std::min(brute,
                       disks[i].center.distance(disks[j].center) -
                         (disks[i].radius + disks[j].radius));
  mpmcd_tests::check("no two disks closer than the gap (minimum_clearance)",
                     clearance >= gap * (1 - 1e-12));
  mpmcd_tests::check("minimum_clearance = least clearance of all pairs",
                     clearance == brute);

  // Radii: in range, sorted, mean and standard deviation of the uniform law.
  bool   in_range = true, sorted = true;
  double sum = 0;
  for (unsigned int k = 0; k < disks.size(); ++k)
    {
      in_range = in_range && disks[k].radius >= r * (1 - p) &&
                 disks[k].radius <= r * (1 + p);
      sorted = sorted && (k == 0 || disks[k].radius <= disks[k - 1].radius);
      sum += disks[k].radius;
    }
  const double n    = disks.size();
  const double mean = sum / n;
  double       sum2 = 0;
  for (const auto &disk : disks)
    sum2 += (disk.radius - mean) * (disk.radius - mean);
  const double std_dev        = std::sqrt(sum2 / (n - 1));
  const double law_std_dev    = p * r / std::sqrt(3.);
  const double standard_error = law_std_dev / std::sqrt(n);
  mpmcd_tests::check("radii in [r (1 - p), r (1 + p)]", in_range);
  mpmcd_tests::check("radii sorted in descending order", sorted);
  mpmcd_tests::check("mean radius within 4 standard errors of r",
                     std::abs(mean - r) < 4 * standard_error);
  mpmcd_tests::check("standard deviation within 20% of p r / sqrt(3)",
                     std::abs(std_dev - law_std_dev) < 0.2 * law_std_dev);
  const double fraction = mpmcd::packing_solid_area(disks) / (20e-3 * 20e-3);
  mpmcd_tests::check("solid area = sum pi r^2",
                     mpmcd_tests::relative_difference(
                       fraction * 20e-3 * 20e-3,
                       numbers::PI * (sum2 + n * mean * mean)) < 1e-12);

  std::cerr << "mean radius " << mean << " (r = " << r << ", standard error "
            << standard_error << ")\nstandard deviation " << std_dev
            << " (p r / sqrt(3) = " << law_std_dev << ")\nleast clearance "
            << clearance << " (gap " << gap << ")\npacking fraction "
            << fraction << "\nplacement time " << seconds << " s" << std::endl;

  // Reproducibility.
  mpmcd_tests::check("the same seed gives bit-identical disks",
                     identical(disks,
                               mpmcd::generate_random_packing(parameters)));
  mpmcd::PackingParameters other = parameters;
  other.seed                     = 8;
  mpmcd_tests::check("another seed gives other disks",
                     !identical(disks, mpmcd::generate_random_packing(other)));

  // Round trip through a file, 17 digits.
  mpmcd::write_packing("packing_roundtrip.txt",
                       disks,
                       "Random packing, seed 7\n200 disks");
  mpmcd_tests::check("write_packing then read_packing: the same numbers",
                     identical(disks,
                               mpmcd::read_packing("packing_roundtrip.txt")));
  std::ifstream written("packing_roundtrip.txt");
  std::string   line1, line2, line3;
  std::getline(written, line1);
  std::getline(written, line2);
  std::getline(written, line3);
  mpmcd_tests::check("the file starts with the comment lines and '# x y r'",
                     line1 == "# Random packing, seed 7" &&
                       line2 == "# 200 disks" && line3 == "# x y r");

  // Comments, blank lines, tabs, commas.
  write_file("packing_formats.txt",
             "# a packing written by hand\n"
             "\n"
             "   # an indented comment\n"
             "1.5e-3 2e-3 0.25e-3\n"
             "\t3e-3\t4e-3\t5e-4  \n"
             "  5e-3, 6e-3,7e-4\r\n"
             "  \t \n"
             "-1e-3 ,+2.5e-3 , 1e-4\n");
  const std::vector<mpmcd::PackedDisk> parsed =
    mpmcd::read_packing("packing_formats.txt");
  mpmcd_tests::check("comments, blank lines, tabs and commas parse",
                     identical(parsed,
                               {{Point<2>(1.5e-3, 2e-3), 0.25e-3},
                                {Point<2>(3e-3, 4e-3), 5e-4},
                                {Point<2>(5e-3, 6e-3), 7e-4},
                                {Point<2>(-1e-3, 2.5e-3), 1e-4}}));

  // Malformed files.
  write_file("packing_malformed.txt", "# x y r\n1 2 0.5\n\n3 4\n5 6 0.5\n");
  const std::string two_numbers = read_error("packing_malformed.txt");
  std::cerr << "message for a line of two numbers: " << two_numbers
            << std::endl;
  mpmcd_tests::check("a line of two numbers throws, naming the file and line",
                     contains(two_numbers, "packing_malformed.txt") &&
                       contains(two_numbers, "line 4") &&
                       contains(two_numbers, "expected three numbers"));
  write_file("packing_malformed.txt", "1 2 0.5\n3 4 5 6\n");
  mpmcd_tests::check("a line of four numbers throws",
                     contains(read_error("packing_malformed.txt"), "line 2"));
  write_file("packing_malformed.txt", "1 2 0.5\n3 4-5\n");
  mpmcd_tests::check("numbers without a separator throw",
                     contains(read_error("packing_malformed.txt"), "line 2"));
  write_file("packing_malformed.txt", "1 2 0.5\n1 2 3 # comment\n");
  mpmcd_tests::check("a comment after the numbers throws",
                     contains(read_error("packing_malformed.txt"), "line 2"));
  write_file("packing_malformed.txt", "1 2 0.5\n\n3 4 -0.5\n");
  mpmcd_tests::check("a negative radius throws",
                     contains(read_error("packing_malformed.txt"), "line 3"));
  write_file("packing_malformed.txt", "1 2 0.5\n3 4 0\n");
  mpmcd_tests::check("a zero radius throws",
                     contains(read_error("packing_malformed.txt"), "line 2"));
  write_file("packing_malformed.txt", "1 nan 0.5\n");
  mpmcd_tests::check("a number that is not finite throws",
                     contains(read_error("packing_malformed.txt"), "line 1"));
  write_file("packing_malformed.txt", "# only a comment\n\n");
  mpmcd_tests::check("a file without disks throws",
                     contains(read_error("packing_malformed.txt"),
                              "holds no disks"));
  mpmcd_tests::check("a missing file throws, naming it",
                     contains(read_error("no_such_packing.txt"),
                              "no_such_packing.txt"));

  // Too dense, and invalid parameters.
  mpmcd::PackingParameters dense = parameters;
  dense.n_disks                  = 2000;
  const std::string too_dense    = generate_error(dense);
  std::cerr << "message for 2000 disks: " << too_dense << std::endl;
  mpmcd_tests::check("2000 disks in the box throw, saying how many fit",
                     contains(too_dense, "Too many disks for the box") &&
                       contains(too_dense, "were placed") &&
                       contains(too_dense, "Packing/Number of disks"));
  mpmcd::PackingParameters invalid = parameters;
  invalid.polydispersity           = 1;
  mpmcd_tests::check("polydispersity 1 throws",
                     contains(generate_error(invalid), "Polydispersity"));
  invalid         = parameters;
  invalid.n_disks = 0;
  mpmcd_tests::check("no disks throw",
                     contains(generate_error(invalid), "Number of disks"));
  invalid             = parameters;
  invalid.mean_radius = 20e-3;
  mpmcd_tests::check("a disk larger than the box throws",
                     contains(generate_error(invalid), "does not fit"));
  invalid       = parameters;
  invalid.upper = Point<2>(20e-3, 0);
  mpmcd_tests::check("an empty box throws",
                     contains(generate_error(invalid), "box is empty"));

  // minimum_clearance: overlaps are negative; a far closest pair is found.
  mpmcd_tests::check("minimum_clearance of overlapping disks is negative",
                     std::abs(
                       mpmcd::minimum_clearance(
                         {{Point<2>(0, 0), 0.3}, {Point<2>(1, 0), 0.8}}) +
                       0.1) < 1e-15);
  // A 4 x 4 lattice: its spacing exceeds the first search radius.
  std::vector<mpmcd::PackedDisk> sparse;
  for (unsigned int k = 0; k < 16; ++k)
    sparse.push_back({Point<2>(k % 4, k / 4), 1e-3});
  mpmcd_tests::check("minimum_clearance of a sparse lattice",
                     std::abs(mpmcd::minimum_clearance(sparse) - (1 - 2e-3)) <
                       1e-12);
  mpmcd_tests::check("minimum_clearance of one disk is infinite",
                     std::isinf(mpmcd::minimum_clearance({sparse[0]})));
}
