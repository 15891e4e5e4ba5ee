#ifndef mpmcd_simulator_h
#define mpmcd_simulator_h

#include <mpmcd/body/body_system.h>
#include <mpmcd/contact/compliance.h>
#include <mpmcd/contact/contact_detector.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/output/postprocessor.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/time_integration/newton_monitor.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The simulator: one scene, run step by step. It owns the components —
   * the grid, the clock, the bodies, the walls, the contacts with their
   * detector and compliance, the postprocessor — and only orchestrates
   * them: advance() reads as the phases of a step in their order, and the
   * retry policy redoes a failed step smaller. Each function says in which
   * file it is implemented; each phase is a TimerOutput section named like
   * the function that runs it.
   */
  template <int dim>
  class Simulator
  {
  public:
    /**
     * Set up a scene from parsed parameters; @p prm is the handler they
     * came from (written to parameters.prm). Throws on an impossible scene
     * before anything is written (source/simulator/simulator.cc).
     */
    Simulator(const Parameters<dim>  &parameters,
              const ParameterHandler &prm,
              const MPI_Comm          mpi_communicator);

    /** @name Running (source/simulator/simulator.cc) */
    /** @{ */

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
    /** @} */

    /** @name Checkpoint and restart (source/simulator/checkpoint.cc) */
    /** @{ */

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
     * For tests: if set, called on rank 0 in the middle of writing a
     * checkpoint file (half of it written, the last one untouched).
     */
    std::function<void()> checkpoint_interruption;
    /** @} */

    /** @name Views of the state (source/simulator/simulator.cc) */
    /** @{ */

    /** The bodies. */
    const BodySystem<dim> &
    get_bodies() const;

    /** The contacts of the current step. */
    const ContactSet<dim> &
    get_contact_set() const;

    /** The statistics collected so far. */
    const Statistics &
    get_statistics() const;

    /**
     * The tangent factorisations of all bodies since the start of the run
     * (see 'Solver/Tangent update').
     */
    unsigned long int
    n_tangent_factorisations() const;

    /** The material points (for tests). */
    const Particles::ParticleHandler<dim> &
    get_particle_handler() const;

    /** The background grid (for tests). */
    const BackgroundGrid<dim> &
    get_grid() const;

    /** Number of bodies. */
    unsigned int
    n_bodies() const;

    /** The nodal field of body @p b of the current step (for tests). */
    const BodyField<dim> &
    get_body_field(const unsigned int b) const;

    /** The rank that owns body @p b's tangent (see Body::owner). */
    unsigned int
    body_owner(const unsigned int b) const;

    /** The outline of body @p b (for tests). */
    const Outline<dim> &
    get_outline(const unsigned int b) const;

    /** The contact points of the current step (for tests). */
    const std::vector<ContactPoint<dim>> &
    get_contacts() const;

    /** Contact forces (normal, tangential per contact) of the current step. */
    const Vector<double> &
    get_contact_forces() const;

    /**
     * Contact impulses (normal, tangential per contact) at the start of the
     * current step ('Contact/Gap rule = inelastic'; zero otherwise).
     */
    const Vector<double> &
    get_contact_impulses() const;

    /** The convergence history of the last step's Newton iterations. */
    const NewtonMonitor &
    get_newton_monitor() const;

    /** The contact problem of the last Newton iteration (for tests). */
    const ContactProblem<dim> &
    get_contact_problem() const;

    /**
     * Apply nodal forces @p f (one vector per body) to the bodies' tangents
     * and return the resulting end-of-step velocity changes (2/dt) K^{-1} f,
     * for tests of the contact compliance. Uses the current factorisations.
     */
    std::vector<Vector<double>>
    velocity_response(const std::vector<Vector<double>> &f) const;

    /**
     * Number of times the grid has been repartitioned among the ranks
     * ('Load balance/...'), the first partition by weight included
     * (source/simulator/load_balance.cc).
     */
    unsigned int
    n_repartitions() const;

    /**
     * The imbalance of the current partition: the largest rank's weight
     * (its cells plus 'Load balance/Point weight' per material point) over
     * the mean; 1 on one rank (source/simulator/load_balance.cc).
     */
    double
    load_imbalance() const;
    /** @} */

  private:
    /** @name Setup, once per run (source/simulator/simulator.cc) */
    /** @{ */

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
    /** @} */

    /** @name One time step, in the order it runs (source/simulator/step.cc) */
    /** @{ */

    /**
     * One step of size @p step_size; a step whose attempt fails is redone as
     * two of half the size, at most 'Time/Max step halvings' deep
     * (@p level counts the halvings so far). The retry policy of fixed
     * steps.
     */
    void
    advance(const double step_size, const unsigned int level);

    /**
     * One step of an adaptive run ('Time/Adaptive'): tries the step size
     * the clock chose, cuts and redoes it while it fails or exceeds
     * 'Time/Displacement limit', then lets the clock choose the next size.
     * The retry policy of adaptive steps.
     */
    void
    advance_adaptive();

    /**
     * The phases of a step that a failure may abandon, in their order:
     * transfer_to_grid(), detect_contacts(), apply_impacts(),
     * solve_newton(). Throws on a numerical failure; nothing of the points
     * has changed then (the caller restores the bodies' step start).
     */
    void
    attempt_step(const double step_size);

    /**
     * The rest of a step whose solve succeeded: transfer_to_points(), the
     * clock and the walls advanced.
     */
    void
    complete_step();

    /** Phase 1: the points' masses, momenta and forces to the bodies' nodes. */
    void
    transfer_to_grid();

    /** Phase 2: the candidate contacts, with normals and gaps. */
    void
    detect_contacts();

    /** Phase 3: the start-of-step impulses ('Contact/Gap rule = inelastic'). */
    void
    apply_impacts();

    /**
     * Phase 4: Newton's method with the contact problem: per iteration
     * assemble_and_factorise(), the compliance, the free solve, the contact
     * solve and the correction, until converged; throws with the residual
     * history if it does not converge (source/simulator/newton.cc).
     */
    void
    solve_newton();

    /**
     * The residual and the tangents to be renewed in Newton iteration @p k;
     * returns how many bodies were factorised (source/simulator/newton.cc).
     */
    unsigned int
    assemble_and_factorise(const unsigned int k);

    /** Phase 5: the points and outlines moved by the converged step. */
    void
    transfer_to_points();

    /** Phase 6: the statistics row and the fields when due. */
    void
    record_output();
    /** @} */

    /** @name Load balance (source/simulator/load_balance.cc) */
    /** @{ */

    /**
     * Repartition the grid's cells among the ranks by the weights of their
     * material points, if 'Load balance/...' asks for it: always when
     * @p initial (after seeding or resuming), else when the imbalance
     * exceeds the threshold at a check. The points travel with their cells.
     */
    void
    balance_load(const bool initial);

    /** Repartition the cells with the weights in partition_weights. */
    void
    repartition();
    /** @} */

    /** @name Checkpoints (source/simulator/checkpoint.cc) */
    /** @{ */

    /**
     * Whether a checkpoint is due after the step just completed; the same
     * answer on every rank.
     */
    bool
    checkpoint_due() const;

    /** Every parameter value of the run that a restart must not change. */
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

    /** @name The components */
    /** @{ */
    /** The scene. */
    const Parameters<dim> &parameters;
    /** The handler the parameters came from. */
    const ParameterHandler &prm;
    /** The communicator. */
    MPI_Comm mpi_communicator;
    /** Output on rank 0. */
    ConditionalOStream pcout;
    /** Output of the timer summary. */
    ConditionalOStream timer_stream;
    /** The phases' wall times. */
    std::unique_ptr<TimerOutput> timer;
    /** The background grid. */
    BackgroundGrid<dim> grid;
    /** The clock. */
    TimeStepper clock;
    /** The bodies and their material points. */
    BodySystem<dim> bodies;
    /** The walls. */
    Walls<dim> walls;
    /** The contact points and their unknowns. */
    ContactSet<dim> contacts;
    /** Contact detection. */
    ContactDetector<dim> detector;
    /** The contact compliance and the contact solve. */
    Compliance<dim> compliance;
    /** Statistics, energy balance and output files. */
    Postprocessor<dim> postprocessor;
    /** The convergence of the last step's Newton iterations. */
    NewtonMonitor monitor;
    /** The last step's Newton counters. */
    StepCounters counters;
    /** @} */

    /** @name Checkpoints and load balance */
    /** @{ */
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
    /** @} */
  };
} // namespace mpmcd

#endif
