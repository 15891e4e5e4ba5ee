#ifndef mpmcd_contact_contact_detector_h
#define mpmcd_contact_contact_detector_h

#include <mpmcd/body/body_system.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/geometry/outline.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/scene/parameters.h>

#include <tuple>
#include <vector>

namespace mpmcd
{
  /**
   * Contact detection: the candidate contact points of a step, where a
   * body's support meets a wall or another body's, with their frames, gaps
   * from the outlines and the interpolation of the bodies' nodal fields.
   * It owns the bucket indices of the outlines (valid while the outlines do
   * not move).
   */
  template <int dim>
  class ContactDetector
  {
  public:
    /**
     * A detector for the scene @p parameters on the grid @p grid.
     */
    ContactDetector(const Parameters<dim>     &parameters,
                    const BackgroundGrid<dim> &grid);

    /**
     * Replace the contact points of @p contacts by the candidates of the
     * bodies @p bodies (after their transfer to the grid) against the walls
     * @p walls and each other.
     */
    void
    detect(const BodySystem<dim> &bodies,
           const Walls<dim>      &walls,
           ContactSet<dim>       &contacts);

  private:
    /**
     * Contacts between body @p b and wall @p w where the wall's line
     * crosses the grid lines ('Contact/Wall contacts = grid lines'), or, with
     * 'lines and outline', those of find_wall_line_and_outline_contacts().
     */
    void
    find_wall_contacts(const BodySystem<dim> &bodies,
                       const Walls<dim>      &walls,
                       const unsigned int     b,
                       const unsigned int     w,
                       ContactSet<dim>       &contacts);

    /**
     * The contacts of find_wall_contacts() with 'Contact/Wall contacts =
     * grid lines'.
     */
    void
    find_wall_line_contacts(const BodySystem<dim> &bodies,
                            const Walls<dim>      &walls,
                            const unsigned int     b,
                            const unsigned int     w,
                            ContactSet<dim>       &contacts);

    /**
     * The contacts of find_wall_contacts() in 3D (source/contact/
     * wall_contacts_3d.cc): where the wall's plane crosses the grid lines
     * along the grid axis closest to its normal, one per column of the
     * other two coordinates, the 2D 'grid lines' rule on planes.
     */
    void
    find_wall_plane_contacts(const BodySystem<dim> &bodies,
                             const Walls<dim>      &walls,
                             const unsigned int     b,
                             const unsigned int     w,
                             ContactSet<dim>       &contacts);

    /**
     * Contacts between body @p b and wall @p w on the body's outline: one at
     * the marker closest to the wall in every cell with markers within the
     * activation distance.
     */
    void
    find_wall_outline_contacts(const BodySystem<dim> &bodies,
                               const Walls<dim>      &walls,
                               const unsigned int     b,
                               const unsigned int     w,
                               ContactSet<dim>       &contacts);

    /**
     * Contacts between body @p b and wall @p w ('Contact/Wall contacts =
     * lines and outline'): those of find_wall_contacts() at the grid lines,
     * and between two neighbouring lines one at the outline's marker
     * closest to the wall if it is closer than both lines' gaps by more than
     * 'Contact/Wall sag allowance' times the outline's sagitta below the
     * chord between the lines' crossings, with the body's velocity
     * interpolated at the marker; none where the outline touches the wall
     * at both lines. A diagnostic (doc/design.md, "One wall-contact rule").
     */
    void
    find_wall_line_and_outline_contacts(const BodySystem<dim> &bodies,
                                        const Walls<dim>      &walls,
                                        const unsigned int     b,
                                        const unsigned int     w,
                                        ContactSet<dim>       &contacts);

    /**
     * Contacts between bodies: at every node where two or more bodies have
     * mass, one candidate per pair, with the normal from the mass gradients
     * and the gap between the outlines along it over the node's patch.
     */
    void
    find_body_contacts(const BodySystem<dim> &bodies,
                       ContactSet<dim>       &contacts);

    /** A body's node with mass: (grid node, body, the body's compact node). */
    using NodeEntry = std::tuple<NodeIndex, unsigned int, unsigned int>;

    /**
     * The candidates of find_body_contacts() at one grid node, whose bodies
     * are @p entries[first] to @p entries[last - 1] (sorted), into
     * @p contacts; @p near_a and @p near_b are scratch space. Reads only, so
     * that nodes can be done on threads at once.
     */
    void
    find_node_contacts(const BodySystem<dim>        &bodies,
                       const std::vector<NodeEntry> &entries,
                       const unsigned int            first,
                       const unsigned int            last,
                       std::vector<unsigned int>    &near_a,
                       std::vector<unsigned int>    &near_b,
                       ContactSet<dim>              &contacts) const;

    /** The scene. */
    const Parameters<dim> &parameters;
    /** The background grid. */
    const BackgroundGrid<dim> &grid;
    /** A bucket index of each body's outline for the gap queries. */
    std::vector<OutlineSearch<dim>> searches;
    /**
     * Per body, whether its outline fits in a cell (its bounding box is
     * narrower than the cell size both ways): such a body can lie between
     * the grid lines through the nodes it shares with another body.
     */
    std::vector<bool> within_a_cell;
  };
} // namespace mpmcd

#endif
