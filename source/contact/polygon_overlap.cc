#include <mpmcd/contact/polygon_overlap.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace mpmcd
{
  namespace
  {
    /**
     * A closed axis-parallel box [lo, hi].
     */
    struct Box
    {
      /**
       * The lower corner.
       */
      std::array<double, 2> lo;

      /**
       * The upper corner.
       */
      std::array<double, 2> hi;
    };



    /**
     * The box of the segment from @p a to @p b.
     */
    inline Box
    segment_box(const Point<2> &a, const Point<2> &b)
    {
      return Box{{{std::min(a[0], b[0]), std::min(a[1], b[1])}},
                 {{std::max(a[0], b[0]), std::max(a[1], b[1])}}};
    }



    /**
     * The box of the vertices of @p p (not empty).
     */
    Box
    vertex_box(const std::vector<Point<2>> &p)
    {
      Box box{{{p[0][0], p[0][1]}}, {{p[0][0], p[0][1]}}};
      for (const Point<2> &x : p)
        for (unsigned int d = 0; d < 2; ++d)
          {
            box.lo[d] = std::min(box.lo[d], x[d]);
            box.hi[d] = std::max(box.hi[d], x[d]);
          }
      return box;
    }



    /**
     * The signed area (shoelace formula relative to the first vertex) of
     * @p p, at least three vertices, and the box of its vertices, in one
     * pass.
     */
    double
    area_and_box(const std::vector<Point<2>> &p, Box &box)
    {
      double sum  = 0;
      double x_lo = p[0][0], x_hi = x_lo, y_lo = p[0][1], y_hi = y_lo;
      for (unsigned int i = 1; i + 1 < p.size(); ++i)
        {
          sum += (p[i][0] - p[0][0]) * (p[i + 1][1] - p[0][1]) -
                 (p[i][1] - p[0][1]) * (p[i + 1][0] - p[0][0]);
          x_lo = std::min(x_lo, p[i][0]);
          x_hi = std::max(x_hi, p[i][0]);
          y_lo = std::min(y_lo, p[i][1]);
          y_hi = std::max(y_hi, p[i][1]);
        }
      const Point<2> &last = p.back();
      box = Box{{{std::min(x_lo, last[0]), std::min(y_lo, last[1])}},
                {{std::max(x_hi, last[0]), std::max(y_hi, last[1])}}};
      return 0.5 * sum;
    }



    /**
     * Whether the closed boxes @p a and @p b have a point in common.
     */
    inline bool
    intersect(const Box &a, const Box &b)
    {
      return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] &&
             b.lo[1] <= a.hi[1];
    }



    /**
     * Whether @p x lies in the closed box @p box.
     */
    inline bool
    contains(const Box &box, const Point<2> &x)
    {
      return box.lo[0] <= x[0] && x[0] <= box.hi[0] && box.lo[1] <= x[1] &&
             x[1] <= box.hi[1];
    }



    /**
     * The sum x + y = @p a + @p b exactly, x the rounded sum (Knuth).
     */
    inline void
    two_sum(const double a, const double b, double &x, double &y)
    {
      x               = a + b;
      const double bv = x - a;
      const double av = x - bv;
      y               = (a - av) + (b - bv);
    }



    /**
     * The orientation determinant of @p a, @p b, @p c in exact arithmetic:
     * the six products are split exactly by fma and summed into a
     * nonoverlapping expansion (Shewchuk's Grow-Expansion). Returns a value
     * of the exact sign (zero exactly when the points are collinear) and
     * close to the exact value.
     */
    double
    orientation_exact(const Point<2> &a, const Point<2> &b, const Point<2> &c)
    {
      const std::array<std::pair<double, double>, 6> products = {
        {{a[0], b[1]},
         {-a[0], c[1]},
         {-a[1], b[0]},
         {a[1], c[0]},
         {b[0], c[1]},
         {-b[1], c[0]}}};
      std::array<double, 12> e;
      unsigned int           n = 0;
      for (const auto &[u, v] : products)
        {
          const double hi = u * v;
          const double lo = std::fma(u, v, -hi);
          for (const double term : {lo, hi})
            {
              double q = term;
              for (unsigned int k = 0; k < n; ++k)
                {
                  double s, r;
                  two_sum(q, e[k], s, r);
                  e[k] = r;
                  q    = s;
                }
              e[n++] = q;
            }
        }
      // The components grow in magnitude: the sign is the one of the last
      // nonzero component, the value about their sum.
      double sum = 0, top = 0;
      for (unsigned int k = 0; k < n; ++k)
        {
          sum += e[k];
          if (e[k] != 0)
            top = e[k];
        }
      return (sum > 0) == (top > 0) && sum != 0 ? sum : top;
    }



    /**
     * The orientation of @p a, @p b, @p c: positive if they are
     * counter-clockwise, negative if clockwise, zero if collinear, with the
     * exact sign (Shewchuk's orient2d error bound, exact fallback). The
     * magnitude is about twice the area of the triangle.
     */
    inline double
    orientation(const Point<2> &a, const Point<2> &b, const Point<2> &c)
    {
      constexpr double eps   = std::numeric_limits<double>::epsilon() / 2;
      constexpr double bound = (3.0 + 16.0 * eps) * eps;
      const double     left  = (a[0] - c[0]) * (b[1] - c[1]);
      const double     right = (a[1] - c[1]) * (b[0] - c[0]);
      const double     det   = left - right;
      const double     error = bound * (std::abs(left) + std::abs(right));
      if (det > error || -det > error)
        return det;
      return orientation_exact(a, b, c);
    }



    /**
     * Whether @p x and @p y are nonzero with opposite signs.
     */
    inline bool
    opposite(const double x, const double y)
    {
      return (x > 0 && y < 0) || (x < 0 && y > 0);
    }



    /**
     * The coordinate along which the segment from @p a to @p b extends most
     * (the parameter along a segment is measured in it).
     */
    inline unsigned int
    main_axis(const Point<2> &a, const Point<2> &b)
    {
      return std::abs(b[0] - a[0]) >= std::abs(b[1] - a[1]) ? 0 : 1;
    }



    /**
     * Classification of a point against a polygon.
     */
    enum class Side
    {
      outside,
      inside,
      boundary,
      unknown
    };



    /**
     * A point where an edge is split: the parameter @p t in [0, 1] along
     * the edge and the point, and on which side of the other polygon the
     * edge lies just before and just after it (+1 inside, -1 outside, 0 not
     * known), decided exactly.
     */
    struct Split
    {
      /**
       * The edge (its first vertex).
       */
      unsigned int edge;

      /**
       * The parameter along the edge.
       */
      double t;

      /**
       * The point.
       */
      Point<2> x;

      /**
       * The side just before the point.
       */
      int before;

      /**
       * The side just after the point.
       */
      int after;

      /**
       * Whether the point is a vertex of the other polygon, whose
       * parameter is a monotone function of an exact coordinate (so that
       * such points are always in order).
       */
      bool exact;
    };



    /**
     * A point of an edge in the order along it: its ends and split points.
     */
    struct Node
    {
      /**
       * The parameter along the edge.
       */
      double t;

      /**
       * The point.
       */
      Point<2> x;

      /**
       * The side just before the point, as in Split (0 for the ends).
       */
      int before;

      /**
       * The side just after the point, as in Split (0 for the ends).
       */
      int after;

      /**
       * Whether the parameter is exactly ordered, as in Split (true for the
       * ends).
       */
      bool exact;

      /**
       * Whether the point is a vertex (an end of the edge).
       */
      bool vertex;
    };



    /**
     * Where a vertex lies on the boundary of the other polygon: nowhere, at
     * a vertex, or inside an edge of it.
     */
    struct Witness
    {
      /**
       * Nowhere (0), at the vertex @p index (1), inside the edge @p index
       * (2).
       */
      unsigned char kind = 0;

      /**
       * The vertex or edge of the other polygon.
       */
      unsigned int index = 0;
    };



    /**
     * The parameter interval (lo, hi) of an edge along which it coincides
     * with an edge of the other polygon, and whether both run in the same
     * direction.
     */
    struct Overlap
    {
      /**
       * The edge (its first vertex).
       */
      unsigned int edge;

      /**
       * The start of the common interval.
       */
      double lo;

      /**
       * The end of the common interval.
       */
      double hi;

      /**
       * Whether the two edges have the same direction.
       */
      bool same_direction;
    };



    /**
     * One counter-clockwise polygon in the computation, with its edges in
     * the bucket grid and what the intersection with the other polygon
     * found on its edges.
     */
    struct Polygon
    {
      /**
       * The vertices, counter-clockwise.
       */
      const std::vector<Point<2>> *points = nullptr;

      /**
       * The box of the vertices.
       */
      Box box;

      /**
       * The axis (0, 1) and direction (+1, -1) of the rays of the inside
       * test against this polygon.
       */
      unsigned int ray_axis = 0;

      /**
       * The direction of the rays along ray_axis.
       */
      int ray_sign = 1;

      /**
       * The region whose edges are in the grid: the box intersection,
       * extended along the ray direction to the side of this polygon's box.
       */
      Box region;

      /**
       * The edges that touch the region, in increasing order (with those of
       * length zero).
       */
      std::vector<unsigned int> region_edges;

      /**
       * The edges that touch the box intersection, in increasing order
       * (with those of length zero).
       */
      std::vector<unsigned int> common_edges;

      /**
       * The edges in each grid cell (compressed rows: cell c holds
       * items[start[c]] to items[start[c + 1] - 1]).
       */
      std::vector<unsigned int> start, items;

      /**
       * Marks of the edges already seen in the current query.
       */
      std::vector<unsigned int> stamp;

      /**
       * The current query's mark.
       */
      unsigned int query = 0;

      /**
       * The split points of the edges.
       */
      std::vector<Split> splits;

      /**
       * The pieces of the edges on an edge of the other polygon.
       */
      std::vector<Overlap> overlaps;

      /**
       * Where each vertex lies on the boundary of the other polygon.
       */
      std::vector<Witness> on_other;

      /**
       * The nodes of the current edge (scratch space).
       */
      std::vector<Node> nodes;

      /**
       * The number of vertices.
       */
      unsigned int
      size() const
      {
        return points->size();
      }

      /**
       * Vertex @p i.
       */
      const Point<2> &
      operator[](const unsigned int i) const
      {
        return (*points)[i];
      }

      /**
       * The vertex after @p i.
       */
      unsigned int
      next(const unsigned int i) const
      {
        return i + 1 == size() ? 0 : i + 1;
      }
    };



    /**
     * The uniform bucket grid over a box; the cell of a point is a
     * monotone function of each coordinate, clamped to the grid, so that a
     * point of a segment always falls in the cells that the segment's box
     * is registered in.
     */
    struct Grid
    {
      /**
       * The lower corner.
       */
      std::array<double, 2> origin;

      /**
       * The inverse cell sizes.
       */
      std::array<double, 2> inverse_size;

      /**
       * The number of cells in each direction.
       */
      std::array<unsigned int, 2> n;

      /**
       * The index in direction @p d of the cell of coordinate @p x.
       */
      unsigned int
      cell(const unsigned int d, const double x) const
      {
        const double f = (x - origin[d]) * inverse_size[d];
        if (!(f > 0))
          return 0;
        if (f >= n[d])
          return n[d] - 1;
        return static_cast<unsigned int>(f);
      }

      /**
       * The number of cells.
       */
      unsigned int
      n_cells() const
      {
        return n[0] * n[1];
      }
    };



    /**
     * The computation of one overlap area of the counter-clockwise
     * polygons @p a and @p b.
     */
    class OverlapComputation
    {
    public:
      /**
       * Set up for the counter-clockwise polygons @p a and @p b, whose box
       * intersection @p common has positive width and height.
       */
      OverlapComputation(const std::vector<Point<2>> &a,
                         const Box                   &box_a,
                         const std::vector<Point<2>> &b,
                         const Box                   &box_b,
                         const Box                   &common);

      /**
       * The area of the intersection.
       */
      double
      area();

    private:
      /**
       * Choose the ray direction of polygon @p p: towards the side of its
       * box nearest to the box intersection.
       */
      void
      choose_rays(Polygon &p) const;

      /**
       * Set up the grid over the regions of both polygons.
       */
      void
      make_grid();

      /**
       * Put the edges of @p p that touch its region into the grid.
       */
      void
      fill_grid(Polygon &p) const;

      /**
       * Intersect edge @p i of polygon 0 with edge @p j of polygon 1.
       */
      void
      intersect_edges(const unsigned int i, const unsigned int j);

      /**
       * Vertex @p v of @p q lies exactly on the line of edge @p i of @p p:
       * mark the vertex if it lies on the edge, split the edge there if it
       * lies inside it.
       */
      static void
      touch(Polygon &p, const unsigned int i, Polygon &q, const unsigned int v);

      /**
       * On which side of @p q the points near its vertex @p v in the
       * direction of @p y lie: +1 inside, -1 outside, 0 along an edge
       * (exact).
       */
      static int
      side_at_vertex(const Polygon &q, const unsigned int v, const Point<2> &y);

      /**
       * On which side of @p q the points near the point @p w of its boundary
       * in the direction of @p y lie (as side_at_vertex()).
       */
      static int
      side_at(const Polygon &q, const Witness &w, const Point<2> &y);

      /**
       * Where @p x lies with respect to polygon @p p: the crossing number of
       * the ray from @p x along the ray direction of @p p, with only the
       * edges in the grid cells along the ray.
       */
      Side
      classify(Polygon &p, const Point<2> &x) const;

      /**
       * Whether the piece from node @p k to node k + 1 of edge @p i of @p p
       * (in p.nodes), not on an edge of @p q, lies inside or outside @p q.
       * In this order: by an end vertex of the piece off the boundary of
       * @p q (crossing-number ray, exact); by the side of @p q just after
       * the start or just before the end of the piece, known exactly at a
       * proper crossing (from the orientations) and at a point of the
       * boundary of @p q (from the wedge or edge of @p q there), if that
       * node is surely in order with its other neighbour; else (split points
       * too close to be ordered) by the midpoint, where @p first decides a
       * midpoint on the boundary (inside for the first polygon).
       */
      Side
      classify_piece(Polygon           &p,
                     Polygon           &q,
                     const unsigned int i,
                     const unsigned int k,
                     const bool         first) const;

      /**
       * The contribution of the pieces of the boundary of @p p inside
       * @p q, twice the area of the triangles with the centre of the box
       * intersection; @p first tells whether @p p is the first polygon
       * (which takes the common edges of the same direction).
       */
      double
      contribution(Polygon &p, Polygon &q, const bool first) const;

      /**
       * The two polygons.
       */
      std::array<Polygon, 2> polygons;

      /**
       * The box intersection.
       */
      Box common;

      /**
       * The grid.
       */
      Grid grid;

      /**
       * The origin of the Green's theorem sum, the centre of the box
       * intersection.
       */
      Point<2> origin;
    };



    OverlapComputation::OverlapComputation(const std::vector<Point<2>> &a,
                                           const Box                   &box_a,
                                           const std::vector<Point<2>> &b,
                                           const Box                   &box_b,
                                           const Box &common_box)
      : common(common_box)
      , origin(0.5 * (common_box.lo[0] + common_box.hi[0]),
               0.5 * (common_box.lo[1] + common_box.hi[1]))
    {
      polygons[0].points = &a;
      polygons[0].box    = box_a;
      polygons[1].points = &b;
      polygons[1].box    = box_b;
      for (Polygon &p : polygons)
        {
          choose_rays(p);
          p.on_other.assign(p.size(), Witness());
          p.stamp.assign(p.size(), 0);
          // The only pass over all edges.
          for (unsigned int i = 0; i < p.size(); ++i)
            {
              const Box e = segment_box(p[i], p[p.next(i)]);
              if (intersect(e, p.region))
                {
                  p.region_edges.push_back(i);
                  if (intersect(e, common))
                    p.common_edges.push_back(i);
                }
            }
        }
      make_grid();
      for (Polygon &p : polygons)
        fill_grid(p);
    }



    void
    OverlapComputation::choose_rays(Polygon &p) const
    {
      // The gaps from the box intersection to the sides of p's box in the
      // directions +x, -x, +y, -y.
      const std::array<double, 4> gap = {{p.box.hi[0] - common.hi[0],
                                          common.lo[0] - p.box.lo[0],
                                          p.box.hi[1] - common.hi[1],
                                          common.lo[1] - p.box.lo[1]}};
      const unsigned int          k =
        std::min_element(gap.begin(), gap.end()) - gap.begin();
      p.ray_axis = k / 2;
      p.ray_sign = k % 2 == 0 ? 1 : -1;
      p.region   = common;
      if (p.ray_sign > 0)
        p.region.hi[p.ray_axis] = p.box.hi[p.ray_axis];
      else
        p.region.lo[p.ray_axis] = p.box.lo[p.ray_axis];
    }



    void
    OverlapComputation::make_grid()
    {
      // The grid covers both regions.
      Box all = polygons[0].region;
      for (unsigned int d = 0; d < 2; ++d)
        {
          all.lo[d] = std::min(all.lo[d], polygons[1].region.lo[d]);
          all.hi[d] = std::max(all.hi[d], polygons[1].region.hi[d]);
        }

      // About two cells per edge within the box intersection, at most eight
      // per edge in the whole grid.
      const double n_edges = std::max<double>(polygons[0].region_edges.size() +
                                                polygons[1].region_edges.size(),
                                              1);
      const std::array<double, 2> width = {
        {all.hi[0] - all.lo[0], all.hi[1] - all.lo[1]}};
      const double cap = 8 * n_edges + 64;
      double       h   = std::sqrt((common.hi[0] - common.lo[0]) *
                           (common.hi[1] - common.lo[1]) / (2 * n_edges));
      if (!(h > 0))
        h = std::max(width[0], width[1]);
      std::array<double, 2> n;
      for (unsigned int d = 0; d < 2; ++d)
        n[d] = std::min(std::max(std::ceil(width[d] / h), 1.), cap);
      if (n[0] * n[1] > cap)
        {
          const double f = std::sqrt(cap / (n[0] * n[1]));
          for (unsigned int d = 0; d < 2; ++d)
            n[d] = std::max(std::floor(n[d] * f), 1.);
          const unsigned int larger = n[0] > n[1] ? 0 : 1;
          if (n[0] * n[1] > cap)
            n[larger] = std::max(std::floor(cap / n[1 - larger]), 1.);
        }
      for (unsigned int d = 0; d < 2; ++d)
        {
          grid.origin[d]       = all.lo[d];
          grid.n[d]            = static_cast<unsigned int>(n[d]);
          grid.inverse_size[d] = n[d] / width[d];
        }
    }



    void
    OverlapComputation::fill_grid(Polygon &p) const
    {
      p.start.assign(grid.n_cells() + 1, 0);
      // Two passes: count the edges of each cell, then fill.
      for (unsigned int pass = 0; pass < 2; ++pass)
        {
          for (const unsigned int i : p.region_edges)
            {
              const Point<2> &x0 = p[i], &x1 = p[p.next(i)];
              const Box       e = segment_box(x0, x1);
              if (x0 == x1)
                continue;
              const unsigned int i0 =
                grid.cell(0, std::max(e.lo[0], p.region.lo[0]));
              const unsigned int i1 =
                grid.cell(0, std::min(e.hi[0], p.region.hi[0]));
              const unsigned int j0 =
                grid.cell(1, std::max(e.lo[1], p.region.lo[1]));
              const unsigned int j1 =
                grid.cell(1, std::min(e.hi[1], p.region.hi[1]));
              for (unsigned int jy = j0; jy <= j1; ++jy)
                for (unsigned int ix = i0; ix <= i1; ++ix)
                  {
                    const unsigned int c = jy * grid.n[0] + ix;
                    if (pass == 0)
                      ++p.start[c + 1];
                    else
                      p.items[p.start[c]++] = i;
                  }
            }
          if (pass == 0)
            {
              for (unsigned int c = 0; c < grid.n_cells(); ++c)
                p.start[c + 1] += p.start[c];
              p.items.resize(p.start.back());
            }
          else
            {
              // The fill moved each start to the next cell's.
              for (unsigned int c = grid.n_cells(); c > 0; --c)
                p.start[c] = p.start[c - 1];
              p.start[0] = 0;
            }
        }
    }



    void
    OverlapComputation::touch(Polygon           &p,
                              const unsigned int i,
                              Polygon           &q,
                              const unsigned int v)
    {
      const Point<2>    &x0 = p[i], &x1 = p[p.next(i)], &x = q[v];
      const unsigned int d  = main_axis(x0, x1);
      const double       lo = std::min(x0[d], x1[d]);
      const double       hi = std::max(x0[d], x1[d]);
      if (x[d] < lo || x[d] > hi)
        return;
      if (x == x0)
        q.on_other[v] = Witness{1, i};
      else if (x == x1)
        q.on_other[v] = Witness{1, p.next(i)};
      else
        {
          q.on_other[v] = Witness{2, i};
          p.splits.push_back(Split{i,
                                   (x[d] - x0[d]) / (x1[d] - x0[d]),
                                   x,
                                   side_at_vertex(q, v, x0),
                                   side_at_vertex(q, v, x1),
                                   true});
        }
    }



    int
    OverlapComputation::side_at_vertex(const Polygon     &q,
                                       const unsigned int v,
                                       const Point<2>    &y)
    {
      // The neighbouring vertices, past repeated ones.
      const unsigned int n    = q.size();
      unsigned int       prev = v, next = v;
      for (unsigned int m = 0; m < n && q[prev] == q[v]; ++m)
        prev = prev == 0 ? n - 1 : prev - 1;
      for (unsigned int m = 0; m < n && q[next] == q[v]; ++m)
        next = q.next(next);
      // Left of the outgoing and of the incoming edge; the interior is the
      // intersection of the two half planes at a convex vertex, their union
      // at a reflex one.
      const double out    = orientation(q[v], q[next], y);
      const double in     = orientation(q[prev], q[v], y);
      const double corner = orientation(q[prev], q[v], q[next]);
      if (corner > 0)
        return out > 0 && in > 0 ? 1 : (out < 0 || in < 0 ? -1 : 0);
      if (corner < 0)
        return out > 0 || in > 0 ? 1 : (out < 0 && in < 0 ? -1 : 0);
      return out > 0 ? 1 : (out < 0 ? -1 : 0);
    }



    int
    OverlapComputation::side_at(const Polygon  &q,
                                const Witness  &w,
                                const Point<2> &y)
    {
      if (w.kind == 1)
        return side_at_vertex(q, w.index, y);
      const double o = orientation(q[w.index], q[q.next(w.index)], y);
      return o > 0 ? 1 : (o < 0 ? -1 : 0);
    }



    void
    OverlapComputation::intersect_edges(const unsigned int i,
                                        const unsigned int j)
    {
      Polygon        &a = polygons[0], &b = polygons[1];
      const Point<2> &p0 = a[i], &p1 = a[a.next(i)];
      const Point<2> &q0 = b[j], &q1 = b[b.next(j)];
      const double    o1 = orientation(q0, q1, p0);
      const double    o2 = orientation(q0, q1, p1);
      const double    o3 = orientation(p0, p1, q0);
      const double    o4 = orientation(p0, p1, q1);

      if (opposite(o1, o2) && opposite(o3, o4))
        {
          // A proper crossing: one point, symmetric in the two edges, for
          // both polygons, with the parameters from the exact (not the
          // filtered) determinants, accurate to a few ulps even for nearly
          // parallel edges. Each polygon lies on the left of its edges.
          const double e1 = orientation_exact(q0, q1, p0);
          const double e2 = orientation_exact(q0, q1, p1);
          const double e3 = orientation_exact(p0, p1, q0);
          const double e4 = orientation_exact(p0, p1, q1);
          const double t  = e1 / (e1 - e2);
          const double s  = e3 / (e3 - e4);
          // The point from the nearer end of each edge.
          const auto at = [](const Point<2> &y0,
                             const Point<2> &y1,
                             const double    f0,
                             const double    f1,
                             const unsigned  d) {
            return std::abs(f0) <= std::abs(f1) ?
                     y0[d] + f0 / (f0 - f1) * (y1[d] - y0[d]) :
                     y1[d] + f1 / (f1 - f0) * (y0[d] - y1[d]);
          };
          Point<2> x;
          for (unsigned int d = 0; d < 2; ++d)
            x[d] = 0.5 * (at(p0, p1, e1, e2, d) + at(q0, q1, e3, e4, d));
          a.splits.push_back(
            Split{i, t, x, o1 > 0 ? 1 : -1, o2 > 0 ? 1 : -1, false});
          b.splits.push_back(
            Split{j, s, x, o3 > 0 ? 1 : -1, o4 > 0 ? 1 : -1, false});
          return;
        }

      // Vertices on the other edge.
      if (o3 == 0)
        touch(a, i, b, j);
      if (o4 == 0)
        touch(a, i, b, b.next(j));
      if (o1 == 0)
        touch(b, j, a, i);
      if (o2 == 0)
        touch(b, j, a, a.next(i));

      // Collinear edges: the common interval, in the parameters of each.
      if (o3 == 0 && o4 == 0)
        {
          const unsigned int d    = main_axis(p0, p1);
          const unsigned int e    = main_axis(q0, q1);
          const bool         same = (p1[d] > p0[d]) == (q1[d] > q0[d]);
          const double       tq0  = (q0[d] - p0[d]) / (p1[d] - p0[d]);
          const double       tq1  = (q1[d] - p0[d]) / (p1[d] - p0[d]);
          const double       tp0  = (p0[e] - q0[e]) / (q1[e] - q0[e]);
          const double       tp1  = (p1[e] - q0[e]) / (q1[e] - q0[e]);
          const double       a_lo = std::max(0., std::min(tq0, tq1));
          const double       a_hi = std::min(1., std::max(tq0, tq1));
          const double       b_lo = std::max(0., std::min(tp0, tp1));
          const double       b_hi = std::min(1., std::max(tp0, tp1));
          if (a_hi > a_lo)
            a.overlaps.push_back(Overlap{i, a_lo, a_hi, same});
          if (b_hi > b_lo)
            b.overlaps.push_back(Overlap{j, b_lo, b_hi, same});
        }
    }



    Side
    OverlapComputation::classify(Polygon &p, const Point<2> &x_in) const
    {
      if (!contains(p.box, x_in))
        return Side::outside;
      // Inside p's box and (up to rounding) in the other's: move onto the
      // box intersection, where the grid has every edge of p along the ray.
      Point<2> x;
      for (unsigned int d = 0; d < 2; ++d)
        x[d] = std::min(std::max(x_in[d], common.lo[d]), common.hi[d]);

      ++p.query;
      const unsigned int ax = p.ray_axis, other = 1 - ax;
      const unsigned int fixed = grid.cell(other, x[other]);
      bool               in    = false;
      for (int k = grid.cell(ax, x[ax]);
           k >= 0 && k < static_cast<int>(grid.n[ax]);
           k += p.ray_sign)
        {
          const unsigned int c =
            ax == 0 ? fixed * grid.n[0] + k : k * grid.n[0] + fixed;
          for (unsigned int m = p.start[c]; m < p.start[c + 1]; ++m)
            {
              const unsigned int i = p.items[m];
              if (p.stamp[i] == p.query)
                continue;
              p.stamp[i]         = p.query;
              const Point<2> &y0 = p[i], &y1 = p[p.next(i)];
              // Half-open rule in the coordinate across the ray.
              if ((y0[other] > x[other]) == (y1[other] > x[other]))
                continue;
              const bool   up = y1[other] > y0[other];
              const double o =
                up ? orientation(y0, y1, x) : orientation(y1, y0, x);
              if (o == 0)
                return Side::boundary;
              // Along +x the edge (upwards in y) crosses ahead if x is left
              // of it; along +y (the edge to the right in x) if x is right
              // of it.
              const bool ahead = ax == 0 ? (o > 0) == (p.ray_sign > 0) :
                                           (o < 0) == (p.ray_sign > 0);
              if (ahead)
                in = !in;
            }
        }
      return in ? Side::inside : Side::outside;
    }



    Side
    OverlapComputation::classify_piece(Polygon           &p,
                                       Polygon           &q,
                                       const unsigned int i,
                                       const unsigned int k,
                                       const bool         first) const
    {
      const std::vector<Node> &nodes = p.nodes;
      const Node              &u = nodes[k], &v = nodes[k + 1];
      const auto               map = [first](const Side side) {
        return side == Side::inside || (first && side == Side::boundary) ?
                               Side::inside :
                               Side::outside;
      };
      const Point<2> &x0 = p[i], &x1 = p[p.next(i)];
      // A vertex off the other's boundary is on the side of the pieces up
      // to the next split point.
      const Witness &w0 = p.on_other[i], &w1 = p.on_other[p.next(i)];
      if (v.vertex && w1.kind == 0)
        return map(classify(q, v.x));
      if (u.vertex && w0.kind == 0)
        return map(classify(q, u.x));
      // Else the side just after the start or just before the end of the
      // piece, if that point is surely in order with its other neighbour:
      // the ends of the edge and vertices of the other polygon are, and
      // crossing parameters are accurate to a few ulps relative.
      const auto ordered = [&nodes](const unsigned int m) {
        return (nodes[m].exact && nodes[m + 1].exact) ||
               nodes[m + 1].t - nodes[m].t > 1e-14 * nodes[m + 1].t;
      };
      const int after  = u.vertex ? side_at(q, w0, x1) : u.after;
      const int before = v.vertex ? side_at(q, w1, x0) : v.before;
      if (after != 0 && (u.vertex || ordered(k - 1)))
        return after > 0 ? Side::inside : Side::outside;
      if (before != 0 && (v.vertex || ordered(k + 1)))
        return before > 0 ? Side::inside : Side::outside;
      Point<2>     x;
      const double t = 0.5 * (u.t + v.t);
      for (unsigned int d = 0; d < 2; ++d)
        x[d] = x0[d] + t * (x1[d] - x0[d]);
      return map(classify(q, x));
    }



    double
    OverlapComputation::contribution(Polygon   &p,
                                     Polygon   &q,
                                     const bool first) const
    {
      std::sort(p.splits.begin(),
                p.splits.end(),
                [](const Split &x, const Split &y) {
                  return x.edge < y.edge || (x.edge == y.edge && x.t < y.t);
                });
      std::sort(p.overlaps.begin(),
                p.overlaps.end(),
                [](const Overlap &x, const Overlap &y) {
                  return x.edge < y.edge;
                });

      const auto cross = [&](const Point<2> &x, const Point<2> &y) {
        return (x[0] - origin[0]) * (y[1] - origin[1]) -
               (x[1] - origin[1]) * (y[0] - origin[0]);
      };

      double             sum    = 0;
      Side               status = Side::unknown;
      std::size_t        s = 0, o = 0;
      std::vector<Node> &nodes = p.nodes;
      for (unsigned int l = 0; l < p.common_edges.size(); ++l)
        {
          const unsigned int i = p.common_edges[l];
          // After edges outside the box intersection (outside the other's
          // box): outside.
          if (l > 0 && i != p.common_edges[l - 1] + 1)
            status = Side::outside;
          const Point<2> &x0 = p[i], &x1 = p[p.next(i)];
          if (x0 == x1)
            continue;
          if (p.on_other[i].kind != 0)
            status = Side::unknown;
          // The common case, a whole edge of a run.
          if (status != Side::unknown &&
              (s == p.splits.size() || p.splits[s].edge != i) &&
              p.on_other[p.next(i)].kind == 0)
            {
              if (status == Side::inside)
                sum += cross(x0, x1);
              continue;
            }

          // The ends and the split points in order; splits at the same
          // parameter are merged, and their sides are then not known unless
          // they agree.
          nodes.clear();
          nodes.push_back(Node{0., x0, 0, 0, true, true});
          for (; s < p.splits.size() && p.splits[s].edge == i; ++s)
            {
              const Split &split = p.splits[s];
              Node        &last  = nodes.back();
              if (!last.vertex && split.t == last.t)
                {
                  if (!(last.exact && split.exact &&
                        last.before == split.before &&
                        last.after == split.after))
                    last.before = last.after = 0;
                  last.exact = last.exact && split.exact;
                }
              else
                nodes.push_back(Node{split.t,
                                     split.x,
                                     split.before,
                                     split.after,
                                     split.exact,
                                     false});
            }
          nodes.push_back(Node{1., x1, 0, 0, true, true});
          for (; o < p.overlaps.size() && p.overlaps[o].edge < i; ++o)
            ;

          for (unsigned int k = 0; k + 1 < nodes.size(); ++k)
            {
              if (k > 0)
                status = Side::unknown;
              const double t = 0.5 * (nodes[k].t + nodes[k + 1].t);

              // On a collinear edge of the other polygon?
              bool on_edge = false, same = false;
              for (std::size_t m = o;
                   m < p.overlaps.size() && p.overlaps[m].edge == i;
                   ++m)
                if (p.overlaps[m].lo < t && t < p.overlaps[m].hi)
                  {
                    on_edge = true;
                    same    = p.overlaps[m].same_direction;
                  }
              if (on_edge)
                {
                  if (first && same)
                    sum += cross(nodes[k].x, nodes[k + 1].x);
                  status = Side::unknown;
                  continue;
                }

              if (status == Side::unknown)
                status = classify_piece(p, q, i, k, first);
              if (status == Side::inside)
                sum += cross(nodes[k].x, nodes[k + 1].x);
            }
        }
      // Split points and common pieces exist only on edges that touch the
      // box intersection.
      Assert(s == p.splits.size() && o <= p.overlaps.size(),
             ExcInternalError());
      return sum;
    }



    double
    OverlapComputation::area()
    {
      Polygon &a = polygons[0], &b = polygons[1];
      for (const unsigned int i : a.common_edges)
        {
          const Point<2> &x0 = a[i], &x1 = a[a.next(i)];
          const Box       e = segment_box(x0, x1);
          if (x0 == x1)
            continue;
          ++b.query;
          const unsigned int i0 = grid.cell(0, std::max(e.lo[0], common.lo[0]));
          const unsigned int i1 = grid.cell(0, std::min(e.hi[0], common.hi[0]));
          const unsigned int j0 = grid.cell(1, std::max(e.lo[1], common.lo[1]));
          const unsigned int j1 = grid.cell(1, std::min(e.hi[1], common.hi[1]));
          for (unsigned int jy = j0; jy <= j1; ++jy)
            for (unsigned int ix = i0; ix <= i1; ++ix)
              {
                const unsigned int c = jy * grid.n[0] + ix;
                for (unsigned int m = b.start[c]; m < b.start[c + 1]; ++m)
                  {
                    const unsigned int j = b.items[m];
                    if (b.stamp[j] == b.query)
                      continue;
                    b.stamp[j] = b.query;
                    if (intersect(e, segment_box(b[j], b[b.next(j)])))
                      intersect_edges(i, j);
                  }
              }
        }
      return 0.5 * (contribution(a, b, true) + contribution(b, a, false));
    }
  } // namespace



  double
  polygon_area(const std::vector<Point<2>> &p)
  {
    if (p.size() < 3)
      return 0;
    double sum = 0;
    for (unsigned int i = 1; i + 1 < p.size(); ++i)
      sum += (p[i][0] - p[0][0]) * (p[i + 1][1] - p[0][1]) -
             (p[i][1] - p[0][1]) * (p[i + 1][0] - p[0][0]);
    return 0.5 * sum;
  }



  BoundingBox<2>
  polygon_bounding_box(const std::vector<Point<2>> &p)
  {
    AssertThrow(!p.empty(), ExcMessage("The polygon has no vertices."));
    const Box box = vertex_box(p);
    return BoundingBox<2>(std::make_pair(Point<2>(box.lo[0], box.lo[1]),
                                         Point<2>(box.hi[0], box.hi[1])));
  }



  bool
  point_in_polygon(const Point<2> &x, const std::vector<Point<2>> &p)
  {
    if (p.size() < 3)
      return false;
    bool in = false;
    for (unsigned int i = 0; i < p.size(); ++i)
      {
        const Point<2> &y0 = p[i], &y1 = p[i + 1 == p.size() ? 0 : i + 1];
        if (contains(segment_box(y0, y1), x) && orientation(y0, y1, x) == 0)
          return true;
        if ((y0[1] > x[1]) == (y1[1] > x[1]))
          continue;
        const double o =
          y1[1] > y0[1] ? orientation(y0, y1, x) : orientation(y1, y0, x);
        if (o > 0)
          in = !in;
      }
    return in;
  }



  double
  overlap_area(const std::vector<Point<2>> &a_in,
               const std::vector<Point<2>> &b_in)
  {
    if (a_in.size() < 3 || b_in.size() < 3)
      return 0;
    Box          box_a, box_b;
    const double area_a = area_and_box(a_in, box_a);
    const double area_b = area_and_box(b_in, box_b);
    if (area_a == 0 || area_b == 0)
      return 0;
    Box common;
    for (unsigned int d = 0; d < 2; ++d)
      {
        common.lo[d] = std::max(box_a.lo[d], box_b.lo[d]);
        common.hi[d] = std::min(box_a.hi[d], box_b.hi[d]);
        // Also false for NaN.
        if (!(common.hi[d] > common.lo[d]))
          return 0;
      }

    // Counter-clockwise copies only where needed.
    std::vector<Point<2>> reversed_a, reversed_b;
    if (area_a < 0)
      reversed_a.assign(a_in.rbegin(), a_in.rend());
    if (area_b < 0)
      reversed_b.assign(b_in.rbegin(), b_in.rend());

    OverlapComputation computation(area_a < 0 ? reversed_a : a_in,
                                   box_a,
                                   area_b < 0 ? reversed_b : b_in,
                                   box_b,
                                   common);
    const double result = computation.area();
    return std::min(std::max(result, 0.),
                    std::min(std::abs(area_a), std::abs(area_b)));
  }
} // namespace mpmcd
