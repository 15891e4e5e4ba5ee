#include <mpmcd/base/utilities.h>
#include <mpmcd/body/shape.h>
#include <mpmcd/scene/parameters_bodies_walls.h>

#include "parameter_tools.h"

namespace mpmcd
{
  using namespace ParameterTools;



  template <int dim>
  void
  BodyParameters<dim>::declare_parameters(ParameterHandler &prm,
                                          const bool        with_shape)
  {
    // The entries of a listed body are declared 'has to be set' (without
    // requiring it): ParameterHandler then records whether the input set
    // them, and read_parameters() refuses a body whose subsection sets
    // none (a subsection missing from the file).
    const bool listed = with_shape;
    if (with_shape)
      {
        prm.declare_entry("Shape",
                          "disk",
                          Patterns::Selection("disk|rectangle"),
                          "Initial shape of the body.",
                          listed);
        prm.declare_entry("Center",
                          zero_vector<dim>(),
                          vector_pattern<dim>(),
                          "Centre of a disk [m].",
                          listed);
        prm.declare_entry("Radius",
                          "5e-4",
                          Patterns::Double(),
                          "Radius of a disk [m]; must be positive.",
                          listed);
        prm.declare_entry("Lower corner",
                          zero_vector<dim>(),
                          vector_pattern<dim>(),
                          "Lower corner of a rectangle [m].",
                          listed);
        prm.declare_entry("Upper corner",
                          zero_vector<dim>(),
                          vector_pattern<dim>(),
                          "Upper corner of a rectangle [m].",
                          listed);
      }
    prm.declare_entry("Velocity",
                      zero_vector<dim>(),
                      vector_pattern<dim>(),
                      "Initial velocity [m/s].",
                      listed);
    prm.declare_entry("Density",
                      "990",
                      Patterns::Double(),
                      "Mass density [kg/m^3]; must be positive.",
                      listed);
    prm.declare_entry("Points per cell",
                      "2",
                      Patterns::Integer(1, 8),
                      "Material points per cell and direction (2 gives "
                      "the paper's 2x2 per cell).",
                      listed);
    prm.declare_entry("Material",
                      "linear elastic",
                      Patterns::Selection(MaterialFactory<dim>::names()),
                      "Constitutive law of the body, set in its "
                      "subsection of the same name. " +
                        MaterialFactory<dim>::descriptions(),
                      listed);
    MaterialFactory<dim>::declare_parameters(prm);
    prm.declare_entry("Angular velocity",
                      "0",
                      Patterns::Double(),
                      "Initial angular velocity about the body's centre "
                      "of mass [rad/s], added to 'Velocity'; in 3D about "
                      "the axis through it parallel to z.",
                      listed);
    prm.declare_entry(
      "Rigid",
      "false",
      Patterns::Bool(),
      "Whether the body moves as a rigid body: three degrees of freedom in "
      "2D, six in 3D (the translation and the rotation vector; Euler's "
      "equations with the inertia tensor of the points) (the paper's limit of frozen internal degrees of freedom, plain "
      "Contact Dynamics), through the same contact solver; its material "
      "is not used. Its points carry its mass and give the contact "
      "normals.",
      listed);
  }



  template <int dim>
  void
  BodyParameters<dim>::parse_parameters(ParameterHandler  &prm,
                                        const std::string &section,
                                        const bool         with_shape)
  {
    if (with_shape)
      {
        shape  = parse_option<BodyShape>(prm.get("Shape"),
                                        {{"disk", BodyShape::disk},
                                          {"rectangle", BodyShape::rectangle}},
                                        section + "Shape");
        center = Point<dim>(get_vector<dim>(prm, "Center"));
        radius = prm.get_double("Radius");
        lower  = Point<dim>(get_vector<dim>(prm, "Lower corner"));
        upper  = Point<dim>(get_vector<dim>(prm, "Upper corner"));
      }
    velocity             = get_vector<dim>(prm, "Velocity");
    density              = prm.get_double("Density");
    points_per_direction = prm.get_integer("Points per cell");
    material_name        = prm.get("Material");
    rigid                = prm.get_bool("Rigid");
    angular_velocity     = prm.get_double("Angular velocity");
    try
      {
        material = MaterialFactory<dim>::create(material_name, prm);
      }
    catch (const std::exception &e)
      {
        require(false,
                "In subsection '" + section +
                  MaterialFactory<dim>::subsection_name(material_name) +
                  "': " + error_message(e));
      }
    require(density > 0,
            "Parameter '" + section + "Density' must be positive.");
    if (!with_shape)
      return;
    if (shape == BodyShape::disk)
      require(radius > 0,
              "Parameter '" + section + "Radius' must be positive.");
    else
      for (unsigned int d = 0; d < dim; ++d)
        require(upper[d] > lower[d],
                "Parameters '" + section + "Upper corner' and '" + section +
                  "Lower corner': the rectangle must have positive "
                  "extent in every coordinate.");
  }



  template <int dim>
  std::unique_ptr<Shape<dim>>
  BodyParameters<dim>::create_shape() const
  {
    if (shape == BodyShape::disk)
      return std::make_unique<Disk<dim>>(center, radius);
    auto rectangle = std::make_unique<Rectangle<dim>>(lower, upper);
    if (rotation == 0)
      return rectangle;
    return std::make_unique<RotatedShape<dim>>(std::move(rectangle), rotation);
  }



  template <int dim>
  void
  WallParameters<dim>::declare_parameters(ParameterHandler  &prm,
                                          const std::string &name)
  {
    // Declared 'has to be set' (without requiring it), so that
    // read_parameters() sees whether the input has the wall's subsection.
    prm.enter_subsection(name);
    prm.declare_entry("Point",
                      zero_vector<dim>(),
                      vector_pattern<dim>(),
                      "A point on the wall's plane at t = 0 [m].",
                      true);
    prm.declare_entry("Normal",
                      unit_vector<dim>(dim - 1),
                      vector_pattern<dim>(),
                      "Normal of the plane, pointing to the side of the "
                      "bodies; normalised on input.",
                      true);
    prm.declare_entry("Velocity",
                      zero_vector<dim>(),
                      vector_pattern<dim>(),
                      "Prescribed velocity of the wall [m/s].",
                      true);
    prm.declare_entry("Friction coefficient",
                      "0",
                      Patterns::Double(0),
                      "Coulomb friction coefficient between the wall "
                      "and the bodies.",
                      true);
    prm.declare_entry(
      "Control",
      "velocity",
      Patterns::Selection("velocity|stress"),
      "How the wall moves: 'velocity', with its prescribed 'Velocity'; "
      "'stress', along its normal by a servo that holds the "
      "compressive stress 'Target stress' (normal force over the "
      "width of the box, 'Box/Walls'): its speed is 'Maximum speed' "
      "times (target - measured)/target, clipped to +-'Maximum "
      "speed', set after every step from that step's force.",
      true);
    prm.declare_entry("Target stress",
                      "0",
                      Patterns::Double(0),
                      "The compressive stress a stress-controlled wall "
                      "holds [Pa].",
                      true);
    prm.declare_entry("Maximum speed",
                      "1",
                      Patterns::Double(0),
                      "Largest speed of a stress-controlled wall "
                      "[m/s].",
                      true);
    prm.leave_subsection();
  }



  template <int dim>
  void
  WallParameters<dim>::parse_parameters(ParameterHandler  &prm,
                                        const std::string &name)
  {
    prm.enter_subsection(name);
    this->name    = name;
    point         = Point<dim>(get_vector<dim>(prm, "Point"));
    normal        = get_vector<dim>(prm, "Normal");
    velocity      = get_vector<dim>(prm, "Velocity");
    friction      = prm.get_double("Friction coefficient");
    control       = parse_option<WallControl>(prm.get("Control"),
                                        {{"velocity", WallControl::velocity},
                                               {"stress", WallControl::stress}},
                                        "Walls/" + name + "/Control");
    target_stress = prm.get_double("Target stress");
    max_speed     = prm.get_double("Maximum speed");
    prm.leave_subsection();
    if (control == WallControl::stress)
      require(target_stress > 0 && max_speed > 0,
              "Parameters 'Walls/" + name + "/Target stress' and 'Walls/" +
                name +
                "/Maximum speed': a stress-controlled wall needs both "
                "positive.");
    require(normal.norm() > 0,
            "Parameter 'Walls/" + name + "/Normal' must be a non-zero vector.");
    normal /= normal.norm();
  }



  void
  BoxParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Box");
    {
      prm.declare_entry(
        "Walls",
        "",
        Patterns::List(Patterns::Anything(), 0, 6),
        "The walls of a rectangular box, in the order left, right, bottom, "
        "top (names from 'Walls/Names'), and in 3D then back, front; or "
        "empty. With a box, statistics.csv has box_height, vertical_strain "
        "(ln(h0/h)), top_stress (top wall force over the box width, over "
        "width times depth in 3D), packing_fraction (solid volume over box "
        "area, over box volume in 3D) and overlap_area (the area covered by "
        "two bodies at once over the box area; in 3D the volume over the "
        "box volume).");
    }
    prm.leave_subsection();
  }



  template <int dim>
  void
  BoxParameters::parse_parameters(ParameterHandler                       &prm,
                                  const std::vector<WallParameters<dim>> &walls)
  {
    prm.enter_subsection("Box");
    const std::vector<std::string> box_names =
      Utilities::split_string_list(prm.get("Walls"), ',');
    prm.leave_subsection();
    if (dim == 2)
      require(box_names.empty() || box_names.size() == 4,
              "Parameter 'Box/Walls' must name four walls (left, right, "
              "bottom, top) or none.");
    else
      require(box_names.empty() || box_names.size() == 6,
              "Parameter 'Box/Walls' must name six walls (left, right, "
              "bottom, top, back, front) or none with 'Dimension' = 3.");
    this->walls.clear();
    for (const auto &name : box_names)
      this->walls.push_back(find_wall(walls, name, "Box/Walls"));
    for (const auto &wall : walls)
      require(wall.control != WallControl::stress || !this->walls.empty(),
              "Parameter 'Walls/" + wall.name +
                "/Control' = stress needs the box ('Box/Walls') whose width "
                "turns the wall's force into a stress.");
  }



  template struct BodyParameters<2>;
  template struct BodyParameters<3>;
  template struct WallParameters<2>;
  template struct WallParameters<3>;
  template void
  BoxParameters::parse_parameters(ParameterHandler &,
                                  const std::vector<WallParameters<2>> &);
  template void
  BoxParameters::parse_parameters(ParameterHandler &,
                                  const std::vector<WallParameters<3>> &);
} // namespace mpmcd
