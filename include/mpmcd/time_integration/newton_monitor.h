#ifndef mpmcd_time_integration_newton_monitor_h
#define mpmcd_time_integration_newton_monitor_h

#include <string>
#include <vector>

namespace mpmcd
{
  /**
   * The convergence test of the Newton iteration of one step (Guilkey and
   * Weiss; the paper's Eq. 17): C1, ||du_k|| / max_j ||du_j|| < eps1, and
   * C2, |du_k . R_k| / |du_1 . R_1| < eps2, with the Euclidean norm. Keeps
   * the history for the error message of a step that fails.
   */
  class NewtonMonitor
  {
  public:
    /**
     * Start a new step.
     */
    void
    reset(const double eps1, const double eps2);

    /**
     * Record iteration k's increment norm, the norm of the displacement it
     * updates, the energy du_k . R_k, and whether the contact solve of the
     * iteration converged. Returns whether the step has converged: C1 and
     * C2 hold, or the increment is at the round-off level of the
     * displacement (then the ratios of C1 and C2 compare round-off with
     * round-off and say nothing).
     */
    bool
    add_iteration(const double increment_norm,
                  const double displacement_norm,
                  const double energy,
                  const bool   contact_converged);

    /**
     * Number of iterations so far.
     */
    unsigned int
    n_iterations() const;

    /**
     * C1 of the last iteration.
     */
    double
    last_c1() const;

    /**
     * C2 of the last iteration.
     */
    double
    last_c2() const;

    /**
     * C1 of every iteration so far.
     */
    const std::vector<double> &
    c1_history() const;

    /**
     * C2 of every iteration so far.
     */
    const std::vector<double> &
    c2_history() const;

    /**
     * The history, one line per iteration.
     */
    std::string
    history() const;

  private:
    double              eps1 = 0, eps2 = 0;
    double              max_increment = 0, first_energy = 0;
    std::vector<double> c1, c2;
    std::vector<bool>   contact;
  };
} // namespace mpmcd

#endif
