// The clock and the trapezoidal relations, without a Simulator:
//  * TimeStepper, fixed steps: n_fixed_steps_left() for end times that are
//    multiples of the step, also where end/step is a little above the
//    integer in floating point (0.07/0.01 = 7.000000000000001: 7 steps, by
//    the 1e-9 rounding), and that are not (one more, partial, step); fewer
//    left after completed steps, none after the end;
//  * the attempts: begin_attempt() sets the step size, complete_attempt()
//    advances the time and counts the substeps, count_cut() the cuts,
//    begin_step() resets both, end_step() counts the steps;
//  * first_adaptive_size(): the chosen size, clipped to the end time, and
//    the last step stretched to the end instead of leaving a sliver of less
//    than 10% of a step (and not stretched for a remainder of more);
//  * choose_next_size(): grows by exactly 'Time step growth' after an easy
//    step, not after more than 'Easy Newton iterations' nor after a cut;
//    keeps the next step at size 0.9 limit/moved below the displacement
//    limit (unless beyond_the_limit); bounded by the maximum (0: none) and
//    minimum steps;
//  * failure(): the ExcStepFailure of the step being taken, its message
//    "Numerical failure in step N (t = a s to b s), Newton iteration k:
//    reason details" and reason(), with and without an iteration;
//  * Newmark: the end state of the predictor (a_new = 0 and v_new = v +
//    dt/2 a, the trapezoidal rule with zero end acceleration), the
//    trapezoidal relations v_new = v + dt/2 (a + a_new) and u = dt/2 (v +
//    v_new) for any u, the exact end velocity and acceleration of a
//    quadratic motion x0 + v t + a t^2/2, and mass_factor * inverse mass
//    tangent * m = 1, velocity_factor * dt = 2; exact (==) for dyadic
//    values, to round-off (1e-14 of the terms) for others.

#include <mpmcd/base/exceptions.h>
#include <mpmcd/time_integration/newmark.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <string>
#include <vector>

#include "component_tests.h"

using namespace dealii;
using component_tests::check;

namespace
{
  mpmcd::TimeStepper::Settings
  fixed(const double end_time, const double time_step)
  {
    mpmcd::TimeStepper::Settings s;
    s.end_time  = end_time;
    s.time_step = time_step;
    return s;
  }

  // Complete @p n steps of size @p size each.
  void
  take_steps(mpmcd::TimeStepper &clock, const unsigned int n, const double size)
  {
    for (unsigned int i = 0; i < n; ++i)
      {
        clock.begin_step();
        clock.begin_attempt(size);
        clock.complete_attempt();
        clock.end_step();
      }
  }

  void
  test_fixed_steps()
  {
    deallog << "Fixed steps" << std::endl;
    {
      const mpmcd::TimeStepper clock(fixed(1e-3, 1e-4));
      deallog << "end 1e-3, step 1e-4: " << clock.n_fixed_steps_left()
              << std::endl;
      check("end a multiple of the step: 10 steps",
            clock.n_fixed_steps_left() == 10);
      check("a fixed clock starts at t = 0, step 0, dt = time step",
            clock.time() == 0 && clock.step() == 0 &&
              clock.step_size() == 1e-4 && !clock.steps_may_be_redone());
    }
    {
      // 0.07 / 0.01 = 7.000000000000001 and 1.1e-6 / 1e-7 =
      // 11.000000000000002: a plain ceil() would add a step.
      const mpmcd::TimeStepper a(fixed(0.07, 0.01));
      const mpmcd::TimeStepper b(fixed(1.1e-6, 1e-7));
      deallog << "end 0.07, step 0.01: " << a.n_fixed_steps_left()
              << "; end 1.1e-6, step 1e-7: " << b.n_fixed_steps_left()
              << std::endl;
      check("end/step just above an integer in floating point: rounded "
            "down (7 and 11 steps)",
            a.n_fixed_steps_left() == 7 && b.n_fixed_steps_left() == 11);
    }
    {
      const mpmcd::TimeStepper a(fixed(1.05e-3, 1e-4));
      const mpmcd::TimeStepper b(fixed(1e-3 * (1 + 1e-8), 1e-4));
      deallog << "end 1.05e-3, step 1e-4: " << a.n_fixed_steps_left()
              << "; end 1e-3 (1 + 1e-8): " << b.n_fixed_steps_left()
              << std::endl;
      check("end not a multiple: one more step (11), also 1e-8 of a step "
            "beyond (above the 1e-9 rounding)",
            a.n_fixed_steps_left() == 11 && b.n_fixed_steps_left() == 11);
    }
    {
      mpmcd::TimeStepper clock(fixed(1e-3, 1e-4));
      take_steps(clock, 3, 1e-4);
      const unsigned int after_3 = clock.n_fixed_steps_left();
      take_steps(clock, 8, 1e-4);
      const unsigned int after_11 = clock.n_fixed_steps_left();
      deallog << "left after 3 steps: " << after_3 << ", after 11: " << after_11
              << std::endl;
      check("7 left after 3 steps, 0 after 11", after_3 == 7 && after_11 == 0);
      check("11 steps counted, t = 11 dt (1e-15 relative)",
            clock.step() == 11 &&
              component_tests::relative_difference(clock.time(), 11e-4) <
                1e-15);
    }
    {
      // Halvings: a step in two substeps, each half the size.
      mpmcd::TimeStepper::Settings s = fixed(1e-3, 1e-4);
      s.max_halvings                 = 2;
      mpmcd::TimeStepper clock(s);
      clock.begin_step();
      for (unsigned int i = 0; i < 2; ++i)
        {
          clock.begin_attempt(0.5e-4);
          clock.complete_attempt();
        }
      clock.end_step();
      check("a step of two halves: 2 substeps, t = dt, 1 step, dt/2 last",
            clock.n_substeps() == 2 && clock.time() == 1e-4 &&
              clock.step() == 1 && clock.step_size() == 0.5e-4 &&
              clock.steps_may_be_redone());
      clock.begin_step();
      check("begin_step() resets the substeps", clock.n_substeps() == 0);
    }
  }

  mpmcd::TimeStepper::Settings
  adaptive(const double end_time, const double first)
  {
    mpmcd::TimeStepper::Settings s;
    s.end_time               = end_time;
    s.time_step              = first;
    s.adaptive               = true;
    s.minimum_time_step      = 1e-6;
    s.maximum_time_step      = 1e-2;
    s.growth                 = 1.5;
    s.cut                    = 0.5;
    s.easy_newton_iterations = 3;
    return s;
  }

  void
  test_first_adaptive_size()
  {
    deallog << "First adaptive size" << std::endl;
    mpmcd::TimeStepper clock(adaptive(1, 0.3));
    check("adaptive: steps may be redone", clock.steps_may_be_redone());
    check("at t = 0: the first step 0.3", clock.first_adaptive_size() == 0.3);

    // To t = 0.66: 0.34 left, more than 1.1 steps: a full step.
    take_steps(clock, 1, 0.3);
    take_steps(clock, 1, 0.36);
    const double at_066 = clock.first_adaptive_size();
    // To t = 0.68: 0.32 left, the last 0.02 less than 10% of a step: the
    // step is stretched to 0.32.
    mpmcd::TimeStepper other(adaptive(1, 0.3));
    take_steps(other, 1, 0.3);
    take_steps(other, 1, 0.38);
    const double remaining_068 = 1 - other.time();
    const double at_068        = other.first_adaptive_size();
    deallog << "t = " << clock.time() << ": " << at_066
            << "; t = " << other.time() << ": " << at_068 << std::endl;
    check("0.34 left: the step stays 0.3", at_066 == 0.3);
    check("0.32 left: stretched to the end, no 0.02 sliver",
          at_068 == remaining_068 && std::abs(at_068 - 0.32) < 1e-15 &&
            !other.at_end());

    // Clipped: 0.1 left of a 0.3 step.
    take_steps(other, 1, 0.22);
    const double remaining_010 = 1 - other.time();
    const double at_090        = other.first_adaptive_size();
    deallog << "t = " << other.time() << ": " << at_090 << std::endl;
    check("0.1 left: clipped to the end time",
          at_090 == remaining_010 && std::abs(at_090 - 0.1) < 1e-15);
    take_steps(other, 1, at_090);
    check("at the end after the clipped step: at_end()", other.at_end());
  }

  void
  test_choose_next_size()
  {
    deallog << "Next adaptive size" << std::endl;
    // The end time far away: first_adaptive_size() is the chosen size.
    mpmcd::TimeStepper clock(adaptive(1e3, 1e-3));
    const double       size = 1e-3;

    clock.begin_step();
    clock.choose_next_size(size, 3, 0, 0, false);
    const double easy = clock.first_adaptive_size();
    clock.choose_next_size(size, 4, 0, 0, false);
    const double hard = clock.first_adaptive_size();
    deallog << "after an easy step: " << easy << ", after a hard one: " << hard
            << std::endl;
    check("an easy step (3 Newton iterations) grows by exactly the growth "
          "factor 1.5",
          easy == size * 1.5);
    check("4 Newton iterations: no growth", hard == size);

    clock.count_cut();
    clock.choose_next_size(size, 1, 0, 0, false);
    const double after_cut = clock.first_adaptive_size();
    check("after a cut: no growth, one cut counted",
          after_cut == size && clock.n_time_step_cuts() == 1);
    clock.begin_step();
    clock.choose_next_size(size, 1, 0, 0, false);
    check("begin_step() resets the cuts: grows again",
          clock.n_time_step_cuts() == 0 &&
            clock.first_adaptive_size() == size * 1.5);

    // The displacement limit.
    const double limit = 1e-5;
    clock.choose_next_size(size, 1, limit, 2e-5, false);
    const double limited = clock.first_adaptive_size();
    clock.choose_next_size(size, 1, limit, 2e-5, true);
    const double beyond = clock.first_adaptive_size();
    clock.choose_next_size(size, 1, limit, 1e-6, false);
    const double small_move = clock.first_adaptive_size();
    clock.choose_next_size(size, 1, 0, 2e-5, false);
    const double no_limit = clock.first_adaptive_size();
    deallog << "moved 2 limits: " << limited << ", beyond the limit: " << beyond
            << ", moved 0.1 limit: " << small_move << std::endl;
    check("moved twice the limit: next = size 0.9 limit/moved = 4.5e-4",
          limited == size * 0.9 * limit / 2e-5 &&
            std::abs(limited - 4.5e-4) < 1e-18);
    check("beyond the limit (a correction): grows as without limit",
          beyond == size * 1.5);
    check("moved 0.1 of the limit: the growth, not 9 size, decides",
          small_move == size * 1.5);
    check("limit 0: no limit", no_limit == size * 1.5);

    // The bounds.
    clock.choose_next_size(8e-3, 1, 0, 0, false);
    const double at_max = clock.first_adaptive_size();
    clock.choose_next_size(1e-6, 1, limit, 1, false);
    const double at_min = clock.first_adaptive_size();
    deallog << "growth beyond the maximum: " << at_max
            << ", limited below the minimum: " << at_min << std::endl;
    check("1.5 * 8e-3 clipped to the maximum step 1e-2", at_max == 1e-2);
    check("9e-12 raised to the minimum step 1e-6", at_min == 1e-6);

    mpmcd::TimeStepper::Settings s = adaptive(1e3, 1e-3);
    s.maximum_time_step            = 0;
    mpmcd::TimeStepper unbounded(s);
    unbounded.begin_step();
    unbounded.choose_next_size(8e-3, 1, 0, 0, false);
    check("maximum 0: no bound (1.2e-2)",
          unbounded.first_adaptive_size() == 8e-3 * 1.5);
  }

  void
  test_failure()
  {
    deallog << "Failures" << std::endl;
    mpmcd::TimeStepper clock(fixed(1, 1e-3));
    take_steps(clock, 2, 1e-3);
    clock.begin_step();
    clock.begin_attempt(5e-4);

    bool        caught = false;
    std::string message, reason;
    try
      {
        AssertThrow(false, clock.failure(4, "a reason.", " Details follow."));
      }
    catch (const mpmcd::ExcStepFailure &e)
      {
        caught  = true;
        message = e.message();
        reason  = e.reason();
      }
    deallog << "message: " << message << std::endl;
    deallog << "reason: " << reason << std::endl;
    check("thrown and caught as ExcStepFailure", caught);
    check("message names step 3, t = 0.002 s to 0.0025 s, iteration 4, the "
          "reason and the details",
          message == "Numerical failure in step 3 (t = 0.002 s to 0.0025 s), "
                     "Newton iteration 4: a reason. Details follow.");
    check("reason(): the iteration and the reason, no step, no details",
          reason == "Newton iteration 4: a reason.");

    const mpmcd::ExcStepFailure outside = clock.failure(0, "outside.");
    deallog << "message: " << outside.message() << std::endl;
    check("iteration 0: no iteration in the message and reason",
          outside.message() ==
              "Numerical failure in step 3 (t = 0.002 s to 0.0025 s): "
              "outside." &&
            outside.reason() == "outside.");
  }

  void
  test_newmark()
  {
    using namespace mpmcd::Newmark;
    deallog << "Newmark" << std::endl;

    struct Case
    {
      double dt, v, a, m;
      bool   dyadic;
    };
    const std::vector<Case> cases = {{0.5, 0.375, -1.25, 3.0, true},
                                     {0.0625, -2.5, 7.75, 0.125, true},
                                     {1e-3, 0.37, -9.81, 2.7e-4, false},
                                     {3.3e-7, -1.7, 4.1e3, 7.9e-6, false}};
    bool predictor = true, relations = true, quadratic = true, factors = true;
    for (const Case &c : cases)
      {
        const double dt = c.dt, v = c.v, a = c.a;
        // The scale of the terms that cancel: 4 v/dt and a.
        const double scale   = 4 * std::abs(v) / dt + 2 * std::abs(a);
        const double v_scale = std::abs(v) + dt * std::abs(a);
        // Within round-off of the terms, exact for dyadic values.
        const auto close = [&](const double x,
                               const double y,
                               const double s,
                               const bool   exact_if_dyadic = true) {
          return c.dyadic && exact_if_dyadic ? x == y :
                                               std::abs(x - y) < 1e-14 * s;
        };

        // The predictor: zero end acceleration, v_new = v + dt/2 a.
        const double u = predicted_displacement(dt, v, a);
        predictor      = predictor &&
                    close(end_acceleration(dt, u, v, a), 0, scale) &&
                    close(end_velocity(dt, u, v), v + dt / 2 * a, v_scale);

        // The trapezoidal relations at other displacements (not dyadic:
        // to round-off).
        for (const double f : {0.3, 1.0, 2.2})
          {
            const double w     = f * u + 0.1 * dt * dt * a;
            const double a_new = end_acceleration(dt, w, v, a);
            const double v_new = end_velocity(dt, w, v);
            relations          = relations &&
                        close(v_new,
                              v + velocity_change(dt, a + a_new),
                              v_scale + dt * std::abs(a_new),
                              false) &&
                        close(w,
                              dt / 2 * (v + v_new),
                              dt * (std::abs(v) + std::abs(v_new)),
                              false);
          }

        // Quadratic motion x0 + v t + a t^2/2 over a step: exact.
        const double u_quadratic = v * dt + a * dt * dt / 2;
        quadratic =
          quadratic &&
          close(end_velocity(dt, u_quadratic, v), v + a * dt, v_scale) &&
          close(end_acceleration(dt, u_quadratic, v, a), a, scale);

        factors =
          factors &&
          close(mass_factor(dt) * inverse_mass_tangent(dt, c.m) * c.m, 1, 1) &&
          close(velocity_factor(dt) * dt, 2, 2);
      }
    check("predictor: a_new = 0, v_new = v + dt/2 a", predictor);
    check("v_new = v + dt/2 (a + a_new), u = dt/2 (v + v_new)", relations);
    check("quadratic motion: v_new = v + a dt, a_new = a", quadratic);
    check("mass_factor * inverse_mass_tangent * m = 1, velocity_factor dt = 2",
          factors);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  component_tests::Log             log;

  test_fixed_steps();
  test_first_adaptive_size();
  test_choose_next_size();
  test_failure();
  test_newmark();
}
