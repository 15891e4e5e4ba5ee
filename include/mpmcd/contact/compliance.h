#ifndef mpmcd_contact_compliance_h
#define mpmcd_contact_compliance_h

#include <mpmcd/body/body_system.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/contact_solver.h>
#include <mpmcd/scene/parameters.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <utility>
#include <vector>

namespace mpmcd
{
  /**
   * The contact compliance G = (2/dt) H K^{-1} H^T of a step, assembled
   * against the bodies' factorised tangents (each body's block by its owner
   * rank, the values of all bodies in one exchange), and the contact solve
   * that computes G's columns only as the contacts need them ('Contact/
   * Compliance = as needed').
   */
  template <int dim>
  class Compliance
  {
  public:
    /**
     * The compliance of the scene @p parameters on @p mpi_communicator.
     */
    Compliance(const Parameters<dim> &parameters,
               const MPI_Comm         mpi_communicator);

    /**
     * Renew G after the tangents changed: every column with 'all
     * candidates', none with 'as needed' (the contact solve adds them).
     */
    void
    renew(const BodySystem<dim> &bodies,
          ContactSet<dim>       &contacts,
          const double           dt) const;

    /**
     * The contact forces of a Newton iteration from the free velocities and
     * bounds of @p contacts: projected Gauss-Seidel on G; with 'as needed',
     * on the contacts whose columns are in G, which are first those with a
     * warm-start force or a free velocity below their bound; then every
     * contact outside G whose end velocity with the forces found falls below
     * its bound gets its columns, and the solve is repeated from those
     * forces, until no contact outside G would take a force. Returns the
     * sweeps of all solves and the last one's convergence. The sections
     * "assemble_compliance" and "solve_contacts" of @p timer time it.
     */
    ContactSolverResult
    solve(const BodySystem<dim> &bodies,
          ContactSet<dim>       &contacts,
          const double           dt,
          TimerOutput           &timer) const;

  private:
    /**
     * The compliance G of every candidate ('all candidates').
     */
    void
    assemble_all(const BodySystem<dim> &bodies,
                 ContactSet<dim>       &contacts,
                 const double           dt) const;

    /**
     * Add to G the columns of the contacts @p new_contacts (sorted, not yet
     * in G) with all their rows: for each body they touch, its owner solves
     * once with the body's tangent per new direction.
     */
    void
    add_columns(const BodySystem<dim>           &bodies,
                ContactSet<dim>                 &contacts,
                const std::vector<unsigned int> &new_contacts,
                const double                     dt) const;

    /**
     * Sum the compliance entries @p values of every body over the ranks (each
     * body's owner computed its own, the others hold zeros) and add (2/dt)
     * times them to G: per body b in turn, the row-major block of
     * @p rows[b] by @p columns[b].
     */
    void
    add_blocks(
      const std::vector<std::vector<std::pair<unsigned int, unsigned int>>>
        &rows,
      const std::vector<std::vector<std::pair<unsigned int, unsigned int>>>
                          &columns,
      std::vector<double> &values,
      ContactSet<dim>     &contacts,
      const double         dt) const;

    /** The scene. */
    const Parameters<dim> &parameters;
    /** The communicator. */
    MPI_Comm mpi_communicator;
  };
} // namespace mpmcd

#endif
