#ifndef mpmcd_contact_contact_solver_h
#define mpmcd_contact_contact_solver_h

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The local relation of the contact problem of one Newton iteration, in
   * the contact frames (normal, tangent) of the n_contacts() contacts:
   * relative end-of-step velocities v = v_free + G f, where the unknowns f
   * are the contact forces (entry 2c the normal, 2c+1 the tangential force
   * of contact c).
   */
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
     * The compliance G, 2 n_contacts x 2 n_contacts: symmetric, except that
     * the tangential columns of frictionless contacts are left zero (never
     * used).
     */
    FullMatrix<double> compliance;
    /** Free relative velocities, 2 n_contacts. */
    Vector<double> free_velocity;
    /**
     * Signorini bound b_c: a contact pushes only while v_n would fall below
     * it; f_n >= 0, v_n >= b_c, f_n (v_n - b_c) = 0.
     */
    std::vector<double> lower_bound;
    /** Coulomb friction coefficient per contact: |f_t| <= mu f_n. */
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
   * Solve one contact's Signorini-Coulomb problem exactly for the 2x2 block
   * @p g (g[0] = G_nn, g[1] = G_nt, g[2] = G_tt) given the velocity
   * @p w_n, @p w_t that the other contacts and the free motion produce.
   * Returns the force (f_n, f_t) in @p f.
   */
  void
  solve_local_contact(const double g[3],
                      const double w_n,
                      const double w_t,
                      const double lower_bound,
                      const double friction,
                      double       f[2]);

  /**
   * Projected block Gauss-Seidel for @p problem, starting from the forces in
   * @p forces (a warm start) and stopping when the largest change of a force
   * in a sweep, relative to the largest force, is below @p tolerance (a max
   * norm), or after @p max_sweeps sweeps.
   */
  ContactSolverResult
  solve_contacts(const ContactProblem &problem,
                 Vector<double>       &forces,
                 const double          tolerance,
                 const unsigned int    max_sweeps);

  /**
   * The status of contact @p c in the solution @p forces.
   */
  ContactStatus
  contact_status(const ContactProblem &problem,
                 const Vector<double> &forces,
                 const unsigned int    c);
} // namespace mpmcd

#endif
