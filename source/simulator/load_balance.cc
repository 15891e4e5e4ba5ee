#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

namespace mpmcd
{
  template <int dim>
  double
  Simulator<dim>::load_imbalance() const
  {
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    if (n_ranks == 1)
      return 1;
    const double mine =
      grid.get_triangulation().n_locally_owned_active_cells() +
      double(parameters.load_balance.point_weight) *
        bodies.get_particle_handler().n_locally_owned_particles();
    const double largest = Utilities::MPI::max(mine, mpi_communicator);
    const double total   = Utilities::MPI::sum(mine, mpi_communicator);
    return total > 0 ? largest * n_ranks / total : 1.;
  }



  template <int dim>
  unsigned int
  Simulator<dim>::n_repartitions() const
  {
    return repartitions;
  }



  template <int dim>
  void
  Simulator<dim>::balance_load(const bool initial)
  {
    if (parameters.load_balance.imbalance_threshold == 0 ||
        Utilities::MPI::n_mpi_processes(mpi_communicator) == 1)
      return;
    const double before = load_imbalance();
    if (!initial && before <= parameters.load_balance.imbalance_threshold)
      return;

    // Every cell's weight, each filled in by its owner.
    std::vector<unsigned int> weights(grid.n_cells(), 0);
    for (const auto &cell : grid.get_triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        weights[grid.cell_index(grid.cell_coordinates(cell->center()))] =
          1 + parameters.load_balance.point_weight *
                bodies.get_particle_handler().n_particles_in_cell(cell);
    partition_weights.resize(weights.size());
    Utilities::MPI::sum(ArrayView<const unsigned int>(weights.data(),
                                                      weights.size()),
                        mpi_communicator,
                        ArrayView<unsigned int>(partition_weights.data(),
                                                partition_weights.size()));
    repartition();
    if (parameters.output.progress && initial)
      pcout << "Partition over "
            << Utilities::MPI::n_mpi_processes(mpi_communicator)
            << " ranks by the points: imbalance " << format_number(before)
            << " -> " << format_number(load_imbalance())
            << " (the largest rank's cells + 'Load balance/Point weight' x "
               "points over the mean)"
            << std::endl;
    if (parameters.output.progress && !initial)
      pcout << "Step " << clock.step()
            << " (t = " << format_number(clock.time())
            << " s): grid repartitioned, imbalance " << format_number(before)
            << " -> " << format_number(load_imbalance()) << std::endl;
  }



  template <int dim>
  void
  Simulator<dim>::repartition()
  {
    bodies.get_particle_handler().prepare_for_coarsening_and_refinement();
    grid.get_triangulation().repartition();
    bodies.get_particle_handler().unpack_after_coarsening_and_refinement();
    bodies.get_particle_handler().update_cached_numbers();
    ++repartitions;
  }



  template class Simulator<2>;
  template class Simulator<3>;
} // namespace mpmcd
