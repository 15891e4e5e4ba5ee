#ifndef mpmcd_geometry_outline_h
#define mpmcd_geometry_outline_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <deal.II/particles/property_pool.h>

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The outline of a body: a closed polyline of massless markers in 2D, a
   * closed triangulated surface over the markers in 3D, seeded on the
   * initial shape and moved every step with the body's nodal displacement.
   * It gives the geometric gaps of the contact activation and the particle
   * borders in the output. The markers are the same on every rank.
   *
   * Its facets are the segments from marker i to marker i + 1 (and from the
   * last to the first) in 2D, the triangles of facets() in 3D, each with its
   * vertices counter-clockwise seen from outside, so that the normals point
   * outward.
   */
  template <int dim>
  class Outline
  {
  public:
    /**
     * Initialise with the markers @p points (counter-clockwise, closed): a
     * polyline (2D; in 3D only without markers).
     */
    void
    reinit(const std::vector<Point<dim>> &points);

    /**
     * Initialise with the markers @p points and the triangles
     * @p triangles over them (3D): a closed surface, each triangle's marker
     * indices counter-clockwise seen from outside.
     */
    void
    reinit(const std::vector<Point<dim>>                  &points,
           const std::vector<std::array<unsigned int, 3>> &triangles);

    /**
     * The markers.
     */
    const std::vector<Point<dim>> &
    markers() const;

    /**
     * The markers (writable, to move them).
     */
    std::vector<Point<dim>> &
    markers();

    /**
     * Number of markers.
     */
    unsigned int
    n_markers() const;

    /**
     * The triangles of the surface (3D; empty in 2D, where the facets are
     * the segments between consecutive markers).
     */
    const std::vector<std::array<unsigned int, 3>> &
    facets() const;

    /**
     * Number of facets: segments in 2D (the number of markers), triangles
     * in 3D.
     */
    unsigned int
    n_facets() const;

    /**
     * Insert markers at the midpoints of segments longer than
     * @p max_spacing (2D: each segment split evenly). In 3D, split the
     * longest edge of the surface at its midpoint, in both triangles that
     * share it, until no edge is longer than @p max_spacing; the inserted
     * markers come after the existing ones, whose indices stay.
     */
    void
    refine(const double max_spacing);

    /**
     * Attach marker i to the material point with id @p anchors[i], at the
     * offset @p offsets[i] in that point's initial configuration: the
     * marker sits at x_p + F_p offset (Contact/Outline motion = points).
     * refine() gives an inserted marker the anchor of the nearer end of its
     * segment and a NaN offset, for the owner to set (in 3D, a marker at
     * an edge's midpoint takes the anchor of the end with the lower
     * index).
     */
    void
    set_anchors(const std::vector<types::particle_index> &anchors,
                const std::vector<Tensor<1, dim>>        &offsets);

    /**
     * Whether the markers are attached to material points.
     */
    bool
    has_anchors() const;

    /**
     * The material point each marker is attached to.
     */
    const std::vector<types::particle_index> &
    anchors() const;

    /**
     * Each marker's offset from its material point, in the point's initial
     * configuration (NaN for a marker inserted by refine()).
     */
    std::vector<Tensor<1, dim>> &
    offsets();

    /**
     * The signed distance t along the unit direction @p direction from
     * @p origin to the nearest crossing of the outline, i.e. the crossing
     * origin + t direction with the smallest |t|; infinity if the line
     * misses the outline.
     */
    double
    nearest_crossing(const Point<dim>     &origin,
                     const Tensor<1, dim> &direction) const;

    /**
     * As nearest_crossing(), over the facets @p segments only (segment i
     * runs from marker i to marker i + 1 in 2D, triangle i of facets() in
     * 3D), in increasing order: the same result where the nearest crossing
     * is among them.
     */
    double
    nearest_crossing(const Point<dim>                &origin,
                     const Tensor<1, dim>            &direction,
                     const std::vector<unsigned int> &segments) const;

    /**
     * Area enclosed by the outline (2D).
     */
    double
    enclosed_area() const;

    /**
     * Volume enclosed by the surface (3D), by the divergence theorem.
     */
    double
    enclosed_volume() const;

  private:
    /**
     * Update @p best with the crossing of segment @p i, if it is nearer.
     */
    void
    add_crossing(const unsigned int    i,
                 const Point<dim>     &origin,
                 const Tensor<1, dim> &direction,
                 double               &best) const;

    std::vector<Point<dim>> points;
    /** The triangles (3D). */
    std::vector<std::array<unsigned int, 3>> triangles;
    /** See set_anchors(); empty if the markers are not attached. */
    std::vector<types::particle_index> anchor_ids;
    /** See set_anchors(). */
    std::vector<Tensor<1, dim>> anchor_offsets;
  };

  /**
   * A bucket index of an outline's facets (segments in 2D, triangles in 3D)
   * on square (cubic) buckets of a given size, for many nearest_crossing()
   * queries near the outline: a query looks at the facets within a radius
   * of its origin and searches the whole outline only when the nearest
   * crossing is not among them, so that it returns exactly what
   * Outline::nearest_crossing() does. Holds a reference: valid while the
   * outline's markers and facets do not change.
   */
  template <int dim>
  class OutlineSearch
  {
  public:
    /**
     * Index the segments of @p outline on buckets of size @p bucket_size.
     */
    OutlineSearch(const Outline<dim> &outline, const double bucket_size);

    /**
     * The facets whose buckets lie within @p radius (in the max norm) of
     * @p center, in increasing order, into @p segments: every facet that
     * reaches into that square (cube) is among them.
     */
    void
    segments_near(const Point<dim>          &center,
                  const double               radius,
                  std::vector<unsigned int> &segments) const;

    /**
     * Remove from @p segments (of segments_near(), in increasing order)
     * those that do not reach into the strip of half-width @p half_width
     * about the line through @p center along the unit direction
     * @p direction: no line along @p direction within the strip crosses
     * them, so nearest_crossing() on such lines gives the same result
     * without them.
     */
    void
    keep_in_strip(const Point<dim>          &center,
                  const Tensor<1, dim>      &direction,
                  const double               half_width,
                  std::vector<unsigned int> &segments) const;

    /**
     * Outline::nearest_crossing(origin, direction) from the segments
     * @p segments of segments_near() (or of keep_in_strip() for a strip
     * that holds @p origin): their nearest crossing if its |t| is
     * at most @p guaranteed (which must not exceed the radius of
     * segments_near() less the max-norm distance of @p origin from its
     * center), otherwise from the whole outline in 2D. In 3D, where a
     * surface has thousands of triangles and a contact query hundreds of
     * lines, a crossing beyond @p guaranteed is not looked for: the result
     * is then +infinity (no facet within that distance along the line),
     * which every caller treats as no contact.
     */
    double
    nearest_crossing(const Point<dim>                &origin,
                     const Tensor<1, dim>            &direction,
                     const std::vector<unsigned int> &segments,
                     const double                     guaranteed) const;

  private:
    /** The bucket index of a coordinate. */
    std::int64_t
    bucket(const double x) const;

    /**
     * Fill the buckets (lowest and n_buckets set) with the outline's
     * triangles (3D), over their bounding boxes.
     */
    void
    index_triangles();

    /**
     * segments_near() in 3D: the triangles whose buckets reach the cube of
     * half-width @p radius about @p center.
     */
    void
    triangles_near(const Point<dim>          &center,
                   const double               radius,
                   std::vector<unsigned int> &triangles) const;

    /**
     * keep_in_strip() in 3D: keep the triangles whose bounding spheres
     * about their centroids reach into the cylinder of radius
     * @p half_width about the line through @p center along @p direction.
     */
    void
    keep_triangles_in_cylinder(const Point<dim>          &center,
                               const Tensor<1, dim>      &direction,
                               const double               half_width,
                               std::vector<unsigned int> &triangles) const;

    const Outline<dim> *outline;
    double              bucket_size;
    /**
     * The buckets cover the outline's bounding box: lowest bucket index
     * and number of buckets in each direction.
     */
    std::int64_t lowest[dim], n_buckets[dim];
    /**
     * Bucket k (k = i + n_buckets[0] (j + n_buckets[1] l)) holds the facets
     * bucket_segments[first[k]] to bucket_segments[first[k + 1] - 1], in
     * increasing order.
     */
    std::vector<unsigned int> first, bucket_segments;
    /**
     * 3D: the lowest bucket index (relative to lowest) of each triangle's
     * bounding box in each direction, so that triangles_near() takes each
     * triangle from one bucket only.
     */
    std::vector<std::array<std::int64_t, dim>> triangle_lowest;
    /**
     * 3D: the centroid of each triangle and the radius of its bounding
     * sphere about it (the largest distance to a corner).
     */
    std::vector<std::pair<Point<dim>, double>> triangle_spheres;
  };
} // namespace mpmcd

#endif
