#include <mpmcd/body/body_dofs.h>

#include <deal.II/base/mpi.h>

#include <algorithm>

namespace mpmcd
{
  template <int dim>
  void
  BodyDofs<dim>::reinit(const BackgroundGrid<dim>        &grid,
                        const std::vector<std::uint64_t> &all_cells,
                        const MPI_Comm                    mpi_communicator)
  {
    occupied_cells = all_cells;
    std::sort(occupied_cells.begin(), occupied_cells.end());
    occupied_cells.erase(std::unique(occupied_cells.begin(),
                                     occupied_cells.end()),
                         occupied_cells.end());

    nodes.clear();
    nodes.reserve(occupied_cells.size() * 2);
    for (const auto c : occupied_cells)
      {
        const auto coordinates = grid.cell_coordinates(c);
        for (unsigned int v = 0; v < BackgroundGrid<dim>::nodes_per_cell; ++v)
          nodes.push_back(grid.node_index(coordinates, v));
      }
    reinit_from_nodes(std::vector<NodeIndex>(nodes), mpi_communicator);
  }



  template <int dim>
  void
  BodyDofs<dim>::reinit_from_nodes(const std::vector<NodeIndex> &all_nodes,
                                   const MPI_Comm mpi_communicator)
  {
    nodes = all_nodes;
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());

    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int n = n_nodes();
    owned.clear();
    owned.set_size(n_dofs());
    const unsigned int first =
      static_cast<unsigned int>(static_cast<std::uint64_t>(n) * rank / n_ranks);
    const unsigned int last = static_cast<unsigned int>(
      static_cast<std::uint64_t>(n) * (rank + 1) / n_ranks);
    owned.add_range(first * dim, last * dim);
    owned.compress();
  }



  template <int dim>
  unsigned int
  BodyDofs<dim>::n_nodes() const
  {
    return nodes.size();
  }



  template <int dim>
  unsigned int
  BodyDofs<dim>::n_dofs() const
  {
    return nodes.size() * dim;
  }



  template <int dim>
  unsigned int
  BodyDofs<dim>::n_cells() const
  {
    return occupied_cells.size();
  }



  template <int dim>
  unsigned int
  BodyDofs<dim>::node(const NodeIndex global_node) const
  {
    const auto it = std::lower_bound(nodes.begin(), nodes.end(), global_node);
    if (it == nodes.end() || *it != global_node)
      return numbers::invalid_unsigned_int;
    return it - nodes.begin();
  }



  template <int dim>
  void
  BodyDofs<dim>::compact_nodes(const NodeIndex   *global_nodes,
                               const unsigned int n,
                               unsigned int      *compact) const
  {
    auto from = nodes.begin();
    for (unsigned int v = 0; v < n; ++v)
      {
        Assert(v == 0 || global_nodes[v] > global_nodes[v - 1],
               ExcMessage("The nodes must be given in increasing order."));
        auto it = from;
        if (it == nodes.end() || *it != global_nodes[v])
          it = std::lower_bound(from, nodes.end(), global_nodes[v]);
        if (it == nodes.end() || *it != global_nodes[v])
          compact[v] = numbers::invalid_unsigned_int;
        else
          {
            compact[v] = it - nodes.begin();
            from       = it + 1;
          }
      }
  }



  template <int dim>
  NodeIndex
  BodyDofs<dim>::global_node(const unsigned int k) const
  {
    return nodes[k];
  }



  template <int dim>
  const std::vector<NodeIndex> &
  BodyDofs<dim>::global_nodes() const
  {
    return nodes;
  }



  template <int dim>
  const std::vector<std::uint64_t> &
  BodyDofs<dim>::cells() const
  {
    return occupied_cells;
  }



  template <int dim>
  const IndexSet &
  BodyDofs<dim>::locally_owned_dofs() const
  {
    return owned;
  }



  template <int dim>
  void
  BodyDofs<dim>::make_sparsity_pattern(const BackgroundGrid<dim> &grid,
                                       DynamicSparsityPattern    &dsp,
                                       const unsigned int         reach) const
  {
    dsp.reinit(n_dofs(), n_dofs());
    const int                            r = reach;
    std::vector<types::global_dof_index> columns;
    for (unsigned int k = 0; k < n_nodes(); ++k)
      {
        const auto center = grid.node_coordinates(nodes[k]);
        columns.clear();
        std::array<int, dim> offset;
        offset.fill(-r);
        while (true)
          {
            std::array<unsigned int, dim> c;
            bool                          inside = true;
            for (unsigned int d = 0; d < dim; ++d)
              {
                const long x = long(center[d]) + offset[d];
                inside       = inside && x >= 0 && x <= long(grid.n_cells(d));
                c[d]         = x;
              }
            if (inside)
              {
                const unsigned int j = node(grid.node_index(c));
                if (j != numbers::invalid_unsigned_int)
                  for (unsigned int e = 0; e < dim; ++e)
                    columns.push_back(j * dim + e);
              }
            unsigned int d = 0;
            for (; d < dim; ++d)
              {
                if (++offset[d] <= r)
                  break;
                offset[d] = -r;
              }
            if (d == dim)
              break;
          }
        std::sort(columns.begin(), columns.end());
        for (unsigned int e = 0; e < dim; ++e)
          dsp.add_entries(k * dim + e, columns.begin(), columns.end(), true);
      }
  }



  template class BodyDofs<2>;
  template class BodyDofs<3>;
} // namespace mpmcd
