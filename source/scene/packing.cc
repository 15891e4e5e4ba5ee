#include <mpmcd/scene/packing.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <locale>
#include <random>
#include <sstream>

namespace mpmcd
{
  namespace
  {
    /**
     * A uniform grid of buckets over a box, each holding the indices of the
     * disks whose centres lie in it. Its cells are at least @p width wide, so
     * two centres closer than @p width lie in the same or neighbouring cells.
     * The cells are enlarged so that there are about as many as items.
     */
    struct CellList
    {
      /**
       * Buckets over the box from @p lower to @p upper for about @p n_items
       * items.
       */
      CellList(const Point<2>    &lower_corner,
               const Point<2>    &upper_corner,
               const double       width,
               const unsigned int n_items)
        : lower(lower_corner)
      {
        const double extent[2] = {upper_corner[0] - lower[0],
                                  upper_corner[1] - lower[1]};
        double       w         = std::max({width,
                                           std::sqrt(extent[0] * extent[1] / n_items),
                                           std::max(extent[0], extent[1]) / (n_items + 1.)});
        // Round-off in the cell index must not make neighbours two apart.
        w *= 1 + 1e-9;
        for (unsigned int d = 0; d < 2; ++d)
          {
            const double count = std::floor(extent[d] / w);
            n[d]       = count < 1 ? 1 : static_cast<unsigned int>(count);
            inverse[d] = n[d] / std::max(extent[d], 1e-300);
          }
        buckets.resize(static_cast<std::size_t>(n[0]) * n[1]);
      }

      /**
       * The cell coordinate of @p p in direction @p d, clamped to the grid.
       */
      unsigned int
      index(const Point<2> &p, const unsigned int d) const
      {
        const double t = (p[d] - lower[d]) * inverse[d];
        return t <= 0 ? 0 : std::min(static_cast<unsigned int>(t), n[d] - 1);
      }

      /**
       * The bucket of cell (@p i, @p j).
       */
      std::vector<unsigned int> &
      bucket(const unsigned int i, const unsigned int j)
      {
        return buckets[i + static_cast<std::size_t>(n[0]) * j];
      }

      /**
       * Call @p f with the index of every item in the 3x3 cells about @p p.
       * Stops and returns false as soon as @p f returns false.
       */
      bool
      for_each_near(const Point<2>                          &p,
                    const std::function<bool(unsigned int)> &f)
      {
        const unsigned int i = index(p, 0), j = index(p, 1);
        for (unsigned int jj = (j == 0 ? 0 : j - 1);
             jj <= std::min(j + 1, n[1] - 1);
             ++jj)
          for (unsigned int ii = (i == 0 ? 0 : i - 1);
               ii <= std::min(i + 1, n[0] - 1);
               ++ii)
            for (const unsigned int q : bucket(ii, jj))
              if (!f(q))
                return false;
        return true;
      }

      /** Lower corner of the grid. */
      Point<2> lower;
      /** Number of cells in each direction. */
      unsigned int n[2];
      /** Inverse cell width in each direction. */
      double inverse[2];
      /** The items of each cell, x fastest. */
      std::vector<std::vector<unsigned int>> buckets;
    };

    /**
     * The clearance of two disks, |c_a - c_b| - (r_a + r_b): the same for
     * (a, b) and (b, a) to the last bit, so that the generator's test and
     * minimum_clearance() agree exactly.
     */
    double
    clearance(const PackedDisk &a, const PackedDisk &b)
    {
      return a.center.distance(b.center) - (a.radius + b.radius);
    }

    /**
     * A uniform double in [0, 1) from the 53 upper bits of @p rng, the same
     * on every platform.
     */
    double
    uniform(std::mt19937_64 &rng)
    {
      return static_cast<double>(rng() >> 11) * 0x1.0p-53;
    }

    /**
     * @p x with four significant digits, for messages.
     */
    std::string
    format(const double x)
    {
      std::ostringstream s;
      s << std::setprecision(4) << x;
      return s.str();
    }

    /**
     * Whether @p c is a character that separates numbers on a line.
     */
    bool
    is_blank(const char c)
    {
      return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
    }

    /**
     * Parse exactly three numbers, separated by blanks and optionally one
     * comma, from @p line into @p values; false if the line is not that. A
     * number out of the range of double is stored as infinity.
     */
    bool
    parse_three_numbers(const std::string &line, double (&values)[3])
    {
      const char *p = line.data(), *const end = line.data() + line.size();
      for (unsigned int k = 0; k < 3; ++k)
        {
          const char *const start = p;
          while (p != end && is_blank(*p))
            ++p;
          if (k > 0 && p != end && *p == ',')
            {
              ++p;
              while (p != end && is_blank(*p))
                ++p;
            }
          if (k > 0 && p == start)
            return false; // two numbers without a separator
          if (p != end && *p == '+' && p + 1 != end && p[1] != '-')
            ++p;
          const auto result = std::from_chars(p, end, values[k]);
          if (result.ec == std::errc::invalid_argument)
            return false;
          if (result.ec == std::errc::result_out_of_range)
            values[k] = std::numeric_limits<double>::infinity();
          p = result.ptr;
        }
      while (p != end && is_blank(*p))
        ++p;
      return p == end;
    }
  } // namespace



  std::vector<PackedDisk>
  generate_random_packing(const PackingParameters &parameters)
  {
    const double    r = parameters.mean_radius, p = parameters.polydispersity;
    const double    gap   = parameters.minimum_gap;
    const Point<2> &lower = parameters.lower, &upper = parameters.upper;
    AssertThrow(parameters.n_disks > 0,
                ExcMessage("'Packing/Number of disks' must be positive."));
    AssertThrow(r > 0 && std::isfinite(r),
                ExcMessage("'Packing/Mean radius' must be positive."));
    AssertThrow(p >= 0 && p < 1,
                ExcMessage("'Packing/Polydispersity' must be in [0, 1)."));
    AssertThrow(gap >= 0 && std::isfinite(gap),
                ExcMessage("'Packing/Minimum gap' must not be negative."));
    AssertThrow(parameters.max_attempts > 0,
                ExcMessage("'Packing/Maximum attempts' must be positive."));
    for (unsigned int d = 0; d < 2; ++d)
      {
        AssertThrow(std::isfinite(lower[d]) && std::isfinite(upper[d]) &&
                      upper[d] > lower[d],
                    ExcMessage("The packing box is empty: 'Packing/Box upper "
                               "corner' must exceed 'Packing/Box lower "
                               "corner' in every coordinate."));
        AssertThrow(2 * (r * (1 + p) + gap) <= upper[d] - lower[d],
                    ExcMessage(
                      "The largest disk, diameter 2 r (1 + p) = " +
                      format(2 * r * (1 + p)) + " plus twice the " +
                      "minimum gap, does not fit in the packing box: enlarge " +
                      "the box ('Packing/Box lower corner', 'Packing/Box " +
                      "upper corner') or reduce 'Packing/Mean radius'."));
      }

    // The radii first, big ones first: they are the hardest to place.
    std::mt19937_64     rng(parameters.seed);
    std::vector<double> radii(parameters.n_disks);
    for (double &radius : radii)
      radius = r * (1 - p + 2 * p * uniform(rng));
    std::sort(radii.begin(), radii.end(), std::greater<double>());

    const double box_area = (upper[0] - lower[0]) * (upper[1] - lower[1]);
    std::vector<PackedDisk> disks;
    disks.reserve(radii.size());
    CellList cells(lower, upper, 2 * radii[0] + gap, parameters.n_disks);
    double   solid_area = 0, requested_area = 0;
    for (const double radius : radii)
      requested_area += numbers::PI * radius * radius;
    for (const double radius : radii)
      {
        PackedDisk disk{Point<2>(), radius};
        bool       placed = false;
        for (unsigned int a = 0; a < parameters.max_attempts && !placed; ++a)
          {
            // x before y: one statement each, for a fixed order of draws.
            for (unsigned int d = 0; d < 2; ++d)
              {
                const double lo = lower[d] + (radius + gap);
                const double hi = upper[d] - (radius + gap);
                disk.center[d]  = lo + (hi - lo) * uniform(rng);
              }
            bool inside = true;
            for (unsigned int d = 0; d < 2; ++d)
              inside = inside && (disk.center[d] - lower[d]) - radius >= gap &&
                       (upper[d] - disk.center[d]) - radius >= gap;
            placed =
              inside &&
              cells.for_each_near(disk.center, [&](const unsigned int q) {
                return clearance(disk, disks[q]) >= gap;
              });
          }
        AssertThrow(
          placed,
          ExcMessage(
            "Too many disks for the box: enlarge the box ('Packing/Box lower "
            "corner', 'Packing/Box upper corner') or reduce the number of "
            "disks ('Packing/Number of disks') or their radius ('Packing/Mean "
            "radius', 'Packing/Minimum gap'). Only " +
            std::to_string(disks.size()) + " of " +
            std::to_string(parameters.n_disks) +
            " disks were placed (packing fraction " +
            format(solid_area / box_area) + ", requested " +
            format(requested_area / box_area) + "): disk " +
            std::to_string(disks.size() + 1) + ", radius " + format(radius) +
            ", found no free place in " +
            std::to_string(parameters.max_attempts) +
            " random tries ('Packing/Maximum attempts'). Random sequential " +
            "addition jams near a packing fraction of 0.55."));
        cells.bucket(cells.index(disk.center, 0), cells.index(disk.center, 1))
          .push_back(disks.size());
        disks.push_back(disk);
        solid_area += numbers::PI * radius * radius;
      }
    return disks;
  }



  void
  write_packing(const std::string             &filename,
                const std::vector<PackedDisk> &disks,
                const std::string             &comment)
  {
    std::ofstream out(filename);
    AssertThrow(out,
                ExcMessage("Cannot open the packing file '" + filename +
                           "' for writing (does its directory exist?)."));
    out.imbue(std::locale::classic());
    std::istringstream comment_lines(comment);
    for (std::string line; std::getline(comment_lines, line);)
      out << "# " << line << '\n';
    out << "# x y r\n" << std::setprecision(17);
    for (const PackedDisk &disk : disks)
      out << disk.center[0] << ' ' << disk.center[1] << ' ' << disk.radius
          << '\n';
    out.close();
    AssertThrow(out,
                ExcMessage("Could not write the packing file '" + filename +
                           "' (disk full?)."));
  }



  std::vector<PackedDisk>
  read_packing(const std::string         &filename,
               std::vector<unsigned int> *line_numbers)
  {
    if (line_numbers != nullptr)
      line_numbers->clear();
    std::ifstream in(filename);
    AssertThrow(in,
                ExcMessage("Cannot open the packing file '" + filename +
                           "' for reading."));
    std::vector<PackedDisk> disks;
    unsigned int            line_number = 0;
    for (std::string line; std::getline(in, line);)
      {
        ++line_number;
        const auto first = std::find_if_not(line.begin(), line.end(), is_blank);
        if (first == line.end() || *first == '#')
          continue;
        const std::string where = "Packing file '" + filename + "', line " +
                                  std::to_string(line_number) + ": ";
        double values[3];
        AssertThrow(parse_three_numbers(line, values),
                    ExcMessage(where + "expected three numbers 'x y r' " +
                               "(separated by spaces, tabs or a comma), " +
                               "found '" + line + "'."));
        AssertThrow(std::isfinite(values[0]) && std::isfinite(values[1]) &&
                      std::isfinite(values[2]),
                    ExcMessage(where + "the numbers 'x y r' must be finite, " +
                               "found '" + line + "'."));
        AssertThrow(values[2] > 0,
                    ExcMessage(where + "the radius r must be positive, " +
                               "found '" + line + "'."));
        disks.push_back({Point<2>(values[0], values[1]), values[2]});
        if (line_numbers != nullptr)
          line_numbers->push_back(line_number);
      }
    AssertThrow(!in.bad(),
                ExcMessage("Could not read the packing file '" + filename +
                           "'."));
    AssertThrow(!disks.empty(),
                ExcMessage("The packing file '" + filename +
                           "' holds no disks: expected lines 'x y r' besides " +
                           "blank lines and '#' comments."));
    return disks;
  }



  double
  minimum_clearance(const std::vector<PackedDisk> &disks)
  {
    if (disks.size() < 2)
      return std::numeric_limits<double>::infinity();
    Point<2> lower = disks[0].center, upper = disks[0].center;
    double   r_max = 0;
    for (const PackedDisk &disk : disks)
      {
        AssertThrow(std::isfinite(disk.center[0]) &&
                      std::isfinite(disk.center[1]) &&
                      std::isfinite(disk.radius),
                    ExcMessage("minimum_clearance(): a disk's centre or "
                               "radius is not finite."));
        for (unsigned int d = 0; d < 2; ++d)
          {
            lower[d] = std::min(lower[d], disk.center[d]);
            upper[d] = std::max(upper[d], disk.center[d]);
          }
        r_max = std::max(r_max, disk.radius);
      }
    const unsigned int n = disks.size();
    // Pairs with a clearance below `search` are centres closer than the cell
    // width, in neighbouring cells. If the least clearance found is not below
    // `search`, a pair further apart may be closer: widen the cells.
    double search =
      std::sqrt((upper[0] - lower[0]) * (upper[1] - lower[1]) / n) + r_max;
    for (;;)
      {
        CellList cells(lower, upper, 2 * r_max + search, n);
        for (unsigned int k = 0; k < n; ++k)
          cells
            .bucket(cells.index(disks[k].center, 0),
                    cells.index(disks[k].center, 1))
            .push_back(k);
        double least = std::numeric_limits<double>::infinity();
        for (unsigned int k = 0; k < n; ++k)
          cells.for_each_near(disks[k].center, [&](const unsigned int q) {
            if (q > k)
              least = std::min(least, clearance(disks[k], disks[q]));
            return true;
          });
        if (least < search || (cells.n[0] <= 2 && cells.n[1] <= 2))
          return least;
        search *= 4;
      }
  }



  double
  packing_solid_area(const std::vector<PackedDisk> &disks)
  {
    double area = 0;
    for (const PackedDisk &disk : disks)
      area += numbers::PI * disk.radius * disk.radius;
    return area;
  }
} // namespace mpmcd
