#ifndef mpmcd_grid_background_grid_h
#define mpmcd_grid_background_grid_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_cartesian.h>

#include <array>
#include <cstdint>

namespace mpmcd
{
  using namespace dealii;

  /**
   * A global index of a node (vertex) of the background grid. The grid is a
   * uniform Cartesian box, so nodes and cells are numbered lexicographically
   * from their integer coordinates: the numbering is the same on every MPI
   * rank and costs nothing to evaluate.
   */
  using NodeIndex = std::uint64_t;

  /**
   * The common background grid: a uniform Cartesian
   * parallel::distributed::Triangulation with cells of size h, the Q1 element
   * and a Cartesian mapping. It never deforms. Besides the triangulation, it
   * provides the arithmetic that maps points to cells and cells to nodes, so
   * that per-body data can be built from a body's own points without walking
   * the grid.
   */
  template <int dim>
  class BackgroundGrid
  {
  public:
    /**
     * Number of nodes of a cell.
     */
    static constexpr unsigned int nodes_per_cell = 1u << dim;

    /**
     * Largest number of nodes that a material point's shape functions reach:
     * 3 per direction with GIMP, 2 with linear (Q1) shape functions.
     */
    static constexpr unsigned int max_support = dim == 1 ? 3 :
                                                dim == 2 ? 9 :
                                                           27;

    /**
     * Create the grid covering the box [lower, upper] with cells of size
     * @p cell_size; the upper corner is moved up to a whole number of cells.
     */
    BackgroundGrid(const MPI_Comm    mpi_communicator,
                   const Point<dim> &lower,
                   const Point<dim> &upper,
                   const double      cell_size);

    /**
     * The triangulation, distributed over the ranks by p4est.
     */
    const parallel::distributed::Triangulation<dim> &
    get_triangulation() const;

    /**
     * The triangulation, distributed over the ranks by p4est (writable, for
     * the particle handler).
     */
    parallel::distributed::Triangulation<dim> &
    get_triangulation();

    /**
     * The Cartesian mapping of the grid.
     */
    const MappingCartesian<dim> &
    get_mapping() const;

    /**
     * The scalar Q1 element whose shape functions are the grid's N_i.
     */
    const FE_Q<dim> &
    get_fe() const;

    /**
     * Cell size h.
     */
    double
    cell_size() const;

    /**
     * Lower corner of the grid.
     */
    const Point<dim> &
    lower_corner() const;

    /**
     * Upper corner of the grid.
     */
    const Point<dim> &
    upper_corner() const;

    /**
     * Number of cells in coordinate direction @p d.
     */
    unsigned int
    n_cells(const unsigned int d) const;

    /**
     * Total number of cells.
     */
    std::uint64_t
    n_cells() const;

    /**
     * Whether @p p lies inside the grid's box.
     */
    bool
    contains(const Point<dim> &p) const;

    /**
     * Integer coordinates of the cell that contains @p p (clamped to the
     * grid).
     */
    std::array<unsigned int, dim>
    cell_coordinates(const Point<dim> &p) const;

    /**
     * Lexicographic index of the cell with integer coordinates @p c.
     */
    std::uint64_t
    cell_index(const std::array<unsigned int, dim> &c) const;

    /**
     * Integer coordinates of the cell with lexicographic index @p index.
     */
    std::array<unsigned int, dim>
    cell_coordinates(const std::uint64_t index) const;

    /**
     * Global index of node @p v (deal.II's vertex order, which is the order
     * of the Q1 shape functions) of the cell with coordinates @p c.
     */
    NodeIndex
    node_index(const std::array<unsigned int, dim> &c,
               const unsigned int                   v) const;

    /**
     * Position of a node.
     */
    Point<dim>
    node_location(const NodeIndex node) const;

    /**
     * Integer coordinates of a node.
     */
    std::array<unsigned int, dim>
    node_coordinates(const NodeIndex node) const;

    /**
     * Global index of the node with integer coordinates @p c.
     */
    NodeIndex
    node_index(const std::array<unsigned int, dim> &c) const;

    /**
     * Values and gradients of the Q1 shape functions of the cell with
     * coordinates @p c at the point @p p (analytic: the mapping is
     * Cartesian).
     */
    void
    shape_functions(
      const std::array<unsigned int, dim>        &c,
      const Point<dim>                           &p,
      std::array<double, nodes_per_cell>         &values,
      std::array<Tensor<1, dim>, nodes_per_cell> &gradients) const;

    /**
     * The nodes that the shape functions of a material point at @p p reach,
     * in increasing order of their index, with the values and gradients
     * there; returns their number. With
     * @p half_width = 0 these are the Q1 functions of the cell that contains
     * @p p (its 2^dim nodes). With @p half_width = lp > 0 they are the uGIMP
     * functions (Bardenhagen and Kober 2004) of a point whose domain is the
     * square [p - lp, p + lp]^dim: the Q1 functions averaged over the
     * domain, which are C1 in p and so do not jump when a point crosses a
     * grid line.
     *
     * With @p bounds, per direction d the interval that the domain is cut
     * to (the walls', see BodySystem::set_walls()): where it cuts the
     * domain, the values are the Q1 functions averaged over the cut domain
     * [a, b] and the gradients (N(b) - N(a)) / (b - a), their average
     * gradients, so that they still sum to one and reproduce a linear field
     * and its gradient exactly, and a node beyond the wall's cell gets
     * nothing. Where it does not, nothing changes.
     */
    unsigned int
    point_support(
      const Point<dim>                             &p,
      const double                                  half_width,
      std::array<NodeIndex, max_support>           &nodes,
      std::array<double, max_support>              &values,
      std::array<Tensor<1, dim>, max_support>      &gradients,
      const std::array<std::array<double, 2>, dim> *bounds = nullptr) const;

  private:
    parallel::distributed::Triangulation<dim> triangulation;
    const MappingCartesian<dim>               mapping;
    const FE_Q<dim>                           fe;
    const double                              h;
    Point<dim>                                lower;
    Point<dim>                                upper;
    std::array<unsigned int, dim>             cells_per_direction;
  };
} // namespace mpmcd

#endif
