#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/walls.h>

#include <algorithm>

namespace mpmcd
{
  namespace
  {
    /**
     * The distance of the box wall of index @p k + 1 in 'Box/Walls' from
     * that of index @p k, along the latter's normal: the box's width
     * (k = 0), height (k = 2) or depth (k = 4).
     */
    template <int dim>
    double
    box_extent(const Parameters<dim>             &parameters,
               const std::vector<WallState<dim>> &states,
               const unsigned int                 k)
    {
      Assert(parameters.box.walls.size() == 2 * dim && k + 1 < 2 * dim,
             ExcInternalError());
      const unsigned int first  = parameters.box.walls[k];
      const unsigned int second = parameters.box.walls[k + 1];
      return (states[second].point - states[first].point) *
             parameters.walls[first].normal;
    }
  } // namespace



  template <int dim>
  Walls<dim>::Walls(const Parameters<dim> &parameters)
    : parameters(parameters)
  {
    for (const auto &wall : parameters.walls)
      states.push_back({wall.point,
                        wall.control == WallControl::stress ?
                          wall.max_speed * wall.normal :
                          wall.velocity});
    initial_height = parameters.box.walls.empty() ? 0. : box_height();
  }



  template <int dim>
  unsigned int
  Walls<dim>::n_walls() const
  {
    return states.size();
  }



  template <int dim>
  const WallState<dim> &
  Walls<dim>::state(const unsigned int w) const
  {
    AssertIndexRange(w, states.size());
    return states[w];
  }



  template <int dim>
  WallState<dim> &
  Walls<dim>::state(const unsigned int w)
  {
    AssertIndexRange(w, states.size());
    return states[w];
  }



  template <int dim>
  Tensor<1, dim>
  Walls<dim>::force(const unsigned int     w,
                    const ContactSet<dim> &contacts,
                    const double           dt) const
  {
    Tensor<1, dim>        force;
    const Vector<double> &contact_forces   = contacts.forces();
    const Vector<double> &contact_impulses = contacts.impulses();
    if (contact_forces.size() != dim * contacts.n_contacts())
      return force;
    const bool with_impulses = contact_impulses.size() == contact_forces.size();
    for (unsigned int c = 0; c < contacts.n_contacts(); ++c)
      if (contacts[c].wall == w)
        {
          // The step's force and the mean force of its start impulse.
          double f[dim];
          for (unsigned int r = 0; r < dim; ++r)
            {
              f[r] = contact_forces[dim * c + r];
              if (with_impulses)
                f[r] += contact_impulses[dim * c + r] / dt;
            }
          Tensor<1, dim> f_c = f[0] * contacts[c].normal;
          for (unsigned int r = 1; r < dim; ++r)
            f_c += f[r] * contacts[c].direction(r);
          force -= f_c;
        }
    return force;
  }



  template <int dim>
  void
  Walls<dim>::move(const double           time,
                   const double           dt,
                   const ContactSet<dim> &contacts)
  {
    for (unsigned int w = 0; w < states.size(); ++w)
      {
        WallState<dim>            &state = states[w];
        const WallParameters<dim> &wall  = parameters.walls[w];
        if (wall.control != WallControl::stress)
          {
            // Not accumulated step by step: the position stays exact.
            state.point = wall.point + time * wall.velocity;
            continue;
          }
        state.point += dt * state.velocity;
        // Compressive stress: the bodies push the wall against its normal.
        const double stress =
          -(force(w, contacts, dt) * wall.normal) / box_cross_section();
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
  Walls<dim>::box_width() const
  {
    return box_extent(parameters, states, 0);
  }



  template <int dim>
  double
  Walls<dim>::box_height() const
  {
    return box_extent(parameters, states, 2);
  }



  template <int dim>
  double
  Walls<dim>::box_depth() const
  {
    return box_extent(parameters, states, 4);
  }



  template <int dim>
  double
  Walls<dim>::box_cross_section() const
  {
    return dim == 2 ? box_width() : box_width() * box_depth();
  }



  template <int dim>
  double
  Walls<dim>::box_volume() const
  {
    return box_cross_section() * box_height();
  }



  template <int dim>
  double
  Walls<dim>::initial_box_height() const
  {
    return initial_height;
  }



  template <int dim>
  void
  Walls<dim>::set_initial_box_height(const double height)
  {
    initial_height = height;
  }



  template class Walls<2>;
  template class Walls<3>;
} // namespace mpmcd
