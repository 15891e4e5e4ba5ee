#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/geometry/contact_frame.h>

#include <algorithm>
#include <utility>

namespace mpmcd
{
  template <int dim>
  void
  ContactPoint<dim>::set(const unsigned int    a,
                         const unsigned int    b,
                         const unsigned int    w,
                         const Point<dim>     &x,
                         const Tensor<1, dim> &n,
                         const double          g,
                         const double          mu,
                         const Key            &k)
  {
    body_a   = a;
    body_b   = b;
    wall     = w;
    location = x;
    normal   = n;
    tangent  = ContactFrame<dim>::tangent(n);
    if constexpr (dim == 3)
      second_tangent = cross_product_3d(n, tangent);
    gap      = g;
    friction = mu;
    key      = k;
  }



  template <int dim>
  const Tensor<1, dim> &
  ContactPoint<dim>::direction(const unsigned int r) const
  {
    AssertIndexRange(r, dim);
    return r == 0 ? normal : (r == 1 ? tangent : second_tangent);
  }



  template <int dim>
  void
  ContactSet<dim>::clear()
  {
    contacts.clear();
    for (auto &list : by_body)
      list.clear();
    n_sweeps = 0;
  }



  template <int dim>
  void
  ContactSet<dim>::add(const ContactPoint<dim> &contact)
  {
    contacts.push_back(contact);
    index_last();
  }



  template <int dim>
  void
  ContactSet<dim>::append(ContactSet<dim> &other)
  {
    for (auto &contact : other.contacts)
      {
        contacts.push_back(std::move(contact));
        index_last();
      }
    other.clear();
  }



  template <int dim>
  void
  ContactSet<dim>::index_last()
  {
    const unsigned int c = contacts.size() - 1;
    for (const unsigned int b : {contacts[c].body_a, contacts[c].body_b})
      if (b != numbers::invalid_unsigned_int)
        {
          if (b >= by_body.size())
            by_body.resize(b + 1);
          by_body[b].push_back(c);
        }
  }



  template <int dim>
  unsigned int
  ContactSet<dim>::n_contacts() const
  {
    return contacts.size();
  }



  template <int dim>
  const ContactPoint<dim> &
  ContactSet<dim>::operator[](const unsigned int c) const
  {
    AssertIndexRange(c, contacts.size());
    return contacts[c];
  }



  template <int dim>
  const std::vector<ContactPoint<dim>> &
  ContactSet<dim>::points() const
  {
    return contacts;
  }



  template <int dim>
  Vector<double>
  ContactSet<dim>::relative_velocities(const std::vector<Vector<double>> &v,
                                       const Walls<dim> &walls) const
  {
    Vector<double> result(dim * contacts.size());
    for (unsigned int c = 0; c < contacts.size(); ++c)
      {
        const ContactPoint<dim> &contact = contacts[c];
        Tensor<1, dim>           rel;
        for (const auto &[k, w] : contact.nodes_a)
          for (unsigned int d = 0; d < dim; ++d)
            rel[d] += w * v[contact.body_a][k * dim + d];
        if (contact.body_b != numbers::invalid_unsigned_int)
          {
            for (const auto &[k, w] : contact.nodes_b)
              for (unsigned int d = 0; d < dim; ++d)
                rel[d] -= w * v[contact.body_b][k * dim + d];
          }
        else
          rel -= walls.state(contact.wall).velocity;
        for (unsigned int r = 0; r < dim; ++r)
          result[dim * c + r] = rel * contact.direction(r);
      }
    return result;
  }



  template <int dim>
  void
  ContactSet<dim>::nodal_forces(const unsigned int    b,
                                const unsigned int    n_dofs,
                                const Vector<double> &forces,
                                Vector<double>       &nodal) const
  {
    nodal.reinit(n_dofs);
    if (b >= by_body.size())
      return;
    for (const unsigned int c : by_body[b])
      {
        const ContactPoint<dim> &contact = contacts[c];
        const Tensor<1, dim>     f       = force_vector(c, forces);
        const bool               on_a    = contact.body_a == b;
        const auto &nodes = on_a ? contact.nodes_a : contact.nodes_b;
        for (const auto &[k, w] : nodes)
          for (unsigned int d = 0; d < dim; ++d)
            nodal[k * dim + d] += (on_a ? w : -w) * f[d];
      }
  }



  template <int dim>
  Tensor<1, dim>
  ContactSet<dim>::force_vector(const unsigned int    c,
                                const Vector<double> &forces) const
  {
    AssertIndexRange(dim * c + dim - 1, forces.size());
    const ContactPoint<dim> &contact = contacts[c];
    Tensor<1, dim>           f       = forces[dim * c] * contact.normal;
    f += forces[dim * c + 1] * contact.tangent;
    if constexpr (dim == 3)
      f += forces[dim * c + 2] * contact.second_tangent;
    return f;
  }



  template <int dim>
  typename ContactSet<dim>::SparseNodal
  ContactSet<dim>::unit_force(const unsigned int b,
                              const unsigned int c,
                              const unsigned int r) const
  {
    const ContactPoint<dim> &contact = contacts[c];
    Assert(contact.body_a == b || contact.body_b == b,
           ExcMessage("Body " + std::to_string(b) +
                      " is not a body of contact " + std::to_string(c) + "."));
    const bool            on_a = contact.body_a == b;
    const Tensor<1, dim> &d    = contact.direction(r);
    SparseNodal           entries;
    for (const auto &[k, w] : on_a ? contact.nodes_a : contact.nodes_b)
      for (unsigned int e = 0; e < dim; ++e)
        entries.emplace_back(k * dim + e, (on_a ? w : -w) * d[e]);
    return entries;
  }



  template <int dim>
  void
  ContactSet<dim>::set_bounds(const Vector<double>  &v_start,
                              const Parameters<dim> &parameters,
                              const double           dt)
  {
    const unsigned int n = contacts.size();
    contact_problem.lower_bound.resize(n);
    contact_problem.friction.resize(n);
    for (unsigned int c = 0; c < n; ++c)
      {
        // An overlap (g < 0) is pushed apart by at most V dt in the step
        // with 'Overlap recovery speed' V > 0.
        const double V = parameters.contact.overlap_recovery_speed;
        const double g =
          V > 0 ? std::max(contacts[c].gap, -V * dt) : contacts[c].gap;
        double bound;
        if (parameters.contact.gap_rule == GapRule::clipped)
          bound = -std::max(g, 0.) / dt;
        else if (parameters.contact.gap_rule == GapRule::full)
          bound = -g / dt;
        else
          bound = -2 * g / dt - v_start[dim * c];
        contact_problem.lower_bound[c] = bound;
        contact_problem.friction[c]    = contacts[c].friction;
      }
  }



  template <int dim>
  const ContactProblem<dim> &
  ContactSet<dim>::problem() const
  {
    return contact_problem;
  }



  template <int dim>
  ContactProblem<dim> &
  ContactSet<dim>::problem()
  {
    return contact_problem;
  }



  template <int dim>
  void
  ContactSet<dim>::warm_start()
  {
    contact_forces.reinit(dim * contacts.size());
    for (unsigned int c = 0; c < contacts.size(); ++c)
      {
        const auto it = previous_forces.find(contacts[c].key);
        if (it != previous_forces.end())
          for (unsigned int r = 0; r < dim; ++r)
            contact_forces[dim * c + r] = it->second[r];
      }
  }



  template <int dim>
  void
  ContactSet<dim>::keep_for_warm_start()
  {
    previous_forces.clear();
    for (unsigned int c = 0; c < contacts.size(); ++c)
      if (contact_forces[dim * c] > 0)
        {
          std::array<double, dim> &f = previous_forces[contacts[c].key];
          for (unsigned int r = 0; r < dim; ++r)
            f[r] = contact_forces[dim * c + r];
        }
  }



  template <int dim>
  const Vector<double> &
  ContactSet<dim>::forces() const
  {
    return contact_forces;
  }



  template <int dim>
  Vector<double> &
  ContactSet<dim>::forces()
  {
    return contact_forces;
  }



  template <int dim>
  const Vector<double> &
  ContactSet<dim>::impulses() const
  {
    return contact_impulses;
  }



  template <int dim>
  Vector<double> &
  ContactSet<dim>::impulses()
  {
    return contact_impulses;
  }



  template struct ContactPoint<2>;
  template struct ContactPoint<3>;
  template class ContactSet<2>;
  template class ContactSet<3>;
} // namespace mpmcd
