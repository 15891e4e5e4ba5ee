#include <mpmcd/scene/packing.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <algorithm>
#include <array>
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
    template <int dim>
    struct CellList
    {
      /**
       * Buckets over the box from @p lower to @p upper for about @p n_items
       * items.
       */
      CellList(const Point<dim>  &lower_corner,
               const Point<dim>  &upper_corner,
               const double       width,
               const unsigned int n_items)
        : lower(lower_corner)
      {
        double extent[dim], volume = 1, longest = 0;
        for (unsigned int d = 0; d < dim; ++d)
          {
            extent[d] = upper_corner[d] - lower[d];
            volume *= extent[d];
            longest = std::max(longest, extent[d]);
          }
        const double per_item = volume / n_items;
        double       w =
          std::max({width,
                    dim == 2 ? std::sqrt(per_item) : std::cbrt(per_item),
                    longest / (n_items + 1.)});
        // Round-off in the cell index must not make neighbours two apart.
        w *= 1 + 1e-9;
        std::size_t n_cells = 1;
        for (unsigned int d = 0; d < dim; ++d)
          {
            const double count = std::floor(extent[d] / w);
            n[d]       = count < 1 ? 1 : static_cast<unsigned int>(count);
            inverse[d] = n[d] / std::max(extent[d], 1e-300);
            n_cells *= n[d];
          }
        buckets.resize(n_cells);
      }

      /**
       * The cell coordinate of @p p in direction @p d, clamped to the grid.
       */
      unsigned int
      index(const Point<dim> &p, const unsigned int d) const
      {
        const double t = (p[d] - lower[d]) * inverse[d];
        return t <= 0 ? 0 : std::min(static_cast<unsigned int>(t), n[d] - 1);
      }

      /**
       * The bucket of the cell of the coordinates @p c.
       */
      std::vector<unsigned int> &
      bucket(const std::array<unsigned int, dim> &c)
      {
        std::size_t k = c[dim - 1];
        for (int d = dim - 2; d >= 0; --d)
          k = k * n[d] + c[d];
        return buckets[k];
      }

      /**
       * The bucket of the cell that holds @p p.
       */
      std::vector<unsigned int> &
      bucket(const Point<dim> &p)
      {
        std::array<unsigned int, dim> c;
        for (unsigned int d = 0; d < dim; ++d)
          c[d] = index(p, d);
        return bucket(c);
      }

      /**
       * Call @p f with the index of every item in the 3^dim cells about
       * @p p. Stops and returns false as soon as @p f returns false.
       */
      bool
      for_each_near(const Point<dim>                        &p,
                    const std::function<bool(unsigned int)> &f)
      {
        std::array<unsigned int, dim> first, last, c;
        for (unsigned int d = 0; d < dim; ++d)
          {
            const unsigned int i = index(p, d);
            first[d]             = i == 0 ? 0 : i - 1;
            last[d]              = std::min(i + 1, n[d] - 1);
          }
        // The cells in lexicographic order, x fastest.
        c = first;
        for (;;)
          {
            for (const unsigned int q : bucket(c))
              if (!f(q))
                return false;
            unsigned int d = 0;
            while (d < dim && c[d] == last[d])
              {
                c[d] = first[d];
                ++d;
              }
            if (d == dim)
              return true;
            ++c[d];
          }
      }

      /** Lower corner of the grid. */
      Point<dim> lower;
      /** Number of cells in each direction. */
      unsigned int n[dim];
      /** Inverse cell width in each direction. */
      double inverse[dim];
      /** The items of each cell, x fastest. */
      std::vector<std::vector<unsigned int>> buckets;
    };

    /**
     * The clearance of two disks, |c_a - c_b| - (r_a + r_b): the same for
     * (a, b) and (b, a) to the last bit, so that the generator's test and
     * minimum_clearance() agree exactly.
     */
    template <int dim>
    double
    clearance(const PackedGrain<dim> &a, const PackedGrain<dim> &b)
    {
      return a.center.distance(b.center) - (a.radius + b.radius);
    }

    /**
     * The area pi r^2 of a disk (dim = 2), the volume 4/3 pi r^3 of a sphere
     * (dim = 3).
     */
    template <int dim>
    double
    grain_measure(const double r)
    {
      return dim == 2 ? numbers::PI * r * r : 4. / 3 * numbers::PI * r * r * r;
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
     * Parse exactly @p n numbers, separated by blanks and optionally one
     * comma each, from @p line into @p values; false if the line is not
     * that. A number out of the range of double is stored as infinity.
     */
    bool
    parse_numbers(const std::string &line, const unsigned int n, double *values)
    {
      const char *p = line.data(), *const end = line.data() + line.size();
      for (unsigned int k = 0; k < n; ++k)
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



  template <int dim>
  std::vector<PackedGrain<dim>>
  generate_random_packing(const PackingParameters<dim> &parameters)
  {
    const double      r = parameters.mean_radius, p = parameters.polydispersity;
    const double      gap   = parameters.minimum_gap;
    const Point<dim> &lower = parameters.lower, &upper = parameters.upper;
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
    for (unsigned int d = 0; d < dim; ++d)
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

    double box_area = 1;
    for (unsigned int d = 0; d < dim; ++d)
      box_area *= upper[d] - lower[d];
    std::vector<PackedGrain<dim>> disks;
    disks.reserve(radii.size());
    CellList<dim> cells(lower, upper, 2 * radii[0] + gap, parameters.n_disks);
    double        solid_area = 0, requested_area = 0;
    for (const double radius : radii)
      requested_area += grain_measure<dim>(radius);
    for (const double radius : radii)
      {
        PackedGrain<dim> disk{Point<dim>(), radius};
        bool             placed = false;
        for (unsigned int a = 0; a < parameters.max_attempts && !placed; ++a)
          {
            // x before y (before z): one statement each, for a fixed order
            // of draws.
            for (unsigned int d = 0; d < dim; ++d)
              {
                const double lo = lower[d] + (radius + gap);
                const double hi = upper[d] - (radius + gap);
                disk.center[d]  = lo + (hi - lo) * uniform(rng);
              }
            bool inside = true;
            for (unsigned int d = 0; d < dim; ++d)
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
            "addition jams near a packing fraction of " +
            (dim == 2 ? "0.55." : "0.38.")));
        cells.bucket(disk.center).push_back(disks.size());
        disks.push_back(disk);
        solid_area += grain_measure<dim>(radius);
      }
    return disks;
  }



  template <int dim>
  void
  write_packing(const std::string                   &filename,
                const std::vector<PackedGrain<dim>> &disks,
                const std::string                   &comment)
  {
    std::ofstream out(filename);
    AssertThrow(out,
                ExcMessage("Cannot open the packing file '" + filename +
                           "' for writing (does its directory exist?)."));
    out.imbue(std::locale::classic());
    std::istringstream comment_lines(comment);
    for (std::string line; std::getline(comment_lines, line);)
      out << "# " << line << '\n';
    out << (dim == 2 ? "# x y r\n" : "# x y z r\n") << std::setprecision(17);
    for (const PackedGrain<dim> &disk : disks)
      {
        for (unsigned int d = 0; d < dim; ++d)
          out << disk.center[d] << ' ';
        out << disk.radius << '\n';
      }
    out.close();
    AssertThrow(out,
                ExcMessage("Could not write the packing file '" + filename +
                           "' (disk full?)."));
  }



  template <int dim>
  std::vector<PackedGrain<dim>>
  read_packing(const std::string         &filename,
               std::vector<unsigned int> *line_numbers)
  {
    if (line_numbers != nullptr)
      line_numbers->clear();
    std::ifstream in(filename);
    AssertThrow(in,
                ExcMessage("Cannot open the packing file '" + filename +
                           "' for reading."));
    std::vector<PackedGrain<dim>> disks;
    unsigned int                  line_number = 0;
    const std::string             numbers = dim == 2 ? "'x y r'" : "'x y z r'";
    for (std::string line; std::getline(in, line);)
      {
        ++line_number;
        const auto first = std::find_if_not(line.begin(), line.end(), is_blank);
        if (first == line.end() || *first == '#')
          continue;
        const std::string where = "Packing file '" + filename + "', line " +
                                  std::to_string(line_number) + ": ";
        double values[dim + 1];
        AssertThrow(parse_numbers(line, dim + 1, values),
                    ExcMessage(where + "expected " +
                               (dim == 2 ? "three" : "four") + " numbers " +
                               numbers +
                               " (separated by spaces, tabs or a comma), " +
                               "found '" + line + "'."));
        bool finite = true;
        for (const double v : values)
          finite = finite && std::isfinite(v);
        AssertThrow(finite,
                    ExcMessage(where + "the numbers " + numbers +
                               " must be finite, found '" + line + "'."));
        AssertThrow(values[dim] > 0,
                    ExcMessage(where + "the radius r must be positive, " +
                               "found '" + line + "'."));
        PackedGrain<dim> grain;
        for (unsigned int d = 0; d < dim; ++d)
          grain.center[d] = values[d];
        grain.radius = values[dim];
        disks.push_back(grain);
        if (line_numbers != nullptr)
          line_numbers->push_back(line_number);
      }
    AssertThrow(!in.bad(),
                ExcMessage("Could not read the packing file '" + filename +
                           "'."));
    AssertThrow(!disks.empty(),
                ExcMessage("The packing file '" + filename + "' holds no " +
                           (dim == 2 ? "disks" : "spheres") +
                           ": expected lines " + numbers + " besides " +
                           "blank lines and '#' comments."));
    return disks;
  }



  template <int dim>
  double
  minimum_clearance(const std::vector<PackedGrain<dim>> &disks)
  {
    if (disks.size() < 2)
      return std::numeric_limits<double>::infinity();
    Point<dim> lower = disks[0].center, upper = disks[0].center;
    double     r_max = 0;
    for (const PackedGrain<dim> &disk : disks)
      {
        bool finite = std::isfinite(disk.radius);
        for (unsigned int d = 0; d < dim; ++d)
          finite = finite && std::isfinite(disk.center[d]);
        AssertThrow(finite,
                    ExcMessage("minimum_clearance(): a disk's centre or "
                               "radius is not finite."));
        for (unsigned int d = 0; d < dim; ++d)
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
    double volume = 1;
    for (unsigned int d = 0; d < dim; ++d)
      volume *= upper[d] - lower[d];
    double search =
      (dim == 2 ? std::sqrt(volume / n) : std::cbrt(volume / n)) + r_max;
    for (;;)
      {
        CellList<dim> cells(lower, upper, 2 * r_max + search, n);
        for (unsigned int k = 0; k < n; ++k)
          cells.bucket(disks[k].center).push_back(k);
        double least = std::numeric_limits<double>::infinity();
        for (unsigned int k = 0; k < n; ++k)
          cells.for_each_near(disks[k].center, [&](const unsigned int q) {
            if (q > k)
              least = std::min(least, clearance(disks[k], disks[q]));
            return true;
          });
        bool coarse = true;
        for (unsigned int d = 0; d < dim; ++d)
          coarse = coarse && cells.n[d] <= 2;
        if (least < search || coarse)
          return least;
        search *= 4;
      }
  }



  template <int dim>
  double
  packing_solid_area(const std::vector<PackedGrain<dim>> &disks)
  {
    double area = 0;
    for (const PackedGrain<dim> &disk : disks)
      area += grain_measure<dim>(disk.radius);
    return area;
  }



  template std::vector<PackedGrain<2>>
  generate_random_packing(const PackingParameters<2> &);
  template std::vector<PackedGrain<3>>
  generate_random_packing(const PackingParameters<3> &);
  template void
  write_packing(const std::string &,
                const std::vector<PackedGrain<2>> &,
                const std::string &);
  template void
  write_packing(const std::string &,
                const std::vector<PackedGrain<3>> &,
                const std::string &);
  template std::vector<PackedGrain<2>>
  read_packing<2>(const std::string &, std::vector<unsigned int> *);
  template std::vector<PackedGrain<3>>
  read_packing<3>(const std::string &, std::vector<unsigned int> *);
  template double
  minimum_clearance(const std::vector<PackedGrain<2>> &);
  template double
  minimum_clearance(const std::vector<PackedGrain<3>> &);
  template double
  packing_solid_area(const std::vector<PackedGrain<2>> &);
  template double
  packing_solid_area(const std::vector<PackedGrain<3>> &);
} // namespace mpmcd
