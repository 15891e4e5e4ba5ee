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
  template <int dim>
  bool
  identical(const std::vector<mpmcd::PackedGrain<dim>> &a,
            const std::vector<mpmcd::PackedGrain<dim>> &b)
  {
    if (a.size() != b.size())
      return false;
    for (unsigned int k = 0; k < a.size(); ++k)
      {
        if (a[k].radius != b[k].radius)
          return false;
        for (unsigned int d = 0; d < dim; ++d)
          if (a[k].center[d] != b[k].center[d])
            return false;
      }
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
  generate_error(const mpmcd::PackingParameters<2> &p)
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

  mpmcd::PackingParameters<2> parameters;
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
  mpmcd::PackingParameters<2> other = parameters;
  other.seed                        = 8;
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
  mpmcd::PackingParameters<2> dense = parameters;
  dense.n_disks                     = 2000;
  const std::string too_dense       = generate_error(dense);
  std::cerr << "message for 2000 disks: " << too_dense << std::endl;
  mpmcd_tests::check("2000 disks in the box throw, saying how many fit",
                     contains(too_dense, "Too many disks for the box") &&
                       contains(too_dense, "were placed") &&
                       contains(too_dense, "Packing/Number of disks"));
  mpmcd::PackingParameters<2> invalid = parameters;
  invalid.polydispersity              = 1;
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
                       mpmcd::minimum_clearance<2>(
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
                     std::isinf(mpmcd::minimum_clearance<2>({sparse[0]})));

  // Spheres (dim = 3): the same generator, a random packing of 300 spheres
  // in a cube.
  {
    mpmcd::PackingParameters<3> spheres;
    spheres.n_disks        = 300;
    spheres.mean_radius    = 0.5e-3;
    spheres.polydispersity = 0.1;
    spheres.lower          = Point<3>(0, 0, 0);
    spheres.upper          = Point<3>(10e-3, 10e-3, 10e-3);
    spheres.minimum_gap    = 1e-6;
    spheres.seed           = 7;
    const auto balls       = mpmcd::generate_random_packing(spheres);
    mpmcd_tests::check("3D: all spheres placed",
                       balls.size() == spheres.n_disks);
    bool inside_3d = true;
    for (const auto &ball : balls)
      for (unsigned int d = 0; d < 3; ++d)
        inside_3d = inside_3d &&
                    (ball.center[d] - spheres.lower[d]) - ball.radius >=
                      spheres.minimum_gap * (1 - 1e-12) &&
                    (spheres.upper[d] - ball.center[d]) - ball.radius >=
                      spheres.minimum_gap * (1 - 1e-12);
    mpmcd_tests::check("3D: every sphere inside the box, the gap from its "
                       "sides",
                       inside_3d);
    double brute_3d = std::numeric_limits<double>::infinity();
    for (unsigned int i = 0; i < balls.size(); ++i)
      for (unsigned int j = i + 1; j < balls.size(); ++j)
        brute_3d = std::min(brute_3d,
                            balls[i].center.distance(balls[j].center) -
                              (balls[i].radius + balls[j].radius));
    const double clearance_3d = mpmcd::minimum_clearance(balls);
    mpmcd_tests::check("3D: no two spheres closer than the gap",
                       clearance_3d >= spheres.minimum_gap * (1 - 1e-12));
    mpmcd_tests::check("3D: minimum_clearance = least clearance of all pairs",
                       clearance_3d == brute_3d);
    double volume = 0;
    for (const auto &ball : balls)
      volume += 4. / 3 * numbers::PI * std::pow(ball.radius, 3);
    mpmcd_tests::check("3D: solid volume = sum 4/3 pi r^3",
                       mpmcd_tests::relative_difference(
                         mpmcd::packing_solid_area(balls), volume) < 1e-12);
    std::cerr << "3D packing fraction " << volume / 1e-6 << ", clearance "
              << clearance_3d << std::endl;
    mpmcd_tests::check("3D: the same seed gives bit-identical spheres",
                       identical(balls,
                                 mpmcd::generate_random_packing(spheres)));
    mpmcd::PackingParameters<3> other_3d = spheres;
    other_3d.seed                        = 8;
    mpmcd_tests::check("3D: another seed gives other spheres",
                       !identical(balls,
                                  mpmcd::generate_random_packing(other_3d)));
    mpmcd::write_packing("packing_3d.txt", balls, "300 spheres");
    mpmcd_tests::check("3D: write_packing then read_packing<3>: the same "
                       "numbers",
                       identical(balls,
                                 mpmcd::read_packing<3>("packing_3d.txt")));
    std::ifstream header("packing_3d.txt");
    std::string   first, second;
    std::getline(header, first);
    std::getline(header, second);
    mpmcd_tests::check("3D: the file starts with '# x y z r'",
                       first == "# 300 spheres" && second == "# x y z r");
    // A 3D file read as 2D, and a 2D file read as 3D, are errors.
    const auto read_error = [](const std::string &file, const bool three) {
      try
        {
          if (three)
            mpmcd::read_packing<3>(file);
          else
            mpmcd::read_packing<2>(file);
        }
      catch (const std::exception &e)
        {
          return std::string(e.what());
        }
      return std::string();
    };
    mpmcd_tests::check("3D: a file 'x y z r' read in 2D is an error",
                       contains(read_error("packing_3d.txt", false),
                                "expected three numbers"));
    mpmcd_tests::check("3D: a file 'x y r' read in 3D is an error",
                       contains(read_error("packing_roundtrip.txt", true),
                                "expected four numbers"));
    // A 3 x 3 x 3 lattice of unit spacing.
    std::vector<mpmcd::PackedGrain<3>> lattice;
    for (unsigned int k = 0; k < 27; ++k)
      lattice.push_back({Point<3>(k % 3, (k / 3) % 3, k / 9), 1e-3});
    mpmcd_tests::check("3D: minimum_clearance of a sparse lattice",
                       std::abs(mpmcd::minimum_clearance(lattice) -
                                (1 - 2e-3)) < 1e-12);
  }
}
