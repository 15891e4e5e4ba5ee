#ifndef mpmcd_contact_impacts_h
#define mpmcd_contact_impacts_h

#include <mpmcd/body/body_system.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/scene/parameters.h>

namespace mpmcd
{
  /**
   * The start-of-step impacts of 'Contact/Gap rule = inelastic': the
   * impulses that stop the contacts of @p contacts which would otherwise
   * have to bounce back (their start velocity closes more than the gap
   * within the step of size @p dt), from the bodies' instantaneous (lumped
   * mass) compliance, Signorini and Coulomb. They go into
   * ContactSet::impulses() and change the bodies' start velocities. Under
   * any other gap rule the impulses are zero (sized to the contacts).
   */
  template <int dim>
  void
  apply_impacts(const Parameters<dim> &parameters,
                const Walls<dim>      &walls,
                const double           dt,
                BodySystem<dim>       &bodies,
                ContactSet<dim>       &contacts);
} // namespace mpmcd

#endif
