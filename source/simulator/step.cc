#include <mpmcd/contact/impacts.h>
#include <mpmcd/simulator.h>

#include <algorithm>
#include <string>

namespace mpmcd
{
  template <int dim>
  void
  Simulator<dim>::advance(const double step_size, const unsigned int level)
  {
    const auto start = bodies.save_step_start();
    try
      {
        attempt_step(step_size);
      }
    catch (const ExceptionBase &)
      {
        // Nothing of the points has changed yet: redo the step in halves.
        if (level >= parameters.time.max_step_halvings)
          throw;
        bodies.restore_step_start(start);
        advance(step_size / 2, level + 1);
        advance(step_size / 2, level + 1);
        return;
      }
    complete_step();
  }



  template <int dim>
  void
  Simulator<dim>::advance_adaptive()
  {
    double       size  = clock.first_adaptive_size();
    const double limit = parameters.time.displacement_limit * grid.cell_size();
    const auto   start = bodies.save_step_start();
    double       moved = 0;
    // The displacement of the last attempt rejected for the limit; whether
    // the accepted step exceeds the limit whatever its size.
    double rejected_moved   = 0;
    bool   beyond_the_limit = false;
    while (true)
      {
        std::string why, full_message;
        double      factor = clock.settings().cut;
        try
          {
            attempt_step(size);
            moved = limit > 0 ? counters.max_point_displacement : 0;
            // A displacement that does not shrink with the step is not the
            // motion over the step but a correction (a gap closed at once,
            // see 'Contact/Gap rule'): no smaller step would remove it.
            beyond_the_limit = moved > limit && rejected_moved > 0 &&
                               moved > 0.75 * rejected_moved;
            if (beyond_the_limit)
              pcout << "Step " << clock.step() + 1
                    << " (t = " << format_number(clock.time())
                    << " s): a material point moved "
                    << format_number(moved / grid.cell_size())
                    << " cells whatever the step size (a contact "
                       "correction); accepted above 'Time/Displacement "
                       "limit'."
                    << std::endl;
            else if (moved > limit)
              {
                rejected_moved = moved;
                why            = "a material point moved " +
                      format_number(moved / grid.cell_size()) +
                      " cells, more than 'Time/Displacement limit' = " +
                      format_number(parameters.time.displacement_limit);
                full_message = why;
                factor       = std::max(0.1, 0.9 * limit / moved);
              }
          }
        catch (const ExcStepFailure &e)
          {
            full_message = e.message();
            why          = e.reason();
          }
        catch (const ExceptionBase &e)
          {
            full_message = error_message(e);
            why =
              full_message.substr(0, full_message.find(" Residual history:"));
          }
        if (why.empty())
          break;

        const double smaller = factor * size;
        AssertThrow(
          smaller >= parameters.time.minimum_time_step,
          ExcMessage(
            "Numerical failure in step " + std::to_string(clock.step() + 1) +
            " (t = " + format_number(clock.time()) +
            " s): the time step would have to be cut to " +
            format_number(smaller) + " s, below 'Time/Minimum time step' = " +
            format_number(parameters.time.minimum_time_step) +
            " s. The last failure, at dt = " + format_number(size) + " s:\n" +
            full_message));
        pcout << "Step " << clock.step() + 1
              << " (t = " << format_number(clock.time())
              << " s): time step cut from " << format_number(size) << " to "
              << format_number(smaller) << " s: " << why << std::endl;
        bodies.restore_step_start(start);
        clock.count_cut();
        size = smaller;
      }
    complete_step();
    clock.choose_next_size(
      size, counters.newton_iterations, limit, moved, beyond_the_limit);
  }



  template <int dim>
  void
  Simulator<dim>::attempt_step(const double step_size)
  {
    clock.begin_attempt(step_size);
    transfer_to_grid();
    detect_contacts();
    apply_impacts();
    solve_newton();
  }



  template <int dim>
  void
  Simulator<dim>::complete_step()
  {
    transfer_to_points();
    clock.complete_attempt();
    walls.move(clock.time(), clock.step_size(), contacts);
  }



  template <int dim>
  void
  Simulator<dim>::transfer_to_grid()
  {
    TimerOutput::Scope t(*timer, "transfer_to_grid");
    bodies.transfer_to_grid();
  }



  template <int dim>
  void
  Simulator<dim>::detect_contacts()
  {
    TimerOutput::Scope t(*timer, "detect_contacts");
    detector.detect(bodies, walls, contacts);
  }



  template <int dim>
  void
  Simulator<dim>::apply_impacts()
  {
    TimerOutput::Scope t(*timer, "apply_impacts");
    mpmcd::apply_impacts(
      parameters, walls, clock.step_size(), bodies, contacts);
  }



  template <int dim>
  void
  Simulator<dim>::transfer_to_points()
  {
    TimerOutput::Scope t(*timer, "transfer_to_points");
    try
      {
        bodies.transfer_to_points();
      }
    catch (const ExcStepFailure &)
      {
        throw;
      }
    catch (const ExceptionBase &e)
      {
        AssertThrow(false,
                    clock.failure(0, "moving the points: " + error_message(e)));
      }
  }



  template <int dim>
  void
  Simulator<dim>::record_output()
  {
    TimerOutput::Scope t(*timer, "record_output");
    postprocessor.record_statistics(clock, bodies, contacts, walls, counters);
    if (parameters.output.interval > 0 &&
        clock.step() % parameters.output.interval == 0)
      postprocessor.write_fields(clock, grid, bodies, contacts);
  }



  template class Simulator<2>;
  template class Simulator<3>;
} // namespace mpmcd
