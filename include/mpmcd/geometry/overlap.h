#ifndef mpmcd_geometry_overlap_h
#define mpmcd_geometry_overlap_h

#include <deal.II/base/point.h>

#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * @name The interpenetration of body outlines
   *
   * An outline is given by its markers in order, the last one not repeated
   * (as in Outline::markers()). In 2D it is the closed polygon through the
   * markers, of either orientation, possibly non-convex; consecutive
   * repeated markers (edges of length zero) are ignored.
   *
   * The computations are those of Boost.Geometry (without its rescaling to
   * an integer grid, BOOST_GEOMETRY_NO_ROBUSTNESS), on coordinates relative
   * to a point near the region in question and multiplied by a power of two
   * that makes them of order one (exact), so that large coordinates do not
   * cancel and small ones do not meet Boost's partly absolute tolerances.
   */
  /** @{ */

  /**
   * The measure of the region covered by the outlines @p a and @p b at
   * once: in 2D the area of the intersection of the two polygons. Markers
   * alone do not define a surface, so for dim = 3 this function throws
   * ExcNotImplemented: the volume covered by two closed triangulated
   * surfaces is overlap_volume() (geometry/overlap_volume.h), which takes
   * their triangles as well.
   *
   * In 2D: zero if either polygon has fewer than three distinct vertices,
   * no area, or if the bounding boxes of the two have no common area
   * (touching boxes give zero at once). Each polygon is first oriented
   * counter-clockwise (reversed if its signed area is negative) and closed,
   * as Boost.Geometry requires. For simple polygons the result is the area
   * of their intersection by boost::geometry::intersection and
   * boost::geometry::area; polygons that only touch (at points or along
   * edges, from outside) have overlap zero to rounding, identical polygons
   * the overlap of their area, and overlap_measure(a, b) agrees with
   * overlap_measure(b, a) to rounding.
   *
   * A polygon that crosses itself (as a wrinkled outline may) is split at
   * its proper self-crossings into closed loops L_i, each simple, with the
   * signs s_i = +1 for counter-clockwise and -1 for clockwise loops, and the
   * result is the sum of s_i s_j area(L_i ∩ L_j) over the loops of @p a and
   * @p b: the integral of the product of the two winding numbers, which is
   * the area of the intersection for simple polygons and does not depend on
   * how the loops are chosen. Self-touching without crossing (a vertex on
   * another edge of the same polygon) is not split and passed on as it is.
   *
   * The result is clipped below at 0 (which removes rounding below zero for
   * touching polygons) and, if neither polygon crosses itself, above at
   * min(|area(a)|, |area(b)|); it is never NaN for finite input, and
   * invalid input gives some finite number, not an error.
   *
   * Accuracy: the rounding of the crossing points and of the area sum,
   * about 1e-16 times the square of the size of the region (measured: 1e-16
   * to 1e-15 relative for lenses of 1000-gons). Boost.Geometry 1.74
   * without rescaling can miss the intersection of two nearly identical
   * polygons, one with extra vertices within an ulp of the other's edges
   * (an empty result; 1 of the 3000 nearly degenerate pairs of
   * tests/unit/overlap), and its rescaling (robustness on) would cost about
   * 1e-11 relative everywhere. Therefore, where the intersection of two
   * loops has area zero but boost::geometry::intersects() says that they
   * meet, the area is recomputed as area(L_i) - area(L_i \\ L_j) by
   * boost::geometry::difference(); only if that exceeds rounding (2^-40
   * area(L_i)), which contradicts the zero, does the union decide, as
   * area(L_i) + area(L_j) - area(L_i ∪ L_j), and the median of the three
   * is taken. A nonzero intersection is never recomputed, so all other
   * results are Boost's intersection as they are; the cost of the check
   * falls only on loops that touch or nearly do (one more difference, and
   * rarely a union).
   *
   * Cost: a linear pass over the vertices of each polygon (area, bounding
   * box), a search for self-crossings among the pairs of edges whose x
   * ranges overlap (the edges sorted by x), and Boost's intersection, which
   * sectionalizes both polygons into monotone runs: about 100 microseconds
   * for two 1000-gons, 2 to 9 times the hand-written clipping this replaced.
   */
  template <int dim>
  double
  overlap_measure(const std::vector<Point<dim>> &a,
                  const std::vector<Point<dim>> &b);

  /**
   * The signed area of the polygon @p p by the shoelace formula, positive if
   * @p p is counter-clockwise, computed relative to its first vertex (which
   * avoids the cancellation of large coordinates). Zero for fewer than three
   * vertices.
   */
  double
  polygon_area(const std::vector<Point<2>> &p);

  /**
   * Whether @p x lies in the polygon @p p (either orientation), by
   * boost::geometry::covered_by: a point on an edge or at a vertex counts as
   * inside. False for fewer than three distinct vertices. Cost: linear in
   * the number of vertices (a counter-clockwise closed copy of @p p is
   * made).
   */
  bool
  point_in_polygon(const Point<2> &x, const std::vector<Point<2>> &p);

  /** @} */
} // namespace mpmcd

#endif
