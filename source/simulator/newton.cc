#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <string>
#include <utility>

namespace mpmcd
{
  namespace
  {
    /**
     * The bound on the volume ratio det F = V / V^0 of a material point:
     * outside [1 / volume_ratio_bound, volume_ratio_bound] no solid is left
     * (a tenth of its volume, or ten times it; no law here is meant for
     * that, and valid scenes stay within [0.6, 1.1]: doc/stability.md).
     */
    constexpr double volume_ratio_bound = 10;

    /**
     * The reason of a step failure for body @p b whose points' volume ratios
     * would span @p range.
     */
    std::string
    volume_ratio_failure(const unsigned int               b,
                         const std::pair<double, double> &range)
    {
      const std::string what =
        range.first <= 0 ?
          "would be inverted (smallest det F = " + format_number(range.first) +
            ")" :
        range.first <= 1 / volume_ratio_bound ?
          "would be crushed to a volume ratio det F = V / V0 of " +
            format_number(range.first) + ", below " +
            format_number(1 / volume_ratio_bound) :
          "would be stretched to a volume ratio det F = V / V0 of " +
            format_number(range.second) + ", above " +
            format_number(volume_ratio_bound);
      return "material points of body " + std::to_string(b) + " " + what +
             ", which no solid gives (an impact too fast for the material, "
             "or a step too long). Reduce 'Time/Time step' or set "
             "'Time/Adaptive = true'.";
    }
  } // namespace



  template <int dim>
  void
  Simulator<dim>::solve_newton()
  {
    const double       dt               = clock.step_size();
    const unsigned int nb               = bodies.n_bodies();
    const bool         with_contacts    = contacts.n_contacts() > 0;
    const bool         tangent_constant = bodies.tangent_is_constant();

    // The Signorini bounds of the step, from the gaps and the velocities at
    // its start (after the impacts).
    {
      std::vector<Vector<double>> v(nb);
      for (unsigned int b = 0; b < nb; ++b)
        v[b] = bodies.body(b).field.velocity;
      contacts.set_bounds(contacts.relative_velocities(v, walls),
                          parameters,
                          dt);
    }
    bodies.predict();
    contacts.warm_start();

    counters.newton_halvings = 0;
    monitor.reset(parameters.solver.displacement_tolerance,
                  parameters.solver.energy_tolerance);
    std::vector<Vector<double>> free_increment(nb), increment(nb);
    bool                        converged                    = false;
    unsigned int                n_unconverged_contact_solves = 0;
    for (unsigned int k = 1; k <= parameters.solver.max_newton_iterations; ++k)
      {
        // A full Newton increment of a finite-strain body can invert a
        // point far from the solution; then it is halved (a backtracking
        // line search on det(I + grad u) > 0), at most 10 times.
        if (k == 1 && !tangent_constant)
          AssertThrow(bodies.smallest_step_jacobian() > 0,
                      clock.failure(0,
                                    "the predicted displacement inverts a "
                                    "material point. Reduce 'Time/Time "
                                    "step'."));
        if (k > 1 && !tangent_constant)
          {
            double       J          = bodies.smallest_step_jacobian();
            double       alpha      = 1;
            unsigned int n_halvings = 0;
            for (; !(J > 0) && n_halvings < 10; ++n_halvings)
              {
                alpha *= 0.5;
                bodies.add_to_displacements(-alpha, increment);
                J = bodies.smallest_step_jacobian();
              }
            counters.newton_halvings += n_halvings;
            AssertThrow(
              J > 0,
              clock.failure(k,
                            "the increment inverts a material point even "
                            "when cut to 1/1024 (smallest det(I + grad u) = " +
                              format_number(J) +
                              "). Reduce 'Time/Time step' or refine "
                              "'Grid/Cell size'.",
                            "\nResidual history:\n" + monitor.history()));
          }
        bodies.select_tangents_to_renew(k);
        const unsigned int n_renewed = assemble_and_factorise(k);
        // G follows the factorisations.
        if (with_contacts && (k == 1 || n_renewed > 0))
          {
            TimerOutput::Scope t(*timer, "assemble_compliance");
            compliance.renew(bodies, contacts, dt);
          }
        {
          TimerOutput::Scope t(*timer, "solve_linear");
          bodies.solve_free(free_increment);
        }

        bool contact_converged = true;
        if (with_contacts)
          {
            {
              TimerOutput::Scope t(*timer, "solve_contacts");
              contacts.problem().free_velocity = contacts.relative_velocities(
                bodies.end_velocities(free_increment), walls);
            }
            const ContactSolverResult result =
              compliance.solve(bodies, contacts, dt, *timer);
            contacts.n_sweeps += result.sweeps;
            contact_converged = result.converged;
            // With step halving allowed, three contact solves in a row that
            // do not converge fail the step at once: a smaller step is
            // cheaper than the remaining Newton iterations.
            n_unconverged_contact_solves =
              contact_converged ? 0 : n_unconverged_contact_solves + 1;
            AssertThrow(!clock.steps_may_be_redone() ||
                          n_unconverged_contact_solves < 3,
                        clock.failure(k,
                                      "the contact solve did not converge in "
                                      "three iterations in a row "
                                      "('Contact/Max sweeps')."));
          }
        bodies.set_contact_forces(contacts, !with_contacts);

        typename BodySystem<dim>::IncrementNorms norms;
        {
          TimerOutput::Scope t(*timer, "solve_linear");
          norms = bodies.correct(free_increment, !with_contacts, increment);
        }
        counters.newton_iterations = k;
        // A material point moves by less than a cell in a step; an iterate
        // beyond that is a failed solve, not a state to converge to. (Nodes
        // of tiny mass may move further: the points do not feel them.)
        const double largest            = bodies.largest_point_displacement();
        counters.max_point_displacement = largest;
        AssertThrow(
          std::isfinite(largest) && largest < grid.cell_size(),
          clock.failure(k,
                        "a nodal displacement of " + format_number(largest) +
                          " m of a material point exceeds the cell size in one "
                          "step" +
                          (contact_converged ? "" :
                                               " (the contact solve did not "
                                               "converge)") +
                          ". Reduce 'Time/Time step'.",
                        "\nResidual history:\n" + monitor.history()));
        if (monitor.add_iteration(std::sqrt(norms.increment_square),
                                  std::sqrt(norms.displacement_square),
                                  norms.energy,
                                  contact_converged))
          {
            converged = true;
            break;
          }
      }

    const unsigned int step = clock.step();
    const double       time = clock.time();
    AssertThrow(converged,
                ExcStepFailure(
                  "Newton's method did not converge in step " +
                    std::to_string(step + 1) + " (t = " + format_number(time) +
                    " s to " + format_number(time + dt) + " s) within " +
                    std::to_string(parameters.solver.max_newton_iterations) +
                    " iterations ('Solver/Max Newton iterations'). Residual "
                    "history:\n" +
                    monitor.history() +
                    "Reduce 'Time/Time step', loosen 'Solver/Displacement "
                    "tolerance' or 'Solver/Energy tolerance', or allow more "
                    "iterations.",
                  "Newton's method did not converge in step " +
                    std::to_string(step + 1) + " (t = " + format_number(time) +
                    " s to " + format_number(time + dt) + " s) within " +
                    std::to_string(parameters.solver.max_newton_iterations) +
                    " iterations ('Solver/Max Newton iterations')."));

    AssertThrow(tangent_constant || bodies.smallest_step_jacobian() > 0,
                clock.failure(0,
                              "the converged displacement inverts a "
                              "material point. Reduce 'Time/Time step'."));

    // A point that the step would invert, or compress or expand beyond
    // what a solid can be (doc/stability.md), fails the step here, where it
    // may still be redone smaller.
    {
      const auto ranges = bodies.jacobian_ranges();
      for (unsigned int b = 0; b < nb; ++b)
        AssertThrow(ranges[b].first > 1 / volume_ratio_bound &&
                      ranges[b].second < volume_ratio_bound,
                    clock.failure(0, volume_ratio_failure(b, ranges[b])));
    }

    // A marker that follows a node of little mass can be flung away while
    // the points barely move; its outline would then be refined without
    // end. Such a step fails here (and may be redone smaller).
    {
      const auto [body, moved] = bodies.compute_marker_moves();
      AssertThrow(
        moved < grid.cell_size(),
        clock.failure(0,
                      "an outline marker of body " + std::to_string(body) +
                        " would move " + format_number(moved) +
                        " m in one step, more than the cell size " +
                        format_number(grid.cell_size()) +
                        " m: it follows nodes where the body has little mass "
                        "(typically where a contact crosses a grid line). Set "
                        "'Contact/Outline motion = points', or reduce "
                        "'Time/Time step'."));
    }

    contacts.keep_for_warm_start();
  }



  template <int dim>
  unsigned int
  Simulator<dim>::assemble_and_factorise(const unsigned int k)
  {
    TimerOutput::Scope t(*timer, "assemble_and_factorise");
    try
      {
        bodies.assemble_residual();
        return bodies.assemble_and_factorise();
      }
    catch (const ExcStepFailure &)
      {
        throw;
      }
    catch (const ExceptionBase &e)
      {
        AssertThrow(false,
                    clock.failure(k,
                                  error_message(e),
                                  "\nResidual history:\n" + monitor.history()));
      }
    return 0;
  }



  template class Simulator<2>;
  template class Simulator<3>;
} // namespace mpmcd
