#ifndef mpmcd_contact_walls_h
#define mpmcd_contact_walls_h

#include <mpmcd/scene/parameters.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <vector>

namespace mpmcd
{
  using namespace dealii;

  template <int dim>
  class ContactSet;

  /**
   * Where a wall is at the start of the step and how it moves over it: its
   * prescribed velocity, or the servo's for a stress-controlled wall.
   */
  template <int dim>
  struct WallState
  {
    /** A point on the plane at the start of the step. */
    Point<dim> point;
    /** Velocity over the step. */
    Tensor<1, dim> velocity;
  };



  /**
   * The rigid walls of a scene ('Walls/...'): where they are, how they
   * move, the force the bodies exert on them, and the box they make
   * ('Box/Walls').
   */
  template <int dim>
  class Walls
  {
  public:
    /**
     * The walls of @p parameters at their start.
     */
    explicit Walls(const Parameters<dim> &parameters);

    /** Number of walls. */
    unsigned int
    n_walls() const;

    /** Wall @p w's state at the start of the step. */
    const WallState<dim> &
    state(const unsigned int w) const;

    /** Wall @p w's state, to change (checkpoints). */
    WallState<dim> &
    state(const unsigned int w);

    /**
     * The force of the bodies on wall @p w in the step just solved, of size
     * @p dt (contact forces and the mean force of the start impulses of
     * @p contacts).
     */
    Tensor<1, dim>
    force(const unsigned int     w,
          const ContactSet<dim> &contacts,
          const double           dt) const;

    /**
     * Move every wall over the step of size @p dt that ended at @p time; a
     * stress-controlled wall then sets its velocity for the next step from
     * the stress it measured (with @p contacts).
     */
    void
    move(const double time, const double dt, const ContactSet<dim> &contacts);

    /**
     * Width of the box: the distance of the right wall from the left along
     * the left wall's normal.
     */
    double
    box_width() const;

    /**
     * Height of the box: the distance of the top wall from the bottom along
     * the bottom wall's normal.
     */
    double
    box_height() const;

    /**
     * Depth of the box (3D): the distance of the front wall from the back
     * along the back wall's normal.
     */
    double
    box_depth() const;

    /**
     * The box's cross-section that the top wall presses on: its width in
     * 2D, width times depth in 3D.
     */
    double
    box_cross_section() const;

    /**
     * The box's area (2D) or volume (3D): box_cross_section() times
     * box_height().
     */
    double
    box_volume() const;

    /** The box's height at the start (0 without a box). */
    double
    initial_box_height() const;

    /** Set the box's height at the start (restart). */
    void
    set_initial_box_height(const double height);

  private:
    /** The scene. */
    const Parameters<dim> &parameters;
    /** The walls' states. */
    std::vector<WallState<dim>> states;
    /** See initial_box_height(). */
    double initial_height;
  };
} // namespace mpmcd

#endif
