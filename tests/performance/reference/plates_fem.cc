// plates_fem: a boundary-fitted finite-element reference for mpmcd's
// disk-between-plates benchmark.
//
// What is computed: the force per unit thickness F(d) on one of two rigid,
// parallel plates that compress a 2D disk of radius R = 5e-4 m (centre at
// the origin) quasi-statically; the plates sit at y = +-(R - d), so each
// plate approaches the centre by d and the plates approach each other by
// 2 d, for 0 <= d <= 0.2 R (50 load steps, 0.001 R apart up to 0.01 R, then
// 0.0025 R up to 0.02 R, then 0.005 R). The material is mpmcd's
// compressible neo-Hookean law (mpmcd::NeoHookean) in plane strain
// (F_33 = 1): W = mu/2 (tr(F^T F) - 3) - mu ln J + lambda/2 (ln J)^2,
// P = mu (F - F^{-T}) + lambda ln J F^{-T}, with E = 1e7 Pa and nu = 0.45.
// Two contact laws: frictionless plates (the default, the benchmark's
// reference) and stick (full adhesion, the mu -> infinity limit of Coulomb
// friction: a node in contact does not slide along the plate).
//
// How: total Lagrangian finite strain, no inertia, on the quarter disk
// x >= 0, y >= 0 of GridGenerator::quarter_hyper_ball (spherical manifold on
// the arc, transfinite interpolation inside) with FE_Q(2)^2 on a MappingQ(2),
// u_x = 0 on x = 0 and u_y = 0 on y = 0. The top plate's unilateral
// constraint y_0 + u_y <= R - d on the nodes of the arc is solved by a
// primal-dual active set method combined with Newton's method and the
// consistent (material + geometric) tangent, in the spirit of deal.II's
// step-41 and step-42: AffineConstraints move the y displacement of the
// active nodes onto the plate within a Newton update (so that the mesh
// follows smoothly; an update that inverts a cell is halved), active nodes
// with a tensile nodal reaction are released and inactive nodes that
// penetrate the plate are activated, and a step has converged when the
// residual is below 1e-9 E R for an active set that no longer changes. The
// nodal reactions are the consistent internal forces at the active nodes;
// F = 2 x (the quarter model's plate reaction), checked against the
// reaction of the line y = 0. The tangent systems are solved with UMFPACK,
// whose factorization also preconditions CG for the later Newton iterations
// of a step.
//
// Stick: an active node's x displacement is held as well, at its value u_x^n
// at the end of the last converged load step n; the release criterion is
// the same (a tensile normal reaction releases the node, which is then free
// in x again), and the tangential nodal reaction is unbounded. This is the
// incremental (backward Euler) no-slip condition u_x^{n+1} - u_x^n = 0 of
// computational friction: a node that stays in contact keeps u_x^n, which is
// its value at the step where it entered, and a node that enters the contact
// in step n + 1 (it was inactive at step n) is held at u_x^n, its position
// at the end of the last step in which it was free. The other option, the x
// of the Newton / active set iterate at which the node was activated, is
// not used: that iterate is not an equilibrium state (it may be the
// extrapolated predictor or a half-converged Newton iterate), so the anchor,
// and F, would depend on the solver's path, and a node released and
// activated again within a step would move. With u_x^n, the anchor is a
// function of the converged states alone, the node does not move
// tangentially while it is in contact (the stick reactions do no work, so
// the plates' work still equals the strain energy), and its error, the
// slip of the node between step n and its touch-down, vanishes with the load
// step. At the edge of the contact zone, the anchor can make the discrete
// problem have no consistent active set: a node that is tensile when it is
// held and penetrates the plate when it is free (the active set cycles). In
// stick (and only there) such a cycle is resolved by keeping every node that
// is active in some set of the cycle active, with the set fixed for the rest
// of the step; the node then stays stuck with a small tensile reaction. The
// number of such steps and the largest tensile reaction and penetration that
// the converged steps leave are printed per level. The node at (0, R) is
// held in x by the symmetry already; its x reaction is the symmetry line's,
// not friction, and it is left out of the friction coefficient that stick
// needs, needed_mu = max |f_x| / |f_y| over the other active nodes (f the
// nodal reaction), which is printed per load step of the finest level with
// the contact half-width, the plate's x force (checked against the x
// reaction of the line x = 0) and the same maximum over the active nodes
// inside 0.9 x the half-width. needed_mu is mostly attained at the outermost
// active node, whose normal reaction is small and depends on how far the
// node has been pushed in since it touched down: it jumps from step to step
// and is a property of the mesh and the load steps, not a converged quantity
// (in the continuum, a slip zone at the contact edge is expected for every
// finite friction coefficient, cf. Spence's analysis of Hertz contact with
// finite friction, 1975); the inner maximum is the smoother measure.
//
// Mesh levels: level l refines the three cells of quarter_hyper_ball
// globally l - 1 times, then twice near the top point (0, R) and three times
// in the layer of cells along the contact zone of the arc (x < 0.6 R), so
// that each level halves the cell sizes everywhere. The finest level is the
// reference; the change of F from level to level shows the convergence.
// F / ((pi/4) E* d) at d = 0.005 R and 0.01 R is printed against Johnson's
// 2D (frictionless) law as a sanity check (not asserted).
//
// Build: cmake -S tests/performance/reference -B <build dir>
//          -DCMAKE_BUILD_TYPE=Release && make -C <build dir> -j2
// Run:   plates_fem [n_levels [output_directory [frictionless|stick]]]
//   n_levels (default 6, about 3.5 minutes on one core): the levels
//   1, ..., n_levels are computed; output_directory (default .) receives,
//   for the frictionless law (the default), plates_fem.csv (d_over_R, d,
//   force_per_thickness of the finest level) and plates_fem_convergence.csv
//   (level, n_dofs, F at d = 0.05 R, 0.1 R, 0.2 R); for stick,
//   plates_fem_stick.csv (the same columns and needed_mu, the friction
//   coefficient that stick needs on the finest level, 0 where no node but
//   the one at (0, R) is in contact) and plates_fem_stick_convergence.csv.
//   The repository's results come from
//     plates_fem 6 tests/performance/results
//     plates_fem 6 tests/performance/results stick
// If Newton's method or the active set does not converge (or a cell stays
// inverted), the program prints the load step and the residuals and exits
// with code 1.

#include <deal.II/base/function.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q_cache.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace plates_fem
{
  using namespace dealii;

  /**
   * The problem is two-dimensional (plane strain).
   */
  constexpr unsigned int dim = 2;

  /**
   * The physical parameters of the benchmark (those of mpmcd's scene).
   */
  namespace physics
  {
    /**
     * Disk radius R [m].
     */
    constexpr double radius = 5e-4;

    /**
     * Young's modulus E [Pa].
     */
    constexpr double youngs_modulus = 1e7;

    /**
     * Poisson's ratio nu.
     */
    constexpr double poisson_ratio = 0.45;

    /**
     * The plane-strain effective modulus E* = E / (1 - nu^2) of Johnson's
     * law.
     */
    constexpr double effective_modulus =
      youngs_modulus / (1 - poisson_ratio * poisson_ratio);
  } // namespace physics

  /**
   * Boundary ids of the quarter disk.
   */
  namespace boundary
  {
    /**
     * The arc (quarter_hyper_ball's id for the curved boundary).
     */
    constexpr types::boundary_id arc = 0;

    /**
     * The symmetry line x = 0 (u_x = 0).
     */
    constexpr types::boundary_id symmetry_x = 1;

    /**
     * The symmetry line y = 0 (u_y = 0).
     */
    constexpr types::boundary_id symmetry_y = 2;
  } // namespace boundary



  /**
   * The contact law of the plates.
   */
  enum class ContactLaw
  {
    /**
     * Frictionless: an active node is held in y on the plate and is free in
     * x.
     */
    frictionless,

    /**
     * Stick (full adhesion): an active node is held in y on the plate and
     * in x at its x displacement of the last converged load step.
     */
    stick
  };



  /**
   * The name of @p law on the command line and in the output files.
   */
  std::string
  name(const ContactLaw law)
  {
    return law == ContactLaw::stick ? "stick" : "frictionless";
  }



  /**
   * The load steps, the values of d / R: 0, then 0.001 up to 0.01 (steps of
   * 0.001), 0.0125 up to 0.02 (steps of 0.0025) and 0.025 up to 0.2 (steps
   * of 0.005): 50 steps after d = 0.
   */
  std::vector<double>
  load_steps()
  {
    std::vector<double> d_over_R = {0.};
    for (unsigned int k = 1; k <= 10; ++k)
      d_over_R.push_back(0.001 * k);
    for (unsigned int k = 5; k <= 8; ++k)
      d_over_R.push_back(0.0025 * k);
    for (unsigned int k = 5; k <= 40; ++k)
      d_over_R.push_back(0.005 * k);
    return d_over_R;
  }



  /**
   * Johnson's law (Contact Mechanics, 1985, eq. 5.36) for a cylinder between
   * two plates: the force per unit thickness at the displacement @p d of
   * one plate, from d / R = f (ln(4 / f) - 1), f = F / (pi E* R), on the
   * increasing branch f < 4 / e^2 (bisection on ln f).
   */
  double
  johnson_force(const double d)
  {
    const double delta = d / physics::radius;
    double       lo = std::log(1e-300), hi = std::log(4. / std::exp(2.));
    for (unsigned int it = 0; it < 200; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        const double f   = std::exp(mid);
        if (f * (std::log(4. / f) - 1.) < delta)
          lo = mid;
        else
          hi = mid;
      }
    return std::exp(0.5 * (lo + hi)) * numbers::PI *
           physics::effective_modulus * physics::radius;
  }



  /**
   * Compressible neo-Hookean hyperelasticity in plane strain, the law of
   * mpmcd::NeoHookean with lambda_3 = 1: W(F) = mu/2 (F:F - 2) - mu ln J +
   * lambda/2 (ln J)^2 per unit reference area (and unit thickness) of the
   * in-plane deformation gradient F, J = det F.
   */
  class NeoHookeanPlaneStrain
  {
  public:
    /**
     * The law with the Lame constants of Young's modulus @p E and Poisson's
     * ratio @p nu.
     */
    NeoHookeanPlaneStrain(const double E, const double nu);

    /**
     * The strain energy density W(F).
     */
    double
    energy(const Tensor<2, dim> &F) const;

    /**
     * The first Piola-Kirchhoff stress
     * P = mu (F - F^{-T}) + lambda ln J F^{-T}.
     */
    Tensor<2, dim>
    piola(const Tensor<2, dim> &F) const;

    /**
     * The consistent tangent dP_iJ/dF_kL = mu d_ik d_JL
     * + (mu - lambda ln J) Finv_Li Finv_Jk + lambda Finv_Ji Finv_Lk.
     */
    Tensor<4, dim>
    tangent(const Tensor<2, dim> &F) const;

    /**
     * The largest relative difference between tangent() and central
     * differences of piola(), and between piola() and central differences
     * of energy(), at a few deformation gradients: a self-check of the
     * law's derivatives.
     */
    double
    derivative_check() const;

  private:
    /**
     * Shear modulus mu.
     */
    double mu;

    /**
     * Lame's first parameter lambda.
     */
    double lambda;
  };



  NeoHookeanPlaneStrain::NeoHookeanPlaneStrain(const double E, const double nu)
    : mu(E / (2 * (1 + nu)))
    , lambda(E * nu / ((1 + nu) * (1 - 2 * nu)))
  {}



  double
  NeoHookeanPlaneStrain::energy(const Tensor<2, dim> &F) const
  {
    const double ln_J = std::log(determinant(F));
    // tr(F^T F) - 3 of F (+) 1 is F:F - 2.
    return 0.5 * mu * (scalar_product(F, F) - 2) - mu * ln_J +
           0.5 * lambda * ln_J * ln_J;
  }



  Tensor<2, dim>
  NeoHookeanPlaneStrain::piola(const Tensor<2, dim> &F) const
  {
    const Tensor<2, dim> F_inv_T = transpose(invert(F));
    return mu * (F - F_inv_T) + lambda * std::log(determinant(F)) * F_inv_T;
  }



  Tensor<4, dim>
  NeoHookeanPlaneStrain::tangent(const Tensor<2, dim> &F) const
  {
    const Tensor<2, dim> F_inv = invert(F);
    const double         c     = mu - lambda * std::log(determinant(F));
    Tensor<4, dim>       A;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            A[i][J][k][L] = (i == k && J == L ? mu : 0.) +
                            c * F_inv[L][i] * F_inv[J][k] +
                            lambda * F_inv[J][i] * F_inv[L][k];
    return A;
  }



  double
  NeoHookeanPlaneStrain::derivative_check() const
  {
    const double h     = 1e-6;
    double       error = 0;
    for (const double s : {0., 0.1, 0.3})
      {
        Tensor<2, dim> F;
        F[0][0]                = 1 + 0.4 * s;
        F[0][1]                = 0.3 * s;
        F[1][0]                = -0.2 * s;
        F[1][1]                = 1 - 0.5 * s;
        const Tensor<2, dim> P = piola(F);
        const Tensor<4, dim> A = tangent(F);
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            {
              Tensor<2, dim> F_plus = F, F_minus = F;
              F_plus[k][L] += h;
              F_minus[k][L] -= h;
              const double dW = (energy(F_plus) - energy(F_minus)) / (2 * h);
              error = std::max(error, std::abs(dW - P[k][L]) / (mu + lambda));
              const Tensor<2, dim> dP =
                (piola(F_plus) - piola(F_minus)) / (2 * h);
              for (unsigned int i = 0; i < dim; ++i)
                for (unsigned int J = 0; J < dim; ++J)
                  error = std::max(error,
                                   std::abs(dP[i][J] - A[i][J][k][L]) /
                                     (mu + lambda));
            }
      }
    return error;
  }



  /**
   * The state of one converged load step.
   */
  struct StepResult
  {
    /**
     * The displacement d of each plate.
     */
    double d = 0;

    /**
     * The force per unit thickness on one plate of the full disk,
     * 2 x the quarter model's plate reaction (the sum of the contact nodes'
     * reactions).
     */
    double force = 0;

    /**
     * The same force from the reaction of the symmetry line y = 0 (equal to
     * force at equilibrium): a check.
     */
    double force_from_symmetry_line = 0;

    /**
     * The strain energy of the full disk per unit thickness (4 x the
     * quarter's).
     */
    double energy = 0;

    /**
     * The number of active contact nodes of the quarter model.
     */
    unsigned int n_active = 0;

    /**
     * The current x of the outermost active node and of the innermost
     * inactive node of the arc: the contact half-width lies in between.
     */
    double last_active_x = 0, first_inactive_x = 0;

    /**
     * The friction coefficient that stick needs: the largest
     * |tangential| / |normal| nodal reaction over the active nodes that are
     * free in x without contact (all but the one at (0, R)); 0 if there is
     * none, and 0 for frictionless plates.
     */
    double needed_mu = 0;

    /**
     * The current x of the node where needed_mu is attained.
     */
    double needed_mu_x = 0;

    /**
     * needed_mu over the active nodes inside 0.9 x last_active_x only: away
     * from the edge of the contact zone, where the normal reaction falls to
     * zero.
     */
    double needed_mu_inner = 0;

    /**
     * The tangential (x) force of the plate on the quarter model, the sum of
     * the x reactions of the active nodes free in x without contact (zero
     * for frictionless plates; the two halves of the contact zone cancel).
     */
    double tangential_force = 0;

    /**
     * The x reaction of the symmetry line x = 0, which balances
     * tangential_force at equilibrium: a check.
     */
    double force_x_from_symmetry_line = 0;

    /**
     * Stick: whether the active set cycled and was resolved by keeping the
     * cycle's nodes active.
     */
    bool cycle_resolved = false;

    /**
     * The largest tensile normal reaction of an active node (0 if none is
     * tensile) and the largest penetration of an inactive node into the
     * plate (0 if none penetrates): the violations of the contact
     * conditions that the converged step leaves.
     */
    double max_tension = 0, max_penetration = 0;

    /**
     * The number of Newton iterations of the step.
     */
    unsigned int newton_iterations = 0;

    /**
     * The number of changes of the active set in the step.
     */
    unsigned int active_set_changes = 0;
  };



  /**
   * Thrown when the nonlinear solver of a load step fails.
   */
  class SolverFailure : public std::runtime_error
  {
  public:
    /**
     * The failure with the message @p what.
     */
    explicit SolverFailure(const std::string &what)
      : std::runtime_error(what)
    {}
  };



  /**
   * Solves the tangent systems K x = b of Newton's method: directly with the
   * LU factorization (UMFPACK) of K at the first Newton iteration of a load
   * step, then by CG preconditioned with that factorization, which stays a
   * good preconditioner over the step's Newton iterations and active set
   * changes; K is factorized afresh when CG does not reach the tolerance
   * within a few iterations. (K is symmetric, and positive definite at the
   * stable states met here.)
   */
  class TangentSolver
  {
  public:
    /**
     * Solve @p K @p x = @p b to the residual
     * max(@p relative_tolerance |b|, @p absolute_tolerance).
     */
    void
    solve(const SparseMatrix<double> &K,
          const Vector<double>       &b,
          Vector<double>             &x,
          const double                relative_tolerance,
          const double                absolute_tolerance);

    /**
     * Factorize the matrix of the next solve().
     */
    void
    refactorize();

    /**
     * The number of factorizations so far.
     */
    unsigned int n_factorizations = 0;

    /**
     * The number of CG iterations so far.
     */
    unsigned int n_cg_iterations = 0;

  private:
    /**
     * The most CG iterations before K is factorized afresh (one iteration
     * costs about a tenth of a factorization).
     */
    static constexpr unsigned int max_cg_iterations = 10;

    SparseDirectUMFPACK factorization;
    bool                up_to_date = false;
  };



  void
  TangentSolver::solve(const SparseMatrix<double> &K,
                       const Vector<double>       &b,
                       Vector<double>             &x,
                       const double                relative_tolerance,
                       const double                absolute_tolerance)
  {
    x.reinit(b.size());
    const double tolerance =
      std::max(relative_tolerance * b.l2_norm(), absolute_tolerance);
    if (up_to_date)
      {
        SolverControl control(max_cg_iterations, tolerance, false, false);
        SolverCG<Vector<double>> cg(control);
        try
          {
            cg.solve(K, x, b, factorization);
            n_cg_iterations += control.last_step();
            // SolverCG of deal.II 9.4 returns silently when it stops at the
            // initial check: test the residual as well.
            if (control.last_value() <= tolerance)
              return;
          }
        catch (const SolverControl::NoConvergence &)
          {
            n_cg_iterations += control.last_step();
          }
      }
    factorization.initialize(K);
    up_to_date = true;
    ++n_factorizations;
    factorization.vmult(x, b);
  }



  void
  TangentSolver::refactorize()
  {
    up_to_date = false;
  }



  /**
   * The mesh of one level: the refinements of GridGenerator's quarter disk,
   * in this order.
   */
  struct RefinementPlan
  {
    /**
     * Global refinements.
     */
    unsigned int n_global = 0;

    /**
     * Refinements of the cells near the top point (0, R) (a vertex closer
     * than 0.15 R): the contact zone of small d.
     */
    unsigned int n_top = 0;

    /**
     * Refinements of the cells on the arc with centre x < 0.6 R (a layer
     * along the contact zone up to d = 0.2 R).
     */
    unsigned int n_band = 0;
  };



  /**
   * The quarter-disk contact problem on one mesh.
   */
  class PlatesProblem
  {
  public:
    /**
     * The problem on the mesh of @p plan with the contact law @p law.
     */
    PlatesProblem(const RefinementPlan &plan, const ContactLaw law);

    /**
     * Solve the load steps d = @p d_over_R * R in order and return their
     * results. Throws SolverFailure if a step does not converge.
     */
    std::vector<StepResult>
    run(const std::vector<double> &d_over_R);

    /**
     * The number of degrees of freedom.
     */
    types::global_dof_index
    n_dofs() const;

    /**
     * The number of active cells.
     */
    unsigned int
    n_active_cells() const;

    /**
     * The mean distance between neighbouring nodes of the arc in the
     * reference contact zone x < 0.5 R.
     */
    double
    contact_node_spacing() const;

    /**
     * The linear solver, with its statistics.
     */
    const TangentSolver &
    tangent_solver() const;

  private:
    /**
     * Make the mesh: ids, manifolds, refinement.
     */
    void
    make_grid(const RefinementPlan &plan);

    /**
     * Distribute the dofs, find the contact candidates and the symmetry
     * line's y dofs, and make the sparsity pattern.
     */
    void
    setup_system();

    /**
     * Fill @p c with the constraints of a Newton update at the plate
     * displacement @p d: hanging nodes, the symmetry conditions and, on the
     * active contact nodes, the y update that puts the node on the plate
     * from the current solution and, for stick, the x update that puts it at
     * its anchor stick_x (both zero if @p homogeneous).
     */
    void
    make_constraints(const double               d,
                     const bool                 homogeneous,
                     AffineConstraints<double> &c) const;

    /**
     * At the current solution, assemble the internal force vector
     * (condensed with the hanging nodes only), the residual condensed with the
     * homogeneous constraints, the strain energy, and the tangent system of the
     * Newton update with the constraints of the update. Returns false (and
     * stops) if det F <= 0 at a quadrature point.
     */
    bool
    assemble();

    /**
     * One primal-dual active set update at plate displacement @p d: an
     * active node stays active unless its reaction is tensile, an inactive
     * node becomes active if it penetrates the plate. Returns whether the
     * set changed.
     */
    bool
    update_active_set(const double d);

    /**
     * Newton's method within the active set iteration for load step
     * @p step, plate displacement @p d, from the current solution (the
     * predictor) and active set; @p last_converged is the solution of the
     * previous step (for stick, the active nodes' x anchors).
     */
    StepResult
    solve_step(const unsigned int    step,
               const double          d,
               const Vector<double> &last_converged);

    const ContactLaw      law;
    Triangulation<dim>    triangulation;
    MappingQCache<dim>    mapping;
    const FESystem<dim>   fe;
    DoFHandler<dim>       dof_handler;
    NeoHookeanPlaneStrain material;

    /**
     * The hanging node constraints alone.
     */
    AffineConstraints<double> hanging_node_constraints;

    /**
     * The constraints of a Newton update for the current active set:
     * inhomogeneous (active nodes move onto the plate) and homogeneous.
     */
    AffineConstraints<double> constraints, homogeneous_constraints;

    SparsityPattern      sparsity_pattern;
    SparseMatrix<double> system_matrix;
    TangentSolver        linear_solver;

    /**
     * The right-hand side of the Newton update, -residual condensed with
     * the inhomogeneous constraints.
     */
    Vector<double> system_rhs;

    /**
     * The residual condensed with the homogeneous constraints (zero at
     * constrained dofs): its norm is Newton's convergence measure.
     */
    Vector<double> free_residual;

    /**
     * The internal force vector int P : grad N dV, condensed with the
     * hanging node constraints only: its entries at the contact and
     * symmetry dofs are the nodal reactions.
     */
    Vector<double> internal_force;

    /**
     * The displacement.
     */
    Vector<double> solution;

    /**
     * The strain energy of the quarter at the last assembly.
     */
    double energy = 0;

    /**
     * The y dofs of the arc's nodes that may touch the plate, the x dofs of
     * the same nodes, their reference positions and whether they are active.
     */
    std::vector<types::global_dof_index> contact_y_dofs, contact_x_dofs;
    std::vector<Point<dim>>              contact_points;
    std::vector<bool>                    active;

    /**
     * Whether the x dof of each contact node is free without contact (all
     * but the node at (0, R), which the symmetry holds).
     */
    std::vector<bool> contact_x_free;

    /**
     * Stick: the x displacement at which each contact node is held while it
     * is active, its x displacement at the end of the last converged load
     * step.
     */
    std::vector<double> stick_x;

    /**
     * The x dofs of the symmetry line x = 0.
     */
    std::vector<types::global_dof_index> symmetry_x_dofs;

    /**
     * The y dofs of the symmetry line y = 0.
     */
    std::vector<types::global_dof_index> symmetry_y_dofs;
  };



  PlatesProblem::PlatesProblem(const RefinementPlan &plan, const ContactLaw law)
    : law(law)
    , mapping(2)
    , fe(FE_Q<dim>(2), dim)
    , dof_handler(triangulation)
    , material(physics::youngs_modulus, physics::poisson_ratio)
  {
    make_grid(plan);
    // Cache the support points of MappingQ(2) (the transfinite manifold is
    // costly to evaluate).
    mapping.initialize(MappingQ<dim>(2), triangulation);
    setup_system();
  }



  void
  PlatesProblem::make_grid(const RefinementPlan &plan)
  {
    const double R = physics::radius;
    GridGenerator::quarter_hyper_ball(triangulation, Point<dim>(), R);
    // quarter_hyper_ball gives the two straight sides the same id: split.
    for (const auto &cell : triangulation.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary() && face->boundary_id() != boundary::arc)
          face->set_boundary_id(std::abs(face->center()[0]) < 1e-12 * R ?
                                  boundary::symmetry_x :
                                  boundary::symmetry_y);

    // The arc follows the circle, the cells interpolate it transfinitely,
    // the straight sides stay straight.
    triangulation.set_all_manifold_ids(1);
    for (const auto &cell : triangulation.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          face->set_manifold_id(face->boundary_id() == boundary::arc ?
                                  0 :
                                  numbers::flat_manifold_id);
    triangulation.set_manifold(0, SphericalManifold<dim>(Point<dim>()));
    TransfiniteInterpolationManifold<dim> transfinite;
    transfinite.initialize(triangulation);
    triangulation.set_manifold(1, transfinite);

    triangulation.refine_global(plan.n_global);
    for (unsigned int pass = 0; pass < plan.n_top; ++pass)
      {
        for (const auto &cell : triangulation.active_cell_iterators())
          for (const unsigned int v : cell->vertex_indices())
            if (cell->vertex(v).distance(Point<dim>(0, R)) < 0.15 * R)
              {
                cell->set_refine_flag();
                break;
              }
        triangulation.execute_coarsening_and_refinement();
      }
    // The reference contact edge stays below x = 0.55 R up to d = 0.2 R.
    for (unsigned int pass = 0; pass < plan.n_band; ++pass)
      {
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->center()[0] < 0.6 * R)
            for (const auto &face : cell->face_iterators())
              if (face->at_boundary() && face->boundary_id() == boundary::arc)
                cell->set_refine_flag();
        triangulation.execute_coarsening_and_refinement();
      }
  }



  void
  PlatesProblem::setup_system()
  {
    dof_handler.distribute_dofs(fe);

    std::vector<Point<dim>> support_points(dof_handler.n_dofs());
    DoFTools::map_dofs_to_support_points(mapping, dof_handler, support_points);

    // The symmetry conditions without contact tell which arc nodes are free
    // in y (all but the node at (R, 0)).
    AffineConstraints<double> base;
    make_constraints(0, true, base);

    // Pair the x and y dofs of each node on the arc (and collect the y dofs
    // on y = 0) face by face.
    std::map<types::global_dof_index, types::global_dof_index> y_to_x;
    std::vector<bool> on_symmetry_y(dof_handler.n_dofs(), false),
      on_symmetry_x(dof_handler.n_dofs(), false);
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            face->get_dof_indices(face_dofs);
            if (face->boundary_id() == boundary::symmetry_y)
              {
                for (unsigned int i = 0; i < face_dofs.size(); ++i)
                  if (fe.face_system_to_component_index(i).first == 1)
                    on_symmetry_y[face_dofs[i]] = true;
              }
            else if (face->boundary_id() == boundary::symmetry_x)
              {
                for (unsigned int i = 0; i < face_dofs.size(); ++i)
                  if (fe.face_system_to_component_index(i).first == 0)
                    on_symmetry_x[face_dofs[i]] = true;
              }
            else if (face->boundary_id() == boundary::arc)
              {
                std::map<unsigned int, types::global_dof_index> x_of_node,
                  y_of_node;
                for (unsigned int i = 0; i < face_dofs.size(); ++i)
                  {
                    const auto ci = fe.face_system_to_component_index(i);
                    (ci.first == 0 ? x_of_node : y_of_node)[ci.second] =
                      face_dofs[i];
                  }
                for (const auto &node : y_of_node)
                  y_to_x[node.second] = x_of_node.at(node.first);
              }
          }

    contact_y_dofs.clear();
    contact_x_dofs.clear();
    contact_points.clear();
    contact_x_free.clear();
    for (const auto &pair : y_to_x)
      if (!base.is_constrained(pair.first))
        {
          contact_y_dofs.push_back(pair.first);
          contact_x_dofs.push_back(pair.second);
          contact_points.push_back(support_points[pair.first]);
          contact_x_free.push_back(!base.is_constrained(pair.second));
        }
    active.assign(contact_y_dofs.size(), false);
    stick_x.assign(contact_y_dofs.size(), 0.);

    symmetry_y_dofs.clear();
    symmetry_x_dofs.clear();
    for (types::global_dof_index i = 0; i < dof_handler.n_dofs(); ++i)
      {
        if (on_symmetry_y[i])
          symmetry_y_dofs.push_back(i);
        if (on_symmetry_x[i])
          symmetry_x_dofs.push_back(i);
      }

    // Contact constraints only remove couplings: the pattern of the hanging
    // node constraints, with the constrained dofs kept, holds every matrix.
    hanging_node_constraints.clear();
    DoFTools::make_hanging_node_constraints(dof_handler,
                                            hanging_node_constraints);
    hanging_node_constraints.close();
    DynamicSparsityPattern dsp(dof_handler.n_dofs());
    DoFTools::make_sparsity_pattern(dof_handler,
                                    dsp,
                                    hanging_node_constraints,
                                    true);
    sparsity_pattern.copy_from(dsp);
    system_matrix.reinit(sparsity_pattern);

    system_rhs.reinit(dof_handler.n_dofs());
    free_residual.reinit(dof_handler.n_dofs());
    internal_force.reinit(dof_handler.n_dofs());
    solution.reinit(dof_handler.n_dofs());
  }



  types::global_dof_index
  PlatesProblem::n_dofs() const
  {
    return dof_handler.n_dofs();
  }



  unsigned int
  PlatesProblem::n_active_cells() const
  {
    return triangulation.n_active_cells();
  }



  double
  PlatesProblem::contact_node_spacing() const
  {
    const double        R = physics::radius;
    std::vector<double> x;
    for (const auto &p : contact_points)
      if (p[0] < 0.5 * R)
        x.push_back(p[0]);
    std::sort(x.begin(), x.end());
    if (x.size() < 2)
      return R;
    // Along the arc: the angle from the y axis times R.
    return (std::asin(x.back() / R) - std::asin(x.front() / R)) * R /
           (x.size() - 1);
  }



  const TangentSolver &
  PlatesProblem::tangent_solver() const
  {
    return linear_solver;
  }



  void
  PlatesProblem::make_constraints(const double               d,
                                  const bool                 homogeneous,
                                  AffineConstraints<double> &c) const
  {
    c.clear();
    DoFTools::make_hanging_node_constraints(dof_handler, c);
    VectorTools::interpolate_boundary_values(mapping,
                                             dof_handler,
                                             boundary::symmetry_x,
                                             Functions::ZeroFunction<dim>(dim),
                                             c,
                                             fe.component_mask(
                                               FEValuesExtractors::Scalar(0)));
    VectorTools::interpolate_boundary_values(mapping,
                                             dof_handler,
                                             boundary::symmetry_y,
                                             Functions::ZeroFunction<dim>(dim),
                                             c,
                                             fe.component_mask(
                                               FEValuesExtractors::Scalar(1)));
    // Active nodes move onto the plate y = R - d.
    for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
      if (active[k])
        {
          const types::global_dof_index i = contact_y_dofs[k];
          c.add_line(i);
          if (!homogeneous)
            c.set_inhomogeneity(i,
                                physics::radius - d - contact_points[k][1] -
                                  solution[i]);
          // Stick: and stay at the x anchor.
          if (law == ContactLaw::stick && contact_x_free[k])
            {
              const types::global_dof_index j = contact_x_dofs[k];
              c.add_line(j);
              if (!homogeneous)
                c.set_inhomogeneity(j, stick_x[k] - solution[j]);
            }
        }
    c.close();
  }



  bool
  PlatesProblem::assemble()
  {
    system_matrix  = 0;
    system_rhs     = 0;
    free_residual  = 0;
    internal_force = 0;
    energy         = 0;

    const QGauss<dim>  quadrature(fe.degree + 1);
    FEValues<dim>      fe_values(mapping,
                            fe,
                            quadrature,
                            update_gradients | update_JxW_values);
    const unsigned int n_q           = quadrature.size();
    const unsigned int dofs_per_cell = fe.n_dofs_per_cell();

    FullMatrix<double> cell_matrix(dofs_per_cell, dofs_per_cell);
    Vector<double>     cell_force(dofs_per_cell);
    std::vector<types::global_dof_index> local_dofs(dofs_per_cell);
    std::vector<Tensor<2, dim>>          grad_u(n_q);
    std::vector<Tensor<1, dim>>          grad_phi(dofs_per_cell);
    std::vector<Tensor<2, dim>>          A_grad_phi(dofs_per_cell);
    std::vector<unsigned int>            component(dofs_per_cell);
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
      component[i] = fe.system_to_component_index(i).first;
    const FEValuesExtractors::Vector displacement(0);

    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        fe_values.reinit(cell);
        fe_values[displacement].get_function_gradients(solution, grad_u);
        cell_matrix = 0;
        cell_force  = 0;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const Tensor<2, dim> F =
              Tensor<2, dim>(unit_symmetric_tensor<dim>()) + grad_u[q];
            if (!(determinant(F) > 0))
              return false;
            const Tensor<2, dim> P   = material.piola(F);
            const Tensor<4, dim> A   = material.tangent(F);
            const double         JxW = fe_values.JxW(q);
            energy += material.energy(F) * JxW;

            // FE_Q^2 is primitive: grad N_i has the single nonzero row
            // component[i], equal to grad phi_i.
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              grad_phi[i] = fe_values.shape_grad(i, q);
            // (A : grad N_j)_kK = A_kKcL grad phi_j,L with c = component[j].
            for (unsigned int j = 0; j < dofs_per_cell; ++j)
              for (unsigned int k = 0; k < dim; ++k)
                for (unsigned int K = 0; K < dim; ++K)
                  {
                    double a = 0;
                    for (unsigned int L = 0; L < dim; ++L)
                      a += A[k][K][component[j]][L] * grad_phi[j][L];
                    A_grad_phi[j][k][K] = a;
                  }
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              {
                const unsigned int ci = component[i];
                cell_force(i) += (P[ci] * grad_phi[i]) * JxW;
                for (unsigned int j = 0; j < dofs_per_cell; ++j)
                  cell_matrix(i, j) += (A_grad_phi[j][ci] * grad_phi[i]) * JxW;
              }
          }
        cell->get_dof_indices(local_dofs);
        hanging_node_constraints.distribute_local_to_global(cell_force,
                                                            local_dofs,
                                                            internal_force);
        cell_force *= -1;
        homogeneous_constraints.distribute_local_to_global(cell_force,
                                                           local_dofs,
                                                           free_residual);
        // With matrix and vector, the inhomogeneities enter the rhs.
        constraints.distribute_local_to_global(
          cell_matrix, cell_force, local_dofs, system_matrix, system_rhs);
      }
    return true;
  }



  bool
  PlatesProblem::update_active_set(const double d)
  {
    const double R = physics::radius;
    // Tolerances that keep round-off from toggling a node at the contact
    // edge: a reaction counts as tensile below -1e-9 E R (Newton's
    // tolerance), a gap as penetration below -1e-10 R.
    const double tensile_tolerance     = 1e-9 * physics::youngs_modulus * R;
    const double penetration_tolerance = 1e-10 * R;
    bool         changed               = false;
    for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
      {
        // PDAS: active where lambda - c g > 0, with the contact force lambda
        // zero on inactive nodes and the gap g zero on active ones.
        bool now_active;
        if (active[k])
          {
            const double lambda = -internal_force[contact_y_dofs[k]];
            now_active          = lambda > -tensile_tolerance;
          }
        else
          {
            const double gap =
              R - d - (contact_points[k][1] + solution[contact_y_dofs[k]]);
            now_active = gap < -penetration_tolerance;
          }
        if (now_active != active[k])
          {
            active[k] = now_active;
            changed   = true;
          }
      }
    return changed;
  }



  StepResult
  PlatesProblem::solve_step(const unsigned int    step,
                            const double          d,
                            const Vector<double> &last_converged)
  {
    const double R = physics::radius;
    // Newton converges when the active nodes are on the plate and the
    // condensed residual is below 1e-9 E R (about 1e-8 of the nodal forces
    // at d = 0.2 R). Before that, the active set is already updated once
    // the residual is below 1e-5 E R (at most max_early_updates times per
    // step), which saves most Newton solves to full convergence for
    // intermediate sets.
    const double       tolerance          = 1e-9 * physics::youngs_modulus * R;
    const double       early_tolerance    = 1e-5 * physics::youngs_modulus * R;
    const double       on_plate_tolerance = 1e-12 * R;
    const unsigned int max_early_updates  = 10;
    const unsigned int max_newton_iterations  = 100;
    const unsigned int max_active_set_changes = 50;
    const unsigned int max_halvings           = 10;

    StepResult result;
    result.d = d;
    // The active sets for which Newton converged in this step: meeting one
    // again is a cycle of the active set method.
    std::vector<std::vector<bool>> converged_sets;
    // Stick: the active set is kept fixed after a cycle (see below).
    bool                frozen = false;
    std::vector<double> residuals;

    const auto fail = [&](const std::string &why) {
      std::ostringstream message;
      message << why << " in load step " << step << " (d = " << d / R
              << " R) after " << result.newton_iterations
              << " Newton iterations and " << result.active_set_changes
              << " active set changes; residuals:";
      for (const double r : residuals)
        message << ' ' << r;
      throw SolverFailure(message.str());
    };

    // Stick: an active node stays at its x of the last converged step (see
    // the header comment).
    if (law == ContactLaw::stick)
      for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
        stick_x[k] = last_converged[contact_x_dofs[k]];

    // The predictor's penetrating nodes start active.
    for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
      if (R - d - (contact_points[k][1] + solution[contact_y_dofs[k]]) < 0)
        active[k] = true;

    linear_solver.refactorize();
    Vector<double> update;
    bool           predictor_dropped = false;
    unsigned int   early_updates = 0, halvings = 0;
    while (true)
      {
        make_constraints(d, false, constraints);
        make_constraints(d, true, homogeneous_constraints);
        if (!assemble())
          {
            // A cell inverted: halve the last Newton update, or restart from
            // the last converged state if the predictor inverted it.
            if (update.size() > 0 && halvings < max_halvings)
              {
                update *= 0.5;
                solution -= update;
                ++halvings;
                continue;
              }
            if (update.size() == 0 && !predictor_dropped)
              {
                solution          = last_converged;
                predictor_dropped = true;
                continue;
              }
            fail("a cell inverted (det F <= 0)");
          }
        const double residual = free_residual.l2_norm();
        residuals.push_back(residual);
        if (!std::isfinite(residual))
          fail("the residual is not finite");
        // How far the active nodes are from where their constraints put them
        // (on the plate and, for stick, at the x anchor).
        double off_plate = 0;
        for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
          if (active[k])
            {
              off_plate = std::max(off_plate,
                                   std::abs(R - d - contact_points[k][1] -
                                            solution[contact_y_dofs[k]]));
              if (law == ContactLaw::stick && contact_x_free[k])
                off_plate =
                  std::max(off_plate,
                           std::abs(stick_x[k] - solution[contact_x_dofs[k]]));
            }
        const bool on_plate  = off_plate <= on_plate_tolerance;
        const bool converged = on_plate && residual <= tolerance;

        if (converged || (on_plate && residual <= early_tolerance &&
                          early_updates < max_early_updates))
          {
            if (converged && frozen)
              break;
            if (converged)
              {
                const auto repeated = std::find(converged_sets.begin(),
                                                converged_sets.end(),
                                                active);
                if (repeated != converged_sets.end())
                  {
                    if (law != ContactLaw::stick)
                      fail("the active set cycles");
                    // Stick: a node can be tensile when held and penetrate
                    // when free (its x anchor pulls it off the plate), so
                    // that no active set is consistent. Keep every node
                    // that is active somewhere in the cycle active and stop
                    // updating the set: the node stays stuck with a small
                    // tensile reaction, which is reported.
                    for (auto set = repeated; set != converged_sets.end();
                         ++set)
                      for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
                        if ((*set)[k])
                          active[k] = true;
                    frozen                = true;
                    result.cycle_resolved = true;
                    continue;
                  }
                converged_sets.push_back(active);
              }
            if (!frozen && update_active_set(d))
              {
                ++result.active_set_changes;
                if (!converged)
                  ++early_updates;
                if (result.active_set_changes > max_active_set_changes)
                  fail("the active set does not converge");
                continue;
              }
            if (converged)
              break;
          }

        if (result.newton_iterations >= max_newton_iterations)
          fail("Newton's method does not converge");
        // An inexact solve (1e-4 of the residual) keeps Newton's
        // convergence; the floor keeps it from chasing round-off.
        linear_solver.solve(
          system_matrix, system_rhs, update, 1e-4, 1e-2 * tolerance);
        constraints.distribute(update);
        solution += update;
        halvings = 0;
        ++result.newton_iterations;
      }

    // Reactions: the internal force at the constrained dofs.
    double plate = 0, symmetry_line = 0;
    for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
      if (active[k])
        plate -= internal_force[contact_y_dofs[k]];
    for (const auto i : symmetry_y_dofs)
      symmetry_line += internal_force[i];
    result.force                    = 2 * plate;
    result.force_from_symmetry_line = 2 * symmetry_line;
    result.energy                   = 4 * energy;

    result.first_inactive_x = R;
    for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
      {
        const double x = contact_points[k][0] + solution[contact_x_dofs[k]];
        if (active[k])
          {
            ++result.n_active;
            result.last_active_x = std::max(result.last_active_x, x);
            result.max_tension =
              std::max(result.max_tension, internal_force[contact_y_dofs[k]]);
          }
        else
          {
            result.first_inactive_x = std::min(result.first_inactive_x, x);
            result.max_penetration =
              std::max(result.max_penetration,
                       contact_points[k][1] + solution[contact_y_dofs[k]] -
                         (R - d));
          }
      }

    // The tangential reactions (stick) and the friction coefficient they
    // need, over all active nodes and over those inside 0.9 x the contact
    // half-width.
    for (unsigned int k = 0; k < contact_y_dofs.size(); ++k)
      if (active[k] && contact_x_free[k])
        {
          const double tangential = internal_force[contact_x_dofs[k]];
          const double normal     = -internal_force[contact_y_dofs[k]];
          const double x = contact_points[k][0] + solution[contact_x_dofs[k]];
          result.tangential_force += tangential;
          const double ratio = std::abs(tangential) / std::abs(normal);
          if (law != ContactLaw::stick)
            continue;
          if (ratio > result.needed_mu)
            {
              result.needed_mu   = ratio;
              result.needed_mu_x = x;
            }
          if (x <= 0.9 * result.last_active_x)
            result.needed_mu_inner = std::max(result.needed_mu_inner, ratio);
        }
    for (const auto i : symmetry_x_dofs)
      result.force_x_from_symmetry_line += internal_force[i];
    return result;
  }



  std::vector<StepResult>
  PlatesProblem::run(const std::vector<double> &d_over_R)
  {
    std::vector<StepResult> results;
    Vector<double>          previous(solution), current(solution);
    for (unsigned int n = 0; n < d_over_R.size(); ++n)
      {
        const double d = d_over_R[n] * physics::radius;
        current        = solution;
        // Predictor: extrapolate the last two converged states linearly.
        if (n >= 2)
          {
            const double d_1   = results[n - 1].d;
            const double ratio = (d - d_1) / (d_1 - results[n - 2].d);
            solution.sadd(1 + ratio, -ratio, previous);
          }
        results.push_back(solve_step(n, d, current));
        previous = current;
      }
    return results;
  }



  /**
   * The result of @p results at d / R = @p d_over_R (which must be a load
   * step).
   */
  const StepResult &
  at(const std::vector<StepResult> &results, const double d_over_R)
  {
    for (const auto &r : results)
      if (std::abs(r.d / physics::radius - d_over_R) < 1e-9)
        return r;
    throw std::logic_error("no load step at d = " + std::to_string(d_over_R) +
                           " R");
  }



  /**
   * The mesh of refinement level @p level >= 1: level - 1 global
   * refinements, then two refinements near the top point and three of the
   * layer of cells along the contact zone, so that each level halves the
   * cell sizes everywhere.
   */
  RefinementPlan
  refinement_plan(const unsigned int level)
  {
    RefinementPlan plan;
    plan.n_global = level - 1;
    plan.n_top    = 2;
    plan.n_band   = 3;
    return plan;
  }
} // namespace plates_fem



int
main(int argc, char *argv[])
{
  using namespace plates_fem;
  try
    {
      dealii::MultithreadInfo::set_thread_limit(1);
      unsigned int n_levels   = 6;
      std::string  output_dir = ".";
      ContactLaw   law        = ContactLaw::frictionless;
      bool         known_law  = true;
      if (argc > 1)
        n_levels = std::stoul(argv[1]);
      if (argc > 2)
        output_dir = argv[2];
      if (argc > 3)
        {
          const std::string mode = argv[3];
          if (mode == name(ContactLaw::stick))
            law = ContactLaw::stick;
          else
            known_law = mode == name(ContactLaw::frictionless);
        }
      if (n_levels < 1 || argc > 4 || !known_law)
        {
          std::cerr << "usage: " << argv[0]
                    << " [n_levels >= 1 [output_directory "
                       "[frictionless|stick]]]"
                    << std::endl;
          return 1;
        }
      // The output files: plates_fem.csv, plates_fem_convergence.csv for
      // frictionless plates, plates_fem_stick*.csv for stick.
      const std::string output_stem =
        output_dir + "/plates_fem" +
        (law == ContactLaw::stick ? "_" + name(law) : std::string());
      std::cout << "contact law: " << name(law) << std::endl;

      const NeoHookeanPlaneStrain material(physics::youngs_modulus,
                                           physics::poisson_ratio);
      const double                check = material.derivative_check();
      std::cout << "material derivative check (relative to mu + lambda): "
                << check << std::endl;
      if (check > 1e-6)
        throw std::logic_error("the material's derivatives are inconsistent");

      const double              R       = physics::radius;
      const std::vector<double> steps   = load_steps();
      const std::vector<double> table_d = {0.05, 0.1, 0.2};

      /**
       * The results of one level.
       */
      struct Level
      {
        unsigned int            level;
        types::global_dof_index n_dofs;
        std::vector<StepResult> results;
      };
      std::vector<Level> levels;

      dealii::Timer total_timer;
      for (unsigned int level = 1; level <= n_levels; ++level)
        {
          dealii::Timer        timer;
          const RefinementPlan plan = refinement_plan(level);
          PlatesProblem        problem(plan, law);
          std::cout << "level " << level << " (" << plan.n_global << " global, "
                    << plan.n_top << " top, " << plan.n_band
                    << " band refinements): " << problem.n_active_cells()
                    << " cells, " << problem.n_dofs()
                    << " dofs, contact node spacing "
                    << problem.contact_node_spacing() / R << " R" << std::endl;
          Level l{level, problem.n_dofs(), problem.run(steps)};

          unsigned int newton = 0, changes = 0, cycles = 0;
          double       balance = 0, balance_x = 0, work = 0, tension = 0,
                 penetration = 0;
          for (unsigned int n = 0; n < l.results.size(); ++n)
            {
              const auto &r = l.results[n];
              newton += r.newton_iterations;
              changes += r.active_set_changes;
              cycles += r.cycle_resolved;
              tension     = std::max(tension, r.max_tension);
              penetration = std::max(penetration, r.max_penetration);
              if (r.force > 0)
                {
                  balance =
                    std::max(balance,
                             std::abs(r.force_from_symmetry_line - r.force) /
                               r.force);
                  // Horizontal balance of the quarter: the plate's x force
                  // against the reaction of x = 0 (F is the full disk's).
                  balance_x = std::max(balance_x,
                                       std::abs(r.force_x_from_symmetry_line +
                                                r.tangential_force) /
                                         (0.5 * r.force));
                }
              // The work of the two plates, 2 int F dd (trapezoidal rule).
              if (n > 0)
                work += (r.d - l.results[n - 1].d) *
                        (r.force + l.results[n - 1].force);
            }
          const TangentSolver &solver = problem.tangent_solver();
          std::cout << "  " << timer.wall_time() << " s, " << newton
                    << " Newton iterations (" << solver.n_factorizations
                    << " factorizations, " << solver.n_cg_iterations
                    << " CG iterations), " << changes << " active set changes\n"
                    << "  checks: max |F_symmetry_line / F - 1| = " << balance
                    << ", max |x reactions of plate + x = 0| / (F / 2) = "
                    << balance_x
                    << ", plates' work / strain energy - 1 at the end = "
                    << work / l.results.back().energy - 1 << std::endl;
          if (law == ContactLaw::stick)
            std::cout << "  stick: " << cycles
                      << " load steps with a cycling active set (resolved by "
                         "keeping the cycle's nodes active); largest tensile "
                         "nodal reaction "
                      << tension << " N/m, largest penetration "
                      << penetration / R << " R" << std::endl;
          for (const double dR : table_d)
            {
              const StepResult &r = at(l.results, dR);
              // Johnson's contact half-width a = sqrt(4 F R / (pi E*)).
              const double a_johnson = std::sqrt(
                4 * r.force * R / (numbers::PI * physics::effective_modulus));
              std::cout << "  d = " << dR << " R: F = " << r.force << " N/m, "
                        << r.n_active << " active nodes, contact half-width "
                        << "in [" << r.last_active_x / R << ", "
                        << r.first_inactive_x / R << "] R (Johnson "
                        << a_johnson / R << " R)" << std::endl;
            }
          levels.push_back(std::move(l));
        }

      // The finest curve and the convergence table.
      const Level  &finest = levels.back();
      const bool    stick  = law == ContactLaw::stick;
      std::ofstream curve(output_stem + ".csv");
      curve << "d_over_R,d,force_per_thickness" << (stick ? ",needed_mu" : "")
            << '\n'
            << std::setprecision(10);
      for (const auto &r : finest.results)
        {
          curve << r.d / R << ',' << r.d << ',' << r.force;
          if (stick)
            curve << ',' << r.needed_mu;
          curve << '\n';
        }
      std::ofstream table(output_stem + "_convergence.csv");
      table << "level,n_dofs,F_0.05R,F_0.1R,F_0.2R\n" << std::setprecision(10);
      for (const auto &l : levels)
        {
          table << l.level << ',' << l.n_dofs;
          for (const double dR : table_d)
            table << ',' << at(l.results, dR).force;
          table << '\n';
        }
      curve.close();
      table.close();
      if (!curve || !table)
        throw std::runtime_error("cannot write the CSV files in " + output_dir);

      if (stick)
        {
          // Per load step of the finest level: the friction that stick needs
          // and the contact zone.
          std::cout
            << "\nstick, level " << finest.level
            << ": per load step F, the needed friction coefficient "
               "max |f_x| / |f_y| over the active nodes (and the "
               "node's current x) and over those inside 0.9 x the "
               "half-width, the plate's x force on the half "
               "x > 0 of the disk, and the contact half-width (between the "
               "outermost active and innermost inactive node)\n"
            << std::setw(8) << "d/R" << std::setw(12) << "F [N/m]"
            << std::setw(7) << "active" << std::setw(11) << "needed_mu"
            << std::setw(10) << "at x/R" << std::setw(10) << "inner"
            << std::setw(13) << "F_x [N/m]" << std::setw(24) << "half-width / R"
            << '\n';
          for (const auto &r : finest.results)
            {
              std::ostringstream width;
              width << std::fixed << std::setprecision(5) << '['
                    << r.last_active_x / R << ", " << r.first_inactive_x / R
                    << ']';
              std::cout << std::fixed << std::setprecision(4) << std::setw(8)
                        << r.d / R << std::setw(12) << r.force << std::setw(7)
                        << r.n_active << std::setw(11) << r.needed_mu
                        << std::setw(10) << r.needed_mu_x / R << std::setw(10)
                        << r.needed_mu_inner << std::scientific
                        << std::setprecision(3) << std::setw(13)
                        << r.tangential_force << std::setw(24) << width.str()
                        << '\n';
            }
          std::cout << std::defaultfloat << std::setprecision(6);
        }

      std::cout << "\nF [N/m] on one plate per unit thickness, and its "
                   "relative change from the level before\n"
                << std::setw(5) << "level" << std::setw(9) << "n_dofs";
      for (const double dR : table_d)
        std::cout << std::setw(12) << dR << " R" << std::setw(10) << "change";
      std::cout << '\n';
      for (unsigned int i = 0; i < levels.size(); ++i)
        {
          std::cout << std::setw(5) << levels[i].level << std::setw(9)
                    << levels[i].n_dofs;
          for (const double dR : table_d)
            {
              const double F = at(levels[i].results, dR).force;
              std::cout << std::fixed << std::setprecision(4) << std::setw(14)
                        << F << std::scientific << std::setprecision(2)
                        << std::setw(10);
              if (i > 0)
                std::cout << F / at(levels[i - 1].results, dR).force - 1;
              else
                std::cout << "";
            }
          std::cout << std::defaultfloat << std::setprecision(6) << '\n';
        }

      std::cout << "\nsmall d: F / ((pi/4) E* d), and F / F_Johnson\n";
      for (const double dR : {0.005, 0.01})
        {
          const double d = dR * R;
          const double F_linear =
            0.25 * numbers::PI * physics::effective_modulus * d;
          std::cout << "  d = " << dR << " R: Johnson's law "
                    << johnson_force(d) / F_linear << "; levels";
          for (const auto &l : levels)
            std::cout << ' ' << std::setprecision(5)
                      << at(l.results, dR).force / F_linear;
          std::cout << "; finest F / F_Johnson = "
                    << at(finest.results, dR).force / johnson_force(d)
                    << std::setprecision(6) << std::endl;
        }
      std::cout << "total run time " << total_timer.wall_time() << " s"
                << std::endl;
    }
  catch (const SolverFailure &e)
    {
      std::cerr << "plates_fem: the solver failed: " << e.what() << std::endl;
      return 1;
    }
  catch (const std::exception &e)
    {
      std::cerr << "plates_fem: " << e.what() << std::endl;
      return 1;
    }
  return 0;
}
