#ifndef mpmcd_geometry_overlap_volume_h
#define mpmcd_geometry_overlap_volume_h

#include <deal.II/base/numbers.h>
#include <deal.II/base/point.h>

#include <array>
#include <cstddef>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * What overlap_volume() did: the axis of its columns, how many columns it
   * integrated over, how many of them it dropped and how many triangles it
   * kept.
   */
  struct OverlapVolumeStatistics
  {
    /**
     * The coordinate axis along which the columns run (the one along which
     * the intersection of the two bounding boxes is thinnest), or
     * numbers::invalid_unsigned_int if the function returned before
     * choosing one (the boxes do not overlap).
     */
    unsigned int column_axis = numbers::invalid_unsigned_int;

    /**
     * The number of columns of the lattice: zero if the bounding boxes do
     * not overlap or one surface has no triangle over their intersection.
     */
    std::size_t n_columns = 0;

    /**
     * The number of columns that crossed one of the surfaces (or both) an
     * odd number of times (through an edge or a vertex exactly, or a
     * surface that is not closed) and contributed nothing. Zero for closed
     * surfaces, except for columns that run through an edge or a vertex to
     * rounding.
     */
    std::size_t n_dropped_columns = 0;

    /**
     * The number of triangles of both surfaces kept for the columns: those
     * whose projection along the column axis is not degenerate and whose
     * bounding box in the other two coordinates meets the lattice's
     * rectangle.
     */
    std::size_t n_triangles = 0;
  };



  /**
   * The volume of the region enclosed by both closed triangulated surfaces
   * at once: the surface of the triangles @p triangles_a over the points
   * @p points_a and that of @p triangles_b over @p points_b (each closed,
   * that is, every edge shared by two triangles; counter-clockwise seen
   * from outside, as geodesic_sphere() and box_surface() make them, though
   * the orientation is not used). Meant for deformed bodies in contact,
   * whose overlap is a thin lens or film between nearly coincident faces.
   *
   * Method: column integration, exact along each column.
   * - The bounding boxes of the two point sets (all points, used by a
   *   triangle or not) are intersected; if the intersection has no extent
   *   along some axis (the boxes are apart or touch), the result is 0.
   * - The columns run along the axis k along which that intersection box is
   *   thinnest (the first of equal ones), so that they cross a lens between
   *   bodies side by side along its thickness; u = k + 1 and v = k + 2
   *   (cyclically) are the other two.
   * - The rectangle of the columns is the box's in (u, v), cut down to the
   *   projection of the part inside the slab of the box along k of each
   *   surface whose own box ends where the intersection box does (one
   *   surface or both): the parts of its triangles inside the slab. Such a
   *   surface can cover the slab only above that projection (a column
   *   inside it somewhere in the slab leaves it, or enters it, before the
   *   slab's end that is the surface's own). For two spheres in contact
   *   this is about the lens, not the whole cross-section of the slab.
   * - The rectangle is divided into n_u = ceil(extent_u / @p spacing) by
   *   n_v cells (at least one; a ratio at most 1e-9 above an integer taken
   *   as that integer), each of the area extent_u / n_u times extent_v /
   *   n_v. The column of cell (i, j) stands at the fraction 0.5 + 0.118...
   *   of the cell along u in even rows j, 0.5 - 0.118... in odd ones, and
   *   at 0.5 - 0.0858... along v in even columns i, 0.5 + 0.0858... in odd
   *   ones: irrational offsets from the centre, so that columns do not run
   *   exactly through the vertices and edges of symmetric meshes, which
   *   alternate so that their first order errors cancel where the
   *   thickness does not vanish at the rectangle's boundary (a film that
   *   ends at faces along k).
   * - The triangles of each surface whose bounding box in (u, v) meets the
   *   rectangle and whose projection onto (u, v) is not degenerate (a
   *   triangle along k) are binned into a grid of buckets over the
   *   rectangle, each about a third of the mean triangle wide (at least one
   *   column), so that a column tests only the triangles near it.
   * - A column crosses a triangle if its point (u, v) is strictly on one
   *   side of all three projected edges (either side, so that both
   *   orientations count). Each edge's function is evaluated by one
   *   expression from the edge's end with the lower index, so that the two
   *   triangles sharing an edge get exactly opposite values and a column
   *   near an edge crosses exactly one of them (a column exactly on an
   *   edge crosses neither). The crossing's coordinate along k is that of
   *   the triangle's plane, interpolated with the barycentric coordinates
   *   (exact where the triangle is normal to k). The crossings of each
   *   surface, sorted, are paired into the intervals inside it (even-odd
   *   rule). A column with an odd number of crossings of either surface
   *   (through an edge or vertex exactly, or a surface not closed) is
   *   dropped, contributes nothing and is counted in
   *   OverlapVolumeStatistics::n_dropped_columns.
   * - The length of the intersection of the two sets of intervals, clipped
   *   to the intersection box along k, is summed over the columns (row by
   *   row, then the rows) and multiplied by the area of a cell.
   *
   * All coordinates are taken relative to the centre of the intersection
   * box, so that large absolute coordinates do not cancel the digits of a
   * thin overlap.
   *
   * Accuracy: each column's length is exact up to rounding, the sum over
   * the columns is a lattice rule for the integral over (u, v) of the
   * thickness of the overlap of the two polyhedra. Where the faces bounding
   * the overlap are normal to k (boxes overlapping in a slab) every column
   * is exact, and so is the volume to rounding (measured: 2e-15 relative
   * for a slab 0.05 of the box thick; 3e-11 relative to the intended
   * thickness for one 1e-6 thick, which is the rounding of the input
   * coordinates). Otherwise the error is that of sampling the thickness,
   * a continuous, piecewise linear function with kinks along the projected
   * edges and along the rim of the lens, and is of second order in the
   * spacing. Measured for geodesic spheres in contact, relative to the
   * exact volume of the intersection of the two polyhedra
   * (tests/unit/overlap_volume and 180 random placements): at most
   * 0.37 (spacing / a)^2 for a lens of a radius a of 4 spacings or more,
   * typically a third of that, for edges R/10 (0.17 for edges R/20); for
   * spheres of radius R with edges R/10, 0.01 R deep (a = 0.1 R), columns
   * R/80: at most 3.0e-3, mean 1.1e-3. A film 1e-6 thick between a flat
   * face and a wrinkled one (triangles 8 columns wide): 1e-6. A sphere
   * inside another: within 4e-5 of its enclosed_volume() at columns of
   * its radius / 100. Note that this is the overlap of the polyhedra: for
   * lenses about as thin as the gap between a polyhedron and the sphere it
   * approximates (edge^2 / (8 R)), the two differ by much more (by a third
   * for the spheres with edges R/10 above).
   *
   * The result is deterministic (no threads, no state; the same input
   * gives the same bits) and the same, bit for bit, with the surfaces
   * swapped: the box, the rectangle, the lattice and each column's
   * crossings do not depend on the order, and the intersection of the
   * intervals is symmetric. Safe to call from several threads at once.
   *
   * Cost: up to three passes over the points of each surface (bounding
   * box, position relative to the slab and to the rectangle, a byte each)
   * and two over its triangles (three byte loads for each triangle away
   * from the slab or the rectangle), then per column the edge functions of
   * the few triangles of its bucket and a sort of its few crossings
   * (about 40 ns a column). Measured for two spheres of 1962 points and
   * 3920 triangles each (radius R, edges R/10), 0.01 R deep, columns R/80
   * (484 columns): 50 microseconds a call, of which 30 for the passes over
   * points and triangles; with 7842 points each, about 150 microseconds.
   *
   * @p spacing must be positive; a lattice of more than 4e9 columns is an
   * error (the spacing is much too small for the overlap of the boxes). If
   * @p statistics is not null, what the function did is written to it.
   */
  double
  overlap_volume(const std::vector<Point<3>>                    &points_a,
                 const std::vector<std::array<unsigned int, 3>> &triangles_a,
                 const std::vector<Point<3>>                    &points_b,
                 const std::vector<std::array<unsigned int, 3>> &triangles_b,
                 const double                                    spacing,
                 OverlapVolumeStatistics *statistics = nullptr);
} // namespace mpmcd

#endif
