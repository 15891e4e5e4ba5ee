#ifndef mpmcd_tests_unit_spd_matrices_h
#define mpmcd_tests_unit_spd_matrices_h

// Tangent-like symmetric positive definite test matrices, shared by the
// tests of the factorisations (band_cholesky, sparse_cholesky).

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <cmath>
#include <random>

namespace spd_matrices
{
  using namespace dealii;

  // Nodes of an nx x ny grid, numbered y fastest as a body's nodes are,
  // each coupled to the nodes at most @p reach apart in each direction,
  // two dofs per node.
  inline void
  make_pattern(const unsigned int nx,
               const unsigned int ny,
               const int          reach,
               SparsityPattern   &sparsity)
  {
    const unsigned int     n = 2 * nx * ny;
    DynamicSparsityPattern dsp(n, n);
    for (unsigned int x = 0; x < nx; ++x)
      for (unsigned int y = 0; y < ny; ++y)
        for (int dx = -reach; dx <= reach; ++dx)
          for (int dy = -reach; dy <= reach; ++dy)
            {
              const int x2 = int(x) + dx, y2 = int(y) + dy;
              if (x2 < 0 || y2 < 0 || x2 >= int(nx) || y2 >= int(ny))
                continue;
              for (unsigned int d = 0; d < 2; ++d)
                for (unsigned int e = 0; e < 2; ++e)
                  dsp.add(2 * (x * ny + y) + d, 2 * (x2 * ny + y2) + e);
            }
    sparsity.copy_from(dsp);
  }



  // Random symmetric entries on the pattern, made positive definite by a
  // dominant diagonal (the 4/dt^2 M of a tangent).
  inline void
  fill_spd(SparseMatrix<double> &K, std::mt19937 &rng)
  {
    std::uniform_real_distribution<double> u(-1, 1);
    for (unsigned int i = 0; i < K.m(); ++i)
      for (auto it = K.begin(i); it != K.end(i); ++it)
        if (it->column() < i)
          {
            const double v = u(rng);
            it->value()    = v;
            K.set(it->column(), i, v);
          }
    for (unsigned int i = 0; i < K.m(); ++i)
      {
        double row = 0;
        for (auto it = K.begin(i); it != K.end(i); ++it)
          if (it->column() != i)
            row += std::abs(it->value());
        K.set(i, i, row + 0.5 + u(rng) * 0.25);
      }
  }
} // namespace spd_matrices

#endif
