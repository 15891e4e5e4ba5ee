#ifndef mpmcd_contact_contact_solver_h
#define mpmcd_contact_contact_solver_h

#include <mpmcd/contact/contact_compliance.h>
#include <mpmcd/contact/local_contact.h>

#include <deal.II/lac/vector.h>

#include <vector>

namespace mpmcd
{
  using namespace dealii;



  /**
   * The local relation of the contact problem of one Newton iteration, in
   * the contact frames (normal, tangents) of the n_contacts() contacts:
   * relative end-of-step velocities v = v_free + G f, where the unknowns f
   * are the contact forces (entry dim c the normal, dim c + 1 (and dim c +
   * 2 in 3D) the tangential forces of contact c).
   */
  template <int dim>
  struct ContactProblem
  {
    /**
     * Number of contacts.
     */
    unsigned int
    n_contacts() const
    {
      return lower_bound.size();
    }

    /**
     * The compliance G, dim n_contacts x dim n_contacts: symmetric; the
     * tangential rows and columns of frictionless contacts are left zero
     * (never used).
     */
    ContactCompliance<dim> compliance;
    /** Free relative velocities, dim n_contacts. */
    Vector<double> free_velocity;
    /**
     * Signorini bound b_c: a contact pushes only while v_n would fall below
     * it; f_n >= 0, v_n >= b_c, f_n (v_n - b_c) = 0.
     */
    std::vector<double> lower_bound;
    /**
     * Coulomb friction coefficient per contact: |f_t| <= mu f_n (in 3D the
     * tangential force lies in the disk of radius mu f_n: Coulomb's cone).
     */
    std::vector<double> friction;
  };



  /**
   * What the contact solve did.
   */
  struct ContactSolverResult
  {
    /** Gauss-Seidel sweeps performed. */
    unsigned int sweeps = 0;
    /** Whether the max-norm test was met. */
    bool converged = false;
    /** Largest relative change of a force in the last sweep. */
    double change = 0;
  };



  /**
   * Status of a contact in a solution.
   */
  enum class ContactStatus
  {
    /** No force. */
    open,
    /** Normal force, no slip. */
    sticking,
    /** Normal force, friction on the Coulomb cone. */
    sliding
  };



  /**
   * Projected block Gauss-Seidel for @p problem, starting from the forces in
   * @p forces (a warm start) and stopping when the largest change of a force
   * in a sweep, relative to the largest force, is below @p tolerance (a max
   * norm), or after @p max_sweeps sweeps. If @p normal_velocity is given,
   * it returns the normal end velocities of the forces found, entry c the
   * normal row dim c of v_free + G f (summed afresh, as
   * ContactCompliance::vmult_add_normal() does, not the sweeps' running
   * sums).
   */
  template <int dim>
  ContactSolverResult
  solve_contacts(const ContactProblem<dim> &problem,
                 Vector<double>            &forces,
                 const double               tolerance,
                 const unsigned int         max_sweeps,
                 std::vector<double>       *normal_velocity = nullptr);

  /**
   * The status of contact @p c in the solution @p forces.
   */
  template <int dim>
  ContactStatus
  contact_status(const ContactProblem<dim> &problem,
                 const Vector<double>      &forces,
                 const unsigned int         c);
} // namespace mpmcd

#endif
