#ifndef mpmcd_body_body_dofs_h
#define mpmcd_body_body_dofs_h

#include <mpmcd/grid/background_grid.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <vector>

namespace mpmcd
{
  /**
   * The nodal degrees of freedom of one body: a compact numbering of the
   * nodes of the cells that the body's points occupy (the body's own mesh of
   * the paper's multi-mesh). Built every step from the body's points, so
   * that it costs what the body costs, never what the grid costs. Node k of
   * the body carries the dofs k*dim, ..., k*dim + dim - 1.
   *
   * The numbering is the same on every rank: the occupied cells are
   * gathered from all ranks. Dofs are owned by ranks in contiguous blocks.
   */
  template <int dim>
  class BodyDofs
  {
  public:
    /**
     * Rebuild from the cells that the body's points occupy, gathered from
     * all ranks (duplicates allowed).
     */
    void
    reinit(const BackgroundGrid<dim>        &grid,
           const std::vector<std::uint64_t> &all_cells,
           const MPI_Comm                    mpi_communicator);

    /**
     * Rebuild from the nodes that the body's points reach, gathered from
     * all ranks (duplicates allowed). The cells() are then left empty.
     */
    void
    reinit_from_nodes(const std::vector<NodeIndex> &all_nodes,
                      const MPI_Comm                mpi_communicator);

    /**
     * Number of nodes of the body.
     */
    unsigned int
    n_nodes() const;

    /**
     * Number of dofs of the body.
     */
    unsigned int
    n_dofs() const;

    /**
     * Number of occupied cells.
     */
    unsigned int
    n_cells() const;

    /**
     * Compact index of a global node, or numbers::invalid_unsigned_int if
     * the body has no mass there.
     */
    unsigned int
    node(const NodeIndex global_node) const;

    /**
     * The compact indices of the @p n global nodes @p global_nodes, given
     * in increasing order, into @p compact (as node() does for each, at
     * the cost of a search from the previous one; a node that follows its
     * predecessor in the grid's numbering, as the next node of a row does,
     * costs one comparison).
     */
    void
    compact_nodes(const NodeIndex   *global_nodes,
                  const unsigned int n,
                  unsigned int      *compact) const;

    /**
     * Global node of compact node @p k.
     */
    NodeIndex
    global_node(const unsigned int k) const;

    /**
     * The body's global nodes, sorted: compact node k is the k-th.
     */
    const std::vector<NodeIndex> &
    global_nodes() const;

    /**
     * The occupied cells (lexicographic grid indices, sorted).
     */
    const std::vector<std::uint64_t> &
    cells() const;

    /**
     * The dofs whose nodes this rank writes in the grid output (contiguous
     * blocks, one per rank).
     */
    const IndexSet &
    locally_owned_dofs() const;

    /**
     * The coupling of the dofs (all rows, on every rank): every pair of the
     * body's nodes at most
     * @p reach nodes apart in each direction (1 for Q1 shape functions,
     * whose points couple the nodes of one cell; 2 for GIMP, whose points
     * reach 3 nodes per direction).
     */
    void
    make_sparsity_pattern(const BackgroundGrid<dim> &grid,
                          DynamicSparsityPattern    &dsp,
                          const unsigned int         reach = 1) const;

  private:
    std::vector<std::uint64_t> occupied_cells;
    std::vector<NodeIndex>     nodes;
    IndexSet                   owned;
  };
} // namespace mpmcd

#endif
