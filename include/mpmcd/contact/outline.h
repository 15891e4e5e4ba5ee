#ifndef mpmcd_contact_outline_h
#define mpmcd_contact_outline_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <deal.II/particles/property_pool.h>

#include <limits>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The outline of a body: a closed polyline of massless markers, seeded on
   * the initial shape and moved every step with the body's nodal
   * displacement. It gives the geometric gaps of the contact activation and
   * the particle borders in the output. The markers are the same on every
   * rank.
   */
  template <int dim>
  class Outline
  {
  public:
    /**
     * Initialise with the markers @p points (counter-clockwise, closed).
     */
    void
    reinit(const std::vector<Point<dim>> &points);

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
     * Insert markers at the midpoints of segments longer than
     * @p max_spacing.
     */
    void
    refine(const double max_spacing);

    /**
     * Attach marker i to the material point with id @p anchors[i], at the
     * offset @p offsets[i] in that point's initial configuration: the
     * marker sits at x_p + F_p offset (Contact/Outline motion = points).
     * refine() gives an inserted marker the anchor of the nearer end of its
     * segment and a NaN offset, for the owner to set.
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
     * Area enclosed by the outline (2D).
     */
    double
    enclosed_area() const;

  private:
    std::vector<Point<dim>> points;
    /** See set_anchors(); empty if the markers are not attached. */
    std::vector<types::particle_index> anchor_ids;
    /** See set_anchors(). */
    std::vector<Tensor<1, dim>> anchor_offsets;
  };
} // namespace mpmcd

#endif
