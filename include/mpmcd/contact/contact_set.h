#ifndef mpmcd_contact_contact_set_h
#define mpmcd_contact_contact_set_h

#include <mpmcd/contact/contact_solver.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/scene/parameters.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/lac/vector.h>

#include <array>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  template <int dim>
  class Walls;

  /**
   * One contact point of a step: a place on the common grid where body a
   * touches body b or a wall, with the contact frame (the normal points
   * from b into a) and the interpolation of each body's nodal field to it.
   */
  template <int dim>
  struct ContactPoint
  {
    /** The key that identifies a contact across steps (warm start). */
    using Key = std::tuple<unsigned int, unsigned int, NodeIndex>;

    /** The body on the side the normal points into. */
    unsigned int body_a = numbers::invalid_unsigned_int;
    /** The other body, or numbers::invalid_unsigned_int for a wall. */
    unsigned int body_b = numbers::invalid_unsigned_int;
    /** The wall, or numbers::invalid_unsigned_int for two bodies. */
    unsigned int wall = numbers::invalid_unsigned_int;
    /** Where the contact is. */
    Point<dim> location;
    /** Unit normal, from b into a. */
    Tensor<1, dim> normal;
    /**
     * Unit tangent: in 2D the normal turned by +90 degrees, in 3D
     * ContactFrame<3>::tangent().
     */
    Tensor<1, dim> tangent;
    /** The second unit tangent in 3D, normal x tangent (zero in 2D). */
    Tensor<1, dim> second_tangent;
    /** Geometric gap between the outlines along the normal. */
    double gap = 0;
    /** Coulomb coefficient of the pair. */
    double friction = 0;
    /** Compact nodes of body a and their interpolation weights. */
    std::vector<std::pair<unsigned int, double>> nodes_a;
    /** Compact nodes of body b and their weights (empty for a wall). */
    std::vector<std::pair<unsigned int, double>> nodes_b;
    /** See Key. */
    Key key;

    /**
     * Set everything but the nodes: the bodies (or the wall), where, the
     * frame from the unit normal @p n (ContactFrame), the gap, the friction
     * coefficient and the key.
     */
    void
    set(const unsigned int    a,
        const unsigned int    b,
        const unsigned int    w,
        const Point<dim>     &x,
        const Tensor<1, dim> &n,
        const double          g,
        const double          mu,
        const Key            &k);

    /**
     * The direction @p r of the frame: 0 the normal, 1 the tangent, 2 (in
     * 3D) the second tangent.
     */
    const Tensor<1, dim> &
    direction(const unsigned int r) const;
  };



  /**
   * The contact points of a step and their unknowns: the candidates found
   * by the ContactDetector, their contact problem (compliance, free
   * velocities, Signorini bounds, friction), the forces and start impulses,
   * and the forces kept for the next step's warm start. The only code that
   * applies the contact operator H (relative contact velocities from nodal
   * velocities) and its transpose (nodal forces from contact forces).
   */
  template <int dim>
  class ContactSet
  {
  public:
    /** A sparse nodal vector of one body: (dof, value). */
    using SparseNodal = std::vector<std::pair<unsigned int, double>>;

    /** @name The contact points */
    /** @{ */

    /** Remove every contact point (a new step's detection begins). */
    void
    clear();

    /** Add the contact point @p contact. */
    void
    add(const ContactPoint<dim> &contact);

    /**
     * Move the contact points of @p other to the end of these, in their
     * order (@p other is left without contact points).
     */
    void
    append(ContactSet<dim> &other);

    /** Number of contact points. */
    unsigned int
    n_contacts() const;

    /** Contact point @p c. */
    const ContactPoint<dim> &
    operator[](const unsigned int c) const;

    /** All contact points. */
    const std::vector<ContactPoint<dim>> &
    points() const;
    /** @} */

    /** @name The contact operator: the only place H and H^T are applied */
    /** @{ */

    /**
     * H v: the relative velocities in the contact frames (normal, then
     * tangential, dim entries per contact) of the nodal velocities @p v (one
     * vector per body); walls move with their velocity in @p walls.
     */
    Vector<double>
    relative_velocities(const std::vector<Vector<double>> &v,
                        const Walls<dim>                  &walls) const;

    /**
     * H^T f on body @p b: the nodal forces of the contact forces @p forces
     * (normal, then tangential, dim entries per contact), into @p nodal (of
     * @p n_dofs).
     */
    void
    nodal_forces(const unsigned int    b,
                 const unsigned int    n_dofs,
                 const Vector<double> &forces,
                 Vector<double>       &nodal) const;

    /**
     * The force vector of contact @p c in @p forces (dim entries per
     * contact, in its frame): f_n n + f_t t (+ f_t2 t2 in 3D).
     */
    Tensor<1, dim>
    force_vector(const unsigned int c, const Vector<double> &forces) const;

    /**
     * The sparse structure of H, contact by contact and side by side: calls
     * @p f(c, body, sign, nodes) for each contact c in order with its body
     * a (sign +1) and, unless it is a wall contact, its body b (sign -1),
     * where nodes are the body's compact nodes and interpolation weights.
     * Row (c, r) of H on that body has the entries sign w d_r at the nodes.
     */
    template <typename Function>
    void
    for_each_side(const Function &f) const
    {
      for (unsigned int c = 0; c < contacts.size(); ++c)
        {
          f(c, contacts[c].body_a, 1., contacts[c].nodes_a);
          if (contacts[c].body_b != numbers::invalid_unsigned_int)
            f(c, contacts[c].body_b, -1., contacts[c].nodes_b);
        }
    }

    /**
     * One column of H^T on body @p b (one of the two bodies of contact
     * @p c): the nodal force of a unit force along direction @p r (0 normal,
     * 1 and in 3D 2 the tangents) of contact @p c.
     */
    SparseNodal
    unit_force(const unsigned int b,
               const unsigned int c,
               const unsigned int r) const;
    /** @} */

    /** @name The contact problem of the step */
    /** @{ */

    /**
     * The Signorini bound of each contact from its gap and the relative
     * normal velocity @p v_start at the start of the step of size @p dt
     * ('Contact/Gap rule'; an overlap pushed apart at most at 'Contact/
     * Overlap recovery speed'), and the friction coefficients.
     */
    void
    set_bounds(const Vector<double>  &v_start,
               const Parameters<dim> &parameters,
               const double           dt);

    /** The contact problem (compliance, free velocities, bounds). */
    const ContactProblem<dim> &
    problem() const;

    /** The contact problem, to assemble and solve. */
    ContactProblem<dim> &
    problem();

    /** Start the forces from the last step's at the same keys. */
    void
    warm_start();

    /** Keep the forces of the converged step for the next warm start. */
    void
    keep_for_warm_start();

    /** The contact forces (dim per contact: normal, tangential). */
    const Vector<double> &
    forces() const;

    /** The contact forces, to solve for. */
    Vector<double> &
    forces();

    /**
     * The contact impulses at the start of the step ('Contact/Gap rule =
     * inelastic'; zero otherwise).
     */
    const Vector<double> &
    impulses() const;

    /** The contact impulses, to solve for. */
    Vector<double> &
    impulses();

    /**
     * Per contact, whether its columns are in the compliance (all of them
     * with 'Contact/Compliance = all candidates').
     */
    std::vector<bool> in_compliance;

    /** Gauss-Seidel sweeps of the step's contact solves (impacts included). */
    unsigned int n_sweeps = 0;

    /**
     * Write or read the warm start (checkpoints).
     */
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int version);
    /** @} */

  private:
    /** See points(). */
    std::vector<ContactPoint<dim>> contacts;
    /**
     * Per body, its contacts (as body a or b) in increasing order, so that
     * nodal_forces() visits only those.
     */
    std::vector<std::vector<unsigned int>> by_body;
    /** Enter the last contact point in by_body. */
    void
    index_last();
    /** See problem(). */
    ContactProblem<dim> contact_problem;
    /** See forces(). */
    Vector<double> contact_forces;
    /** See impulses(). */
    Vector<double> contact_impulses;
    /** The last step's positive forces, by key. */
    std::map<typename ContactPoint<dim>::Key, std::array<double, dim>>
      previous_forces;
  };



  template <int dim>
  template <class Archive>
  void
  ContactSet<dim>::serialize(Archive &ar, const unsigned int)
  {
    // Keyed by (body, body or wall, node); dim values per key.
    std::vector<std::uint64_t> keys;
    std::vector<double>        values;
    for (const auto &[key, f] : previous_forces)
      {
        keys.push_back(std::get<0>(key));
        keys.push_back(std::get<1>(key));
        keys.push_back(std::get<2>(key));
        values.insert(values.end(), f.begin(), f.end());
      }
    ar &keys &values;
    if (Archive::is_loading::value)
      {
        previous_forces.clear();
        for (unsigned int i = 0; i < keys.size() / 3; ++i)
          {
            std::array<double, dim> &f =
              previous_forces[{static_cast<unsigned int>(keys[3 * i]),
                               static_cast<unsigned int>(keys[3 * i + 1]),
                               static_cast<NodeIndex>(keys[3 * i + 2])}];
            for (unsigned int r = 0; r < dim; ++r)
              f[r] = values[dim * i + r];
          }
      }
  }
} // namespace mpmcd

#endif
