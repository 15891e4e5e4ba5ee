#ifndef mpmcd_contact_outline_h
#define mpmcd_contact_outline_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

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
  };
} // namespace mpmcd

#endif
