#ifndef mpmcd_body_body_h
#define mpmcd_body_body_h

#include <mpmcd/body/body_dofs.h>
#include <mpmcd/geometry/outline.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/time_integration/band_cholesky.h>
#include <mpmcd/time_integration/sparse_cholesky.h>

#include <deal.II/base/tensor.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <memory>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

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
     * tangent (see Body::owner).
     */
    std::unique_ptr<SparsityPattern> sparsity;
    /** The half bandwidth max |i - j| of sparsity, kept with it. */
    unsigned int half_bandwidth = 0;
    /**
     * Tangent K = K_material + 4/dt^2 M: complete on the owner rank after
     * BodySystem::assemble_and_factorise(); released elsewhere.
     */
    std::unique_ptr<SparseMatrix<double>> matrix;
    /**
     * Band Cholesky factorisation of the tangent ('direct' where the band
     * is narrow), on the owner rank.
     */
    std::unique_ptr<BandCholesky> band;
    /**
     * Sparse Cholesky factorisation of the tangent ('direct' where the band
     * is wide), on the owner rank.
     */
    std::unique_ptr<SparseCholesky> cholmod;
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
     * (BodySystem::mass_drift()) decides when a kept tangent is renewed.
     */
    Vector<double> factorised_mass;
    /** See factorised_mass. */
    Vector<double> factorised_diagonal;
    /** The step (completed steps before it) whose state was factorised. */
    unsigned int factorised_step = 0;
  };



  /**
   * The state of a rigid body ('Bodies/Body k/Rigid'): the centre of mass
   * and the rotation about it, with their rates, replicated on every rank;
   * three degrees of freedom in 2D (the rotation about z), six in 3D (the
   * rotation vector). Its nodal field holds the rigid motion at the nodes,
   * u_k = U + theta x (x_k - X), so that the contact operators see it like
   * any other body.
   */
  template <int dim>
  struct RigidBodyState
  {
    /** Components of a rotation: 1 in 2D (about z), 3 in 3D. */
    static constexpr unsigned int n_rotations = (dim == 2 ? 1 : 3);
    /** The rigid coordinates: dim translations, then the rotations. */
    static constexpr unsigned int n_coordinates = dim + n_rotations;

    /** Mass of the body's points. */
    double mass = 0;
    /**
     * Inertia tensor of the points about the centre of mass, in the body's
     * orientation at the start of the step (in 2D the polar moment).
     */
    Tensor<2, n_rotations> inertia;
    /** Centre of mass at the start of the step. */
    Point<dim> center;
    /** Velocity of the centre of mass. */
    Tensor<1, dim> velocity;
    /** Angular velocity. */
    Tensor<1, n_rotations> angular_velocity;
    /** Acceleration of the centre of mass. */
    Tensor<1, dim> acceleration;
    /** Angular acceleration. */
    Tensor<1, n_rotations> angular_acceleration;
    /**
     * Inverse of sum_k m_k B_k^T B_k over the body's nodes, B_k the rigid
     * modes at node k: it maps nodal vectors in the range of the modes back
     * to the rigid coordinates.
     */
    FullMatrix<double> nodal_gram_inverse;

    /**
     * Write or read the state (checkpoints).
     */
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &mass &inertia &center &velocity &angular_velocity &acceleration
        &angular_acceleration &nodal_gram_inverse;
    }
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
   * One body: what belongs to it alone. Its material points live in the
   * BodySystem's particle handler (PointProperty::body_id says whose they
   * are); here are its node numbering and nodal field, its outline, who
   * owns its linear system, and, for a rigid body, its rigid state.
   */
  template <int dim>
  struct Body
  {
    /** The nodal field and linear system of the step. */
    BodyField<dim> field;
    /** The outline: markers on the body's boundary. */
    Outline<dim> outline;
    /**
     * The rank that assembles the complete tangent, factorises it and
     * solves with it (for a rigid body: the rank that computes its share of
     * the contact compliance). Chosen each step by transfer_to_grid(); a
     * kept factorisation keeps its owner.
     */
    unsigned int owner = 0;
    /**
     * Whether its points lie on more than one rank or on another rank than
     * the owner (then the ranks' shares of the tangent are summed on the
     * owner).
     */
    bool split = false;
    /** Whether this rank holds some of its points. */
    bool here = false;
    /**
     * The displacement of each outline marker over the step when the
     * markers move with the nodes (empty otherwise): computed once at the
     * converged iterate by BodySystem::compute_marker_moves(), applied by
     * BodySystem::transfer_to_points().
     */
    std::vector<Tensor<1, dim>> marker_moves;
    /** The rigid state (used only by a rigid body). */
    RigidBodyState<dim> rigid_state;
  };
} // namespace mpmcd

#endif
