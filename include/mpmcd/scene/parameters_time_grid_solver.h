#ifndef mpmcd_scene_parameters_time_grid_solver_h
#define mpmcd_scene_parameters_time_grid_solver_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The parameters of the subsection 'Time': the end time, the time step and
   * its control.
   */
  struct TimeParameters
  {
    /**
     * Declare the subsection 'Time' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Time' of @p prm and check its rules.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /** End time ('Time/End time'). */
    double end_time;
    /** Time step ('Time/Time step'). */
    double time_step;
    /** Halvings of a failed step before the run stops. */
    unsigned int max_step_halvings;
    /** Whether the step size adapts ('Time/Adaptive'). */
    bool adaptive;
    /** Smallest step of an adaptive run. */
    double minimum_time_step;
    /** Largest step of an adaptive run; 0: no bound. */
    double maximum_time_step;
    /** Growth factor of the step after an easy step. */
    double growth_factor;
    /** Factor by which a failed step is cut. */
    double cut_factor;
    /** Newton iterations of a step that lets the next one grow. */
    unsigned int easy_newton_iterations;
    /** Largest point displacement per step, in cell sizes; 0: none. */
    double displacement_limit;
    /** Allowed energy gain, as a fraction of the energy exchanged. */
    double energy_growth_limit;
  };



  /**
   * How material points see the grid ('Grid/Shape functions').
   */
  enum class ShapeFunctions
  {
    /** The Q1 functions of the cell a point is in ("linear"). */
    linear,
    /** The Q1 functions averaged over the point's domain ("gimp"). */
    gimp
  };



  /**
   * The parameters of the subsection 'Grid': the background grid.
   */
  template <int dim>
  struct GridParameters
  {
    /**
     * Declare the subsection 'Grid' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Grid' of @p prm and check its rules.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /**
     * The most cells a grid may have: every rank holds the whole coarse
     * grid, about 1 kB a cell (measured: 1.3 kB a cell with its points), so
     * 1e7 cells take some 10 GB on each rank.
     */
    static constexpr double max_cells = 1e7;

    /** Cell size h. */
    double cell_size;
    /** Lower corner of the grid. */
    Point<dim> lower;
    /** Upper corner of the grid. */
    Point<dim> upper;
    /** Linear (Q1) or GIMP shape functions for the points. */
    ShapeFunctions shape_functions;
    /**
     * The least share of a cell's volume that a deformable body's points
     * must give a node for the node to be the body's ('Grid/Minimum node
     * volume'); 0 keeps every node.
     */
    double minimum_node_volume;
  };



  /**
   * The factorisation of a band tangent ('Solver/Band factorisation').
   */
  enum class BandFactorisation
  {
    /** LAPACK's blocked dpbtrf ("LAPACK"). */
    lapack,
    /** mpmcd's own column-by-column code ("built-in"). */
    built_in
  };



  /**
   * The solver of each body's tangent system ('Solver/Linear solver').
   */
  enum class LinearSolver
  {
    /** Band Cholesky or UMFPACK, a factorisation ("direct"). */
    direct,
    /** Always UMFPACK ("umfpack"). */
    umfpack,
    /** Conjugate gradients with algebraic multigrid ("cg-amg"). */
    cg_amg
  };



  /**
   * When each body's tangent is assembled and factorised ('Solver/Tangent
   * update').
   */
  enum class TangentUpdate
  {
    /** At every Newton iteration ("every iteration"). */
    every_iteration,
    /** At the first iteration of a step ("every step"). */
    every_step,
    /** Kept over the steps while it holds ("when needed"). */
    when_needed
  };



  /**
   * The parameters of the subsection 'Solver': Newton's method and the
   * linear solves.
   */
  struct SolverParameters
  {
    /**
     * Declare the subsection 'Solver' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Solver' of @p prm.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /** eps1 of criterion C1. */
    double displacement_tolerance;
    /** eps2 of criterion C2. */
    double energy_tolerance;
    /** Newton iterations before a step fails. */
    unsigned int max_newton_iterations;
    /** Direct (band Cholesky or UMFPACK), UMFPACK or CG with AMG. */
    LinearSolver linear_solver;
    /** 'Solver/Band factorisation'. */
    BandFactorisation band_factorisation;
    /** Relative tolerance of the iterative linear solver. */
    double linear_tolerance;
    /** Every iteration, every step or when needed. */
    TangentUpdate tangent_update;
    /** Relative change of a kept tangent's mass term that renews it. */
    double tangent_drift;
    /** Whether the sums over the points are exact (ExactSum). */
    bool reproducible_sums;
  };
} // namespace mpmcd

#endif
