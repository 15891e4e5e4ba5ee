#include <mpmcd/scene/parameters_contact_physics.h>

#include <deal.II/base/numbers.h>

#include <cmath>

#include "parameter_tools.h"

namespace mpmcd
{
  using namespace ParameterTools;



  void
  ContactParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Contact");
    {
      prm.declare_entry(
        "Tolerance",
        "1e-8",
        Patterns::Double(0),
        "The projected Gauss-Seidel stops when the largest change of a "
        "contact force in a sweep, over the largest contact force, is below "
        "this value (a max norm).");
      prm.declare_entry("Max sweeps",
                        "10000",
                        Patterns::Integer(1),
                        "Gauss-Seidel sweeps after which the contact solve of "
                        "a Newton iteration counts as not converged.");
      prm.declare_entry(
        "Compliance",
        "as needed",
        Patterns::Selection("as needed|all candidates"),
        "Which columns of the contact compliance G = (2/dt) H K^-1 H^T are "
        "computed, each at the cost of solves with the body's tangent: 'as "
        "needed' (default) those of the contacts that take a force, found "
        "by an active set around the Gauss-Seidel solve (the contacts with a "
        "warm-start force or a free velocity below their bound first, then "
        "each open one whose end velocity would violate its bound, until "
        "none does); 'all candidates' those of every candidate contact "
        "(within 'Activation distance'), one forward solve each. Both solve "
        "the same problem; they differ by the contact tolerance. 'as "
        "needed' costs what the closed contacts do, not the candidates.");
      prm.declare_entry(
        "Gap rule",
        "inelastic",
        Patterns::Selection("clipped|full|displacement|inelastic"),
        "How the geometric gap g enters the Signorini condition on the "
        "end-of-step normal velocity v_n: 'clipped' v_n >= -max(g,0)/dt; "
        "'full' v_n >= -g/dt; 'displacement' the trapezoidal step "
        "displacement closes at most the gap, dt/2 (v_n^n + v_n) >= -g (a "
        "contact closing faster bounces back elastically); 'inelastic' the "
        "displacement rule after an inelastic impact at the start of the "
        "step that slows every contact whose start velocity v_n^n would "
        "close more than the gap to v_n^n = -2 max(g,0)/dt (lumped-mass "
        "impulses with Signorini and Coulomb), so that it ends touching, "
        "at rest, instead of bouncing.");
      prm.declare_entry(
        "Overlap recovery speed",
        "0",
        Patterns::Double(0),
        "With the 'displacement', 'inelastic' and 'full' gap rules: the "
        "largest speed [m/s] at which a contact pushes an overlap of the "
        "outlines (a negative gap) apart; 0: no limit, the whole overlap is "
        "closed within the step. Closing an overlap g within one step moves "
        "the nodes apart at a speed of order |g|/dt and feeds kinetic energy "
        "of order m (g/dt)^2 into the bodies at every step: the smaller the "
        "time step, the more (see doc/design.md, 'Energy from overlaps'). "
        "A limit V closes at most V dt of an overlap per step, so that the "
        "energy fed in no longer grows as the step shrinks.");
      prm.declare_entry("Activation distance",
                        "1",
                        Patterns::Double(0),
                        "A node becomes a candidate contact when the gap "
                        "between the outlines at it is below this many cell "
                        "sizes.");
      prm.declare_entry(
        "Gap patch",
        "0.5",
        Patterns::Double(0, 2),
        "The gap of a contact between two bodies at a node is the smallest "
        "distance between their outlines along the contact normal, measured "
        "on the line through the node and on lines a quarter of a cell apart "
        "up to +- this many cell sizes from it along the tangent: the contact "
        "then keeps the outlines apart over the node's patch, not only at the "
        "node. Each outline "
        "follows its own body's points and wrinkles between the nodes by "
        "about a tenth of a cell; measured at the node only (0), the "
        "wrinkles of two pressed bodies interpenetrate between the nodes "
        "(doc/design.md, 'The overlap of the outlines').");
      prm.declare_entry(
        "Wall points per cell",
        "1",
        Patterns::Integer(1, 64),
        "With 'Wall contacts = grid lines': contact points per cell along a "
        "wall, one where the wall crosses a grid line and the others equally "
        "spaced up to the next line (their velocity interpolated between the "
        "two crossings'), so that a curved body cannot sag between grid "
        "lines; 1 puts contacts at the grid lines only.");
      prm.declare_entry(
        "Wall sag allowance",
        "0",
        Patterns::Double(0, 1),
        "With 'Wall contacts = lines and outline': how much of the outline "
        "between two grid lines may lie inside the wall, as a fraction of "
        "its sagitta below the chord between the lines' crossings. 0: none "
        "(a contact at the marker closest to the wall wherever it is closer "
        "than both lines); 1: all of it (the 'grid lines' contacts alone "
        "where the body reaches both lines). See doc/design.md, 'One "
        "wall-contact rule'.");
      prm.declare_entry(
        "Outline spacing",
        "0.125",
        Patterns::Double(0),
        "Spacing of the outline markers seeded on each body's shape, in cell "
        "sizes; where an outline stretches, markers are inserted to keep the "
        "spacing below twice this. Must be positive.");
      prm.declare_entry(
        "Outline motion",
        "nodes",
        Patterns::Selection("nodes|points"),
        "How the outline markers move: 'nodes', by their body's nodal "
        "displacement interpolated at the marker (Q1 over the nodes of its "
        "cell where the body has mass); 'points', each attached to the "
        "body's material point nearest to it at the start, at x_p + F_p d "
        "(d its initial offset), so that the outline is the boundary of the "
        "points' deformed domains and does not feel nodes of small mass "
        "(large compressions, doc/step-3).");
      prm.declare_entry(
        "Wall contacts",
        "grid lines",
        Patterns::Selection("grid lines|outline|lines and outline"),
        "Where a body touches a wall: 'outline' at each outline marker near "
        "the wall (gap: the marker's distance to the plane; velocity: the "
        "body's, interpolated at the marker); 'grid lines' where the wall "
        "crosses the grid lines most perpendicular to it (gap: along the "
        "normal to the outline; velocity interpolated between the nodes on "
        "either side of the wall); 'lines and outline' (a diagnostic, "
        "doc/design.md) those of 'grid lines' and, between two lines, one "
        "at the marker closest to the wall where it is closer than both "
        "lines by more than 'Wall sag allowance' allows.");
      prm.declare_entry("Friction coefficient",
                        "0",
                        Patterns::Double(0),
                        "Coulomb friction coefficient between two bodies "
                        "(each wall has its own, in its subsection of "
                        "'Walls'). Zero skips all friction work.");
    }
    prm.leave_subsection();
  }



  void
  ContactParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Contact");
    tolerance  = prm.get_double("Tolerance");
    max_sweeps = prm.get_integer("Max sweeps");
    compliance = parse_option<ComplianceColumns>(
      prm.get("Compliance"),
      {{"as needed", ComplianceColumns::as_needed},
       {"all candidates", ComplianceColumns::all_candidates}},
      "Contact/Compliance");
    gap_rule               = parse_option<GapRule>(prm.get("Gap rule"),
                                     {{"clipped", GapRule::clipped},
                                                    {"full", GapRule::full},
                                                    {"displacement", GapRule::displacement},
                                                    {"inelastic", GapRule::inelastic}},
                                     "Contact/Gap rule");
    overlap_recovery_speed = prm.get_double("Overlap recovery speed");
    activation_distance    = prm.get_double("Activation distance");
    gap_patch              = prm.get_double("Gap patch");
    body_friction          = prm.get_double("Friction coefficient");
    wall_contacts =
      parse_option<WallContacts>(prm.get("Wall contacts"),
                                 {{"grid lines", WallContacts::grid_lines},
                                  {"outline", WallContacts::outline},
                                  {"lines and outline",
                                   WallContacts::lines_and_outline}},
                                 "Contact/Wall contacts");
    outline_spacing = prm.get_double("Outline spacing");
    outline_motion =
      parse_option<OutlineMotion>(prm.get("Outline motion"),
                                  {{"nodes", OutlineMotion::nodes},
                                   {"points", OutlineMotion::points}},
                                  "Contact/Outline motion");
    wall_points_per_cell = prm.get_integer("Wall points per cell");
    wall_sag_allowance   = prm.get_double("Wall sag allowance");
    prm.leave_subsection();
    require(outline_spacing > 0,
            "Parameter 'Contact/Outline spacing' must be positive.");
  }



  template <int dim>
  void
  PhysicsParameters<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Physics");
    {
      prm.declare_entry("Gravity",
                        zero_vector<dim>(),
                        vector_pattern<dim>(),
                        "Gravitational acceleration [m/s^2], in the lab "
                        "frame.");
      prm.declare_entry(
        "Gravity ramp time",
        "0",
        Patterns::Double(0),
        "Time [s] over which gravity rises smoothly from zero to its value, "
        "g (1 - cos(pi t / T)) / 2, so that bodies released in contact are "
        "loaded without a shock (an undamped elastic body loaded at once "
        "vibrates, its contact forces dropping to zero each period). 0: "
        "gravity acts in full from the start.");
      prm.declare_entry(
        "Incline angle",
        "0",
        Patterns::Double(-90, 90),
        "The scene's geometry (bodies, walls, their points, normals and "
        "velocities) is given in the frame of an incline: x along the slope, "
        "y normal to it. This is the slope's angle above the horizontal, in "
        "degrees (positive: the slope descends towards -x). Zero: the frame "
        "is the lab's.");
      prm.declare_entry(
        "Incline method",
        "rotate geometry",
        Patterns::Selection("rotate geometry|rotate gravity"),
        "How the incline is made: 'rotate geometry' turns the geometry by the "
        "angle about the origin onto the grid (a wall along the slope cuts "
        "the grid's cells); 'rotate gravity' keeps the geometry on the grid "
        "and turns gravity by minus the angle instead (the same physics, "
        "with walls along grid lines). 'Grid/Lower corner' and 'Grid/Upper "
        "corner' are always the grid's own coordinates.");
    }
    prm.leave_subsection();
  }



  template <int dim>
  void
  PhysicsParameters<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Physics");
    gravity           = get_vector<dim>(prm, "Gravity");
    gravity_ramp_time = prm.get_double("Gravity ramp time");
    incline_angle     = prm.get_double("Incline angle") * numbers::PI / 180;
    incline_method    = parse_option<InclineMethod>(
      prm.get("Incline method"),
      {{"rotate geometry", InclineMethod::rotate_geometry},
          {"rotate gravity", InclineMethod::rotate_gravity}},
      "Physics/Incline method");
    prm.leave_subsection();
  }



  template <int dim>
  Tensor<1, dim>
  PhysicsParameters<dim>::gravity_at(const double t) const
  {
    if (t >= gravity_ramp_time)
      return gravity;
    return 0.5 * (1 - std::cos(numbers::PI * t / gravity_ramp_time)) * gravity;
  }



  template struct PhysicsParameters<2>;
  template struct PhysicsParameters<3>;
} // namespace mpmcd
