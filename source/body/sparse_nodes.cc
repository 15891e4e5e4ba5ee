#include <mpmcd/base/utilities.h>
#include <mpmcd/body/body_system.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace mpmcd
{
  namespace
  {
    /**
     * Sort (node, volume) pairs by node and sum the volumes of each node
     * (in a fixed order: the pairs sort by node, then by volume).
     */
    void
    sum_by_node(std::vector<std::pair<NodeIndex, double>> &volumes)
    {
      std::sort(volumes.begin(), volumes.end());
      std::size_t n = 0;
      for (std::size_t i = 0; i < volumes.size(); ++i)
        if (n > 0 && volumes[n - 1].first == volumes[i].first)
          volumes[n - 1].second += volumes[i].second;
        else
          volumes[n++] = volumes[i];
      volumes.resize(n);
    }
  } // namespace



  template <int dim>
  void
  BodySystem<dim>::drop_sparse_nodes()
  {
    using P              = PointProperty<dim>;
    const unsigned int n = bodies.size();
    const double       min =
      parameters.grid.minimum_node_volume * std::pow(grid.cell_size(), dim);
    auto &pool = particle_handler.get_property_pool();

    // Each deformable body's volume at its nodes, sum_p V_p N_i(x_p), from
    // this rank's points, then from all ranks' (the sums only decide which
    // nodes stay, so their order of summation does not reach the results
    // unless a node's volume lies within round-off of the bound).
    std::vector<std::vector<std::pair<NodeIndex, double>>> volumes(n);
    for_each_index(n, [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      for (const unsigned int i : body_points[b])
        {
          const double V = pool.get_properties(i)[P::volume];
          for (unsigned int v = 0; v < cache[i].n_nodes; ++v)
            volumes[b].emplace_back(support_nodes[i][v],
                                    V * cache[i].values[v]);
        }
      sum_by_node(volumes[b]);
    });
    if (Utilities::MPI::n_mpi_processes(mpi_communicator) > 1)
      {
        std::vector<std::pair<std::pair<unsigned int, NodeIndex>, double>> mine;
        for (unsigned int b = 0; b < n; ++b)
          for (const auto &[node, volume] : volumes[b])
            mine.push_back({{b, node}, volume});
        for (auto &list : volumes)
          list.clear();
        for (const auto &from_rank :
             Utilities::MPI::all_gather(mpi_communicator, mine))
          for (const auto &[key, volume] : from_rank)
            volumes[key.first].emplace_back(key.second, volume);
        for_each_index(n,
                       [&](const unsigned int b) { sum_by_node(volumes[b]); });
      }

    // Renormalise each point's functions over the nodes kept: N_i / S and
    // its gradient (grad N_i - N_i / S sum_k grad N_k) / S, S = sum_k N_k.
    for_each_index(n, [&](const unsigned int b) {
      if (is_rigid(b))
        return;
      const auto &list = volumes[b];
      for (const unsigned int i : body_points[b])
        {
          PointCache<dim> &c     = cache[i];
          auto            &nodes = support_nodes[i];
          unsigned int     kept  = 0;
          double           sum   = 0;
          Tensor<1, dim>   gradient_sum;
          for (unsigned int v = 0; v < c.n_nodes; ++v)
            {
              const auto at = std::lower_bound(
                list.begin(),
                list.end(),
                std::make_pair(nodes[v], -std::numeric_limits<double>::max()));
              Assert(at != list.end() && at->first == nodes[v],
                     ExcInternalError());
              if (at->second < min)
                continue;
              nodes[kept]       = nodes[v];
              c.values[kept]    = c.values[v];
              c.gradients[kept] = c.gradients[v];
              sum += c.values[v];
              gradient_sum += c.gradients[v];
              ++kept;
            }
          AssertThrow(kept > 0,
                      ExcMessage("'Grid/Minimum node volume' leaves a material "
                                 "point of body " +
                                 std::to_string(b) +
                                 " without nodes: it must be smaller."));
          if (kept == c.n_nodes)
            continue;
          c.n_nodes = kept;
          for (unsigned int v = 0; v < kept; ++v)
            {
              c.values[v] /= sum;
              c.gradients[v] =
                (c.gradients[v] - c.values[v] * gradient_sum) / sum;
            }
        }
    });
  }



  template class BodySystem<2>;
  template class BodySystem<3>;
} // namespace mpmcd
