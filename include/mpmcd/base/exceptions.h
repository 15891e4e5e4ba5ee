#ifndef mpmcd_base_exceptions_h
#define mpmcd_base_exceptions_h

#include <deal.II/base/exceptions.h>

#include <ostream>
#include <string>

namespace mpmcd
{
  /**
   * A time step that failed numerically (Newton's method not converging, an
   * inverted material point, a point or outline marker flung beyond a cell,
   * a NaN): thrown with AssertThrow by the phase that found it. It carries
   * what the retry policy needs — the step, its time interval, the Newton
   * iteration and the reason on its own — so that no caller parses message
   * text. Its message is "Numerical failure in step N (t = a s to b s),
   * Newton iteration k: reason details" (without the iteration when it is
   * 0), or the @p message given whole.
   */
  class ExcStepFailure : public dealii::ExceptionBase
  {
  public:
    /**
     * A failure of step @p step (counted from 1) from time @p start to
     * @p end, in Newton iteration @p iteration (0: outside the iterations),
     * for @p reason; @p details (for example the residual history) follow
     * the reason in the message but not in reason().
     */
    ExcStepFailure(const unsigned int step,
                   const double       start,
                   const double       end,
                   const unsigned int iteration,
                   const std::string &reason,
                   const std::string &details = "");

    /**
     * A failure whose whole message is @p message and whose reason, for the
     * retry policy's log, is @p reason.
     */
    ExcStepFailure(const std::string &message, const std::string &reason);

    /**
     * The reason, with the Newton iteration in front ("Newton iteration k:
     * reason") when there is one, without the step and the details.
     */
    const std::string &
    reason() const;

    /**
     * The whole message.
     */
    const std::string &
    message() const;

    /**
     * Print the message (deal.II's "Additional information").
     */
    virtual void
    print_info(std::ostream &out) const override;

  private:
    /** See reason(). */
    std::string short_reason;
    /** See message(). */
    std::string text;
  };
} // namespace mpmcd

#endif
