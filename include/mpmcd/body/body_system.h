#ifndef mpmcd_body_body_system_h
#define mpmcd_body_body_system_h

#include <mpmcd/body/body.h>
#include <mpmcd/body/point_properties.h>
#include <mpmcd/contact/contact_solver.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/material/material.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <deal.II/particles/particle_handler.h>

#include <utility>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  template <int dim>
  class ContactSet;

  template <int dim>
  class Walls;

  /**
   * All bodies of a scene and their material points: the transfers between
   * the points and the bodies' nodal fields, the residual and the tangent,
   * its factorisation and the solves, for every body. Deformable and rigid
   * bodies are behind this one interface: whether a body is rigid is known
   * here and nowhere else. The loops over the bodies are here too: the
   * per-body work runs on threads over the bodies (for_each_index()), each
   * body's sums in the same order whatever the number of threads, so that
   * the results do not depend on it (doc/design.md, "Threads").
   *
   * The functions are grouped by the phase of the step they belong to;
   * each says in which file it is implemented.
   */
  template <int dim>
  class BodySystem
  {
  public:
    /**
     * The bodies of @p parameters on the grid @p grid, timed by @p clock
     * (for the step size and the messages of failures). No points yet:
     * seed() makes them.
     */
    BodySystem(const Parameters<dim>     &parameters,
               const BackgroundGrid<dim> &grid,
               const TimeStepper         &clock,
               const MPI_Comm             mpi_communicator);

    /** @name Setup (source/body/seeding.cc) */
    /** @{ */

    /**
     * Seed each body's material points and outline.
     */
    void
    seed();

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

    /**
     * Mass, centre and inertia of the rigid bodies from their points, and
     * their initial motion; once at the start (source/body/rigid.cc).
     */
    void
    initialize_rigid_bodies();

    /**
     * The walls that cut the GIMP points' domains: a point's domain ends at
     * the plane of every wall it reaches (along the grid direction closest
     * to the wall's normal), so that the nodes beyond a wall's cell get no
     * share of a point, which would leave them a sliver of mass and
     * stiffness free of any contact. Issue 23.
     */
    void
    set_walls(const Walls<dim> &walls);
    /** @} */

    /** @name 1. Transfer to the grid (source/body/transfer.cc) */
    /** @{ */

    /**
     * Every body's node numbering from its points (and its owner rank), the
     * points' shape functions, and the nodal mass, velocity, acceleration
     * and body force from the points; rigid bodies get the rigid motion at
     * their nodes.
     */
    void
    transfer_to_grid();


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
    /** @} */

    /** @name 3. Impacts (source/body/rigid.cc, source/body/solve.cc) */
    /** @{ */

    /**
     * Add the instantaneous compliance H M^-1 H^T of the contacts @p contacts
     * to @p W: lumped nodal masses for a deformable body, the mass and
     * inertia for a rigid one.
     */
    void
    add_impact_compliance(const ContactSet<dim>  &contacts,
                          ContactCompliance<dim> &W) const;

    /**
     * Apply the contact impulses @p impulses (normal, tangential per contact
     * of @p contacts) to the bodies' start velocities.
     */
    void
    apply_impulses(const ContactSet<dim> &contacts,
                   const Vector<double>  &impulses);
    /** @} */

    /** @name 4. Newton's method (source/body/solve.cc, source/body/tangent.cc)
     */
    /** @{ */

    /**
     * Whether no body's tangent changes with its displacement (linear
     * materials, rigid bodies).
     */
    bool
    tangent_is_constant() const;

    /**
     * The predictor: the displacement of constant acceleration over the
     * step.
     */
    void
    predict();

    /**
     * Decide which tangents to renew in Newton iteration @p k ('Solver/
     * Tangent update'): at the first iteration those without a
     * factorisation and, with 'when needed', the kept ones whose mass term
     * drifted by more than 'Solver/Tangent drift'; later every one in
     * Newton's method; with 'when needed' at the third iteration those kept
     * from an earlier step, from the fourth all (of a non-constant tangent).
     */
    void
    select_tangents_to_renew(const unsigned int k);

    /**
     * Trial stresses at the current iterate and the residual without
     * contact, R = f_ext + f_int - M a(u).
     */
    void
    assemble_residual();

    /**
     * The tangent and its factorisation of every body that has none at the
     * current iterate; returns how many bodies were factorised.
     */
    unsigned int
    assemble_and_factorise();

    /**
     * Whether the bodies' solves may run on threads, one body each: not
     * with 'Solver/Linear solver = cg amg' (Trilinos' AMG is not known to be
     * thread safe).
     */
    bool
    solves_on_threads() const;

    /**
     * This rank's share of the solution of K x = f for body @p b (f
     * replicated on all ranks): the solution on the body's owner rank, zero
     * on the others; for a rigid body, the solution on every rank.
     * reduce_over_owners() makes the shares whole.
     */
    void
    solve_linear(const unsigned int    b,
                 const Vector<double> &f,
                 Vector<double>       &x) const;

    /**
     * Sum the shares @p x of solve_linear() (one vector per body) over the
     * ranks, in one exchange for all deformable bodies, so that every rank
     * holds every solution.
     */
    void
    reduce_over_owners(std::vector<Vector<double>> &x) const;

    /**
     * The free increments K^-1 R of every body (on every rank) into
     * @p free_increment.
     */
    void
    solve_free(std::vector<Vector<double>> &free_increment) const;

    /**
     * The end-of-step nodal velocities 2/dt (u + du) - v of the current
     * iterate u changed by @p increment (one vector per body).
     */
    std::vector<Vector<double>>
    end_velocities(const std::vector<Vector<double>> &increment) const;

    /**
     * The nodal contact forces H^T f of every body from the contact forces
     * of @p contacts (zero with @p none).
     */
    void
    set_contact_forces(const ContactSet<dim> &contacts, const bool none);

    /**
     * The norms of a Newton increment for the convergence test.
     */
    struct IncrementNorms
    {
      /** |du|^2. */
      double increment_square = 0;
      /** |u|^2 after the increment. */
      double displacement_square = 0;
      /** du . (R + H^T f). */
      double energy = 0;
    };

    /**
     * The Newton increment du = du_free + K^-1 H^T f (without the
     * correction when @p without_contacts), into @p increment, and the
     * displacement moved by it; returns its norms.
     */
    IncrementNorms
    correct(const std::vector<Vector<double>> &free_increment,
            const bool                         without_contacts,
            std::vector<Vector<double>>       &increment);

    /**
     * Move every body's displacement by @p factor times @p increment (the
     * line search of a Newton increment that inverts a point).
     */
    void
    add_to_displacements(const double                       factor,
                         const std::vector<Vector<double>> &increment);

    /**
     * On body @p b's owner rank: the entries h_i . K^-1 h_j of its block
     * of the contact compliance for the unit forces @p h (dense, one per
     * direction), row-major into @p values (m by m).
     */
    void
    compliance_block(const unsigned int                 b,
                     const std::vector<Vector<double>> &h,
                     double                            *values) const;

    /**
     * On body @p b's owner rank: the entries h_i . K^-1 g_j for the unit
     * forces @p rows (sparse, (dof, value)) and @p columns, row-major into
     * @p values (rows by columns); only the entries of K^-1 g_j at the
     * rows' dofs are computed.
     */
    void
    compliance_columns(
      const unsigned int                                               b,
      const std::vector<std::vector<std::pair<unsigned int, double>>> &rows,
      const std::vector<std::vector<std::pair<unsigned int, double>>> &columns,
      double *values) const;

    /**
     * Apply nodal forces @p f (one vector per body) to the bodies' tangents
     * and return the end-of-step velocity changes (2/dt) K^{-1} f.
     */
    std::vector<Vector<double>>
    velocity_response(const std::vector<Vector<double>> &f) const;

    /**
     * The smallest det(I + grad u) over the material points of all
     * deformable bodies at the current iterate u, over all ranks: at or
     * below zero the iterate inverts a point.
     */
    double
    smallest_step_jacobian() const;

    /**
     * Per body, the smallest and the largest det F of its material points
     * at the end of the step that the current iterate u would give,
     * F = (I + grad u) F_n, over all ranks (a collective call): the range of
     * the volume ratio V / V^0 after the step. (1, 1) for a rigid body and
     * one without points; the smallest is -1 where a determinant is not
     * finite.
     */
    std::vector<std::pair<double, double>>
    jacobian_ranges() const;

    /**
     * The largest displacement of a material point of a deformable body at
     * the current iterate, over all ranks (infinity if one is not finite).
     */
    double
    largest_point_displacement() const;

    /**
     * The displacement of every outline marker that moves with its body's
     * nodes ('Contact/Outline motion = nodes') at the current iterate;
     * returns the largest and its body (infinity if one is not finite).
     */
    std::pair<unsigned int, double>
    compute_marker_moves();
    /** @} */

    /** @name 5. Transfer to the points (source/body/transfer.cc,
     * source/body/rigid.cc) */
    /** @{ */

    /**
     * Update the points from the converged step and move the outlines.
     */
    void
    transfer_to_points();
    /** @} */

    /** @name Retry of a failed step */
    /** @{ */

    /**
     * What a failed attempt may have changed and a retry must restore (the
     * rigid states: the impulses change them at the start of a step).
     */
    using StepStart = std::vector<RigidBodyState<dim>>;

    /** The state to restore if the attempt fails. */
    StepStart
    save_step_start() const;

    /** Restore @p start. */
    void
    restore_step_start(const StepStart &start);
    /** @} */

    /** @name Views */
    /** @{ */

    /** Number of bodies. */
    unsigned int
    n_bodies() const;

    /** Body @p b. */
    const Body<dim> &
    body(const unsigned int b) const;

    /** Body @p b, to change (checkpoints). */
    Body<dim> &
    body(const unsigned int b);

    /** The material points. */
    const Particles::ParticleHandler<dim> &
    get_particle_handler() const;

    /** The material points, to change (checkpoints, load balance). */
    Particles::ParticleHandler<dim> &
    get_particle_handler();

    /** Degrees of freedom of all bodies. */
    unsigned int
    n_dofs() const;

    /** The number of material points at the start. */
    types::particle_index
    n_initial_points() const;

    /** Set the number of material points at the start (restart). */
    void
    set_n_initial_points(const types::particle_index n);

    /** Tangent factorisations (of all bodies) since the start of the run. */
    unsigned long int
    n_tangent_factorisations() const;

    /**
     * The balance of the bodies' own work over the ranks: the degrees of
     * freedom of the deformable bodies each rank owns (it assembles and
     * factorises their tangents and solves their compliance columns), the
     * largest rank's over the mean, at the last choice of the owners. 1 on
     * one rank or without deformable bodies.
     */
    double
    owner_imbalance() const;

    /**
     * The mean of owner_imbalance() over the choices of the owners in this
     * run (one a step, and one more for each retry of a cut step).
     */
    double
    mean_owner_imbalance() const;

    /** The largest owner_imbalance() of the choices in this run. */
    double
    max_owner_imbalance() const;

    /**
     * Make the next step renew every tangent ('Solver/Tangent update = when
     * needed'): after a checkpoint, so that a restarted run and the run that
     * goes on factorise the same states.
     */
    void
    renew_all_tangents();
    /** @} */

  private:
    /** Whether body @p b is rigid (source/body/rigid.cc). */
    bool
    is_rigid(const unsigned int b) const;

    /**
     * Half width of the domain of body @p b's points for the shape
     * functions (0 for linear shape functions).
     */
    double
    point_half_width(const unsigned int b) const;

    /**
     * Per direction, the interval that the walls cut the domain of a point
     * at @p x to (see set_walls()); false if no wall does
     * (source/body/seeding.cc).
     */
    bool
    point_domain_bounds(const Point<dim>                       &x,
                        const double                            half_width,
                        std::array<std::array<double, 2>, dim> &bounds) const;

    /** Node numbering and owners (source/body/transfer.cc). */
    void
    setup_body_dofs();

    /**
     * 'Grid/Minimum node volume': leave out of each deformable body the
     * nodes its points give less than that share of a cell's volume, and
     * renormalise the shape functions of the points that reached them
     * (source/body/sparse_nodes.cc).
     */
    void
    drop_sparse_nodes();

    /**
     * Record owner_imbalance() for the owners just chosen by
     * setup_body_dofs().
     */
    void
    record_owner_balance();

    /** The compact node indices of the points' shape functions. */
    void
    compute_point_cache();

    /** Nodal mass, velocity, acceleration and body force from the points. */
    void
    particles_to_grid();

    /** Move the outlines whose markers are attached to material points. */
    void
    move_anchored_outlines();

    /**
     * The material part of the tangents to be renewed, summed over the
     * points in floating point (source/body/tangent.cc).
     */
    void
    assemble_tangents();

    /** The same in exact sums ('Solver/Reproducible sums'). */
    void
    assemble_tangents_exactly();

    /**
     * A point's material state for the step from its properties @p props
     * and the displacement gradient @p grad_u of the current iterate.
     */
    MaterialState<dim>
    point_state(const ArrayView<const double> &props,
                const Tensor<2, dim>          &grad_u) const;

    /** How far body @p b's mass term has moved from its kept factorisation. */
    double
    mass_drift(const unsigned int b) const;

    /** The rigid bodies' nodal velocity and acceleration
     * (source/body/rigid.cc). */
    void
    set_rigid_nodal_fields();

    /** The generalised force B^T f of the nodal vector @p f of rigid body @p b.
     */
    Vector<double>
    rigid_resultant(const unsigned int b, const Vector<double> &f) const;

    /** The nodal vector B q of the rigid coordinates @p q of body @p b. */
    void
    rigid_to_nodes(const unsigned int    b,
                   const Vector<double> &q,
                   Vector<double>       &nodal) const;

    /** The rigid coordinates of a nodal vector @p u of body @p b. */
    Vector<double>
    rigid_from_nodes(const unsigned int b, const Vector<double> &u) const;

    /**
     * The solve x = K^-1 f of rigid body @p b with K = 4/dt^2 M on its rigid
     * coordinates (the mass, and the inertia tensor for the rotations).
     */
    void
    rigid_solve(const unsigned int    b,
                const Vector<double> &f,
                Vector<double>       &x) const;

    /** The residual of rigid body @p b at the current displacement. */
    void
    assemble_rigid_residual(const unsigned int b);

    /** The rigid part of add_impact_compliance(). */
    void
    add_rigid_impact_compliance(const ContactSet<dim>  &contacts,
                                ContactCompliance<dim> &W) const;

    /** The rigid part of apply_impulses(). */
    void
    apply_rigid_impulses(const ContactSet<dim> &contacts,
                         const Vector<double>  &impulses);

    /** Move the rigid bodies' points and outlines by their converged step. */
    void
    rigid_grid_to_particles();

    /** The scene. */
    const Parameters<dim> &parameters;
    /** The background grid. */
    const BackgroundGrid<dim> &grid;
    /** The clock: time and step size. */
    const TimeStepper &clock;
    /** The communicator. */
    MPI_Comm mpi_communicator;
    /** The bodies. */
    std::vector<Body<dim>> bodies;
    /** The material points of all bodies. */
    Particles::ParticleHandler<dim> particle_handler;
    /** Points at the start: none may leave the grid. */
    types::particle_index n_initial_particles = 0;
    /** Per point (by local index): its cell, nodes and shape functions. */
    std::vector<PointCache<dim>> cache;
    /**
     * Per body, the local indices of its points on this rank in the order
     * of the particle handler (rebuilt with the cache): the loops over the
     * points run body by body, a body on one thread.
     */
    std::vector<std::vector<unsigned int>> body_points;
    /** This rank (asked once: the threads make no MPI call). */
    unsigned int this_rank;
    /**
     * The global nodes of each point's shape functions (by local index),
     * from setup_body_dofs() to compute_point_cache().
     */
    std::vector<std::array<NodeIndex, BackgroundGrid<dim>::max_support>>
      support_nodes;
    /**
     * The points' step tangents (by local index), between the two passes
     * of assemble_tangents_exactly().
     */
    std::vector<Tensor<4, dim>> point_tangents;
    /** See set_walls(). */
    const Walls<dim> *walls = nullptr;
    /** See renew_all_tangents(). */
    bool renew_tangents = true;
    /** See n_tangent_factorisations(). */
    unsigned long int n_factorisations = 0;
    /** See owner_imbalance(). */
    double last_owner_imbalance = 1;
    /** The sum of owner_imbalance() over the choices of the owners. */
    double sum_owner_imbalance = 0;
    /** See max_owner_imbalance(). */
    double largest_owner_imbalance = 1;
    /** The choices of the owners in this run. */
    unsigned long int n_owner_choices = 0;
  };
} // namespace mpmcd

#endif
