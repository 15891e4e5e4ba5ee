#include <mpmcd/geometry/overlap_volume.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace mpmcd
{
  namespace
  {
    /**
     * The fractions of its cell (i, j), along u and along v, at which a
     * column stands: 0.5 + 0.118... along u in even rows j and 0.5 - 0.118...
     * in odd ones, 0.5 - 0.0858... along v in even columns i and 0.5 +
     * 0.0858... in odd ones. Irrational offsets from the cell's centre, so
     * that columns do not run exactly through the vertices or edges of
     * meshes symmetric about the box's centre or aligned with the lattice;
     * alternating, so that the first order errors of neighbouring rows (or
     * columns) cancel where the thickness does not vanish at the
     * rectangle's boundary (a film that ends at faces along k).
     */
    constexpr double column_fraction_u = 0.6180339887498949;
    constexpr double column_fraction_v = 0.4142135623730950;


    /**
     * The edge function of the projected edge from (p_u, p_v) along
     * (d_u, d_v) at the column (x_u, x_v): twice the signed area of the
     * triangle of the edge and the column, positive if the column lies to
     * the left. Every edge function is computed by this one expression, from
     * the edge's end with the lower index, so that the two triangles sharing
     * an edge get the same bits.
     */
    inline double
    edge_function(const double d_u,
                  const double d_v,
                  const double p_u,
                  const double p_v,
                  const double x_u,
                  const double x_v)
    {
      return d_u * (x_v - p_v) - d_v * (x_u - p_u);
    }


    /**
     * A triangle kept for the columns, its vertices a, b, c sorted by
     * their indices (the orientation does not matter to the crossing
     * test): the coordinates in the lattice's plane (u, v) relative to the
     * box's centre, its edges b - a, c - b and c - a in that plane (each
     * from its end with the lower index), and its k coordinates as that of
     * a and the differences to it of those of b and c.
     */
    struct ColumnTriangle
    {
      double a_u, a_v, b_u, b_v;
      double ab_u, ab_v, bc_u, bc_v, ac_u, ac_v;
      double a_k, b_dk, c_dk;
    };


    /**
     * The triangles of one surface over the lattice's rectangle, binned
     * into the buckets: those of bucket i are
     * triangles[index[offsets[i]]] to triangles[index[offsets[i+1]-1]].
     */
    struct BucketedSurface
    {
      std::vector<ColumnTriangle> triangles;
      std::vector<unsigned int>   offsets;
      std::vector<unsigned int>   index;

      /**
       * Put the sorted k coordinates of the crossings of the column at
       * (@p x_u, @p x_v) with the triangles of bucket @p bucket into
       * @p crossings.
       */
      void
      column_crossings(const unsigned int   bucket,
                       const double         x_u,
                       const double         x_v,
                       std::vector<double> &crossings) const
      {
        crossings.clear();
        for (unsigned int n = offsets[bucket]; n < offsets[bucket + 1]; ++n)
          {
            const ColumnTriangle &t = triangles[index[n]];
            const double          e_ab =
              edge_function(t.ab_u, t.ab_v, t.a_u, t.a_v, x_u, x_v);
            const double e_bc =
              edge_function(t.bc_u, t.bc_v, t.b_u, t.b_v, x_u, x_v);
            // The edge from c to a, computed from a.
            const double e_ca =
              -edge_function(t.ac_u, t.ac_v, t.a_u, t.a_v, x_u, x_v);
            if ((e_ab > 0 && e_bc > 0 && e_ca > 0) ||
                (e_ab < 0 && e_bc < 0 && e_ca < 0))
              // Barycentric coordinates e_bc, e_ca, e_ab (divided by their
              // sum) of a, b and c: a convex combination of the three k.
              crossings.push_back(t.a_k + (e_ca * t.b_dk + e_ab * t.c_dk) /
                                            (e_ab + e_bc + e_ca));
          }
        std::sort(crossings.begin(), crossings.end());
      }
    };


    /**
     * The bounding box of @p points into @p lower and @p upper (lower above
     * upper if there are none).
     */
    void
    bounding_box(const std::vector<Point<3>> &points,
                 double                       lower[3],
                 double                       upper[3])
    {
      // Six scalars, which the compiler keeps in registers (an array of
      // them costs about a third more).
      double lo_0 = std::numeric_limits<double>::infinity(), hi_0 = -lo_0;
      double lo_1 = lo_0, hi_1 = hi_0, lo_2 = lo_0, hi_2 = hi_0;
      for (const Point<3> &p : points)
        {
          lo_0 = std::min(lo_0, p[0]);
          hi_0 = std::max(hi_0, p[0]);
          lo_1 = std::min(lo_1, p[1]);
          hi_1 = std::max(hi_1, p[1]);
          lo_2 = std::min(lo_2, p[2]);
          hi_2 = std::max(hi_2, p[2]);
        }
      lower[0] = lo_0;
      lower[1] = lo_1;
      lower[2] = lo_2;
      upper[0] = hi_0;
      upper[1] = hi_1;
      upper[2] = hi_2;
    }


    /**
     * The geometry of the lattice of columns: the axes, the centre of the
     * intersection box that all coordinates are relative to, the
     * rectangle in (u, v), the columns and the buckets.
     */
    struct Lattice
    {
      unsigned int k, u, v;
      double       center[3];
      double       lower_u, lower_v, upper_u, upper_v;
      unsigned int n_u, n_v;
      double       du, dv;
      unsigned int bucket_u, bucket_v, n_buckets_u, n_buckets_v;

      /**
       * The range of the columns (along u if @p along_u, else along v)
       * whose coordinate may lie in [@p lo, @p hi] at either of their two
       * fractions (with a margin of 1e-6 of a column's spacing against
       * rounding), clipped to the lattice: [first, last] into @p first and
       * @p last, false if empty.
       */
      bool
      column_range(const bool    along_u,
                   const double  lo,
                   const double  hi,
                   unsigned int &first,
                   unsigned int &last) const
      {
        const double lower = along_u ? lower_u : lower_v;
        const double step  = along_u ? du : dv;
        const double f     = along_u ? column_fraction_u : column_fraction_v;
        const double n     = along_u ? n_u : n_v;
        // Column i stands at lower + (i + f) step or lower + (i + 1 - f)
        // step.
        const double i_lo =
          std::ceil((lo - lower) / step - std::max(f, 1 - f) - 1e-6);
        const double i_hi =
          std::floor((hi - lower) / step - std::min(f, 1 - f) + 1e-6);
        if (!(i_hi >= 0 && i_lo <= n - 1 && i_lo <= i_hi))
          return false;
        first = static_cast<unsigned int>(std::max(0., i_lo));
        last  = static_cast<unsigned int>(std::min(n - 1, i_hi));
        return true;
      }
    };


    /**
     * Extend the rectangle [@p lower_u, @p upper_u] x [@p lower_v,
     * @p upper_v] by the projection onto (u, v) of the parts of the
     * triangles of @p triangles over @p points inside the slab @p lower_k
     * <= x_k <= @p upper_k (absolute coordinates): their vertices inside
     * it and the crossings of their edges with its two planes. @p outside
     * is scratch space.
     */
    void
    add_slab_footprint(
      const std::vector<Point<3>>                    &points,
      const std::vector<std::array<unsigned int, 3>> &triangles,
      const unsigned int                              k,
      const unsigned int                              u,
      const unsigned int                              v,
      const double                                    lower_k,
      const double                                    upper_k,
      std::vector<std::uint8_t>                      &outside,
      double                                         &lower_u,
      double                                         &upper_u,
      double                                         &lower_v,
      double                                         &upper_v)
    {
      // Below the slab, above it: a triangle with its three points on one
      // side misses it. (The bounds in local variables, which the byte
      // stores cannot alias.)
      const double      lo = lower_k, hi = upper_k;
      const std::size_t n_points = points.size();
      const Point<3>   *p        = points.data();
      outside.resize(n_points);
      std::uint8_t *code = outside.data();
      for (std::size_t i = 0; i < n_points; ++i)
        code[i] = (p[i][k] < lo ? 1 : 0) | (p[i][k] > hi ? 2 : 0);
      double     lo_u = lower_u, hi_u = upper_u, lo_v = lower_v, hi_v = upper_v;
      const auto add = [&](const double x_u, const double x_v) {
        lo_u = std::min(lo_u, x_u);
        hi_u = std::max(hi_u, x_u);
        lo_v = std::min(lo_v, x_v);
        hi_v = std::max(hi_v, x_v);
      };
      for (const auto &t : triangles)
        {
          AssertIndexRange(t[0], points.size());
          AssertIndexRange(t[1], points.size());
          AssertIndexRange(t[2], points.size());
          if ((outside[t[0]] & outside[t[1]] & outside[t[2]]) != 0)
            continue;
          for (unsigned int e = 0; e < 3; ++e)
            {
              const Point<3> &x = points[t[e]], &y = points[t[(e + 1) % 3]];
              if (outside[t[e]] == 0)
                add(x[u], x[v]);
              for (const double plane : {lower_k, upper_k})
                if ((x[k] < plane && y[k] > plane) ||
                    (x[k] > plane && y[k] < plane))
                  {
                    const double s = (plane - x[k]) / (y[k] - x[k]);
                    add(x[u] + s * (y[u] - x[u]), x[v] + s * (y[v] - x[v]));
                  }
            }
        }
      lower_u = lo_u;
      upper_u = hi_u;
      lower_v = lo_v;
      upper_v = hi_v;
    }


    /**
     * The triangles of @p triangles over @p points whose bounding box in
     * (u, v) meets the lattice's rectangle and whose projection onto it is
     * not degenerate, converted, into @p surface, and for each the range
     * of the columns its bounding box spans (first and last along u, first
     * and last along v) into @p ranges; their extents along u and v added
     * to @p sum_u and @p sum_v. @p outside is scratch space.
     */
    void
    keep_triangles(const std::vector<Point<3>>                    &points,
                   const std::vector<std::array<unsigned int, 3>> &triangles,
                   const Lattice                                  &lattice,
                   std::vector<std::uint8_t>                      &outside,
                   BucketedSurface                                &surface,
                   std::vector<std::array<unsigned int, 4>>       &ranges,
                   double                                         &sum_u,
                   double                                         &sum_v)
    {
      const unsigned int u = lattice.u, v = lattice.v, k = lattice.k;
      const double       c_u = lattice.center[u], c_v = lattice.center[v];
      const double       c_k = lattice.center[k];

      // Where each point lies relative to the rectangle, one bit for each
      // side it is beyond: a triangle whose three points are all beyond
      // one side misses it. (The bounds in local variables, which the
      // byte stores cannot alias.)
      const double      lower_u = lattice.lower_u, upper_u = lattice.upper_u;
      const double      lower_v = lattice.lower_v, upper_v = lattice.upper_v;
      const std::size_t n_points = points.size();
      const Point<3>   *p        = points.data();
      outside.resize(n_points);
      std::uint8_t *code = outside.data();
      for (std::size_t i = 0; i < n_points; ++i)
        {
          const double p_u = p[i][u] - c_u, p_v = p[i][v] - c_v;
          code[i] = (p_u < lower_u ? 1 : 0) | (p_u > upper_u ? 2 : 0) |
                    (p_v < lower_v ? 4 : 0) | (p_v > upper_v ? 8 : 0);
        }

      surface.triangles.clear();
      ranges.clear();
      for (const auto &t : triangles)
        {
          AssertIndexRange(t[0], points.size());
          AssertIndexRange(t[1], points.size());
          AssertIndexRange(t[2], points.size());
          if ((outside[t[0]] & outside[t[1]] & outside[t[2]]) != 0)
            continue;
          std::array<unsigned int, 3> s = t;
          std::sort(s.begin(), s.end());
          const Point<3> &a = points[s[0]], &b = points[s[1]],
                         &c = points[s[2]];
          ColumnTriangle x;
          x.a_u                = a[u] - c_u;
          x.a_v                = a[v] - c_v;
          x.b_u                = b[u] - c_u;
          x.b_v                = b[v] - c_v;
          const double c_u_rel = c[u] - c_u, c_v_rel = c[v] - c_v;
          x.ab_u = x.b_u - x.a_u;
          x.ab_v = x.b_v - x.a_v;
          x.bc_u = c_u_rel - x.b_u;
          x.bc_v = c_v_rel - x.b_v;
          x.ac_u = c_u_rel - x.a_u;
          x.ac_v = c_v_rel - x.a_v;
          // Twice the projected area: zero for a triangle along k.
          if (edge_function(x.ab_u, x.ab_v, x.a_u, x.a_v, c_u_rel, c_v_rel) ==
              0)
            continue;
          x.a_k  = a[k] - c_k;
          x.b_dk = (b[k] - c_k) - x.a_k;
          x.c_dk = (c[k] - c_k) - x.a_k;

          const double                lo_u = std::min({x.a_u, x.b_u, c_u_rel});
          const double                hi_u = std::max({x.a_u, x.b_u, c_u_rel});
          const double                lo_v = std::min({x.a_v, x.b_v, c_v_rel});
          const double                hi_v = std::max({x.a_v, x.b_v, c_v_rel});
          std::array<unsigned int, 4> r;
          if (!lattice.column_range(true, lo_u, hi_u, r[0], r[1]) ||
              !lattice.column_range(false, lo_v, hi_v, r[2], r[3]))
            continue;
          surface.triangles.push_back(x);
          ranges.push_back(r);
          sum_u += hi_u - lo_u;
          sum_v += hi_v - lo_v;
        }
    }


    /**
     * Bin the triangles of @p surface, with the column ranges @p ranges,
     * into the buckets of @p lattice (counted, then filled in the order of
     * the triangles).
     */
    void
    bin_triangles(const Lattice                                  &lattice,
                  const std::vector<std::array<unsigned int, 4>> &ranges,
                  BucketedSurface                                &surface)
    {
      const unsigned int n_buckets_u = lattice.n_buckets_u;
      const unsigned int n_buckets   = n_buckets_u * lattice.n_buckets_v;
      const unsigned int bucket_u    = lattice.bucket_u,
                         bucket_v    = lattice.bucket_v;
      // The buckets of the triangle with the column ranges r.
      const auto for_each_bucket = [&](const std::array<unsigned int, 4> &r,
                                       const auto                        &f) {
        const unsigned int i_0 = r[0] / bucket_u, i_1 = r[1] / bucket_u;
        const unsigned int j_0 = r[2] / bucket_v, j_1 = r[3] / bucket_v;
        for (unsigned int j = j_0; j <= j_1; ++j)
          for (unsigned int i = i_0; i <= i_1; ++i)
            f(j * n_buckets_u + i);
      };
      std::vector<unsigned int> &offsets = surface.offsets;
      offsets.assign(n_buckets + 1, 0);
      for (const auto &r : ranges)
        for_each_bucket(r, [&](const unsigned int b) { ++offsets[b + 1]; });
      for (unsigned int b = 0; b < n_buckets; ++b)
        offsets[b + 1] += offsets[b];
      surface.index.resize(offsets[n_buckets]);
      std::vector<unsigned int> fill(offsets.begin(), offsets.end() - 1);
      for (unsigned int t = 0; t < ranges.size(); ++t)
        for_each_bucket(ranges[t], [&](const unsigned int b) {
          surface.index[fill[b]++] = t;
        });
    }


    /**
     * The length of the intersection of the intervals (a[0], a[1]),
     * (a[2], a[3]), ... with the intervals of @p b and with (@p lower,
     * @p upper); symmetric in @p a and @p b, bit for bit.
     */
    double
    common_length(const std::vector<double> &a,
                  const std::vector<double> &b,
                  const double               lower,
                  const double               upper)
    {
      double      length = 0;
      std::size_t i = 0, j = 0;
      while (i + 1 < a.size() && j + 1 < b.size())
        {
          const double lo = std::max(std::max(a[i], b[j]), lower);
          const double hi = std::min(std::min(a[i + 1], b[j + 1]), upper);
          if (hi > lo)
            length += hi - lo;
          // Past the interval that ends first (either, if both end at
          // once: the other's next interval starts after this end).
          if (a[i + 1] < b[j + 1])
            i += 2;
          else
            j += 2;
        }
      return length;
    }
  } // namespace



  double
  overlap_volume(const std::vector<Point<3>>                    &points_a,
                 const std::vector<std::array<unsigned int, 3>> &triangles_a,
                 const std::vector<Point<3>>                    &points_b,
                 const std::vector<std::array<unsigned int, 3>> &triangles_b,
                 const double                                    spacing,
                 OverlapVolumeStatistics                        *statistics)
  {
    AssertThrow(spacing > 0,
                ExcMessage("The spacing of the columns must be positive."));
    OverlapVolumeStatistics  dummy;
    OverlapVolumeStatistics &stats = statistics ? *statistics : dummy;
    stats                          = OverlapVolumeStatistics();
    if (triangles_a.empty() || triangles_b.empty())
      return 0;

    // The intersection of the bounding boxes; nothing if it is flat.
    double lower_a[3], upper_a[3], lower_b[3], upper_b[3];
    bounding_box(points_a, lower_a, upper_a);
    bounding_box(points_b, lower_b, upper_b);
    double lower[3], upper[3];
    for (unsigned int d = 0; d < 3; ++d)
      {
        AssertThrow(std::isfinite(lower_a[d]) && std::isfinite(upper_a[d]) &&
                      std::isfinite(lower_b[d]) && std::isfinite(upper_b[d]),
                    ExcMessage("The points of a surface are not finite."));
        lower[d] = std::max(lower_a[d], lower_b[d]);
        upper[d] = std::min(upper_a[d], upper_b[d]);
        if (!(upper[d] > lower[d]))
          return 0;
      }

    // The columns along the thinnest axis.
    Lattice lattice;
    lattice.k = 0;
    for (unsigned int d = 1; d < 3; ++d)
      if (upper[d] - lower[d] < upper[lattice.k] - lower[lattice.k])
        lattice.k = d;
    const unsigned int k = lattice.k, u = (k + 1) % 3, v = (k + 2) % 3;
    lattice.u         = u;
    lattice.v         = v;
    stats.column_axis = k;
    for (unsigned int d = 0; d < 3; ++d)
      lattice.center[d] = lower[d] + 0.5 * (upper[d] - lower[d]);

    // The rectangle: the box's, cut down to the footprint in the slab (the
    // box along k) of each surface whose own box ends where the slab does
    // (at least one of the two). Such a surface is inside the slab only
    // over that footprint: a column inside it somewhere in the slab leaves
    // it (or enters it) between there and the slab's end that is the
    // surface's own.
    std::vector<std::uint8_t> outside_a, outside_b;
    double                    lower_u = lower[u], upper_u = upper[u];
    double                    lower_v = lower[v], upper_v = upper[v];
    for (const bool first : {true, false})
      {
        const double *lower_s = first ? lower_a : lower_b;
        const double *upper_s = first ? upper_a : upper_b;
        if (lower_s[k] != lower[k] && upper_s[k] != upper[k])
          continue;
        double lo_u = std::numeric_limits<double>::infinity(), hi_u = -lo_u;
        double lo_v = lo_u, hi_v = hi_u;
        add_slab_footprint(first ? points_a : points_b,
                           first ? triangles_a : triangles_b,
                           k,
                           u,
                           v,
                           lower[k],
                           upper[k],
                           first ? outside_a : outside_b,
                           lo_u,
                           hi_u,
                           lo_v,
                           hi_v);
        lower_u = std::max(lower_u, lo_u);
        upper_u = std::min(upper_u, hi_u);
        lower_v = std::max(lower_v, lo_v);
        upper_v = std::min(upper_v, hi_v);
      }
    if (!(upper_u > lower_u && upper_v > lower_v))
      return 0;

    // The lattice over the rectangle, relative to the box's centre. A
    // ratio of extent and spacing within rounding of an integer n gives n
    // columns, not n + 1 (so that moved coordinates give the same lattice).
    lattice.lower_u       = lower_u - lattice.center[u];
    lattice.upper_u       = upper_u - lattice.center[u];
    lattice.lower_v       = lower_v - lattice.center[v];
    lattice.upper_v       = upper_v - lattice.center[v];
    const double lower_k  = lower[k] - lattice.center[k];
    const double upper_k  = upper[k] - lattice.center[k];
    const double extent_u = lattice.upper_u - lattice.lower_u;
    const double extent_v = lattice.upper_v - lattice.lower_v;
    const double n_u      = std::max(1., std::ceil(extent_u / spacing - 1e-9));
    const double n_v      = std::max(1., std::ceil(extent_v / spacing - 1e-9));
    AssertThrow(n_u * n_v <= 4e9,
                ExcMessage("Too many columns: the spacing is much too small "
                           "for the overlap of the bounding boxes."));
    lattice.n_u = static_cast<unsigned int>(n_u);
    lattice.n_v = static_cast<unsigned int>(n_v);
    lattice.du  = extent_u / lattice.n_u;
    lattice.dv  = extent_v / lattice.n_v;

    // The triangles over the rectangle; the buckets about a third of their
    // mean extent wide (at least one column), not many more than two per
    // triangle.
    BucketedSurface                          a, b;
    std::vector<std::array<unsigned int, 4>> ranges_a, ranges_b;
    double                                   sum_u = 0, sum_v = 0;
    keep_triangles(
      points_a, triangles_a, lattice, outside_a, a, ranges_a, sum_u, sum_v);
    keep_triangles(
      points_b, triangles_b, lattice, outside_b, b, ranges_b, sum_u, sum_v);
    const std::size_t n_kept = a.triangles.size() + b.triangles.size();
    stats.n_triangles        = n_kept;
    if (a.triangles.empty() || b.triangles.empty())
      return 0;
    const auto width = [&](const double mean, const double step) {
      return static_cast<unsigned int>(
        std::max(1., std::floor(mean / (3 * step))));
    };
    lattice.bucket_u = std::min(width(sum_u / n_kept, lattice.du), lattice.n_u);
    lattice.bucket_v = std::min(width(sum_v / n_kept, lattice.dv), lattice.n_v);
    while (true)
      {
        lattice.n_buckets_u =
          (lattice.n_u + lattice.bucket_u - 1) / lattice.bucket_u;
        lattice.n_buckets_v =
          (lattice.n_v + lattice.bucket_v - 1) / lattice.bucket_v;
        if (double(lattice.n_buckets_u) * lattice.n_buckets_v <=
            2. * n_kept + 64)
          break;
        lattice.bucket_u = std::min(2 * lattice.bucket_u, lattice.n_u);
        lattice.bucket_v = std::min(2 * lattice.bucket_v, lattice.n_v);
      }
    bin_triangles(lattice, ranges_a, a);
    bin_triangles(lattice, ranges_b, b);

    // The columns, row by row.
    stats.n_columns = std::size_t(lattice.n_u) * lattice.n_v;
    std::vector<double> crossings_a, crossings_b;
    double              sum = 0;
    for (unsigned int j = 0; j < lattice.n_v; ++j)
      {
        const double f_u =
          j % 2 == 0 ? column_fraction_u : 1 - column_fraction_u;
        const unsigned int row = (j / lattice.bucket_v) * lattice.n_buckets_u;
        double             row_sum = 0;
        for (unsigned int i = 0; i < lattice.n_u; ++i)
          {
            const double x_u = lattice.lower_u + (i + f_u) * lattice.du;
            const double x_v =
              lattice.lower_v +
              (j + (i % 2 == 0 ? column_fraction_v : 1 - column_fraction_v)) *
                lattice.dv;
            const unsigned int bucket = row + i / lattice.bucket_u;
            a.column_crossings(bucket, x_u, x_v, crossings_a);
            b.column_crossings(bucket, x_u, x_v, crossings_b);
            if (crossings_a.size() % 2 != 0 || crossings_b.size() % 2 != 0)
              {
                ++stats.n_dropped_columns;
                continue;
              }
            row_sum +=
              common_length(crossings_a, crossings_b, lower_k, upper_k);
          }
        sum += row_sum;
      }
    return sum * (lattice.du * lattice.dv);
  }
} // namespace mpmcd
