#include <mpmcd/body/shape.h>
#include <mpmcd/scene/packing.h>
#include <mpmcd/scene/parameters.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace mpmcd
{
  namespace
  {
    /**
     * A pattern for a list of exactly dim numbers.
     */
    template <int dim>
    Patterns::List
    vector_pattern()
    {
      return Patterns::List(Patterns::Double(), dim, dim, ",");
    }

    template <int dim>
    Tensor<1, dim>
    get_vector(ParameterHandler &prm, const std::string &name)
    {
      const std::vector<double> values = Utilities::string_to_double(
        Utilities::split_string_list(prm.get(name), ','));
      Tensor<1, dim> t;
      for (unsigned int d = 0; d < dim; ++d)
        t[d] = values[d];
      return t;
    }

    template <int dim>
    std::string
    unit_vector(const unsigned int k)
    {
      std::string s;
      for (unsigned int d = 0; d < dim; ++d)
        s += (d == 0 ? "" : ", ") + std::string(d == k ? "1" : "0");
      return s;
    }

    template <int dim>
    std::string
    constant_vector(const std::string &value)
    {
      std::string s = value;
      for (unsigned int d = 1; d < dim; ++d)
        s += ", " + value;
      return s;
    }

    template <int dim>
    std::string
    zero_vector()
    {
      return constant_vector<dim>("0");
    }

    void
    require(const bool condition, const std::string &message)
    {
      AssertThrow(condition, ExcMessage(message));
    }



    /**
     * Declare the entries of one body in the current subsection: its shape
     * (if @p with_shape), motion, density, seeding, material and whether it
     * is rigid.
     */
    template <int dim>
    void
    declare_body_entries(ParameterHandler &prm, const bool with_shape)
    {
      if (with_shape)
        {
          prm.declare_entry("Shape",
                            "disk",
                            Patterns::Selection("disk|rectangle"),
                            "Initial shape of the body.");
          prm.declare_entry("Center",
                            zero_vector<dim>(),
                            vector_pattern<dim>(),
                            "Centre of a disk [m].");
          prm.declare_entry("Radius",
                            "5e-4",
                            Patterns::Double(),
                            "Radius of a disk [m]; must be positive.");
          prm.declare_entry("Lower corner",
                            zero_vector<dim>(),
                            vector_pattern<dim>(),
                            "Lower corner of a rectangle [m].");
          prm.declare_entry("Upper corner",
                            zero_vector<dim>(),
                            vector_pattern<dim>(),
                            "Upper corner of a rectangle [m].");
        }
      prm.declare_entry("Velocity",
                        zero_vector<dim>(),
                        vector_pattern<dim>(),
                        "Initial velocity [m/s].");
      prm.declare_entry("Density",
                        "990",
                        Patterns::Double(),
                        "Mass density [kg/m^3]; must be positive.");
      prm.declare_entry("Points per cell",
                        "2",
                        Patterns::Integer(1, 8),
                        "Material points per cell and direction (2 gives "
                        "the paper's 2x2 per cell).");
      prm.declare_entry("Material",
                        "linear elastic",
                        Patterns::Selection(MaterialFactory<dim>::names()),
                        "Constitutive law of the body, set in its "
                        "subsection of the same name. " +
                          MaterialFactory<dim>::descriptions());
      MaterialFactory<dim>::declare_parameters(prm);
      prm.declare_entry("Angular velocity",
                        "0",
                        Patterns::Double(),
                        "Initial angular velocity about the body's centre "
                        "of mass [rad/s] (2D), added to 'Velocity'.");
      prm.declare_entry(
        "Rigid",
        "false",
        Patterns::Bool(),
        "Whether the body moves as a rigid body: three degrees of freedom in "
        "2D (the paper's limit of frozen internal degrees of freedom, plain "
        "Contact Dynamics), through the same contact solver; its material "
        "is not used. Its points carry its mass and give the contact "
        "normals.");
    }



    /**
     * Parse the entries of one body (declared by declare_body_entries) from
     * the current subsection @p section of @p prm into @p body, with its
     * shape if @p with_shape.
     */
    template <int dim>
    void
    parse_body_entries(ParameterHandler    &prm,
                       const std::string   &section,
                       const bool           with_shape,
                       BodyParameters<dim> &body)
    {
      if (with_shape)
        {
          body.shape  = prm.get("Shape");
          body.center = Point<dim>(get_vector<dim>(prm, "Center"));
          body.radius = prm.get_double("Radius");
          body.lower  = Point<dim>(get_vector<dim>(prm, "Lower corner"));
          body.upper  = Point<dim>(get_vector<dim>(prm, "Upper corner"));
        }
      body.velocity             = get_vector<dim>(prm, "Velocity");
      body.density              = prm.get_double("Density");
      body.points_per_direction = prm.get_integer("Points per cell");
      body.material_name        = prm.get("Material");
      body.rigid                = prm.get_bool("Rigid");
      body.angular_velocity     = prm.get_double("Angular velocity");
      try
        {
          body.material = MaterialFactory<dim>::create(body.material_name, prm);
        }
      catch (const std::exception &e)
        {
          require(false,
                  "In subsection '" + section +
                    MaterialFactory<dim>::subsection_name(body.material_name) +
                    "': " + error_message(e));
        }
      require(body.density > 0,
              "Parameter '" + section + "Density' must be positive.");
      if (!with_shape)
        return;
      if (body.shape == "disk")
        require(body.radius > 0,
                "Parameter '" + section + "Radius' must be positive.");
      else
        for (unsigned int d = 0; d < dim; ++d)
          require(body.upper[d] > body.lower[d],
                  "Parameters '" + section + "Upper corner' and '" + section +
                    "Lower corner': the rectangle must have positive "
                    "extent in every coordinate.");
    }
  } // namespace



  template <int dim>
  void
  Parameters<dim>::declare_parameters(
    ParameterHandler               &prm,
    const unsigned int              n_bodies,
    const std::vector<std::string> &wall_names)
  {
    prm.enter_subsection("Time");
    {
      prm.declare_entry("End time",
                        "1e-4",
                        Patterns::Double(),
                        "Simulated time at which the run stops [s].");
      prm.declare_entry("Time step",
                        "1e-7",
                        Patterns::Double(),
                        "Time step dt [s]; must be positive. The scheme is "
                        "implicit (trapezoidal rule), so dt may exceed the "
                        "elastic limit h/c.");
      prm.declare_entry(
        "Max step halvings",
        "0",
        Patterns::Integer(0, 20),
        "A step whose solve fails numerically (Newton does not converge, "
        "an increment inverts a point or moves one by more than a cell) is "
        "redone as two steps of half the size, recursively up to this many "
        "times (column 'substeps' of statistics.csv); 0: the run stops at "
        "the first failure with its message.");
      prm.declare_entry(
        "Adaptive",
        "false",
        Patterns::Bool(),
        "Let the step size follow the solver. 'Time step' is then the first "
        "step; a step that converges in at most 'Easy Newton iterations' "
        "makes the next one 'Growth factor' larger (up to 'Maximum time "
        "step'); a step that fails (Newton, the contact solve, an inverted "
        "point, see 'Max step halvings') is cut by 'Cut factor' and redone, "
        "down to 'Minimum time step', each cut written to the screen and "
        "counted in column 'time_step_cuts'. With 'Displacement limit' > 0 "
        "the limit also decides the size. The last step ends at 'End time'. "
        "Replaces 'Max step halvings'.");
      prm.declare_entry("Minimum time step",
                        "1e-12",
                        Patterns::Double(0),
                        "With 'Adaptive': a step that would have to be cut "
                        "below this size stops the run with the failure's "
                        "message [s].");
      prm.declare_entry("Maximum time step",
                        "0",
                        Patterns::Double(0),
                        "With 'Adaptive': the largest step [s]; 0: no bound.");
      prm.declare_entry("Growth factor",
                        "1.25",
                        Patterns::Double(1),
                        "With 'Adaptive': factor (>= 1) by which the step "
                        "grows after an easy step.");
      prm.declare_entry("Cut factor",
                        "0.5",
                        Patterns::Double(0, 1),
                        "With 'Adaptive': factor (0 < f < 1) by which a failed "
                        "step is cut before it is redone.");
      prm.declare_entry("Easy Newton iterations",
                        "4",
                        Patterns::Integer(1),
                        "With 'Adaptive': a step converged in at most this "
                        "many Newton iterations lets the next one grow.");
      prm.declare_entry(
        "Energy growth limit",
        "0.25",
        Patterns::Double(0),
        "The kinetic plus strain energy of the bodies may exceed their "
        "initial energy plus the work done on them (by walls and gravity) "
        "by at most this fraction of the energy exchanged (the initial "
        "energy plus the sum of |work| of every step); above it the run "
        "stops: a scheme that makes energy is giving garbage (a step much "
        "longer than an impact). Column energy_excess; the 30-disk "
        "compaction at dt = 1 us stays below 0.15. 0: no check.");
      prm.declare_entry(
        "Displacement limit",
        "0",
        Patterns::Double(0),
        "With 'Adaptive': the accuracy tolerance, the largest displacement "
        "of a material point in one step as a fraction of 'Grid/Cell size'. "
        "A step above it is redone smaller (scaled to 0.9 of the limit), "
        "and the next step is sized to stay below it; 0: no limit, the "
        "size follows the solver alone.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Grid");
    {
      prm.declare_entry("Cell size",
                        "2.5e-5",
                        Patterns::Double(),
                        "Size h of the square cells of the background grid "
                        "[m]; must be positive. With 2x2 points per cell the "
                        "resolution is xi = h / (2 R).");
      prm.declare_entry("Lower corner",
                        zero_vector<dim>(),
                        vector_pattern<dim>(),
                        "Lower corner of the background grid [m].");
      prm.declare_entry("Upper corner",
                        constant_vector<dim>("1e-3"),
                        vector_pattern<dim>(),
                        "Upper corner of the background grid [m]; moved up "
                        "to a whole number of cells.");
      prm.declare_entry(
        "Shape functions",
        "linear",
        Patterns::Selection("linear|gimp"),
        "How material points see the grid: 'linear', the Q1 functions of "
        "the cell a point is in (the paper's MPM); 'gimp', the Q1 functions "
        "averaged over the point's square domain (uGIMP, half width "
        "h/(2 n) for n points per cell and direction), which reach 3 nodes "
        "per direction and do not jump when a point crosses a grid line "
        "(it removes the force jumps of the cell-crossing error; near a "
        "wall that cuts a point's domain it is measured 6-7% too soft, see "
        "doc/design.md).");
    }
    prm.leave_subsection();

    prm.enter_subsection("Solver");
    {
      prm.declare_entry(
        "Displacement tolerance",
        "0.1",
        Patterns::Double(0),
        "eps1 of the Newton criterion C1: ||du_k|| / max_j ||du_j|| < eps1, "
        "with the Euclidean (not squared) norm over all nodal displacement "
        "increments of the step.");
      prm.declare_entry(
        "Energy tolerance",
        "1e-3",
        Patterns::Double(0),
        "eps2 of the Newton criterion C2: |du_k . R_k| / |du_1 . R_1| < eps2, "
        "R the residual including the contact forces.");
      prm.declare_entry("Max Newton iterations",
                        "30",
                        Patterns::Integer(1),
                        "Newton iterations after which a step fails with an "
                        "error.");
      prm.declare_entry(
        "Linear solver",
        "direct",
        Patterns::Selection("direct|umfpack|cg-amg"),
        "Solver for each body's tangent system, on the rank that owns the "
        "body: 'direct' (a factorisation, reused for the contact compliance's "
        "solves: band Cholesky in the grid's node order where the band is "
        "narrow and the tangent positive definite, UMFPACK sparse LU "
        "otherwise), 'umfpack' (always UMFPACK) or 'cg-amg' (conjugate "
        "gradients with Trilinos ML algebraic multigrid).");
      prm.declare_entry(
        "Tangent update",
        "every iteration",
        Patterns::Selection("every iteration|every step|when needed"),
        "When each body's tangent is assembled and factorised: 'every "
        "iteration' (Newton's method, quadratic convergence), 'every step' "
        "(at the first iteration of a step, kept over its Newton iterations: "
        "a modified Newton method) or 'when needed' (kept over the steps "
        "while the body covers the same nodes and the time step does not "
        "change, and its mass term has not drifted by more than 'Tangent "
        "drift'; a tangent kept from an earlier step is renewed at the third "
        "Newton iteration of a step, every tangent at each iteration from "
        "the fourth on, and every tangent in the step after a checkpoint so "
        "that a restart repeats the run). With small time steps the tangent is dominated by "
        "the mass term 4/dt^2 M and barely changes: 'when needed' then saves "
        "most factorisations and contact compliances at the cost of a "
        "linear instead of a quadratic convergence of Newton's method. The "
        "converged step meets the same tolerances in each case.");
      prm.declare_entry(
        "Tangent drift",
        "0.005",
        Patterns::Double(0),
        "With 'Tangent update = when needed': a kept tangent is renewed "
        "when its mass term 4/dt^2 M has changed (the points moved) by more "
        "than this fraction of its diagonal at some node (the solves with it "
        "are then those of a tangent off by at most this fraction, which "
        "Newton's iterations correct).");
      prm.declare_entry(
        "Reproducible sums",
        "false",
        Patterns::Bool(),
        "Whether the sums over the material points (the transfer to the "
        "grid, the internal forces, the tangents, the statistics) are exact: "
        "each term rounded to a multiple of 2^-96 of the largest and added "
        "as an integer, so that the result does not depend on the order of "
        "the points or on how they are split over the ranks. A run then "
        "gives the same bits on any number of ranks, with or without a "
        "repartition, and across a restart on another rank count. With "
        "'false', floating-point sums, whose round-off differs between rank "
        "counts (agreement to about 1e-12 after a few steps, less in small "
        "quantities such as spins). Measured on the 30-disk compaction at "
        "the paper's settings: 1.21 times the time per step with 'Tangent "
        "update = when needed', 1.56 times with 'every iteration' "
        "(doc/benchmarks.md, 'reproducible').");
      prm.declare_entry("Linear solver tolerance",
                        "1e-12",
                        Patterns::Double(0),
                        "Relative residual tolerance of 'cg-amg'.");
    }
    prm.leave_subsection();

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
        Patterns::Selection("grid lines|outline"),
        "Where a body touches a wall: 'outline' at each outline marker near "
        "the wall (gap: the marker's distance to the plane; velocity: the "
        "body's, interpolated at the marker); 'grid lines' where the wall "
        "crosses the grid lines most perpendicular to it (gap: along the "
        "normal to the outline; velocity interpolated between the nodes on "
        "either side of the wall).");
      prm.declare_entry("Friction coefficient",
                        "0",
                        Patterns::Double(0),
                        "Coulomb friction coefficient between two bodies "
                        "(each wall has its own, in its subsection of "
                        "'Walls'). Zero skips all friction work.");
    }
    prm.leave_subsection();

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

    prm.enter_subsection("Bodies");
    {
      prm.declare_entry("Number of bodies",
                        "1",
                        Patterns::Integer(0),
                        "Number of bodies given one by one; each has a "
                        "subsection 'Body k', k = 0, 1, ... Bodies of a "
                        "'Packing' follow them.");
      for (unsigned int b = 0; b < n_bodies; ++b)
        {
          prm.enter_subsection("Body " + std::to_string(b));
          declare_body_entries<dim>(prm, true);
          prm.leave_subsection();
        }
    }
    prm.leave_subsection();

    prm.enter_subsection("Walls");
    {
      prm.declare_entry("Names",
                        "",
                        Patterns::List(Patterns::Anything()),
                        "Comma-separated names of the rigid walls; each has a "
                        "subsection of its name. Statistics columns are "
                        "named wall_<name>_fx and so on.");
      for (const auto &name : wall_names)
        {
          prm.enter_subsection(name);
          prm.declare_entry("Point",
                            zero_vector<dim>(),
                            vector_pattern<dim>(),
                            "A point on the wall's plane at t = 0 [m].");
          prm.declare_entry("Normal",
                            unit_vector<dim>(dim - 1),
                            vector_pattern<dim>(),
                            "Normal of the plane, pointing to the side of the "
                            "bodies; normalised on input.");
          prm.declare_entry("Velocity",
                            zero_vector<dim>(),
                            vector_pattern<dim>(),
                            "Prescribed velocity of the wall [m/s].");
          prm.declare_entry("Friction coefficient",
                            "0",
                            Patterns::Double(0),
                            "Coulomb friction coefficient between the wall "
                            "and the bodies.");
          prm.declare_entry(
            "Control",
            "velocity",
            Patterns::Selection("velocity|stress"),
            "How the wall moves: 'velocity', with its prescribed 'Velocity'; "
            "'stress', along its normal by a servo that holds the "
            "compressive stress 'Target stress' (normal force over the "
            "width of the box, 'Box/Walls'): its speed is 'Maximum speed' "
            "times (target - measured)/target, clipped to +-'Maximum "
            "speed', set after every step from that step's force.");
          prm.declare_entry("Target stress",
                            "0",
                            Patterns::Double(0),
                            "The compressive stress a stress-controlled wall "
                            "holds [Pa].");
          prm.declare_entry("Maximum speed",
                            "1",
                            Patterns::Double(0),
                            "Largest speed of a stress-controlled wall "
                            "[m/s].");
          prm.leave_subsection();
        }
    }
    prm.leave_subsection();

    prm.enter_subsection("Box");
    {
      prm.declare_entry(
        "Walls",
        "",
        Patterns::List(Patterns::Anything(), 0, 4),
        "The walls of a rectangular box, in the order left, right, bottom, "
        "top (names from 'Walls/Names'), or empty. With a box, "
        "statistics.csv has box_height, vertical_strain (ln(h0/h)), "
        "top_stress (top wall force over the box width), packing_fraction "
        "(solid volume over box area) and overlap_area over the box area.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Packing");
    {
      prm.declare_entry(
        "Source",
        "none",
        Patterns::Selection("none|file|random"),
        "Disks added to the bodies of 'Bodies': 'none'; 'file', one disk a "
        "line 'x y r' from 'File' (lines starting with # are comments); "
        "'random', 'Number of disks' placed at random without overlap in "
        "the box from 'Box lower corner' to 'Box upper corner'. Every disk "
        "takes the entries of the subsection 'Grains'.");
      prm.declare_entry("File",
                        "",
                        Patterns::Anything(),
                        "The packing file (Source = file); a relative path "
                        "is taken from the directory of the parameter file.");
      prm.declare_entry("Number of disks",
                        "30",
                        Patterns::Integer(1),
                        "Number of disks (Source = random).");
      prm.declare_entry("Mean radius",
                        "5e-4",
                        Patterns::Double(0),
                        "Mean radius of the disks [m] (Source = random).");
      prm.declare_entry("Polydispersity",
                        "0.1",
                        Patterns::Double(0, 0.99),
                        "Radii uniform in [r(1-p), r(1+p)] (Source = random).");
      prm.declare_entry("Box lower corner",
                        zero_vector<dim>(),
                        vector_pattern<dim>(),
                        "Lower corner of the box the random disks are placed "
                        "in [m].");
      prm.declare_entry("Box upper corner",
                        constant_vector<dim>("1e-2"),
                        vector_pattern<dim>(),
                        "Upper corner of the box the random disks are placed "
                        "in [m].");
      prm.declare_entry("Minimum gap",
                        "0",
                        Patterns::Double(0),
                        "Least distance between two random disks and from a "
                        "disk to the box [m].");
      prm.declare_entry("Seed",
                        "1",
                        Patterns::Integer(0),
                        "Seed of the random placement: the same seed gives "
                        "the same packing on every machine.");
      prm.declare_entry("Top wall",
                        "",
                        Patterns::Anything(),
                        "Name of a wall that is moved along its normal, "
                        "before the run, until it touches the packing (the "
                        "box height h0 of a prepared packing); empty: none.");
      prm.declare_entry(
        "Write file",
        "",
        Patterns::Anything(),
        "File name, in the output directory, that the packing at the end of "
        "the run is written to (one disk a line 'x y r': the centroid of "
        "each body's outline and the radius of a disk of its area), to be "
        "read by another scene with Source = file; empty: none.");
      prm.enter_subsection("Grains");
      declare_body_entries<dim>(prm, false);
      prm.leave_subsection();
    }
    prm.leave_subsection();

    prm.enter_subsection("Output");
    {
      prm.declare_entry("Directory",
                        "output",
                        Patterns::Anything(),
                        "Directory for statistics.csv, parameters.prm and "
                        "the ParaView files; created if missing.");
      prm.declare_entry("Interval",
                        "100",
                        Patterns::Integer(0),
                        "Steps between field outputs (ParaView files); 0 "
                        "for none.");
      prm.declare_entry(
        "Format",
        "vtu",
        Patterns::Selection("vtu|hdf5"),
        "File format of the particle, grid and contact point clouds. vtu: "
        "every rank writes its piece NAME-NNNNN.RANK.vtu, rank 0 the "
        "NAME-NNNNN.pvtu record and the time series NAME.pvd. hdf5: all "
        "ranks write one file NAME-NNNNN.h5 per output together (parallel "
        "HDF5), and NAME.xdmf lists every output so far with its time "
        "(open it in ParaView with the XDMF reader); the stress goes out "
        "as its components stress_xx, stress_xy, ...; an output without "
        "contacts adds no contacts file. NAME is particles, grid or "
        "contacts. The body outlines are small and written by rank "
        "0 as outlines-NNNNN.vtu with outlines.pvd in both formats.");
      prm.declare_entry(
        "Fields",
        "particles, grid, contacts, outlines, bodies",
        Patterns::MultipleSelection("particles|grid|contacts|outlines|bodies"),
        "What each field output (every 'Interval' steps) writes: particles "
        "(the material points and their fields), grid (each body's nodes: "
        "mass, velocity, contact force and status), contacts (the step's "
        "contact points and forces), outlines (each body's outline), "
        "bodies (the table bodies-NNNNN.csv, with several bodies). Leave "
        "out what is not needed: each costs time and disk at every output.");
      prm.declare_entry("Progress",
                        "true",
                        Patterns::Bool(),
                        "Print a one-line progress report while running.");
      prm.declare_entry("Timer summary",
                        "true",
                        Patterns::Bool(),
                        "Print the TimerOutput summary at the end.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Checkpoint");
    {
      prm.declare_entry(
        "Interval",
        "0",
        Patterns::Integer(0),
        "Steps between checkpoints; 0 for none. A checkpoint is the file "
        "checkpoint.bin in 'Output/Directory': everything a run needs to "
        "continue (the material points with all their properties, outlines, "
        "rigid bodies, walls, contact forces for the warm start, time-step "
        "control, energy balance, statistics and output history). It is "
        "written completely to checkpoint.bin.new before it replaces the "
        "last one, so that a crash while writing loses nothing. Continue a "
        "run with 'mpmcd FILE.prm --resume DIR'; only 'Time/End time', "
        "'Output/...' and 'Checkpoint/...' may differ from the run that "
        "wrote it, on any number of ranks.");
      prm.declare_entry("Wall time interval",
                        "0",
                        Patterns::Double(0),
                        "Wall-clock seconds between checkpoints; 0 for none. "
                        "With 'Interval' as well, whichever comes first.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Load balance");
    {
      prm.declare_entry(
        "Imbalance threshold",
        "1.1",
        Patterns::Double(0),
        "On several ranks, the grid's cells are partitioned by weight: an "
        "empty cell weighs 1, each material point in it 'Point weight'. "
        "The partition is made once the points are seeded and remade "
        "whenever the largest rank's weight exceeds this multiple of the "
        "mean (checked every 'Interval' steps); the material points travel "
        "with their cells. 0 keeps the partition of the cells alone, made "
        "once at the start (every cell weighs the same). The partition "
        "changes the order of sums over the ranks only (round-off).");
      prm.declare_entry("Point weight",
                        "100",
                        Patterns::Integer(0),
                        "Weight of a material point relative to an empty "
                        "cell; the cost of a step follows the points.");
      prm.declare_entry("Interval",
                        "10",
                        Patterns::Integer(1),
                        "Steps between checks of the imbalance.");
    }
    prm.leave_subsection();
  }



  template <int dim>
  std::unique_ptr<Shape<dim>>
  BodyParameters<dim>::create_shape() const
  {
    if (shape == "disk")
      return std::make_unique<Disk<dim>>(center, radius);
    auto rectangle = std::make_unique<Rectangle<dim>>(lower, upper);
    if (rotation == 0)
      return rectangle;
    return std::make_unique<RotatedShape<dim>>(std::move(rectangle), rotation);
  }



  template <int dim>
  Tensor<1, dim>
  Parameters<dim>::gravity_at(const double t) const
  {
    if (t >= gravity_ramp_time)
      return gravity;
    return 0.5 * (1 - std::cos(numbers::PI * t / gravity_ramp_time)) * gravity;
  }



  template <int dim>
  void
  Parameters<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Time");
    end_time                         = prm.get_double("End time");
    time_step                        = prm.get_double("Time step");
    max_step_halvings                = prm.get_integer("Max step halvings");
    const std::string time_step_text = prm.get("Time step");
    adaptive_time_step               = prm.get_bool("Adaptive");
    minimum_time_step                = prm.get_double("Minimum time step");
    maximum_time_step                = prm.get_double("Maximum time step");
    time_step_growth                 = prm.get_double("Growth factor");
    time_step_cut                    = prm.get_double("Cut factor");
    easy_newton_iterations = prm.get_integer("Easy Newton iterations");
    displacement_limit     = prm.get_double("Displacement limit");
    energy_growth_limit    = prm.get_double("Energy growth limit");
    prm.leave_subsection();
    require(time_step > 0,
            "Parameter 'Time/Time step' must be positive, but is " +
              time_step_text + ".");
    if (adaptive_time_step)
      {
        require(minimum_time_step > 0 && minimum_time_step <= time_step,
                "Parameter 'Time/Minimum time step' must be positive and at "
                "most 'Time/Time step' (" +
                  time_step_text + ").");
        require(maximum_time_step == 0 || maximum_time_step >= time_step,
                "Parameter 'Time/Maximum time step' must be 0 (no bound) or "
                "at least 'Time/Time step' (" +
                  time_step_text + ").");
        require(time_step_cut > 0 && time_step_cut < 1,
                "Parameter 'Time/Cut factor' must lie strictly between 0 "
                "and 1.");
      }
    require(end_time >= 0, "Parameter 'Time/End time' must not be negative.");

    prm.enter_subsection("Grid");
    cell_size                        = prm.get_double("Cell size");
    const std::string cell_size_text = prm.get("Cell size");
    grid_lower      = Point<dim>(get_vector<dim>(prm, "Lower corner"));
    grid_upper      = Point<dim>(get_vector<dim>(prm, "Upper corner"));
    shape_functions = prm.get("Shape functions");
    prm.leave_subsection();
    require(cell_size > 0,
            "Parameter 'Grid/Cell size' must be positive, but is " +
              cell_size_text + ".");
    for (unsigned int d = 0; d < dim; ++d)
      require(grid_upper[d] > grid_lower[d],
              "Parameters 'Grid/Upper corner' and 'Grid/Lower corner': the "
              "upper corner must lie above the lower one in every "
              "coordinate.");

    prm.enter_subsection("Solver");
    displacement_tolerance = prm.get_double("Displacement tolerance");
    energy_tolerance       = prm.get_double("Energy tolerance");
    max_newton_iterations  = prm.get_integer("Max Newton iterations");
    linear_solver          = prm.get("Linear solver");
    linear_tolerance       = prm.get_double("Linear solver tolerance");
    tangent_update         = prm.get("Tangent update");
    tangent_drift          = prm.get_double("Tangent drift");
    reproducible_sums      = prm.get_bool("Reproducible sums");
    prm.leave_subsection();

    prm.enter_subsection("Contact");
    contact_tolerance      = prm.get_double("Tolerance");
    max_contact_sweeps     = prm.get_integer("Max sweeps");
    contact_compliance     = prm.get("Compliance");
    gap_rule               = prm.get("Gap rule");
    overlap_recovery_speed = prm.get_double("Overlap recovery speed");
    activation_distance    = prm.get_double("Activation distance");
    gap_patch              = prm.get_double("Gap patch");
    body_friction          = prm.get_double("Friction coefficient");
    wall_contacts          = prm.get("Wall contacts");
    outline_spacing        = prm.get_double("Outline spacing");
    outline_motion         = prm.get("Outline motion");
    wall_points_per_cell   = prm.get_integer("Wall points per cell");
    prm.leave_subsection();
    require(outline_spacing > 0,
            "Parameter 'Contact/Outline spacing' must be positive.");

    prm.enter_subsection("Physics");
    gravity           = get_vector<dim>(prm, "Gravity");
    gravity_ramp_time = prm.get_double("Gravity ramp time");
    incline_angle     = prm.get_double("Incline angle") * numbers::PI / 180;
    incline_method    = prm.get("Incline method");
    prm.leave_subsection();

    prm.enter_subsection("Bodies");
    const unsigned int n_bodies = prm.get_integer("Number of bodies");
    bodies.resize(n_bodies);
    for (unsigned int b = 0; b < n_bodies; ++b)
      {
        const std::string section = "Bodies/Body " + std::to_string(b) + "/";
        prm.enter_subsection("Body " + std::to_string(b));
        try
          {
            parse_body_entries(prm, section, true, bodies[b]);
          }
        catch (...)
          {
            prm.leave_subsection();
            prm.leave_subsection();
            throw;
          }
        prm.leave_subsection();
      }
    prm.leave_subsection();

    prm.enter_subsection("Walls");
    const std::vector<std::string> names =
      Utilities::split_string_list(prm.get("Names"), ',');
    walls.clear();
    for (const auto &name : names)
      {
        prm.enter_subsection(name);
        WallParameters<dim> wall;
        wall.name          = name;
        wall.point         = Point<dim>(get_vector<dim>(prm, "Point"));
        wall.normal        = get_vector<dim>(prm, "Normal");
        wall.velocity      = get_vector<dim>(prm, "Velocity");
        wall.friction      = prm.get_double("Friction coefficient");
        wall.control       = prm.get("Control");
        wall.target_stress = prm.get_double("Target stress");
        wall.max_speed     = prm.get_double("Maximum speed");
        prm.leave_subsection();
        if (wall.control == "stress")
          require(wall.target_stress > 0 && wall.max_speed > 0,
                  "Parameters 'Walls/" + name + "/Target stress' and 'Walls/" +
                    name +
                    "/Maximum speed': a stress-controlled wall needs both "
                    "positive.");
        require(wall.normal.norm() > 0,
                "Parameter 'Walls/" + name +
                  "/Normal' must be a non-zero vector.");
        wall.normal /= wall.normal.norm();
        walls.push_back(wall);
      }
    prm.leave_subsection();

    const auto wall_index = [&](const std::string &name,
                                const std::string &parameter) {
      for (unsigned int w = 0; w < walls.size(); ++w)
        if (walls[w].name == name)
          return w;
      require(false,
              "Parameter '" + parameter + "': there is no wall named '" + name +
                "' in 'Walls/Names'.");
      return numbers::invalid_unsigned_int;
    };

    prm.enter_subsection("Box");
    const std::vector<std::string> box_names =
      Utilities::split_string_list(prm.get("Walls"), ',');
    prm.leave_subsection();
    require(box_names.empty() || box_names.size() == 4,
            "Parameter 'Box/Walls' must name four walls (left, right, bottom, "
            "top) or none.");
    box_walls.clear();
    for (const auto &name : box_names)
      box_walls.push_back(wall_index(name, "Box/Walls"));
    for (const auto &wall : walls)
      require(wall.control != "stress" || !box_walls.empty(),
              "Parameter 'Walls/" + wall.name +
                "/Control' = stress needs the box ('Box/Walls') whose width "
                "turns the wall's force into a stress.");

    n_listed_bodies = bodies.size();
    prm.enter_subsection("Packing");
    packing_source                   = prm.get("Source");
    packing_file                     = prm.get("File");
    packing_output_file              = prm.get("Write file");
    const std::string       top_wall = prm.get("Top wall");
    std::vector<PackedDisk> disks;
    if (packing_source == "file")
      {
        require(!packing_file.empty(),
                "Parameter 'Packing/File' must name a file when "
                "'Packing/Source' = file.");
        if (!packing_file.empty() && packing_file[0] != '/')
          packing_file = input_directory + "/" + packing_file;
        try
          {
            disks = read_packing(packing_file);
          }
        catch (const std::exception &e)
          {
            prm.leave_subsection();
            require(false, "Parameter 'Packing/File': " + error_message(e));
          }
      }
    else if (packing_source == "random")
      {
        PackingParameters random;
        random.n_disks             = prm.get_integer("Number of disks");
        random.mean_radius         = prm.get_double("Mean radius");
        random.polydispersity      = prm.get_double("Polydispersity");
        const Tensor<1, dim> lower = get_vector<dim>(prm, "Box lower corner");
        const Tensor<1, dim> upper = get_vector<dim>(prm, "Box upper corner");
        random.lower               = Point<2>(lower[0], lower[1]);
        random.upper               = Point<2>(upper[0], upper[1]);
        random.minimum_gap         = prm.get_double("Minimum gap");
        random.seed                = prm.get_integer("Seed");
        try
          {
            disks = generate_random_packing(random);
          }
        catch (const std::exception &e)
          {
            prm.leave_subsection();
            require(false, "In subsection 'Packing': " + error_message(e));
          }
      }
    if (!disks.empty())
      {
        BodyParameters<dim> grain;
        prm.enter_subsection("Grains");
        try
          {
            parse_body_entries(prm, "Packing/Grains/", false, grain);
          }
        catch (...)
          {
            prm.leave_subsection();
            prm.leave_subsection();
            throw;
          }
        prm.leave_subsection();
        grain.shape = "disk";
        for (const auto &disk : disks)
          {
            BodyParameters<dim> body = grain;
            for (unsigned int d = 0; d < 2; ++d)
              body.center[d] = disk.center[d];
            body.radius = disk.radius;
            bodies.push_back(body);
          }
      }
    prm.leave_subsection();
    require(!bodies.empty(),
            "The scene has no bodies: set 'Bodies/Number of bodies' to at "
            "least 1 or give a packing ('Packing/Source').");

    // A wall moved onto the packing: along its normal until it touches.
    packing_top_wall = numbers::invalid_unsigned_int;
    if (!top_wall.empty())
      {
        packing_top_wall = wall_index(top_wall, "Packing/Top wall");
        require(!disks.empty(),
                "Parameter 'Packing/Top wall' needs a packing "
                "('Packing/Source').");
        WallParameters<dim> &wall  = walls[packing_top_wall];
        double               shift = std::numeric_limits<double>::max();
        for (unsigned int b = n_listed_bodies; b < bodies.size(); ++b)
          shift = std::min(shift,
                           (bodies[b].center - wall.point) * wall.normal -
                             bodies[b].radius);
        wall.point += shift * wall.normal;
      }

    // The incline: the geometry was given in the incline's frame.
    if (incline_angle != 0)
      {
        if (incline_method == "rotate geometry")
          {
            for (auto &body : bodies)
              {
                body.center =
                  Point<dim>(rotate_about_z(body.center, incline_angle));
                body.velocity = rotate_about_z(body.velocity, incline_angle);
                body.rotation = incline_angle;
              }
            for (auto &wall : walls)
              {
                wall.point =
                  Point<dim>(rotate_about_z(wall.point, incline_angle));
                wall.normal   = rotate_about_z(wall.normal, incline_angle);
                wall.velocity = rotate_about_z(wall.velocity, incline_angle);
              }
          }
        else
          gravity = rotate_about_z(gravity, -incline_angle);
      }

    prm.enter_subsection("Output");
    output_directory = prm.get("Directory");
    output_interval  = prm.get_integer("Interval");
    for (const auto &field : Utilities::split_string_list(prm.get("Fields")))
      output_fields.insert(field);
    output_format = prm.get("Format");
    progress      = prm.get_bool("Progress");
    timer_summary = prm.get_bool("Timer summary");
    prm.leave_subsection();

    prm.enter_subsection("Checkpoint");
    checkpoint_interval           = prm.get_integer("Interval");
    checkpoint_wall_time_interval = prm.get_double("Wall time interval");
    prm.leave_subsection();

    prm.enter_subsection("Load balance");
    imbalance_threshold   = prm.get_double("Imbalance threshold");
    point_weight          = prm.get_integer("Point weight");
    load_balance_interval = prm.get_integer("Interval");
    prm.leave_subsection();
    require(imbalance_threshold == 0 || imbalance_threshold >= 1,
            "Parameter 'Load balance/Imbalance threshold' must be 0 (never "
            "repartition) or at least 1 (the largest rank's weight over the "
            "mean), not " +
              format_number(imbalance_threshold) + ".");
    require(!output_directory.empty(),
            "Parameter 'Output/Directory' must not be empty.");
  }



  void
  set_parameter(ParameterHandler  &prm,
                const std::string &path,
                const std::string &value)
  {
    const std::vector<std::string> parts =
      Utilities::split_string_list(path, '/');
    AssertThrow(parts.size() >= 1 && !parts.back().empty(),
                ExcMessage("--set '" + path +
                           "': expected Section/Parameter=value."));
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.enter_subsection(parts[i]);
    try
      {
        prm.set(parts.back(), value);
      }
    catch (const std::exception &e)
      {
        for (unsigned int i = 0; i + 1 < parts.size(); ++i)
          prm.leave_subsection();
        AssertThrow(false,
                    ExcMessage("--set '" + path + "=" + value +
                               "': " + error_message(e)));
      }
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.leave_subsection();
  }



  std::string
  error_message(const std::exception &e)
  {
    std::string       text   = e.what();
    const std::string marker = "Additional information:";
    const auto        start  = text.find(marker);
    if (start != std::string::npos)
      {
        text           = text.substr(start + marker.size());
        const auto end = text.find("Stacktrace:");
        if (end != std::string::npos)
          text = text.substr(0, end);
        const auto dashes = text.find("--------------------");
        if (dashes != std::string::npos)
          text = text.substr(0, dashes);
      }
    // Collapse white space.
    std::string result;
    bool        space = false;
    for (const char c : text)
      if (std::isspace(static_cast<unsigned char>(c)))
        space = !result.empty();
      else
        {
          if (space)
            result += ' ';
          result += c;
          space = false;
        }
    return result;
  }



  std::string
  format_number(const double x)
  {
    std::ostringstream out;
    out << std::setprecision(6) << x;
    return out.str();
  }



  template <int dim>
  void
  read_parameters(
    const std::string                                      &filename,
    const std::vector<std::pair<std::string, std::string>> &overrides,
    ParameterHandler                                       &prm,
    Parameters<dim>                                        &parameters)
  {
    {
      std::ifstream in(filename);
      AssertThrow(std::filesystem::is_regular_file(filename) && in.good(),
                  ExcMessage("Cannot open the parameter file '" + filename +
                             "': no such file, or not readable."));
    }

    // First pass: how many bodies, which walls.
    unsigned int             n_bodies = 1;
    std::vector<std::string> wall_names;
    {
      ParameterHandler first;
      Parameters<dim>::declare_parameters(first, 0, {});
      first.parse_input(filename, "", true);
      for (const auto &o : overrides)
        if (o.first == "Bodies/Number of bodies" || o.first == "Walls/Names")
          set_parameter(first, o.first, o.second);
      n_bodies = first.get_integer({"Bodies"}, "Number of bodies");
      wall_names =
        Utilities::split_string_list(first.get({"Walls"}, "Names"), ',');
      for (unsigned int i = 0; i < wall_names.size(); ++i)
        {
          AssertThrow(wall_names[i].find('/') == std::string::npos,
                      ExcMessage("Parameter 'Walls/Names': a wall name must "
                                 "not contain '/'."));
          for (unsigned int j = 0; j < i; ++j)
            AssertThrow(wall_names[i] != wall_names[j],
                        ExcMessage("Parameter 'Walls/Names': the wall name '" +
                                   wall_names[i] + "' appears twice."));
        }
    }

    // Second pass: every parameter, strictly.
    Parameters<dim>::declare_parameters(prm, n_bodies, wall_names);
    prm.parse_input(filename, "", false);
    for (const auto &o : overrides)
      set_parameter(prm, o.first, o.second);
    parameters.input_directory =
      std::filesystem::path(filename).parent_path().string();
    if (parameters.input_directory.empty())
      parameters.input_directory = ".";
    parameters.parse_parameters(prm);
  }



  template struct BodyParameters<2>;
  template struct BodyParameters<3>;
  template struct Parameters<2>;
  template struct Parameters<3>;
  template void
  read_parameters(const std::string &,
                  const std::vector<std::pair<std::string, std::string>> &,
                  ParameterHandler &,
                  Parameters<2> &);
  template void
  read_parameters(const std::string &,
                  const std::vector<std::pair<std::string, std::string>> &,
                  ParameterHandler &,
                  Parameters<3> &);
} // namespace mpmcd
