// The arithmetic of mpmcd::BackgroundGrid: the analytic Q1 shape functions
// at arbitrary points agree with deal.II's FE_Q<2>(1) on the reference cell,
// form a partition of unity that reproduces linear functions, and the
// lexicographic cell and node numbering agrees with the cells and vertices
// of the underlying deal.II triangulation. The uGIMP functions of
// point_support() are the Q1 hats averaged over the point's domain
// (computed here with FE_Q(1) by quadrature), a partition of unity that
// reproduces linear functions and is C1 across grid lines.

#include <mpmcd/grid/background_grid.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_cartesian.h>

#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  constexpr int      dim = 2;
  constexpr unsigned nc  = mpmcd::BackgroundGrid<dim>::nodes_per_cell;

  // Largest deviations seen over all checks of one kind.
  struct Deviations
  {
    double value_sum    = 0;
    double gradient_sum = 0;
    double value_fe     = 0;
    double gradient_fe  = 0;
    double linear       = 0;
    double linear_grad  = 0;
  };


  // Check the shape functions of cell @p c at @p p, whose reference
  // coordinates are @p xi, against FE_Q(1) and the linear completeness.
  void
  check_point(const mpmcd::BackgroundGrid<dim>    &grid,
              const FE_Q<dim>                     &fe,
              const std::array<unsigned int, dim> &c,
              const Point<dim>                    &p,
              const Point<dim>                    &xi,
              Deviations                          &dev)
  {
    const double                   h = grid.cell_size();
    std::array<double, nc>         values;
    std::array<Tensor<1, dim>, nc> gradients;
    grid.shape_functions(c, p, values, gradients);

    double         sum = 0;
    Tensor<1, dim> grad_sum;
    Point<dim>     reproduced;
    Tensor<2, dim> reproduced_gradient;
    for (unsigned int v = 0; v < nc; ++v)
      {
        sum += values[v];
        grad_sum += gradients[v];
        const Point<dim> x = grid.node_location(grid.node_index(c, v));
        reproduced += values[v] * x;
        reproduced_gradient += outer_product(x, gradients[v]);

        dev.value_fe =
          std::max(dev.value_fe, std::abs(values[v] - fe.shape_value(v, xi)));
        dev.gradient_fe =
          std::max(dev.gradient_fe,
                   (gradients[v] - fe.shape_grad(v, xi) / h).norm() * h);
      }
    dev.value_sum    = std::max(dev.value_sum, std::abs(sum - 1));
    dev.gradient_sum = std::max(dev.gradient_sum, grad_sum.norm() * h);
    dev.linear       = std::max(dev.linear, (reproduced - p).norm() / h);
    dev.linear_grad  = std::max(dev.linear_grad,
                               (reproduced_gradient -
                                Tensor<2, dim>(unit_symmetric_tensor<dim>()))
                                 .norm());
  }
  // The uGIMP weights of a point at p with half width lp, computed with
  // deal.II's FE_Q(1) from their definition: the Q1 hat of each node
  // averaged over the point's domain [p - lp, p + lp]^2 (2x2 Gauss points on
  // each piece of the domain in one cell, exact for the bilinear hats), and
  // their gradients, (1 / (2 lp)^2) times the integral of the hat along the
  // domain's edges (with the outward sign).
  void
  gimp_reference(const mpmcd::BackgroundGrid<dim>           &grid,
                 const FE_Q<dim>                            &fe,
                 const Point<dim>                           &p,
                 const double                                lp,
                 std::map<mpmcd::NodeIndex, double>         &values,
                 std::map<mpmcd::NodeIndex, Tensor<1, dim>> &gradients)
  {
    const double h        = grid.cell_size();
    const double gauss[2] = {0.5 - 0.5 / std::sqrt(3.),
                             0.5 + 0.5 / std::sqrt(3.)};
    const double area     = 4 * lp * lp;
    values.clear();
    gradients.clear();

    // The pieces of [a, b] in the cells of direction d: (cell, from, to).
    const auto pieces =
      [&](const unsigned int d, const double a, const double b) {
        std::vector<std::tuple<unsigned int, double, double>> result;
        const double x0 = grid.lower_corner()[d];
        for (unsigned int i = 0; i < grid.n_cells(d); ++i)
          {
            const double lo = std::max(a, x0 + i * h);
            const double hi = std::min(b, x0 + (i + 1) * h);
            if (hi > lo)
              result.emplace_back(i, lo, hi);
          }
        return result;
      };
    const auto hat = [&](const std::array<unsigned int, dim> &c,
                         const unsigned int                   v,
                         const Point<dim>                    &x) {
      Point<dim> xi;
      for (unsigned int d = 0; d < dim; ++d)
        xi[d] = (x[d] - grid.lower_corner()[d]) / h - c[d];
      return fe.shape_value(v, xi);
    };

    // Values: the integral over the domain.
    for (const auto &[i, x_lo, x_hi] : pieces(0, p[0] - lp, p[0] + lp))
      for (const auto &[j, y_lo, y_hi] : pieces(1, p[1] - lp, p[1] + lp))
        {
          const std::array<unsigned int, dim> c = {{i, j}};
          for (unsigned int v = 0; v < nc; ++v)
            {
              double integral = 0;
              for (const double gx : gauss)
                for (const double gy : gauss)
                  integral += 0.25 * (x_hi - x_lo) * (y_hi - y_lo) *
                              hat(c,
                                  v,
                                  Point<dim>(x_lo + gx * (x_hi - x_lo),
                                             y_lo + gy * (y_hi - y_lo)));
              values[grid.node_index(c, v)] += integral / area;
            }
        }

    // Gradients: the hats along the four edges of the domain.
    for (unsigned int d = 0; d < dim; ++d)
      for (const double side : {-1., 1.})
        {
          const unsigned int e    = 1 - d;
          const double       edge = p[d] + side * lp;
          for (const auto &[j, lo, hi] : pieces(e, p[e] - lp, p[e] + lp))
            {
              // A cell column that contains the edge (the hats are
              // continuous, so on a grid line either side will do).
              Point<dim> on_edge;
              on_edge[d]                      = edge;
              on_edge[e]                      = 0.5 * (lo + hi);
              std::array<unsigned int, dim> c = grid.cell_coordinates(on_edge);
              c[e]                            = j;
              for (unsigned int v = 0; v < nc; ++v)
                {
                  double integral = 0;
                  for (const double g : gauss)
                    {
                      Point<dim> x;
                      x[d] = edge;
                      x[e] = lo + g * (hi - lo);
                      integral += 0.5 * (hi - lo) * hat(c, v, x);
                    }
                  gradients[grid.node_index(c, v)][d] += side * integral / area;
                }
            }
        }
  }


  // The support of a point as a map node -> (value, gradient).
  std::map<mpmcd::NodeIndex, std::pair<double, Tensor<1, dim>>>
  support(const mpmcd::BackgroundGrid<dim> &grid,
          const Point<dim>                 &p,
          const double                      lp)
  {
    constexpr unsigned int ns = mpmcd::BackgroundGrid<dim>::max_support;
    std::array<mpmcd::NodeIndex, ns> nodes;
    std::array<double, ns>           values;
    std::array<Tensor<1, dim>, ns>   gradients;
    const unsigned int n = grid.point_support(p, lp, nodes, values, gradients);
    std::map<mpmcd::NodeIndex, std::pair<double, Tensor<1, dim>>> result;
    for (unsigned int i = 0; i < n && i < ns; ++i)
      {
        result[nodes[i]].first += values[i];
        result[nodes[i]].second += gradients[i];
      }
    return result;
  }


  // uGIMP (point_support with a half width) against its definition, its
  // partition of unity and linear completeness, its continuity across grid
  // lines; with half width 0 it is the cell's Q1 functions.
  void
  check_gimp(const mpmcd::BackgroundGrid<dim> &grid, const FE_Q<dim> &fe)
  {
    const double                           h = grid.cell_size();
    std::mt19937                           rng(4711);
    std::uniform_real_distribution<double> ux(grid.lower_corner()[0] + h,
                                              grid.upper_corner()[0] - h);
    std::uniform_real_distribution<double> uy(grid.lower_corner()[1] + h,
                                              grid.upper_corner()[1] - h);
    double reference = 0, reference_gradient = 0, unity = 0, unity_gradient = 0,
           linear = 0, linear_gradient = 0, q1 = 0;
    bool nodes_ok = true;
    for (const double lp : {h / 4, h / 6, h / 2})
      for (unsigned int i = 0; i < 500; ++i)
        {
          const Point<dim>                           p(ux(rng), uy(rng));
          const auto                                 s = support(grid, p, lp);
          std::map<mpmcd::NodeIndex, double>         ref_values;
          std::map<mpmcd::NodeIndex, Tensor<1, dim>> ref_gradients;
          gimp_reference(grid, fe, p, lp, ref_values, ref_gradients);

          double         sum = 0;
          Tensor<1, dim> grad_sum;
          Point<dim>     reproduced;
          Tensor<2, dim> reproduced_gradient;
          for (const auto &[node, vg] : s)
            {
              sum += vg.first;
              grad_sum += vg.second;
              const Point<dim> x = grid.node_location(node);
              reproduced += vg.first * x;
              reproduced_gradient += outer_product(x, vg.second);
              const auto rv = ref_values.find(node);
              const auto rg = ref_gradients.find(node);
              reference =
                std::max(reference,
                         std::abs(vg.first -
                                  (rv == ref_values.end() ? 0 : rv->second)));
              reference_gradient =
                std::max(reference_gradient,
                         (vg.second - (rg == ref_gradients.end() ?
                                         Tensor<1, dim>() :
                                         rg->second))
                             .norm() *
                           h);
            }
          // No node with weight is missing.
          for (const auto &[node, value] : ref_values)
            if (value > 1e-13 && s.count(node) == 0)
              nodes_ok = false;
          unity          = std::max(unity, std::abs(sum - 1));
          unity_gradient = std::max(unity_gradient, grad_sum.norm() * h);
          linear         = std::max(linear, (reproduced - p).norm() / h);
          linear_gradient =
            std::max(linear_gradient,
                     (reproduced_gradient -
                      Tensor<2, dim>(unit_symmetric_tensor<dim>()))
                       .norm());
        }

    // Half width 0: the Q1 functions of the cell containing the point.
    for (unsigned int i = 0; i < 200; ++i)
      {
        const Point<dim>               p(ux(rng), uy(rng));
        const auto                     s = support(grid, p, 0);
        std::array<double, nc>         values;
        std::array<Tensor<1, dim>, nc> gradients;
        const auto                     c = grid.cell_coordinates(p);
        grid.shape_functions(c, p, values, gradients);
        nodes_ok = nodes_ok && s.size() == nc;
        for (unsigned int v = 0; v < nc; ++v)
          {
            const auto it = s.find(grid.node_index(c, v));
            if (it == s.end())
              nodes_ok = false;
            else
              q1 = std::max({q1,
                             std::abs(it->second.first - values[v]),
                             (it->second.second - gradients[v]).norm() * h});
          }
      }

    // Across a grid line (x = x_i, at a random height): uGIMP values and
    // gradients are continuous, Q1 gradients jump.
    double jump_value = 0, jump_gradient = 0, q1_jump = 1e300;
    for (unsigned int i = 0; i < 100; ++i)
      {
        const Point<dim> q(ux(rng), uy(rng));
        Point<dim>       p = q;
        p[0]               = grid.lower_corner()[0] +
               std::round((q[0] - grid.lower_corner()[0]) / h) * h;
        const double delta = 1e-10 * h;
        for (const double lp : {0., h / 4})
          {
            const auto left =
              support(grid, p + Tensor<1, dim>({-delta, 0.}), lp);
            const auto right =
              support(grid, p + Tensor<1, dim>({delta, 0.}), lp);
            std::set<mpmcd::NodeIndex> all;
            for (const auto &e : left)
              all.insert(e.first);
            for (const auto &e : right)
              all.insert(e.first);
            double dv = 0, dg = 0;
            for (const auto node : all)
              {
                const auto   l  = left.find(node);
                const auto   r  = right.find(node);
                const double vl = l == left.end() ? 0 : l->second.first;
                const double vr = r == right.end() ? 0 : r->second.first;
                const Tensor<1, dim> gl =
                  l == left.end() ? Tensor<1, dim>() : l->second.second;
                const Tensor<1, dim> gr =
                  r == right.end() ? Tensor<1, dim>() : r->second.second;
                dv = std::max(dv, std::abs(vl - vr));
                dg = std::max(dg, (gl - gr).norm() * h);
              }
            if (lp == 0)
              q1_jump = std::min(q1_jump, dg);
            else
              {
                jump_value    = std::max(jump_value, dv);
                jump_gradient = std::max(jump_gradient, dg);
              }
          }
      }

    std::cout << "uGIMP: against the definition " << reference << ", gradients "
              << reference_gradient << "; sum " << unity << ", gradient sum "
              << unity_gradient << "; linear " << linear << ", gradient "
              << linear_gradient << "; half width 0 vs Q1 " << q1
              << "; across a grid line: values " << jump_value << ", gradients "
              << jump_gradient << " (Q1 gradients " << q1_jump << ")"
              << std::endl;
    mpmcd_tests::check("uGIMP values = average of the FE_Q(1) hats over the "
                       "domain (1e-12)",
                       reference < 1e-12);
    mpmcd_tests::check("uGIMP gradients = hats on the domain's edges "
                       "(1e-12 / h)",
                       reference_gradient < 1e-12);
    mpmcd_tests::check("uGIMP support holds every node with weight", nodes_ok);
    mpmcd_tests::check("uGIMP values sum to 1, gradients to 0 (1e-13)",
                       unity < 1e-13 && unity_gradient < 1e-13);
    mpmcd_tests::check("uGIMP reproduces linear functions (1e-12)",
                       linear < 1e-12 && linear_gradient < 1e-12);
    mpmcd_tests::check("half width 0 gives the cell's Q1 functions (1e-14)",
                       q1 < 1e-14);
    mpmcd_tests::check("uGIMP is C1 across grid lines (1e-8)",
                       jump_value < 1e-8 && jump_gradient < 1e-8);
    mpmcd_tests::check("(while Q1 gradients jump there by more than 0.5 / h)",
                       q1_jump > 0.5);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  // A box that is not a whole number of cells: the upper corner moves up.
  const double                     h = 0.05;
  const Point<dim>                 lower(-0.3, 0.1);
  const mpmcd::BackgroundGrid<dim> grid(MPI_COMM_WORLD,
                                        lower,
                                        Point<dim>(0.7, 0.54),
                                        h);
  deallog << "cells: " << grid.n_cells(0) << " x " << grid.n_cells(1)
          << std::endl;
  mpmcd_tests::check("n_cells = 20 x 9 (upper corner rounded up)",
                     grid.n_cells(0) == 20 && grid.n_cells(1) == 9 &&
                       grid.n_cells() == 180);
  mpmcd_tests::check("upper corner = lower + n h",
                     std::abs(grid.upper_corner()[0] - 0.7) < 1e-14 &&
                       std::abs(grid.upper_corner()[1] - 0.55) < 1e-14 &&
                       grid.lower_corner().distance(lower) == 0);
  mpmcd_tests::check("triangulation has the same number of cells",
                     grid.get_triangulation().n_global_active_cells() ==
                       grid.n_cells());

  const FE_Q<dim> &fe = grid.get_fe();
  mpmcd_tests::check("element is scalar Q1 with 4 dofs",
                     fe.degree == 1 && fe.n_components() == 1 &&
                       fe.n_dofs_per_cell() == nc);

  // Random points in random cells.
  std::mt19937                            rng(20240611);
  std::uniform_int_distribution<unsigned> cx(0, grid.n_cells(0) - 1);
  std::uniform_int_distribution<unsigned> cy(0, grid.n_cells(1) - 1);
  std::uniform_real_distribution<double>  unit(1e-6, 1 - 1e-6);
  Deviations                              dev;
  bool                                    coordinates_ok = true;
  const unsigned int                      n_points       = 2000;
  for (unsigned int i = 0; i < n_points; ++i)
    {
      const std::array<unsigned int, dim> c = {{cx(rng), cy(rng)}};
      const Point<dim>                    xi(unit(rng), unit(rng));
      Point<dim>                          p;
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = lower[d] + h * (c[d] + xi[d]);
      coordinates_ok =
        coordinates_ok && grid.cell_coordinates(p) == c && grid.contains(p);
      check_point(grid, fe, c, p, xi, dev);
    }

  // The corners and edges of the grid, where cell_coordinates clamps.
  const std::array<unsigned int, dim> last = {
    {grid.n_cells(0) - 1, grid.n_cells(1) - 1}};
  coordinates_ok = coordinates_ok &&
                   grid.cell_coordinates(grid.upper_corner()) == last &&
                   grid.cell_coordinates(grid.lower_corner()) ==
                     (std::array<unsigned int, dim>{{0, 0}});
  check_point(grid, fe, last, grid.upper_corner(), Point<dim>(1, 1), dev);
  check_point(grid, fe, {{0, 0}}, grid.lower_corner(), Point<dim>(0, 0), dev);
  {
    std::array<double, nc>         values;
    std::array<Tensor<1, dim>, nc> gradients;
    grid.shape_functions(last, grid.upper_corner(), values, gradients);
    mpmcd_tests::check("at the upper corner N_3 = 1, others 0",
                       std::abs(values[3] - 1) < 1e-14 &&
                         std::abs(values[0]) + std::abs(values[1]) +
                             std::abs(values[2]) <
                           1e-14);
  }
  mpmcd_tests::check("points outside the box are not contained",
                     !grid.contains(Point<dim>(-0.3 - 1e-9, 0.2)) &&
                       !grid.contains(Point<dim>(0.0, 0.55 + 1e-9)) &&
                       grid.contains(grid.upper_corner()));

  deallog << "random points: " << n_points << std::endl;
  // The measured deviations, for information (not compared).
  std::cout << "deviations: sum N " << dev.value_sum << ", sum grad N h "
            << dev.gradient_sum << ", N - FE_Q " << dev.value_fe
            << ", (grad N - FE_Q) h " << dev.gradient_fe << ", linear "
            << dev.linear << ", linear gradient " << dev.linear_grad
            << std::endl;
  mpmcd_tests::check("cell_coordinates finds the cell of each point",
                     coordinates_ok);
  mpmcd_tests::check("sum of values = 1 (1e-14)", dev.value_sum < 1e-14);
  mpmcd_tests::check("sum of gradients = 0 (1e-14 / h)",
                     dev.gradient_sum < 1e-14);
  mpmcd_tests::check("values = FE_Q(1) shape_value (1e-12)",
                     dev.value_fe < 1e-12);
  mpmcd_tests::check("gradients = FE_Q(1) shape_grad / h (1e-12 / h)",
                     dev.gradient_fe < 1e-12);
  mpmcd_tests::check("sum N_v x_v = x (1e-12 h)", dev.linear < 1e-12);
  mpmcd_tests::check("sum x_v (x) grad N_v = I (1e-12)",
                     dev.linear_grad < 1e-12);

  // The numbering against the triangulation: every cell's vertices are the
  // nodes node_index(c, v), in deal.II's vertex order, and the reference
  // coordinates of the Cartesian mapping are the ones used above.
  const MappingCartesian<dim> &mapping      = grid.get_mapping();
  bool                         vertices_ok  = true;
  bool                         index_ok     = true;
  bool                         reference_ok = true;
  std::vector<bool>            seen(grid.n_cells(), false);
  for (const auto &cell : grid.get_triangulation().active_cell_iterators())
    {
      if (!cell->is_locally_owned())
        continue;
      const auto          c     = grid.cell_coordinates(cell->center());
      const std::uint64_t index = grid.cell_index(c);
      index_ok = index_ok && index < grid.n_cells() && !seen[index] &&
                 grid.cell_coordinates(index) == c;
      if (index < grid.n_cells())
        seen[index] = true;
      for (unsigned int v = 0; v < nc; ++v)
        {
          const mpmcd::NodeIndex node = grid.node_index(c, v);
          vertices_ok = vertices_ok && grid.node_location(node).distance(
                                         cell->vertex(v)) < 1e-12 * h;
          // Node coordinates round trip.
          vertices_ok =
            vertices_ok && grid.node_index(grid.node_coordinates(node)) == node;
        }
      const Point<dim> p = cell->center() + Point<dim>(0.3 * h, -0.1 * h);
      const Point<dim> xi_dealii = mapping.transform_real_to_unit_cell(cell, p);
      reference_ok =
        reference_ok && xi_dealii.distance(Point<dim>(0.8, 0.4)) < 1e-12;
    }
  mpmcd_tests::check("cell_index/cell_coordinates round trip, one to one",
                     index_ok);
  mpmcd_tests::check("node_index(c, v) is the v-th vertex of the cell",
                     vertices_ok);
  mpmcd_tests::check("MappingCartesian reference coordinates agree",
                     reference_ok);

  // Nodes: (n_x + 1) (n_y + 1), numbered lexicographically, x fastest.
  const mpmcd::NodeIndex n_nodes =
    (grid.n_cells(0) + 1) * (grid.n_cells(1) + 1);
  bool nodes_ok = true;
  for (mpmcd::NodeIndex node = 0; node < n_nodes; ++node)
    {
      const auto n = grid.node_coordinates(node);
      nodes_ok     = nodes_ok && n[0] <= grid.n_cells(0) &&
                 n[1] <= grid.n_cells(1) &&
                 node == n[0] + (grid.n_cells(0) + 1) * n[1];
    }
  nodes_ok =
    nodes_ok &&
    grid.node_index({{grid.n_cells(0), grid.n_cells(1)}}) == n_nodes - 1 &&
    grid.node_location(n_nodes - 1).distance(grid.upper_corner()) < 1e-14;
  mpmcd_tests::check("nodes are numbered lexicographically, x fastest",
                     nodes_ok);

  check_gimp(grid, fe);
}
