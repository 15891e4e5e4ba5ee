#include <mpmcd/simulator.h>

#include <algorithm>

namespace mpmcd
{
  template <int dim>
  Tensor<1, dim>
  Simulator<dim>::wall_force(const unsigned int w) const
  {
    Tensor<1, dim> force;
    if (contact_forces.size() != 2 * contacts.size())
      return force;
    const bool with_impulses = contact_impulses.size() == contact_forces.size();
    for (unsigned int c = 0; c < contacts.size(); ++c)
      if (contacts[c].wall == w)
        {
          // The step's force and the mean force of its start impulse.
          double fn = contact_forces[2 * c], ft = contact_forces[2 * c + 1];
          if (with_impulses)
            {
              fn += contact_impulses[2 * c] / dt;
              ft += contact_impulses[2 * c + 1] / dt;
            }
          force -= fn * contacts[c].normal + ft * contacts[c].tangent;
        }
    return force;
  }



  template <int dim>
  void
  Simulator<dim>::move_walls()
  {
    for (unsigned int w = 0; w < wall_states.size(); ++w)
      {
        WallState<dim>            &state = wall_states[w];
        const WallParameters<dim> &wall  = parameters.walls[w];
        if (wall.control != "stress")
          {
            // Not accumulated step by step: the position stays exact.
            state.point = wall.point + time * wall.velocity;
            continue;
          }
        state.point += dt * state.velocity;
        // Compressive stress: the bodies push the wall against its normal.
        const double stress = -(wall_force(w) * wall.normal) / box_width();
        const double speed =
          wall.max_speed *
          std::clamp((wall.target_stress - stress) / wall.target_stress,
                     -1.,
                     1.);
        state.velocity = speed * wall.normal;
      }
  }



  template <int dim>
  double
  Simulator<dim>::box_width() const
  {
    Assert(parameters.box_walls.size() == 4, ExcInternalError());
    const unsigned int left  = parameters.box_walls[0];
    const unsigned int right = parameters.box_walls[1];
    return (wall_states[right].point - wall_states[left].point) *
           parameters.walls[left].normal;
  }



  template <int dim>
  double
  Simulator<dim>::box_height() const
  {
    Assert(parameters.box_walls.size() == 4, ExcInternalError());
    const unsigned int bottom = parameters.box_walls[2];
    const unsigned int top    = parameters.box_walls[3];
    return (wall_states[top].point - wall_states[bottom].point) *
           parameters.walls[bottom].normal;
  }



  template class Simulator<2>;
} // namespace mpmcd
