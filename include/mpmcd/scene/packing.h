#ifndef mpmcd_scene_packing_h
#define mpmcd_scene_packing_h

#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * One grain of a packing, a disk (dim = 2) or a sphere (dim = 3): its
   * centre and radius [m].
   */
  template <int dim>
  struct PackedGrain
  {
    /** Centre of the grain. */
    Point<dim> center;
    /** Radius of the grain, positive. */
    double radius;
  };

  /** A disk of a 2D packing. */
  using PackedDisk = PackedGrain<2>;



  /**
   * What generate_random_packing() builds. The error messages name these
   * fields by the parameters of a scene's 'Packing' section ('Packing/Number
   * of disks', 'Packing/Mean radius', 'Packing/Polydispersity', 'Packing/Box
   * lower corner', 'Packing/Box upper corner', 'Packing/Minimum gap',
   * 'Packing/Seed', 'Packing/Maximum attempts').
   */
  template <int dim = 2>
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
    Point<dim> lower;
    /** Upper corner of the box that holds the disks. */
    Point<dim> upper;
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
   * A random packing of disks (spheres in 3D) by random sequential addition:
   * all radii are drawn first and sorted in descending order; then each
   * grain in turn takes the first of up to @p parameters.max_attempts
   * uniformly random centres in the box shrunk by its radius plus the
   * minimum gap whose clearance to every grain placed before is at least the
   * minimum gap. A uniform cell list makes the cost about linear in the
   * number of grains.
   *
   * The random numbers come from std::mt19937_64 seeded with
   * @p parameters.seed and converted to doubles here (53 bits), so that a seed
   * gives bit-identical grains on every platform: n_disks numbers for the
   * radii, then the coordinates x, y (and z) of each attempted centre.
   *
   * Throws if a parameter is invalid or if a grain cannot be placed (too many
   * for the box), saying how many were placed.
   */
  template <int dim>
  std::vector<PackedGrain<dim>>
  generate_random_packing(const PackingParameters<dim> &parameters);

  /**
   * Write @p grains to the text file @p filename: each line of @p comment
   * (which may span several lines) prefixed by "# ", the line "# x y r"
   * ("# x y z r" in 3D), then one grain a line, its dim coordinates and
   * radius with 17 significant digits, which read_packing() reads back
   * exactly. Throws, naming the file, if it cannot be written.
   */
  template <int dim>
  void
  write_packing(const std::string                   &filename,
                const std::vector<PackedGrain<dim>> &grains,
                const std::string                   &comment);

  /**
   * Read grains from the text file @p filename: blank lines and lines whose
   * first non-blank character is '#' are skipped; every other line holds
   * exactly dim + 1 numbers "x y r" ("x y z r" in 3D), separated by spaces
   * or tabs and optionally one comma each. Throws one message naming the
   * file, the line and the rule broken if the file cannot be opened, a line
   * is not dim + 1 numbers, a number is not finite, a radius is not
   * positive, or the file holds no grains. If @p line_numbers is given, it
   * receives the line of each grain (counted from 1), for messages about a
   * grain.
   */
  template <int dim = 2>
  std::vector<PackedGrain<dim>>
  read_packing(const std::string         &filename,
               std::vector<unsigned int> *line_numbers = nullptr);

  /**
   * The smallest clearance |c_i - c_j| - r_i - r_j over all pairs of
   * @p grains (negative if two overlap), found with a cell list; +infinity
   * for fewer than two grains.
   */
  template <int dim>
  double
  minimum_clearance(const std::vector<PackedGrain<dim>> &grains);

  /**
   * The area of the disks, the sum of pi r^2 (the volume of the spheres,
   * the sum of 4/3 pi r^3, in 3D; overlaps counted twice).
   */
  template <int dim>
  double
  packing_solid_area(const std::vector<PackedGrain<dim>> &grains);
} // namespace mpmcd

#endif
