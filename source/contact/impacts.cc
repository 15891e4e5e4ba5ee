#include <mpmcd/contact/contact_solver.h>
#include <mpmcd/contact/impacts.h>

#include <algorithm>

namespace mpmcd
{
  template <int dim>
  void
  apply_impacts(const Parameters<dim> &parameters,
                const Walls<dim>      &walls,
                const double           dt,
                BodySystem<dim>       &bodies,
                ContactSet<dim>       &contacts)
  {
    const unsigned int nb = bodies.n_bodies();
    const unsigned int n  = contacts.n_contacts();
    contacts.impulses().reinit(dim * n);
    if (parameters.contact.gap_rule != GapRule::inelastic)
      return;

    // Contacts whose start velocity would close more than the gap within the
    // step, with zero end velocity: under the displacement rule they would
    // have to bounce back.
    std::vector<Vector<double>> v(nb);
    for (unsigned int b = 0; b < nb; ++b)
      v[b] = bodies.body(b).field.velocity;
    const Vector<double> v_start = contacts.relative_velocities(v, walls);
    ContactProblem<dim>  impact;
    impact.lower_bound.resize(n);
    impact.friction.resize(n);
    bool any = false;
    for (unsigned int c = 0; c < n; ++c)
      {
        impact.lower_bound[c] = -2 * std::max(contacts[c].gap, 0.) / dt;
        impact.friction[c]    = contacts[c].friction;
        any                   = any || v_start[dim * c] < impact.lower_bound[c];
      }
    if (!any)
      return;

    impact.compliance.reinit(dim * n, dim * n);
    bodies.add_impact_compliance(contacts, impact.compliance);
    impact.free_velocity = v_start;

    // The impulses are a velocity correction: where redundant contacts
    // (several sharing the same nodes) keep the forces from settling, the
    // velocities have, and the last sweep's forces are used.
    const ContactSolverResult result =
      solve_contacts(impact,
                     contacts.impulses(),
                     parameters.contact.tolerance,
                     std::min(parameters.contact.max_sweeps, 1000u));
    contacts.n_sweeps += result.sweeps;

    bodies.apply_impulses(contacts, contacts.impulses());
  }



  template void
  apply_impacts<2>(const Parameters<2> &,
                   const Walls<2> &,
                   const double,
                   BodySystem<2> &,
                   ContactSet<2> &);
  template void
  apply_impacts<3>(const Parameters<3> &,
                   const Walls<3> &,
                   const double,
                   BodySystem<3> &,
                   ContactSet<3> &);
} // namespace mpmcd
