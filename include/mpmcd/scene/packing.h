#ifndef mpmcd_scene_packing_h
#define mpmcd_scene_packing_h

#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * One disk of a packing: its centre and radius [m].
   */
  struct PackedDisk
  {
    /** Centre of the disk. */
    Point<2> center;
    /** Radius of the disk, positive. */
    double radius;
  };



  /**
   * What generate_random_packing() builds. The error messages name these
   * fields by the parameters of a scene's 'Packing' section ('Packing/Number
   * of disks', 'Packing/Mean radius', 'Packing/Polydispersity', 'Packing/Box
   * lower corner', 'Packing/Box upper corner', 'Packing/Minimum gap',
   * 'Packing/Seed', 'Packing/Maximum attempts').
   */
  struct PackingParameters
  {
    /** Number of disks, at least one. */
    unsigned int n_disks;
    /** Mean radius r [m], positive. */
    double mean_radius;
    /**
     * Polydispersity p, 0 <= p < 1: the radii are uniform in
     * [r (1 - p), r (1 + p)].
     */
    double polydispersity;
    /** Lower corner of the box that holds the disks. */
    Point<2> lower;
    /** Upper corner of the box that holds the disks. */
    Point<2> upper;
    /**
     * The least surface-to-surface distance [m] between two disks and between
     * a disk and the sides of the box, non-negative.
     */
    double minimum_gap;
    /** Seed of the random numbers: the same seed gives the same packing. */
    unsigned int seed;
    /** Random centres tried for one disk before giving up. */
    unsigned int max_attempts = 100000;
  };



  /**
   * A random packing of disks by random sequential addition: all radii are
   * drawn first and sorted in descending order; then each disk in turn takes
   * the first of up to @p parameters.max_attempts uniformly random centres in
   * the box shrunk by its radius plus the minimum gap whose clearance to every
   * disk placed before is at least the minimum gap. A uniform cell list makes
   * the cost about linear in the number of disks.
   *
   * The random numbers come from std::mt19937_64 seeded with
   * @p parameters.seed and converted to doubles here (53 bits), so that a seed
   * gives bit-identical disks on every platform: n_disks numbers for the
   * radii, then x and y of each attempted centre.
   *
   * Throws if a parameter is invalid or if a disk cannot be placed (too many
   * disks for the box), saying how many disks were placed.
   */
  std::vector<PackedDisk>
  generate_random_packing(const PackingParameters &parameters);

  /**
   * Write @p disks to the text file @p filename: each line of @p comment
   * (which may span several lines) prefixed by "# ", the line "# x y r", then
   * one disk a line, "x y r" with 17 significant digits, which read_packing()
   * reads back exactly. Throws, naming the file, if it cannot be written.
   */
  void
  write_packing(const std::string             &filename,
                const std::vector<PackedDisk> &disks,
                const std::string             &comment);

  /**
   * Read disks from the text file @p filename: blank lines and lines whose
   * first non-blank character is '#' are skipped; every other line holds
   * exactly three numbers "x y r", separated by spaces or tabs and optionally
   * one comma. Throws one message naming the file, the line and the rule
   * broken if the file cannot be opened, a line is not three numbers, a
   * number is not finite, a radius is not positive, or the file holds no
   * disks. If @p line_numbers is given, it receives the line of each disk
   * (counted from 1), for messages about a disk.
   */
  std::vector<PackedDisk>
  read_packing(const std::string         &filename,
               std::vector<unsigned int> *line_numbers = nullptr);

  /**
   * The smallest clearance |c_i - c_j| - r_i - r_j over all pairs of
   * @p disks (negative if two disks overlap), found with a cell list;
   * +infinity for fewer than two disks.
   */
  double
  minimum_clearance(const std::vector<PackedDisk> &disks);

  /**
   * The area of the disks, the sum of pi r^2 (overlaps counted twice).
   */
  double
  packing_solid_area(const std::vector<PackedDisk> &disks);
} // namespace mpmcd

#endif
