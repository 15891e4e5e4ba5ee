#ifndef mpmcd_scene_parameters_h
#define mpmcd_scene_parameters_h

#include <mpmcd/material/material.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  template <int dim>
  class Shape;

  /**
   * A rigid wall: a plane through @p point with unit @p normal pointing to
   * the side where the bodies are, moving with a prescribed velocity.
   */
  template <int dim>
  struct WallParameters
  {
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
    /** "velocity" (prescribed) or "stress" (a servo holds a stress). */
    std::string control = "velocity";
    /** Compressive stress the servo holds [Pa] (force over box width). */
    double target_stress = 0;
    /** Largest speed of the servo along the normal [m/s]. */
    double max_speed = 0;
  };



  /**
   * One soft body: its initial shape, motion, density, seeding and
   * material.
   */
  template <int dim>
  struct BodyParameters
  {
    /** "disk" or "rectangle". */
    std::string shape;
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
   * Every run-time parameter of a scene. The `.prm` file is read in two
   * passes: the first finds the number of bodies and the names of the
   * walls, which decide what the second pass declares.
   */
  template <int dim>
  struct Parameters
  {
    /**
     * Declare all parameters for @p n_bodies bodies and the walls named
     * @p wall_names.
     */
    static void
    declare_parameters(ParameterHandler               &prm,
                       const unsigned int              n_bodies,
                       const std::vector<std::string> &wall_names);

    /**
     * Read all values from @p prm and check the rules that a Pattern cannot
     * express; a violated rule throws with a message naming the parameter.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /** End time. */
    double end_time;
    /** Time step. */
    double time_step;
    /** Halvings of a failed step before the run stops. */
    unsigned int max_step_halvings;
    /** Whether the step size adapts ('Time/Adaptive'). */
    bool adaptive_time_step;
    /** Smallest step of an adaptive run. */
    double minimum_time_step;
    /** Largest step of an adaptive run; 0: no bound. */
    double maximum_time_step;
    /** Growth factor of the step after an easy step. */
    double time_step_growth;
    /** Factor by which a failed step is cut. */
    double time_step_cut;
    /** Newton iterations of a step that lets the next one grow. */
    unsigned int easy_newton_iterations;
    /** Largest point displacement per step, in cell sizes; 0: none. */
    double displacement_limit;
    /** Allowed energy gain, as a fraction of the energy exchanged. */
    double energy_growth_limit;

    /** Cell size h. */
    double cell_size;
    /** Lower corner of the grid. */
    Point<dim> grid_lower;
    /** Upper corner of the grid. */
    Point<dim> grid_upper;
    /** "linear" (Q1) or "gimp" shape functions for the points. */
    std::string shape_functions;

    /** eps1 of criterion C1. */
    double displacement_tolerance;
    /** eps2 of criterion C2. */
    double energy_tolerance;
    /** Newton iterations before a step fails. */
    unsigned int max_newton_iterations;
    /** "direct" (band Cholesky or UMFPACK), "umfpack" or "cg-amg". */
    std::string linear_solver;
    /** Relative tolerance of the iterative linear solver. */
    double linear_tolerance;
    /** "every iteration", "every step" or "when needed". */
    std::string tangent_update;
    /** Relative change of a kept tangent's mass term that renews it. */
    double tangent_drift;
    /** Whether the sums over the points are exact (ExactSum). */
    bool reproducible_sums;

    /** Max-norm tolerance of the contact Gauss-Seidel. */
    double contact_tolerance;
    /** Gauss-Seidel sweeps before the contact solve gives up. */
    unsigned int max_contact_sweeps;
    /** "as needed" or "all candidates": which columns of G are computed. */
    std::string contact_compliance;
    /** "clipped", "full", "displacement" or "inelastic". */
    std::string gap_rule;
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
    /** Initial spacing of the outline markers, in cell sizes. */
    double outline_spacing;
    /** "nodes" or "points": how the outline markers move. */
    std::string outline_motion;
    /** "grid lines" or "outline": where wall contacts sit. */
    std::string wall_contacts;
    /** Coulomb coefficient between two bodies. */
    double body_friction;

    /** Gravitational acceleration (on the grid, after the incline). */
    Tensor<1, dim> gravity;
    /** Time over which gravity rises smoothly from zero (0: at once). */
    double gravity_ramp_time;

    /**
     * Gravity at time @p t: the full value after the ramp, before it
     * g (1 - cos(pi t / T)) / 2.
     */
    Tensor<1, dim>
    gravity_at(const double t) const;

    /** Incline angle in radians; the geometry was given in its frame. */
    double incline_angle;
    /** "rotate geometry" or "rotate gravity". */
    std::string incline_method;

    /** The bodies. */
    std::vector<BodyParameters<dim>> bodies;
    /** The walls. */
    std::vector<WallParameters<dim>> walls;

    /**
     * The box of a packing: the indices in #walls of its left, right,
     * bottom and top walls (empty: no box statistics).
     */
    std::vector<unsigned int> box_walls;

    /** "none", "file" or "random": where packing bodies come from. */
    std::string packing_source;
    /**
     * The directory of the parameter file: relative file names in it are
     * taken from there.
     */
    std::string input_directory = ".";
    /** The packing file ('Packing/File'). */
    std::string packing_file;
    /** The file in the output directory the final packing is written to. */
    std::string packing_output_file;
    /** Index of the wall placed on top of the packing, or invalid. */
    unsigned int packing_top_wall;
    /** Number of bodies given one by one in 'Bodies'. */
    unsigned int n_listed_bodies;

    /** Output directory. */
    std::string output_directory;
    /** Steps between field outputs; 0 for none. */
    unsigned int output_interval;
    /**
     * What a field output writes ('Output/Fields'): any of particles, grid,
     * contacts, outlines, bodies.
     */
    std::set<std::string> output_fields;
    /**
     * The file format of the point clouds ('Output/Format'): "vtu" (one
     * .vtu piece per rank, .pvtu and .pvd records) or "hdf5" (one .h5 file
     * per output written by all ranks, an .xdmf time series).
     */
    std::string output_format;
    /** Whether to print a progress line. */
    bool progress;
    /** Whether to print the timer summary. */
    bool timer_summary;

    /** Steps between checkpoints ('Checkpoint/Interval'); 0 for none. */
    unsigned int checkpoint_interval;
    /**
     * Wall-clock seconds between checkpoints ('Checkpoint/Wall time
     * interval'); 0 for none.
     */
    double checkpoint_wall_time_interval;

    /**
     * Weight of a material point relative to an empty cell in the partition
     * of the grid ('Load balance/Point weight').
     */
    unsigned int point_weight;
    /**
     * Imbalance (largest rank's weight over the mean) above which the grid
     * is repartitioned ('Load balance/Imbalance threshold'); 0 for never.
     */
    double imbalance_threshold;
    /** Steps between checks of the imbalance ('Load balance/Interval'). */
    unsigned int load_balance_interval;
  };



  /**
   * Read @p filename into @p prm (declared for the scene's bodies and
   * walls), apply the `--set Section/Name=value` overrides, and parse
   * everything into @p parameters. Every user error throws an exception
   * whose message names the file or parameter and the rule broken.
   */
  template <int dim>
  void
  read_parameters(
    const std::string                                      &filename,
    const std::vector<std::pair<std::string, std::string>> &overrides,
    ParameterHandler                                       &prm,
    Parameters<dim>                                        &parameters);

  /**
   * Set the entry at @p path ("Section/Subsection/Name") of @p prm to
   * @p value, checking it against its pattern.
   */
  void
  set_parameter(ParameterHandler  &prm,
                const std::string &path,
                const std::string &value);

  /**
   * The part of a deal.II exception's text that says what went wrong
   * (without the source location and stack trace).
   */
  std::string
  error_message(const std::exception &e);

  /**
   * A number for a message, with six significant digits.
   */
  std::string
  format_number(const double x);
} // namespace mpmcd

#endif
