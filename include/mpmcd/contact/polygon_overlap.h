#ifndef mpmcd_contact_polygon_overlap_h
#define mpmcd_contact_polygon_overlap_h

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>

#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * @name Polygon geometry for the interpenetration of body outlines
   *
   * A polygon is a closed polyline given by its vertices, the last vertex
   * not repeated (as in Outline::markers()). It must be simple (not
   * self-intersecting); it may be non-convex, and either orientation is
   * accepted where stated. Consecutive repeated vertices (edges of length
   * zero) are allowed and ignored.
   *
   * The predicates (on which side of a line a point lies, whether two edges
   * cross, whether edges are collinear) are evaluated exactly, with a
   * floating point filter and an exact expansion arithmetic fallback (after
   * Shewchuk's orient2d), so that the topology of the computation is
   * consistent even for degenerate input; only the positions of crossing
   * points are rounded. This assumes coordinates whose products neither
   * overflow nor underflow (|x| between about 1e-140 and 1e150, or zero).
   */
  /** @{ */

  /**
   * The signed area of the polygon @p p by the shoelace formula, positive if
   * @p p is counter-clockwise, computed relative to its first vertex (which
   * avoids the cancellation of large coordinates). Zero for fewer than three
   * vertices.
   */
  double
  polygon_area(const std::vector<Point<2>> &p);

  /**
   * The smallest axis-parallel box that contains the vertices of @p p,
   * which must not be empty.
   */
  BoundingBox<2>
  polygon_bounding_box(const std::vector<Point<2>> &p);

  /**
   * Whether @p x lies in the polygon @p p (either orientation), by the
   * crossing number of a ray in +x direction with the half-open rule for
   * vertices on the ray. The polygon is taken as closed: a point exactly on
   * an edge or at a vertex counts as inside (decided exactly). False for
   * fewer than three vertices. Cost: linear in the number of vertices.
   */
  bool
  point_in_polygon(const Point<2> &x, const std::vector<Point<2>> &p);

  /**
   * The area of the intersection of the simple polygons @p a and @p b
   * (convex or not, either orientation: a clockwise polygon is reversed
   * internally). Zero if either has fewer than three vertices or no area.
   *
   * Method (Green's theorem): area(A∩B) = 1/2 ∮ (x dy - y dx) over the
   * boundary of A∩B, which consists of the parts of ∂A inside B and of ∂B
   * inside A, each counter-clockwise. Every edge is split where the other
   * boundary crosses or touches it; a piece between split points lies
   * entirely inside or entirely outside the other polygon, and so do all
   * pieces of a run not separated by a split point or by a vertex on the
   * other boundary. A piece is classified exactly: by a vertex at its end
   * that is off the other boundary (crossing number of a ray), or by the
   * side just after or before its end point, known from the orientations at
   * a proper crossing and from the other polygon's wedge (or edge) where a
   * vertex lies on the other boundary. Only a piece between two split points
   * too close to be ordered safely (closer than about 1e-14 relative in the
   * parameter along the edge) falls back to the test of its midpoint. The
   * crossing points are computed once (from both edges, each from its
   * nearer end) and shared by the pieces of both polygons, so that the
   * boundary of A∩B closes and overlap_area(a, b) and overlap_area(b, a)
   * agree except for the order of summation. The sum is taken relative to
   * the centre of the box intersection (no cancellation of large
   * coordinates). The only rounding is then in the crossing points and the
   * sum, of the order of 1e-16 times the square of the size of the box
   * intersection per crossing: for example 1e-15 for lenses of unit disks,
   * also when vertices of one polygon lie within one ulp of the edges of
   * the other.
   *
   * Cost: a linear pass over the vertices (area, bounding box) and one over
   * the edges; the edges that touch the intersection of the two bounding
   * boxes (zero at once if that has no area) are put into a uniform bucket
   * grid of about two cells per edge, and pairs of edges are tested only
   * within common cells. The ray of an inside test runs from the box
   * intersection towards the nearest side of the other polygon's bounding
   * box, which needs only the edges in the grid as long as that side is one
   * of the box intersection; else (one bounding box inside the other) the
   * grid is extended to that side. Rays are cast once per run, typically a
   * few per call. About 15 microseconds for two 1000-gons with a small
   * overlap, 50 microseconds for two 1000-gons overlapping by a third.
   *
   * Degenerate cases (decided exactly, independent of rounding):
   * - A vertex of one polygon on an edge or a vertex of the other splits the
   *   edge there and ends the run; touching without crossing changes
   *   nothing. Polygons touching only at points have overlap 0 (to
   *   rounding).
   * - Collinear overlapping edges: where an edge of @p a runs along an edge
   *   of @p b in the same direction (both polygons on the same side), the
   *   common piece is part of the boundary of A∩B and is counted once, as
   *   part of @p a; where they run in opposite directions (the polygons on
   *   opposite sides), it is counted for neither. Hence two polygons
   *   sharing an edge from outside have overlap 0, and identical polygons
   *   have the overlap of their area (exactly the shoelace area about the
   *   centre of the box).
   * - Bounding boxes that only touch (an intersection of zero width or
   *   height) give 0 at once.
   * - The sum is clipped to [0, min(|area(a)|, |area(b)|)], which removes
   *   rounding below zero for touching polygons.
   * The result is never NaN for finite input. The polygons must be simple;
   * for self-intersecting input the result is some signed combination of
   * areas, not an error.
   */
  double
  overlap_area(const std::vector<Point<2>> &a, const std::vector<Point<2>> &b);

  /** @} */
} // namespace mpmcd

#endif
