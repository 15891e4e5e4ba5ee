#include <mpmcd/base/utilities.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/geometry/overlap.h>
#include <mpmcd/geometry/overlap_volume.h>
#include <mpmcd/output/postprocessor.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <utility>
#include <vector>

// The statistics of the contacts between bodies: which bodies touch, and
// the area (3D: volume) covered by two bodies at once.

namespace mpmcd
{
  template <int dim>
  std::vector<std::vector<unsigned int>>
  Postprocessor<dim>::touching_bodies(const BodySystem<dim> &bodies,
                                      const ContactSet<dim> &contacts) const
  {
    std::vector<std::vector<unsigned int>> touching(bodies.n_bodies());
    const bool                             have_forces =
      contacts.forces().size() == dim * contacts.n_contacts();
    const bool have_impulses =
      contacts.impulses().size() == dim * contacts.n_contacts();
    for (unsigned int c = 0; c < contacts.n_contacts(); ++c)
      {
        const ContactPoint<dim> &contact = contacts[c];
        if (contact.body_b == numbers::invalid_unsigned_int)
          continue;
        const bool closed = (have_forces && contacts.forces()[dim * c] > 0) ||
                            (have_impulses && contacts.impulses()[dim * c] > 0);
        if (!closed)
          continue;
        touching[contact.body_a].push_back(contact.body_b);
        touching[contact.body_b].push_back(contact.body_a);
      }
    for (auto &list : touching)
      {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
      }
    return touching;
  }



  template <int dim>
  double
  Postprocessor<dim>::total_overlap_area(const BodySystem<dim> &bodies,
                                         const ContactSet<dim> &contacts) const
  {
    std::vector<std::pair<unsigned int, unsigned int>> pairs;
    for (const auto &contact : contacts.points())
      if (contact.body_b != numbers::invalid_unsigned_int)
        pairs.emplace_back(std::min(contact.body_a, contact.body_b),
                           std::max(contact.body_a, contact.body_b));
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    // The outlines are the same on every rank. Each rank measures every
    // n-th pair, on threads; one sum over the ranks (each entry nonzero on
    // one rank only, so exact) gives every rank every area, added in the
    // order of the pairs: the same bits on any number of ranks and threads.
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    std::vector<double> areas(pairs.size(), 0.);
    for_each_index(pairs.size(), [&](const unsigned int i) {
      if (i % n_ranks == rank)
        {
          const Outline<dim> &a = bodies.body(pairs[i].first).outline;
          const Outline<dim> &b = bodies.body(pairs[i].second).outline;
          // 3D: the volume inside both surfaces, integrated exactly along
          // columns h/16 apart (second order in their spacing).
          if constexpr (dim == 3)
            areas[i] = overlap_volume(a.markers(),
                                      a.facets(),
                                      b.markers(),
                                      b.facets(),
                                      parameters.grid.cell_size / 16);
          else
            areas[i] = overlap_measure<dim>(a.markers(), b.markers());
        }
    });
    if (n_ranks > 1 && !areas.empty())
      Utilities::MPI::sum(ArrayView<const double>(areas.data(), areas.size()),
                          mpi_communicator,
                          ArrayView<double>(areas.data(), areas.size()));
    double area = 0;
    for (const double a : areas)
      area += a;
    return area;
  }



  template class Postprocessor<2>;
  template class Postprocessor<3>;
} // namespace mpmcd
