#include <mpmcd/grid/background_grid.h>

#include <deal.II/grid/grid_generator.h>

#include <algorithm>
#include <cmath>

namespace mpmcd
{
  template <int dim>
  BackgroundGrid<dim>::BackgroundGrid(const MPI_Comm    mpi_communicator,
                                      const Point<dim> &lower_corner,
                                      const Point<dim> &upper_corner,
                                      const double      cell_size)
    : triangulation(mpi_communicator)
    , fe(1)
    , h(cell_size)
    , lower(lower_corner)
  {
    std::vector<unsigned int> repetitions(dim);
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double extent = upper_corner[d] - lower_corner[d];
        // A whole number of cells; allow for round-off in extent/h.
        cells_per_direction[d] =
          static_cast<unsigned int>(std::ceil(extent / h - 1e-9));
        if (cells_per_direction[d] == 0)
          cells_per_direction[d] = 1;
        repetitions[d] = cells_per_direction[d];
        upper[d]       = lower[d] + h * cells_per_direction[d];
      }
    GridGenerator::subdivided_hyper_rectangle(triangulation,
                                              repetitions,
                                              lower,
                                              upper);
  }



  template <int dim>
  const parallel::distributed::Triangulation<dim> &
  BackgroundGrid<dim>::get_triangulation() const
  {
    return triangulation;
  }



  template <int dim>
  parallel::distributed::Triangulation<dim> &
  BackgroundGrid<dim>::get_triangulation()
  {
    return triangulation;
  }



  template <int dim>
  const MappingCartesian<dim> &
  BackgroundGrid<dim>::get_mapping() const
  {
    return mapping;
  }



  template <int dim>
  const FE_Q<dim> &
  BackgroundGrid<dim>::get_fe() const
  {
    return fe;
  }



  template <int dim>
  double
  BackgroundGrid<dim>::cell_size() const
  {
    return h;
  }



  template <int dim>
  const Point<dim> &
  BackgroundGrid<dim>::lower_corner() const
  {
    return lower;
  }



  template <int dim>
  const Point<dim> &
  BackgroundGrid<dim>::upper_corner() const
  {
    return upper;
  }



  template <int dim>
  unsigned int
  BackgroundGrid<dim>::n_cells(const unsigned int d) const
  {
    return cells_per_direction[d];
  }



  template <int dim>
  std::uint64_t
  BackgroundGrid<dim>::n_cells() const
  {
    std::uint64_t n = 1;
    for (unsigned int d = 0; d < dim; ++d)
      n *= cells_per_direction[d];
    return n;
  }



  template <int dim>
  bool
  BackgroundGrid<dim>::contains(const Point<dim> &p) const
  {
    for (unsigned int d = 0; d < dim; ++d)
      if (p[d] < lower[d] || p[d] > upper[d])
        return false;
    return true;
  }



  template <int dim>
  std::array<unsigned int, dim>
  BackgroundGrid<dim>::cell_coordinates(const Point<dim> &p) const
  {
    std::array<unsigned int, dim> c;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double s = std::floor((p[d] - lower[d]) / h);
        c[d]           = s < 0 ?
                           0 :
                           (s >= cells_per_direction[d] ? cells_per_direction[d] - 1 :
                                                          static_cast<unsigned int>(s));
      }
    return c;
  }



  template <int dim>
  std::uint64_t
  BackgroundGrid<dim>::cell_index(const std::array<unsigned int, dim> &c) const
  {
    std::uint64_t index = 0;
    for (int d = dim - 1; d >= 0; --d)
      index = index * cells_per_direction[d] + c[d];
    return index;
  }



  template <int dim>
  std::array<unsigned int, dim>
  BackgroundGrid<dim>::cell_coordinates(const std::uint64_t index) const
  {
    std::array<unsigned int, dim> c;
    std::uint64_t                 rest = index;
    for (unsigned int d = 0; d < dim; ++d)
      {
        c[d] = rest % cells_per_direction[d];
        rest /= cells_per_direction[d];
      }
    return c;
  }



  template <int dim>
  NodeIndex
  BackgroundGrid<dim>::node_index(const std::array<unsigned int, dim> &c,
                                  const unsigned int                   v) const
  {
    std::array<unsigned int, dim> n;
    for (unsigned int d = 0; d < dim; ++d)
      n[d] = c[d] + ((v >> d) & 1u);
    return node_index(n);
  }



  template <int dim>
  NodeIndex
  BackgroundGrid<dim>::node_index(const std::array<unsigned int, dim> &n) const
  {
    NodeIndex index = 0;
    for (int d = dim - 1; d >= 0; --d)
      index = index * (cells_per_direction[d] + 1) + n[d];
    return index;
  }



  template <int dim>
  std::array<unsigned int, dim>
  BackgroundGrid<dim>::node_coordinates(const NodeIndex node) const
  {
    std::array<unsigned int, dim> n;
    NodeIndex                     rest = node;
    for (unsigned int d = 0; d < dim; ++d)
      {
        n[d] = rest % (cells_per_direction[d] + 1);
        rest /= (cells_per_direction[d] + 1);
      }
    return n;
  }



  template <int dim>
  Point<dim>
  BackgroundGrid<dim>::node_location(const NodeIndex node) const
  {
    const auto n = node_coordinates(node);
    Point<dim> p;
    for (unsigned int d = 0; d < dim; ++d)
      p[d] = lower[d] + h * n[d];
    return p;
  }



  template <int dim>
  void
  BackgroundGrid<dim>::shape_functions(
    const std::array<unsigned int, dim>        &c,
    const Point<dim>                           &p,
    std::array<double, nodes_per_cell>         &values,
    std::array<Tensor<1, dim>, nodes_per_cell> &gradients) const
  {
    // Reference coordinates in [0,1]^dim; Q1 is the tensor product of the
    // 1D hats (1 - x) and x.
    std::array<double, dim> xi;
    for (unsigned int d = 0; d < dim; ++d)
      xi[d] = (p[d] - lower[d]) / h - c[d];
    for (unsigned int v = 0; v < nodes_per_cell; ++v)
      {
        double value = 1;
        for (unsigned int d = 0; d < dim; ++d)
          value *= ((v >> d) & 1u) ? xi[d] : 1 - xi[d];
        values[v] = value;
        for (unsigned int d = 0; d < dim; ++d)
          {
            double g = ((v >> d) & 1u) ? 1. / h : -1. / h;
            for (unsigned int e = 0; e < dim; ++e)
              if (e != d)
                g *= ((v >> e) & 1u) ? xi[e] : 1 - xi[e];
            gradients[v][d] = g;
          }
      }
  }



  namespace
  {
    /**
     * The 1D uGIMP weight and its derivative for a point at distance xi from
     * a node (xi = x_p - x_i), cell size h, half width lp > 0.
     */
    void
    gimp_1d(const double xi,
            const double h,
            const double lp,
            double      &value,
            double      &derivative)
    {
      const double a = std::abs(xi);
      const double s = xi >= 0 ? 1. : -1.;
      if (a < lp)
        {
          value      = 1 - (xi * xi + lp * lp) / (2 * h * lp);
          derivative = -xi / (h * lp);
        }
      else if (a <= h - lp)
        {
          value      = 1 - a / h;
          derivative = -s / h;
        }
      else if (a < h + lp)
        {
          value      = (h + lp - a) * (h + lp - a) / (4 * h * lp);
          derivative = -s * (h + lp - a) / (2 * h * lp);
        }
      else
        value = derivative = 0;
    }



    /**
     * The integral over x < t of the 1D Q1 hat of a node at 0 over cell
     * size 1.
     */
    double
    hat_integral(const double t)
    {
      if (t <= -1)
        return 0;
      if (t <= 0)
        return 0.5 * (t + 1) * (t + 1);
      if (t <= 1)
        return 1 - 0.5 * (1 - t) * (1 - t);
      return 1;
    }



    /**
     * The 1D Q1 hat of a node at 0 over cell size 1.
     */
    double
    hat(const double t)
    {
      return std::max(0., 1 - std::abs(t));
    }
  } // namespace



  template <int dim>
  unsigned int
  BackgroundGrid<dim>::point_support(
    const Point<dim>                             &p,
    const double                                  lp,
    std::array<NodeIndex, max_support>           &nodes,
    std::array<double, max_support>              &values,
    std::array<Tensor<1, dim>, max_support>      &gradients,
    const std::array<std::array<double, 2>, dim> *bounds) const
  {
    if (lp == 0)
      {
        const auto                                 c = cell_coordinates(p);
        std::array<double, nodes_per_cell>         N;
        std::array<Tensor<1, dim>, nodes_per_cell> G;
        shape_functions(c, p, N, G);
        for (unsigned int v = 0; v < nodes_per_cell; ++v)
          {
            nodes[v]     = node_index(c, v);
            values[v]    = N[v];
            gradients[v] = G[v];
          }
        return nodes_per_cell;
      }

    // Per direction, the nodes within h + lp and their 1D weights.
    std::array<std::array<unsigned int, 3>, dim> index;
    std::array<std::array<double, 3>, dim>       w, dw;
    std::array<unsigned int, dim>                count;
    for (unsigned int d = 0; d < dim; ++d)
      {
        // The domain [a, b], cut to the bounds (only if the point's centre
        // is within them).
        double a = p[d] - lp, b = p[d] + lp;
        bool   cut = false;
        if (bounds != nullptr && p[d] > (*bounds)[d][0] &&
            p[d] < (*bounds)[d][1])
          {
            cut = a < (*bounds)[d][0] || b > (*bounds)[d][1];
            a   = std::max(a, (*bounds)[d][0]);
            b   = std::min(b, (*bounds)[d][1]);
          }
        const long first = std::max<long>(0, std::floor((a - lower[d]) / h));
        const long last  = std::min<long>(cells_per_direction[d],
                                         std::floor((b - lower[d]) / h) + 1);
        count[d]         = 0;
        for (long i = first; i <= last && count[d] < 3; ++i)
          {
            double value, derivative;
            if (cut)
              {
                const double node = lower[d] + i * h;
                value             = h *
                        (hat_integral((b - node) / h) -
                         hat_integral((a - node) / h)) /
                        (b - a);
                derivative =
                  (hat((b - node) / h) - hat((a - node) / h)) / (b - a);
              }
            else
              gimp_1d(p[d] - (lower[d] + i * h), h, lp, value, derivative);
            // Weights below 1e-14 are dropped: a node that only round-off
            // puts into the support would carry no mass and no stiffness.
            if (value <= 1e-14)
              continue;
            index[d][count[d]] = i;
            w[d][count[d]]     = value;
            dw[d][count[d]]    = derivative;
            ++count[d];
          }
      }

    unsigned int                  n = 0;
    std::array<unsigned int, dim> k{};
    while (true)
      {
        std::array<unsigned int, dim> coordinates;
        double                        value = 1;
        Tensor<1, dim>                gradient;
        for (unsigned int d = 0; d < dim; ++d)
          {
            coordinates[d] = index[d][k[d]];
            value *= w[d][k[d]];
          }
        for (unsigned int d = 0; d < dim; ++d)
          {
            double g = dw[d][k[d]];
            for (unsigned int e = 0; e < dim; ++e)
              if (e != d)
                g *= w[e][k[e]];
            gradient[d] = g;
          }
        nodes[n]     = node_index(coordinates);
        values[n]    = value;
        gradients[n] = gradient;
        ++n;

        unsigned int d = 0;
        for (; d < dim; ++d)
          {
            if (++k[d] < count[d])
              break;
            k[d] = 0;
          }
        if (d == dim)
          break;
      }
    return n;
  }



  template class BackgroundGrid<2>;
  template class BackgroundGrid<3>;
} // namespace mpmcd
