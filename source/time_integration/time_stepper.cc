#include <mpmcd/time_integration/time_stepper.h>

#include <algorithm>
#include <cmath>

namespace mpmcd
{
  TimeStepper::TimeStepper(const Settings &settings)
    : parameters(settings)
    , current_time(0)
    , dt(settings.time_step)
    , n_steps(0)
    , next_time_step(settings.time_step)
    , substeps(0)
    , cuts(0)
  {}



  double
  TimeStepper::time() const
  {
    return current_time;
  }



  double
  TimeStepper::step_size() const
  {
    return dt;
  }



  unsigned int
  TimeStepper::step() const
  {
    return n_steps;
  }



  unsigned int
  TimeStepper::n_substeps() const
  {
    return substeps;
  }



  unsigned int
  TimeStepper::n_time_step_cuts() const
  {
    return cuts;
  }



  const TimeStepper::Settings &
  TimeStepper::settings() const
  {
    return parameters;
  }



  unsigned int
  TimeStepper::n_fixed_steps_left() const
  {
    const unsigned int total = static_cast<unsigned int>(
      std::ceil(parameters.end_time / parameters.time_step - 1e-9));
    return total > n_steps ? total - n_steps : 0;
  }



  bool
  TimeStepper::at_end() const
  {
    return current_time >= parameters.end_time * (1 - 1e-12);
  }



  bool
  TimeStepper::steps_may_be_redone() const
  {
    return parameters.adaptive || parameters.max_halvings > 0;
  }



  void
  TimeStepper::begin_step()
  {
    substeps = 0;
    cuts     = 0;
  }



  double
  TimeStepper::first_adaptive_size() const
  {
    const double remaining = parameters.end_time - current_time;
    double       size      = std::min(next_time_step, remaining);
    // No sliver of a step at the end: stretch the last one a little.
    if (remaining - size < 0.1 * size)
      size = remaining;
    return size;
  }



  void
  TimeStepper::begin_attempt(const double size)
  {
    dt = size;
  }



  void
  TimeStepper::count_cut()
  {
    ++cuts;
  }



  void
  TimeStepper::complete_attempt()
  {
    current_time += dt;
    ++substeps;
  }



  void
  TimeStepper::end_step()
  {
    ++n_steps;
  }



  ExcStepFailure
  TimeStepper::failure(const unsigned int iteration,
                       const std::string &reason,
                       const std::string &details) const
  {
    return ExcStepFailure(
      n_steps + 1, current_time, current_time + dt, iteration, reason, details);
  }



  void
  TimeStepper::choose_next_size(const double       size,
                                const unsigned int newton_iterations,
                                const double       limit,
                                const double       moved,
                                const bool         beyond_the_limit)
  {
    double next = size;
    if (cuts == 0 && newton_iterations <= parameters.easy_newton_iterations)
      next *= parameters.growth;
    // The displacement grows with the step: keep the next one below the
    // limit.
    if (limit > 0 && moved > 0 && !beyond_the_limit)
      next = std::min(next, size * 0.9 * limit / moved);
    if (parameters.maximum_time_step > 0)
      next = std::min(next, parameters.maximum_time_step);
    next_time_step = std::max(next, parameters.minimum_time_step);
  }
} // namespace mpmcd
