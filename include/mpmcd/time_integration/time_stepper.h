#ifndef mpmcd_time_integration_time_stepper_h
#define mpmcd_time_integration_time_stepper_h

#include <mpmcd/base/exceptions.h>

#include <string>

namespace mpmcd
{
  /**
   * The clock of a run: the time, the number of completed steps, the size
   * of the step being taken, and the control of the step size — fixed steps
   * that may be halved when they fail ('Time/Max step halvings'), or
   * adaptive steps ('Time/Adaptive') that are cut when they fail and grow
   * after easy ones. It decides sizes; the simulator's retry policy tries
   * them.
   */
  class TimeStepper
  {
  public:
    /**
     * The settings of the control ('Time/...').
     */
    struct Settings
    {
      /** 'Time/End time'. */
      double end_time = 0;
      /** 'Time/Time step': the fixed step, or the first adaptive one. */
      double time_step = 0;
      /** 'Time/Adaptive'. */
      bool adaptive = false;
      /** 'Time/Minimum time step'. */
      double minimum_time_step = 0;
      /** 'Time/Maximum time step' (0: no bound). */
      double maximum_time_step = 0;
      /** 'Time/Time step growth'. */
      double growth = 1;
      /** 'Time/Time step cut'. */
      double cut = 0.5;
      /** 'Time/Easy Newton iterations'. */
      unsigned int easy_newton_iterations = 0;
      /** 'Time/Max step halvings'. */
      unsigned int max_halvings = 0;

      /**
       * The settings of the subsection 'Time' of a scene's parameters
       * (TimeParameters; a template, so that the clock does not depend on
       * the scene).
       */
      template <class TimeParameters>
      static Settings
      from(const TimeParameters &time)
      {
        Settings settings;
        settings.end_time               = time.end_time;
        settings.time_step              = time.time_step;
        settings.adaptive               = time.adaptive;
        settings.minimum_time_step      = time.minimum_time_step;
        settings.maximum_time_step      = time.maximum_time_step;
        settings.growth                 = time.growth_factor;
        settings.cut                    = time.cut_factor;
        settings.easy_newton_iterations = time.easy_newton_iterations;
        settings.max_halvings           = time.max_step_halvings;
        return settings;
      }
    };

    /**
     * A clock at time 0 before the first step.
     */
    explicit TimeStepper(const Settings &settings);

    /** @name The state */
    /** @{ */

    /** The time at the start of the step being taken. */
    double
    time() const;

    /** The size of the step being taken (or of the last one). */
    double
    step_size() const;

    /** Steps completed. */
    unsigned int
    step() const;

    /** Steps of reduced size that made up the last step (1: none). */
    unsigned int
    n_substeps() const;

    /** Cuts of the step size before the last step succeeded (adaptive). */
    unsigned int
    n_time_step_cuts() const;

    /** The settings. */
    const Settings &
    settings() const;
    /** @} */

    /** @name The control */
    /** @{ */

    /**
     * Fixed steps: how many remain to the end time (a resumed run goes on to
     * the same total).
     */
    unsigned int
    n_fixed_steps_left() const;

    /**
     * Whether an adaptive run has reached its end time.
     */
    bool
    at_end() const;

    /**
     * Whether a failed step may be redone smaller (halvings or adaptive
     * steps): then the solve gives up early on a hopeless step.
     */
    bool
    steps_may_be_redone() const;

    /**
     * A new step begins: no substeps, no cuts yet.
     */
    void
    begin_step();

    /**
     * The size of the first attempt of an adaptive step: the size chosen
     * after the last step, clipped to the end time (without leaving a
     * sliver of a step at the end).
     */
    double
    first_adaptive_size() const;

    /**
     * An attempt of size @p size begins.
     */
    void
    begin_attempt(const double size);

    /**
     * The attempt failed and is redone smaller: counted as a cut.
     */
    void
    count_cut();

    /**
     * The attempt succeeded: the time advances by its size.
     */
    void
    complete_attempt();

    /**
     * The step is complete (all its substeps).
     */
    void
    end_step();

    /**
     * After an adaptive step of size @p size: the size of the next one,
     * grown after an easy step (no cut, at most 'Time/Easy Newton
     * iterations' of @p newton_iterations), kept below the displacement
     * limit @p limit for the largest point displacement @p moved (unless
     * @p beyond_the_limit: it was a correction, not motion), bounded by the
     * maximum and minimum steps.
     */
    void
    choose_next_size(const double       size,
                     const unsigned int newton_iterations,
                     const double       limit,
                     const double       moved,
                     const bool         beyond_the_limit);
    /** @} */

    /**
     * The failure of the step being taken, in Newton iteration @p iteration
     * (0: outside the iterations), for @p reason, followed in the message
     * by @p details.
     */
    ExcStepFailure
    failure(const unsigned int iteration,
            const std::string &reason,
            const std::string &details = "") const;

    /**
     * Write or read the clock (checkpoints).
     */
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int version);

  private:
    /** See settings(). */
    const Settings parameters;
    /** See time(). */
    double current_time;
    /** See step_size(). */
    double dt;
    /** See step(). */
    unsigned int n_steps;
    /** The size of the next adaptive step. */
    double next_time_step;
    /** See n_substeps(). */
    unsigned int substeps;
    /** See n_time_step_cuts(). */
    unsigned int cuts;
  };



  template <class Archive>
  void
  TimeStepper::serialize(Archive &ar, const unsigned int)
  {
    ar &current_time &dt &n_steps &next_time_step &substeps &cuts;
  }
} // namespace mpmcd

#endif
