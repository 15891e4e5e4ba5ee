#ifndef mpmcd_simulator_h
#define mpmcd_simulator_h

#include <mpmcd/body/body_dofs.h>
#include <mpmcd/body/point_properties.h>
#include <mpmcd/contact/contact_solver.h>
#include <mpmcd/contact/outline.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/output/statistics.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/band_cholesky.h>
#include <mpmcd/time_integration/newton_monitor.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <deal.II/particles/particle_handler.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * One contact point of a step: a place on the common grid where body a
   * touches body b or a wall, with the contact frame (the normal points
   * from b into a) and the interpolation of each body's nodal field to it.
   */
  template <int dim>
  struct ContactPoint
  {
    /** The body on the side the normal points into. */
    unsigned int body_a;
    /** The other body, or numbers::invalid_unsigned_int for a wall. */
    unsigned int body_b;
    /** The wall, or numbers::invalid_unsigned_int for two bodies. */
    unsigned int wall;
    /** Where the contact is. */
    Point<dim> location;
    /** Unit normal, from b into a. */
    Tensor<1, dim> normal;
    /** Unit tangent: the normal turned by +90 degrees. */
    Tensor<1, dim> tangent;
    /** Geometric gap between the outlines along the normal. */
    double gap;
    /** Coulomb coefficient of the pair. */
    double friction;
    /** Compact nodes of body a and their interpolation weights. */
    std::vector<std::pair<unsigned int, double>> nodes_a;
    /** Compact nodes of body b and their weights (empty for a wall). */
    std::vector<std::pair<unsigned int, double>> nodes_b;
    /** A key that identifies the contact across steps (warm start). */
    std::tuple<unsigned int, unsigned int, NodeIndex> key;

    /**
     * Set everything but the nodes: the bodies (or the wall), where, the
     * frame from the unit normal @p n (2D: the tangent is n turned by +90
     * degrees), the gap, the friction coefficient and the key.
     */
    void
    set(const unsigned int                                       a,
        const unsigned int                                       b,
        const unsigned int                                       w,
        const Point<dim>                                        &x,
        const Tensor<1, dim>                                    &n,
        const double                                             g,
        const double                                             mu,
        const std::tuple<unsigned int, unsigned int, NodeIndex> &k)
    {
      body_a     = a;
      body_b     = b;
      wall       = w;
      location   = x;
      normal     = n;
      tangent[0] = -n[1];
      tangent[1] = n[0];
      gap        = g;
      friction   = mu;
      key        = k;
    }
  };



  /**
   * The nodal field of one body on its own cells (one mesh of the
   * multi-mesh) and its linear system.
   */
  template <int dim>
  struct BodyField
  {
    /** The body's compact node numbering. */
    BodyDofs<dim> dofs;
    /** Lumped nodal mass, per dof (the same for each component). */
    Vector<double> mass;
    /** Nodal velocity at the start of the step. */
    Vector<double> velocity;
    /** Nodal acceleration at the start of the step. */
    Vector<double> acceleration;
    /** External (body) force. */
    Vector<double> external_force;
    /**
     * Mass gradient sum_p m_p grad N_i(x_p), per dof (entry k dim + d is
     * component d at node k); it points out of the body.
     */
    Vector<double> mass_gradient;
    /** Displacement over the step, the Newton unknown. */
    Vector<double> displacement;
    /** Residual without contact forces at the current iterate. */
    Vector<double> residual;
    /** Nodal contact force at the current iterate. */
    Vector<double> contact_force;
    /** Velocity change of the contact impulses at the start of the step. */
    Vector<double> impulse_velocity;
    /**
     * The coupling of the tangent's entries (serial: the whole body). Built
     * on the body's owner rank and on every rank that holds a share of the
     * tangent (see Simulator::body_owner).
     */
    std::unique_ptr<SparsityPattern> sparsity;
    /**
     * Tangent K = K_material + 4/dt^2 M: complete on the owner rank after
     * assemble_and_factorise_tangent(); released elsewhere.
     */
    std::unique_ptr<SparseMatrix<double>> matrix;
    /**
     * Band Cholesky factorisation of the tangent ('direct' where the band
     * is narrow), on the owner rank.
     */
    std::unique_ptr<BandCholesky> band;
    /** Sparse LU factorisation of the tangent (otherwise), on the owner. */
    std::unique_ptr<SparseDirectUMFPACK> direct;
    /** Serial copy of the tangent for the AMG preconditioner (cg-amg). */
    std::unique_ptr<TrilinosWrappers::SparseMatrix> amg_matrix;
    /** AMG preconditioner (cg-amg), on the owner rank. */
    std::unique_ptr<TrilinosWrappers::PreconditionAMG> amg;
    /**
     * Whether a factorisation of a tangent on the current dofs exists (on
     * the owner rank; the flag is the same on every rank). With 'Solver/
     * Tangent update = when needed' it may be of an earlier state.
     */
    bool factorised = false;
    /** The time step of the factorised tangent's mass term 4/dt^2 M. */
    double factorised_dt = 0;
    /**
     * The nodal mass and the diagonal of the factorised tangent ('Tangent
     * update = when needed'): the drift of the mass term since
     * (Simulator::mass_drift()) decides when a kept tangent is renewed.
     */
    Vector<double> factorised_mass;
    /** See factorised_mass. */
    Vector<double> factorised_diagonal;
    /** The step (completed steps before it) whose state was factorised. */
    unsigned int factorised_step = 0;
  };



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
   * The state of a rigid body ('Bodies/Body k/Rigid'): in 2D three degrees
   * of freedom, the centre of mass and the rotation about it, with their
   * rates, replicated on every rank. Its nodal field holds the rigid motion
   * at the nodes, u_k = U + theta e_z x (x_k - X), so that the contact
   * operators see it like any other body.
   */
  template <int dim>
  struct RigidBodyState
  {
    /** Mass of the body's points. */
    double mass = 0;
    /** Moment of inertia of the points about the centre of mass. */
    double inertia = 0;
    /** Centre of mass at the start of the step. */
    Point<dim> center;
    /** Velocity of the centre of mass. */
    Tensor<1, dim> velocity;
    /** Angular velocity. */
    double angular_velocity = 0;
    /** Acceleration of the centre of mass. */
    Tensor<1, dim> acceleration;
    /** Angular acceleration. */
    double angular_acceleration = 0;
    /**
     * Inverse of sum_k m_k B_k^T B_k over the body's nodes, B_k the rigid
     * modes at node k: it maps nodal vectors in the range of the modes back
     * to the three rigid coordinates.
     */
    FullMatrix<double> nodal_gram_inverse;
  };



  /**
   * Per-step scratch data of one material point: its cell, nodes and shape
   * functions, stored in a vector indexed by get_local_index().
   */
  template <int dim>
  struct PointCache
  {
    /** The body. */
    unsigned int body;
    /** Number of nodes the point's shape functions reach. */
    unsigned int n_nodes;
    /** Compact indices of those nodes in the body's field. */
    std::array<unsigned int, BackgroundGrid<dim>::max_support> nodes;
    /** Shape values. */
    std::array<double, BackgroundGrid<dim>::max_support> values;
    /** Shape gradients. */
    std::array<Tensor<1, dim>, BackgroundGrid<dim>::max_support> gradients;
    /** Displacement gradient of the current Newton iterate. */
    Tensor<2, dim> displacement_gradient;
    /** First stress of the step's current Newton iterate. */
    Tensor<2, dim> step_stress;
  };



  /**
   * The simulator: one scene, run step by step. Its functions are grouped
   * by the phase of the step they belong to.
   */
  template <int dim>
  class Simulator
  {
  public:
    /**
     * Set up a scene from parsed parameters; @p prm is the handler they
     * came from (written to parameters.prm). Throws on an impossible scene
     * before anything is written.
     */
    Simulator(const Parameters<dim>  &parameters,
              const ParameterHandler &prm,
              const MPI_Comm          mpi_communicator);

    /**
     * Run to the end time.
     */
    void
    run();

    /**
     * Run @p n_steps steps (or to the end time), for tests. Output files
     * are written as in run().
     */
    void
    run_steps(const unsigned int n_steps);

    /**
     * The statistics collected so far.
     */
    const Statistics &
    get_statistics() const;

    /**
     * The tangent factorisations of all bodies since the start of the run
     * (see 'Solver/Tangent update').
     */
    unsigned long int
    n_tangent_factorisations() const;

    /**
     * The particle handler (for tests).
     */
    const Particles::ParticleHandler<dim> &
    get_particle_handler() const;

    /**
     * The background grid (for tests).
     */
    const BackgroundGrid<dim> &
    get_grid() const;

    /**
     * Number of bodies.
     */
    unsigned int
    n_bodies() const;

    /**
     * The nodal field of body @p b of the current step (for tests).
     */
    const BodyField<dim> &
    get_body_field(const unsigned int b) const;

    /**
     * The rank that assembles the complete tangent of body @p b, factorises
     * it and solves with it (for a rigid body: the rank that computes its
     * share of the contact compliance).
     */
    unsigned int
    body_owner(const unsigned int b) const;

    /**
     * The outline of body @p b (for tests).
     */
    const Outline<dim> &
    get_outline(const unsigned int b) const;

    /**
     * The contacts of the current step (for tests).
     */
    const std::vector<ContactPoint<dim>> &
    get_contacts() const;

    /**
     * Contact forces (normal, tangential per contact) of the current step.
     */
    const Vector<double> &
    get_contact_forces() const;

    /**
     * Contact impulses (normal, tangential per contact) at the start of the
     * current step ('Contact/Gap rule = inelastic'; zero otherwise).
     */
    const Vector<double> &
    get_contact_impulses() const;

    /**
     * The convergence history of the last step's Newton iterations.
     */
    const NewtonMonitor &
    get_newton_monitor() const;

    /**
     * The contact problem of the last Newton iteration (for tests).
     */
    const ContactProblem &
    get_contact_problem() const;

    /**
     * Apply nodal forces @p f (one vector per body) to the bodies' tangents
     * and return the resulting end-of-step velocity changes (2/dt) K^{-1} f,
     * for tests of the contact compliance. Uses the current factorisations.
     */
    std::vector<Vector<double>>
    velocity_response(const std::vector<Vector<double>> &f);

    /**
     * Continue the run whose checkpoint is in the output directory
     * @p directory (its checkpoint.bin): the state at the end of the step it
     * was written in replaces the initial one, statistics.csv is rewritten
     * with the rows up to that step, and run() goes on from there. Refused,
     * before any output is touched, if the checkpoint is missing or damaged
     * or if a parameter other than 'Time/End time', 'Output/...' and
     * 'Checkpoint/...' differs from the run that wrote it. The number of
     * ranks may differ.
     */
    void
    resume(const std::string &directory);

    /**
     * Write a checkpoint of the current state to checkpoint.bin in the
     * output directory (run() does so as 'Checkpoint/...' asks).
     */
    void
    write_checkpoint();

    /**
     * Number of times the grid has been repartitioned among the ranks
     * ('Load balance/...'), the first partition by weight included.
     */
    unsigned int
    n_repartitions() const;

    /**
     * The imbalance of the current partition: the largest rank's weight
     * (its cells plus 'Load balance/Point weight' per material point) over
     * the mean; 1 on one rank.
     */
    double
    load_imbalance() const;

    /**
     * For tests: if set, called on rank 0 in the middle of writing a
     * checkpoint file (half of it written, the last one untouched).
     */
    std::function<void()> checkpoint_interruption;

    // ---------------------------------------------------------------------
    /** @name Setup, once per run */
    /** @{ */
  private:
    /**
     * Seed each body's material points and outline.
     */
    void
    seed_bodies();

    /**
     * Check that the scene is possible: bodies inside the grid, no body
     * overlapping a wall.
     */
    void
    validate_scene() const;

    /**
     * Create the output directory (checking that it is writable) and write
     * parameters.prm.
     */
    void
    prepare_output();

    /**
     * Insert the material points at @p positions with ids @p ids and
     * properties @p properties (PointProperty::n_properties per point, one
     * after another) that lie in this rank's cells, in the order given.
     * Every rank passes every point.
     */
    void
    insert_points(const std::vector<Point<dim>>            &positions,
                  const std::vector<types::particle_index> &ids,
                  const std::vector<double>                &properties);
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Load balance */
    /** @{ */

    /**
     * Repartition the grid's cells among the ranks by the weights of their
     * material points, if 'Load balance/...' asks for it: always when
     * @p initial (after seeding or resuming), else when the imbalance
     * exceeds the threshold at a check. The points travel with their cells.
     */
    void
    balance_load(const bool initial);

    /**
     * Repartition the cells with the weights in partition_weights.
     */
    void
    repartition();
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Checkpoint and restart */
    /** @{ */

    /**
     * Whether a checkpoint is due after the step just completed
     * ('Checkpoint/Interval', 'Checkpoint/Wall time interval'); the same
     * answer on every rank.
     */
    bool
    checkpoint_due() const;

    /**
     * Every parameter value of the run that a restart must not change.
     */
    std::map<std::string, std::string>
    fixed_parameter_values() const;

    /**
     * Write the state replicated on every rank (everything but the material
     * points) to, or read it from, the boost archive @p ar.
     */
    template <class Archive>
    void
    serialize_replicated_state(Archive &ar);
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Phase 1-3 of a step: the bodies' own meshes and the transfer
     * of the points to the grid */
    /** @{ */

    /**
     * Half width of the domain of body @p b's points for the shape
     * functions (0 for linear shape functions).
     */
    double
    point_half_width(const unsigned int b) const;

    /**
     * Rebuild every body's compact node numbering from its points, and
     * choose each body's owner rank (the rank with most of its points);
     * the points' shape values and gradients go into the cache.
     */
    void
    setup_body_dofs();

    /**
     * The compact node indices of the points' shape functions in the cache,
     * once per step after setup_body_dofs().
     */
    void
    compute_point_cache();

    /**
     * Nodal mass, velocity, acceleration and body force from the points.
     */
    void
    particles_to_grid();
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Phase 4: contact detection */
    /** @{ */

    /**
     * Find the candidate contacts of the step: where a body's support meets
     * a wall, with normals and gaps from the outlines.
     */
    void
    find_contacts();

    /**
     * Contacts between body @p b and wall @p w.
     */
    void
    find_wall_contacts(const unsigned int b, const unsigned int w);

    /**
     * Contacts between body @p b and wall @p w on the body's outline: one at
     * every marker within the activation distance of the wall.
     */
    void
    find_wall_outline_contacts(const unsigned int b, const unsigned int w);

    /**
     * Contacts between bodies: at every node where two or more bodies have
     * mass, one candidate per pair, with the normal from the mass gradients
     * and the gap between the outlines along it.
     */
    void
    find_body_contacts();

    /**
     * Under the 'inelastic' gap rule: the impulses at the start of the step
     * that stop the contacts which would otherwise have to bounce back
     * (their start velocity closes more than the gap), with the lumped-mass
     * compliance of an instant, Signorini and Coulomb; they change the
     * bodies' start velocities.
     */
    void
    apply_contact_impacts();
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Phase 5: the implicit solve */
    /** @{ */

    /**
     * One step of size @p step_size: transfer to the grid, contact
     * detection, the Newton solve, transfer to the points, walls. A step
     * whose solve fails is redone as two of half the size, at most
     * 'Time/Max step halvings' deep (@p level counts the halvings so far).
     */
    void
    advance(const double step_size, const unsigned int level);

    /**
     * One step of an adaptive run ('Time/Adaptive'): tries the step size
     * chosen after the last step (clipped to the end time), cuts and redoes
     * it while it fails or exceeds 'Time/Displacement limit', then chooses
     * the next size.
     */
    void
    advance_adaptive();

    /**
     * The part of a step that a failure may abandon: transfer to the grid,
     * contact detection and the Newton solve with dt = @p step_size. Throws
     * on a numerical failure; nothing of the points has changed then, but
     * the rigid bodies' states must be restored by the caller.
     */
    void
    attempt_step(const double step_size);

    /**
     * The rest of a step whose solve succeeded: transfer to the points,
     * time and walls advanced.
     */
    void
    complete_step();

    /**
     * Whether a failed step may be redone smaller (halvings or adaptive
     * steps): then the solve gives up early on a hopeless step.
     */
    bool
    steps_may_be_redone() const;

    /**
     * The message of a numerical failure in the current step: "Numerical
     * failure in step N (t = a s to b s), Newton iteration k: @p what"
     * (without the iteration when @p iteration is 0).
     */
    std::string
    failure_message(const unsigned int iteration,
                    const std::string &what) const;

    /**
     * Newton iterations with the contact problem; throws with the residual
     * history if they do not converge.
     */
    void
    solve_time_step();

    /**
     * Trial stresses at the current iterate and the residual without
     * contact, R = f_ext + f_int - M a(u).
     */
    void
    assemble_residual();

    /**
     * The smallest det(I + grad u) over the material points of all
     * deformable bodies at the current iterate u, over all ranks: at or
     * below zero the iterate inverts a point.
     */
    double
    smallest_step_jacobian() const;

    /**
     * The largest displacement of a material point of a deformable body at
     * the current iterate, over all ranks (infinity if one is not finite).
     */
    double
    largest_point_displacement() const;

    /**
     * The displacement of every outline marker that moves with its body's
     * nodes ('Contact/Outline motion = nodes') at the current iterate, into
     * marker_moves; returns the largest and its body (infinity if one is
     * not finite).
     */
    std::pair<unsigned int, double>
    compute_marker_moves();

    /**
     * The tangent and its factorisation of every body that has none
     * (BodyField::factorised false) at the current iterate; returns how many
     * bodies were factorised.
     */
    unsigned int
    assemble_and_factorise_tangent();

    /**
     * The material part of the tangents to be renewed, summed over the
     * points in floating point (in the order of the points, and over the
     * ranks for a body whose points several ranks hold).
     */
    void
    assemble_tangents();

    /**
     * The same in exact sums ('Solver/Reproducible sums'): the entries on
     * and above the diagonal, mirrored below, independent of the order of
     * the points and of the ranks.
     */
    void
    assemble_tangents_exactly();

    /**
     * A point's material state for the step: its stress and deformation
     * gradient at the start of the step (from its properties @p props) and
     * the displacement gradient @p grad_u of the current iterate.
     */
    MaterialState<dim>
    point_state(const ArrayView<const double> &props,
                const Tensor<2, dim>          &grad_u) const;

    /**
     * How far body @p b's mass term has moved from its kept factorisation:
     * max_i 4/dt^2 |m_i - m_i,factorised| / K_ii,factorised (infinity
     * without one).
     */
    double
    mass_drift(const unsigned int b) const;

    /**
     * This rank's share of the solution of K x = f for body @p b (f
     * replicated on all ranks): the solution on the body's owner rank, zero
     * on the others; for a rigid body, the solution on every rank.
     * reduce_over_owners() makes the shares whole.
     */
    void
    solve_linear(const unsigned int    b,
                 const Vector<double> &f,
                 Vector<double>       &x);

    /**
     * Sum the shares @p x of solve_linear() (one vector per body) over the
     * ranks, in one exchange for all deformable bodies, so that every rank
     * holds every solution.
     */
    void
    reduce_over_owners(std::vector<Vector<double>> &x) const;

    /**
     * The compliance G = (2/dt) H K^{-1} H^T of the contacts.
     */
    void
    assemble_contact_compliance();

    /**
     * With 'Contact/Compliance = as needed': add to G the columns of the
     * contacts @p new_contacts (sorted, not yet in G) with all their rows.
     * For each body they touch, its owner solves once with the body's
     * tangent per new direction and takes the entries h_i . x_j of every
     * direction i on the body; the values of all bodies travel in one
     * exchange.
     */
    void
    add_compliance_columns(const std::vector<unsigned int> &new_contacts);

    /**
     * Sum the compliance entries @p values of every body over the ranks (each
     * body's owner computed its own, the others hold zeros) and add
     * (2/dt) times them to G: per body b in turn, the row-major block of
     * @p rows[b] by @p columns[b].
     */
    void
    add_compliance_blocks(
      const std::vector<std::vector<std::pair<unsigned int, unsigned int>>>
        &rows,
      const std::vector<std::vector<std::pair<unsigned int, unsigned int>>>
                          &columns,
      std::vector<double> &values);

    /**
     * The contact solve of a Newton iteration with 'Contact/Compliance = as
     * needed': Gauss-Seidel on the contacts whose columns are in G, which
     * are first those with a warm-start force or a free velocity below
     * their bound; then every contact outside G whose end velocity with the
     * forces found falls below its bound gets its columns, and the solve is
     * repeated from those forces, until no contact outside G would take a
     * force. Returns the sweeps of all solves and the last one's
     * convergence.
     */
    ContactSolverResult
    solve_contacts_as_needed();

    /**
     * Nodal forces of the contact forces @p forces on body @p b.
     */
    void
    contact_nodal_forces(const unsigned int    b,
                         const Vector<double> &forces,
                         Vector<double>       &nodal) const;

    /**
     * Relative velocities in the contact frames of the nodal velocities
     * @p v (one vector per body); walls move with their velocity.
     */
    Vector<double>
    relative_velocities(const std::vector<Vector<double>> &v) const;
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Rigid bodies: three degrees of freedom through the same
     * operators */
    /** @{ */

    /**
     * Whether body @p b is rigid.
     */
    bool
    is_rigid(const unsigned int b) const;

    /**
     * Mass, centre and inertia of the rigid bodies from their points, and
     * their initial motion; once at the start.
     */
    void
    initialize_rigid_bodies();

    /**
     * After the transfer to the grid: the rigid bodies' nodal velocity and
     * acceleration become the rigid motion at the nodes.
     */
    void
    set_rigid_nodal_fields();

    /**
     * The generalised force B^T f (force, then moment about the centre) of
     * the nodal vector @p f of rigid body @p b.
     */
    Vector<double>
    rigid_resultant(const unsigned int b, const Vector<double> &f) const;

    /**
     * The nodal vector B q of the rigid coordinates @p q of body @p b.
     */
    void
    rigid_to_nodes(const unsigned int    b,
                   const Vector<double> &q,
                   Vector<double>       &nodal) const;

    /**
     * The rigid coordinates of a nodal vector @p u of body @p b that lies in
     * the range of its modes (mass-weighted least squares, exact there).
     */
    Vector<double>
    rigid_from_nodes(const unsigned int b, const Vector<double> &u) const;

    /**
     * The residual of rigid body @p b at the current displacement: the
     * generalised external force minus the inertia of the trapezoidal rule,
     * spread over the nodes so that B^T r is that generalised residual.
     */
    void
    assemble_rigid_residual(const unsigned int b);

    /**
     * The instantaneous compliance W of the contacts on rigid bodies
     * (d_c . d_c' / m + (r_c x d_c)(r_c' x d_c') / I), added to @p W.
     */
    void
    add_rigid_impact_compliance(ContactCompliance &W) const;

    /**
     * Apply the impulses @p impulses (normal, tangential per contact) to the
     * rigid bodies' state and nodal start velocities.
     */
    void
    apply_rigid_impulses(const Vector<double> &impulses);

    /**
     * Move the rigid bodies' points and outlines by their converged step
     * (the rotation exactly) and update their state.
     */
    void
    rigid_grid_to_particles();
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Phase 6: back to the points */
    /** @{ */

    /**
     * The weights that interpolate body @p b's nodal field at @p x: Q1 over
     * the nodes of x's cell where the body has mass, normalised to sum 1
     * (empty if it has none). Outline markers move, and wall contacts on
     * them see the body's velocity, through these weights.
     */
    void
    interpolation_weights(
      const unsigned int                            b,
      const Point<dim>                             &x,
      std::vector<std::pair<unsigned int, double>> &weights) const;

    /**
     * Update the points from the converged step and move the outlines.
     */
    void
    grid_to_particles();

    /**
     * Move the outlines whose markers are attached to material points
     * ('Contact/Outline motion = points') to x_p + F_p d, and refine them.
     */
    void
    move_anchored_outlines();
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Phase 7: the walls move */
    /** @{ */

    /**
     * The force of the bodies on wall @p w in the step just solved (contact
     * forces and the mean force of the start impulses).
     */
    Tensor<1, dim>
    wall_force(const unsigned int w) const;

    /**
     * Move every wall by its velocity over the step just solved; a
     * stress-controlled wall then sets its velocity for the next step from
     * the stress it measured.
     */
    void
    move_walls();

    /**
     * Width of the box ('Box/Walls'): the distance of the right wall from
     * the left along the left wall's normal.
     */
    double
    box_width() const;

    /**
     * Height of the box: the distance of the top wall from the bottom along
     * the bottom wall's normal.
     */
    double
    box_height() const;
    /** @} */

    // ---------------------------------------------------------------------
    /** @name Phase 8: measurements and output */
    /** @{ */

    /**
     * Per body: the bodies it touches in the current step (a contact with a
     * positive normal force or impulse), sorted.
     */
    std::vector<std::vector<unsigned int>>
    touching_bodies() const;

    /**
     * The area covered by two bodies' outlines at once, summed over the
     * pairs of bodies with contact candidates.
     */
    double
    total_overlap_area() const;

    /**
     * Write bodies-NNNNN.csv: per body its centroid, area, the number of
     * bodies it touches and its elongation.
     */
    void
    write_body_table();

    /**
     * Write the packing at the end of the run ('Packing/Write file').
     */
    void
    write_final_packing() const;

    /**
     * Append the step's row to the statistics.
     */
    void
    record_statistics();

    /**
     * Update the energy balance with the step just taken: @p energy the
     * bodies' kinetic plus strain energy, @p mass_moment the sum of m x
     * over the points.
     */
    void
    update_energy_balance(const double          energy,
                          const Tensor<1, dim> &mass_moment);

    /**
     * Stop the run if the energy (@p energy, for the message) exceeds the
     * initial energy plus the work done by more than 'Time/Energy growth
     * limit' of the energy exchanged.
     */
    void
    check_energy_balance(const double energy) const;

    /**
     * Write the ParaView files of the current state.
     */
    void
    write_fields();

    /**
     * The one-line progress report.
     */
    void
    report_progress(const bool final);
    /** @} */

    // ---------------------------------------------------------------------
    /** @name State */
    /** @{ */
    const Parameters<dim>       &parameters;
    const ParameterHandler      &prm;
    MPI_Comm                     mpi_communicator;
    ConditionalOStream           pcout;
    ConditionalOStream           timer_stream;
    std::unique_ptr<TimerOutput> timer;

    BackgroundGrid<dim>             grid;
    Particles::ParticleHandler<dim> particle_handler;
    std::vector<Outline<dim>>       outlines;
    /**
     * A bucket index of each outline for the gap queries of
     * find_contacts(), built there (valid while the outlines do not move).
     */
    std::vector<OutlineSearch<dim>> outline_searches;
    types::particle_index           n_initial_particles;

    std::vector<BodyField<dim>> fields;
    /**
     * Per body: the rank that owns its tangent (body_owner()), whether its
     * points lie on more than one rank or on another rank than the owner
     * (then the ranks' shares of the tangent are summed on the owner), and
     * whether this rank holds some of its points. Set by setup_body_dofs()
     * each step; a kept factorisation keeps its owner.
     */
    std::vector<unsigned int>        owner_rank;
    std::vector<bool>                body_split;
    std::vector<bool>                body_here;
    std::vector<RigidBodyState<dim>> rigid_states;
    std::vector<PointCache<dim>>     cache;
    /**
     * The global nodes of each point's shape functions (by local index),
     * from setup_body_dofs() to compute_point_cache().
     */
    std::vector<std::array<NodeIndex, BackgroundGrid<dim>::max_support>>
      support_nodes;
    /**
     * The points' step tangents (by local index), between the two passes
     * of assemble_and_factorise_tangent().
     */
    std::vector<Tensor<4, dim>> point_tangents;

    std::vector<WallState<dim>> wall_states;
    double                      initial_box_height;

    /**
     * Energy balance, updated by record_statistics(): the kinetic plus
     * strain energy at the start, the work done on the bodies since (by
     * walls and gravity), the sum of its magnitude per step, and what the
     * last step started from (its time, the sum of m x over the points, the
     * walls' points).
     */
    struct EnergyBalance
    {
      double initial_energy = 0;
      double work           = 0;
      double exchanged      = 0;
      /** (energy - initial - work) / (initial + exchanged). */
      double relative_excess = 0;
      /** Time of the last update. */
      double                  time = 0;
      Tensor<1, dim>          mass_moment;
      std::vector<Point<dim>> wall_points;
    } energy_balance;

    /**
     * Per body, the displacement of each outline marker over the step when
     * the markers move with the nodes (empty otherwise): computed once at
     * the converged iterate by compute_marker_moves(), applied by
     * grid_to_particles().
     */
    std::vector<std::vector<Tensor<1, dim>>> marker_moves;

    std::vector<ContactPoint<dim>> contacts;
    ContactProblem                 contact_problem;
    /**
     * Per contact, whether its columns are in contact_problem.compliance
     * (all of them with 'Contact/Compliance = all candidates').
     */
    std::vector<bool> contact_in_compliance;
    Vector<double>    contact_forces;
    Vector<double>    contact_impulses;
    std::map<std::tuple<unsigned int, unsigned int, NodeIndex>,
             std::pair<double, double>>
      previous_forces;

    double       time;
    double       dt;
    unsigned int step;
    unsigned int newton_iterations;
    unsigned int contact_sweeps;
    /** Halvings of Newton increments that inverted a point, this step. */
    unsigned int newton_halvings;
    /** Steps of reduced size that made up the last step (1: none). */
    unsigned int n_substeps;
    /** Cuts of the step size before the last step succeeded (adaptive). */
    unsigned int n_time_step_cuts;
    /**
     * The largest displacement of a material point of a deformable body in
     * the last step (at its last Newton iterate).
     */
    double max_point_displacement;
    /** Size of the next step of an adaptive run. */
    double                                      next_time_step;
    unsigned int                                output_index;
    NewtonMonitor                               monitor;
    Statistics                                  statistics;
    std::vector<std::pair<double, std::string>> particle_records;
    std::vector<std::pair<double, std::string>> grid_records;
    std::vector<std::pair<double, std::string>> outline_records;
    std::vector<std::pair<double, std::string>> contact_records;
    /**
     * The XDMF time series of the particle, grid and contact clouds written
     * with 'Output/Format = hdf5' (one entry per output, on every rank);
     * saved in checkpoints, so that a restarted run's .xdmf files still list
     * the outputs before the restart.
     */
    std::vector<XDMFEntry> particle_xdmf_entries;
    /** See particle_xdmf_entries. */
    std::vector<XDMFEntry> grid_xdmf_entries;
    /** See particle_xdmf_entries. */
    std::vector<XDMFEntry>                contact_xdmf_entries;
    std::chrono::steady_clock::time_point start_wall_time;
    std::chrono::steady_clock::time_point last_progress;
    /** When the last checkpoint was written (or the run started). */
    std::chrono::steady_clock::time_point last_checkpoint_time;
    /** The step of the last checkpoint written or resumed from. */
    unsigned int last_checkpoint_step = 0;
    /**
     * The weight of every cell of the grid (by BackgroundGrid::cell_index())
     * in the last partition; empty before the first. Kept in checkpoints, so
     * that a restart on as many ranks partitions the grid the same way.
     */
    std::vector<unsigned int> partition_weights;
    /** Repartitions so far. */
    unsigned int repartitions = 0;
    /**
     * Whether the next step renews every tangent ('Solver/Tangent update =
     * when needed'): set after a checkpoint, so that a restarted run and the
     * run that goes on factorise the same states.
     */
    bool renew_tangents = true;
    /** Tangent factorisations (of all bodies) since the start of the run. */
    unsigned long int n_factorisations = 0;
    /** @} */
  };
} // namespace mpmcd

#endif
