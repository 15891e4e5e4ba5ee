#include <mpmcd/base/utilities.h>
#include <mpmcd/scene/parameters_time_grid_solver.h>

#include <cmath>

#include "parameter_tools.h"

namespace mpmcd
{
  using namespace ParameterTools;



  void
  TimeParameters::declare_parameters(ParameterHandler &prm)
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
  }



  void
  TimeParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Time");
    end_time                         = prm.get_double("End time");
    time_step                        = prm.get_double("Time step");
    max_step_halvings                = prm.get_integer("Max step halvings");
    const std::string time_step_text = prm.get("Time step");
    adaptive                         = prm.get_bool("Adaptive");
    minimum_time_step                = prm.get_double("Minimum time step");
    maximum_time_step                = prm.get_double("Maximum time step");
    growth_factor                    = prm.get_double("Growth factor");
    cut_factor                       = prm.get_double("Cut factor");
    easy_newton_iterations = prm.get_integer("Easy Newton iterations");
    displacement_limit     = prm.get_double("Displacement limit");
    energy_growth_limit    = prm.get_double("Energy growth limit");
    prm.leave_subsection();
    require(time_step > 0,
            "Parameter 'Time/Time step' must be positive, but is " +
              time_step_text + ".");
    if (adaptive)
      {
        require(minimum_time_step > 0 && minimum_time_step <= time_step,
                "Parameter 'Time/Minimum time step' must be positive and at "
                "most 'Time/Time step' (" +
                  time_step_text + ").");
        require(maximum_time_step == 0 || maximum_time_step >= time_step,
                "Parameter 'Time/Maximum time step' must be 0 (no bound) or "
                "at least 'Time/Time step' (" +
                  time_step_text + ").");
        require(cut_factor > 0 && cut_factor < 1,
                "Parameter 'Time/Cut factor' must lie strictly between 0 "
                "and 1.");
      }
    require(end_time >= 0, "Parameter 'Time/End time' must not be negative.");
  }



  template <int dim>
  void
  GridParameters<dim>::declare_parameters(ParameterHandler &prm)
  {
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
      prm.declare_entry(
        "Minimum node volume",
        "0",
        Patterns::Double(0, 0.5),
        "A node of a deformable body whose points give it less than this "
        "share of a cell's volume (sum over the points of V_p N_i(x_p), "
        "over h^dim) is left out of the body, and the shape functions of "
        "the points that reached it are renormalised over the nodes kept "
        "(N_i / sum N, a partition of unity again). Such a node sits past "
        "the body's surface, touched by the edge of one point's domain; "
        "with almost no mass it moves freely, and its gradient weight lets "
        "it stretch that point: deep in a compaction, where it lies inside "
        "a neighbour, a point goes to det F > 2 this way (doc/design.md, "
        "'Nodes past a body's surface'). 0 keeps every node (the paper's MPM).");
    }
    prm.leave_subsection();
  }



  template <int dim>
  void
  GridParameters<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Grid");
    cell_size                        = prm.get_double("Cell size");
    const std::string cell_size_text = prm.get("Cell size");
    lower = Point<dim>(get_vector<dim>(prm, "Lower corner"));
    upper = Point<dim>(get_vector<dim>(prm, "Upper corner"));
    shape_functions =
      parse_option<ShapeFunctions>(prm.get("Shape functions"),
                                   {{"linear", ShapeFunctions::linear},
                                    {"gimp", ShapeFunctions::gimp}},
                                   "Grid/Shape functions");
    minimum_node_volume = prm.get_double("Minimum node volume");
    prm.leave_subsection();
    require(cell_size > 0,
            "Parameter 'Grid/Cell size' must be positive, but is " +
              cell_size_text + ".");
    for (unsigned int d = 0; d < dim; ++d)
      require(upper[d] > lower[d],
              "Parameters 'Grid/Upper corner' and 'Grid/Lower corner': the "
              "upper corner must lie above the lower one in every "
              "coordinate.");
    // The grid ends at a whole number of cells: a cell larger than the
    // extent would move 'Upper corner' by more than a cell.
    double n_cells = 1;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double extent = upper[d] - lower[d];
        require(cell_size <= extent * (1 + 1e-9),
                "Parameter 'Grid/Cell size' = " + cell_size_text +
                  " exceeds the extent of the grid in coordinate " +
                  std::to_string(d) + " (" + format_number(extent) +
                  " m, 'Grid/Lower corner' to 'Grid/Upper corner'): the grid "
                  "would silently grow past 'Grid/Upper corner'. Use a cell "
                  "no larger than the grid.");
        n_cells *= std::ceil(extent / cell_size - 1e-9);
      }
    // Every rank holds the whole coarse grid (about 1 kB a cell): refuse a
    // grid that cannot fit before it is made.
    require(n_cells <= max_cells,
            "Parameter 'Grid/Cell size' = " + cell_size_text + " gives " +
              format_number(n_cells) + " cells between 'Grid/Lower corner' " +
              "and 'Grid/Upper corner', more than the " +
              format_number(max_cells) +
              " a grid may have (every rank holds the whole grid, about 1 kB " +
              "a cell): use a larger cell or a smaller grid.");
  }



  void
  SolverParameters::declare_parameters(ParameterHandler &prm)
  {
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
        "solves: for a symmetric positive definite tangent a band Cholesky "
        "in the grid's node order where n kd^2 <= 4e8 for n dofs and half "
        "bandwidth kd (below about 6000 dofs), CHOLMOD's sparse Cholesky "
        "above, where it factorises as fast and solves 1.7 to 3.5 times "
        "faster (doc/benchmarks.md, factorisation); UMFPACK sparse LU for "
        "any other tangent), 'umfpack' (always UMFPACK) or 'cg-amg' "
        "(conjugate gradients with Trilinos ML algebraic multigrid).");
      prm.declare_entry(
        "Band factorisation",
        "built-in",
        Patterns::Selection("LAPACK|built-in"),
        "How 'Linear solver = direct' factorises a band tangent: 'built-in' "
        "(mpmcd's own code of LAPACK's unblocked dpbtf2; its bits are the "
        "same on every CPU and with any LAPACK) or 'LAPACK' (the blocked "
        "dpbtrf of the LAPACK that the system provides; scripts/setup "
        "installs OpenBLAS, on which the Hertz scene's assembly and "
        "factorisation took 0.57 times as long, the whole run 0.77 times the "
        "CPU time; OpenBLAS chooses its kernels by the CPU, so that the last "
        "bits may differ between machines). The two agree to rounding, but "
        "rounding can decide a contact's state: the rolling disk of "
        "tests/rolling/inclined_wall at xi = 0.05 lifts off the incline by "
        "1.02e-3 R with 'LAPACK' and 6.8e-4 R with 'built-in' over 0.01 s, "
        "which is why 'built-in' stays the default for now.");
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
  }



  void
  SolverParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Solver");
    displacement_tolerance = prm.get_double("Displacement tolerance");
    energy_tolerance       = prm.get_double("Energy tolerance");
    max_newton_iterations  = prm.get_integer("Max Newton iterations");
    linear_solver =
      parse_option<LinearSolver>(prm.get("Linear solver"),
                                 {{"direct", LinearSolver::direct},
                                  {"umfpack", LinearSolver::umfpack},
                                  {"cg-amg", LinearSolver::cg_amg}},
                                 "Solver/Linear solver");
    linear_tolerance = prm.get_double("Linear solver tolerance");
    band_factorisation =
      parse_option<BandFactorisation>(prm.get("Band factorisation"),
                                      {{"LAPACK", BandFactorisation::lapack},
                                       {"built-in",
                                        BandFactorisation::built_in}},
                                      "Solver/Band factorisation");
    tangent_update =
      parse_option<TangentUpdate>(prm.get("Tangent update"),
                                  {{"every iteration",
                                    TangentUpdate::every_iteration},
                                   {"every step", TangentUpdate::every_step},
                                   {"when needed", TangentUpdate::when_needed}},
                                  "Solver/Tangent update");
    tangent_drift     = prm.get_double("Tangent drift");
    reproducible_sums = prm.get_bool("Reproducible sums");
    prm.leave_subsection();
  }



  template struct GridParameters<2>;
  template struct GridParameters<3>;
} // namespace mpmcd
