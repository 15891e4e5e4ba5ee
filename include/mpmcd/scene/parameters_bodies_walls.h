#ifndef mpmcd_scene_parameters_bodies_walls_h
#define mpmcd_scene_parameters_bodies_walls_h

#include <mpmcd/material/material.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <memory>
#include <string>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  template <int dim>
  class Shape;

  /**
   * The initial shape of a body ('Bodies/Body k/Shape').
   */
  enum class BodyShape
  {
    /** A disk of a centre and a radius ("disk"). */
    disk,
    /** A rectangle of two corners ("rectangle"). */
    rectangle
  };



  /**
   * One soft body, the entries of a subsection 'Bodies/Body k' (or, without
   * the shape, 'Packing/Grains'): its initial shape, motion, density,
   * seeding and material.
   */
  template <int dim>
  struct BodyParameters
  {
    /**
     * Declare the entries of one body in the current subsection of @p prm:
     * its shape (if @p with_shape), motion, density, seeding, material and
     * whether it is rigid.
     */
    static void
    declare_parameters(ParameterHandler &prm, const bool with_shape);

    /**
     * Read the entries of one body (declared by declare_parameters()) from
     * the current subsection of @p prm, named @p section ("Bodies/Body 0/")
     * in the messages, with its shape if @p with_shape, and check their
     * rules.
     */
    void
    parse_parameters(ParameterHandler  &prm,
                     const std::string &section,
                     const bool         with_shape);

    /** Disk or rectangle. */
    BodyShape shape;
    /** Centre of a disk. */
    Point<dim> center;
    /** Radius of a disk. */
    double radius;
    /** Lower corner of a rectangle. */
    Point<dim> lower;
    /** Upper corner of a rectangle. */
    Point<dim> upper;
    /** Initial velocity. */
    Tensor<1, dim> velocity;
    /** Initial angular velocity about the centre of mass (2D). */
    double angular_velocity = 0;
    /** Mass density. */
    double density;
    /** Material points per cell and direction. */
    unsigned int points_per_direction;
    /** Name of the constitutive law. */
    std::string material_name;
    /** The constitutive law, parsed. */
    std::shared_ptr<const Material<dim>> material;
    /**
     * Angle by which the rectangle given by its corners is turned about the
     * origin (the incline of 'Physics/Incline angle'); a disk's centre is
     * turned when parsed.
     */
    double rotation = 0;
    /** Whether the body moves as a rigid body (3 degrees of freedom). */
    bool rigid = false;

    /**
     * The body's initial shape.
     */
    std::unique_ptr<Shape<dim>>
    create_shape() const;
  };



  /**
   * How a wall moves ('Walls/<name>/Control').
   */
  enum class WallControl
  {
    /** With its prescribed velocity ("velocity"). */
    velocity,
    /** By a servo that holds a compressive stress ("stress"). */
    stress
  };



  /**
   * A rigid wall, the entries of a subsection 'Walls/<name>': a plane
   * through @p point with unit @p normal pointing to the side where the
   * bodies are, moving with a prescribed velocity.
   */
  template <int dim>
  struct WallParameters
  {
    /**
     * Declare the subsection @p name of the current subsection of @p prm
     * and the entries of a wall in it.
     */
    static void
    declare_parameters(ParameterHandler &prm, const std::string &name);

    /**
     * Read the wall of the subsection @p name of the current subsection
     * ('Walls') of @p prm, check its rules and normalise its normal.
     */
    void
    parse_parameters(ParameterHandler &prm, const std::string &name);

    /** The wall's name, used in the statistics columns. */
    std::string name;
    /** A point on the plane at t = 0. */
    Point<dim> point;
    /** Unit normal, pointing into the half-space of the bodies. */
    Tensor<1, dim> normal;
    /** Prescribed velocity. */
    Tensor<1, dim> velocity;
    /** Coulomb friction coefficient between the wall and the bodies. */
    double friction;
    /** Prescribed velocity, or a servo that holds a stress. */
    WallControl control = WallControl::velocity;
    /** Compressive stress the servo holds [Pa] (force over box width). */
    double target_stress = 0;
    /** Largest speed of the servo along the normal [m/s]. */
    double max_speed = 0;
  };



  /**
   * The parameters of the subsection 'Box': the walls of a rectangular box
   * whose statistics are written.
   */
  struct BoxParameters
  {
    /**
     * Declare the subsection 'Box' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Box' of @p prm and find its walls among
     * @p walls; check that a stress-controlled wall has a box.
     */
    template <int dim>
    void
    parse_parameters(ParameterHandler                       &prm,
                     const std::vector<WallParameters<dim>> &walls);

    /**
     * The indices in Parameters::walls of the box's left, right, bottom and
     * top walls, and in 3D its back and front walls (empty: no box
     * statistics).
     */
    std::vector<unsigned int> walls;
  };
} // namespace mpmcd

#endif
