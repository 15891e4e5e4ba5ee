#ifndef mpmcd_scene_parameters_contact_physics_h
#define mpmcd_scene_parameters_contact_physics_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

namespace mpmcd
{
  using namespace dealii;

  /**
   * Which columns of the contact compliance G are computed
   * ('Contact/Compliance').
   */
  enum class ComplianceColumns
  {
    /** Those of the contacts that take a force ("as needed"). */
    as_needed,
    /** Those of every candidate contact ("all candidates"). */
    all_candidates
  };



  /**
   * How the geometric gap enters the Signorini condition ('Contact/Gap
   * rule').
   */
  enum class GapRule
  {
    /** v_n >= -max(g, 0)/dt ("clipped"). */
    clipped,
    /** v_n >= -g/dt ("full"). */
    full,
    /** The trapezoidal step displacement closes at most the gap
     * ("displacement"). */
    displacement,
    /** The displacement rule after an inelastic impact ("inelastic"). */
    inelastic
  };



  /**
   * How the outline markers move ('Contact/Outline motion').
   */
  enum class OutlineMotion
  {
    /** By their body's nodal displacement ("nodes"). */
    nodes,
    /** Each with a material point ("points"). */
    points
  };



  /**
   * Where a body touches a wall ('Contact/Wall contacts').
   */
  enum class WallContacts
  {
    /** Where the wall crosses the grid lines ("grid lines"). */
    grid_lines,
    /** At the outline markers near the wall ("outline"). */
    outline,
    /**
     * At the grid lines, and at the outline's lowest marker between two
     * lines where it lies below both lines' gaps ("lines and outline").
     */
    lines_and_outline
  };



  /**
   * The parameters of the subsection 'Contact': the contact solve, the gaps
   * and the outlines.
   */
  struct ContactParameters
  {
    /**
     * Declare the subsection 'Contact' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Contact' of @p prm and check its rules.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /** Max-norm tolerance of the contact Gauss-Seidel. */
    double tolerance;
    /** Gauss-Seidel sweeps before the contact solve gives up. */
    unsigned int max_sweeps;
    /** As needed or all candidates: which columns of G are computed. */
    ComplianceColumns compliance;
    /** Clipped, full, displacement or inelastic. */
    GapRule gap_rule;
    /** Largest push-out speed of an overlap (0: no limit). */
    double overlap_recovery_speed;
    /** Gaps below this many cell sizes make a candidate contact. */
    double activation_distance;
    /**
     * Half width, in cell sizes, of the patch along the tangent over which a
     * body-body contact's gap is the smallest (0: at the node only).
     */
    double gap_patch;
    /** Wall contact points per cell along a wall ("grid lines"). */
    unsigned int wall_points_per_cell;
    /**
     * With 'Wall contacts = lines and outline': the fraction of the sagitta
     * of the outline between two grid lines that may lie inside the wall
     * ('Contact/Wall sag allowance').
     */
    double wall_sag_allowance;
    /** Initial spacing of the outline markers, in cell sizes. */
    double outline_spacing;
    /** Nodes or points: how the outline markers move. */
    OutlineMotion outline_motion;
    /** Grid lines, outline or both: where wall contacts sit. */
    WallContacts wall_contacts;
    /** Coulomb coefficient between two bodies. */
    double body_friction;
  };



  /**
   * How an incline is made ('Physics/Incline method').
   */
  enum class InclineMethod
  {
    /** Turn the geometry onto the grid ("rotate geometry"). */
    rotate_geometry,
    /** Turn gravity by minus the angle ("rotate gravity"). */
    rotate_gravity
  };



  /**
   * The parameters of the subsection 'Physics': gravity and the incline.
   */
  template <int dim>
  struct PhysicsParameters
  {
    /**
     * Declare the subsection 'Physics' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Physics' of @p prm (the incline angle converted
     * to radians).
     */
    void
    parse_parameters(ParameterHandler &prm);

    /**
     * Gravity at time @p t: the full value after the ramp, before it
     * g (1 - cos(pi t / T)) / 2.
     */
    Tensor<1, dim>
    gravity_at(const double t) const;

    /** Gravitational acceleration (on the grid, after the incline). */
    Tensor<1, dim> gravity;
    /** Time over which gravity rises smoothly from zero (0: at once). */
    double gravity_ramp_time;
    /** Incline angle in radians; the geometry was given in its frame. */
    double incline_angle;
    /** Rotate geometry or rotate gravity. */
    InclineMethod incline_method;
  };
} // namespace mpmcd

#endif
