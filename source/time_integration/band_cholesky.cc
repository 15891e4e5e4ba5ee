#include <mpmcd/time_integration/band_cholesky.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>

namespace mpmcd
{
  unsigned int
  BandCholesky::half_bandwidth(const SparseMatrix<double> &matrix)
  {
    return matrix.get_sparsity_pattern().bandwidth();
  }



  bool
  BandCholesky::factorize(const SparseMatrix<double> &matrix)
  {
    Assert(matrix.m() == matrix.n(), ExcNotQuadratic());
    n_rows = matrix.m();
    kd     = half_bandwidth(matrix);
    band.assign(static_cast<std::size_t>(kd + 1) * n_rows, 0.);
    const unsigned int ldab = kd + 1;

    // Lower band storage: entry (i, j), i >= j, at band[j ldab + i - j].
    double largest = 0;
    for (unsigned int i = 0; i < n_rows; ++i)
      for (auto it = matrix.begin(i); it != matrix.end(i); ++it)
        {
          const unsigned int j = it->column();
          largest              = std::max(largest, std::abs(it->value()));
          if (i >= j)
            band[static_cast<std::size_t>(j) * ldab + i - j] = it->value();
        }
    for (unsigned int i = 0; i < n_rows; ++i)
      for (auto it = matrix.begin(i); it != matrix.end(i); ++it)
        {
          const unsigned int j = it->column();
          if (i < j &&
              std::abs(band[static_cast<std::size_t>(i) * ldab + j - i] -
                       it->value()) > 1e-12 * largest)
            {
              *this = BandCholesky();
              return false;
            }
        }

    // Column by column (LAPACK's dpbtf2, with contiguous inner loops): the
    // pivot, the column below it, and the rank-one update of the kd x kd
    // triangle that follows.
    for (unsigned int j = 0; j < n_rows; ++j)
      {
        double *const column = band.data() + static_cast<std::size_t>(j) * ldab;
        if (!(column[0] > 0))
          {
            *this = BandCholesky();
            return false;
          }
        const double       pivot = std::sqrt(column[0]);
        const unsigned int m     = std::min(kd, n_rows - 1 - j);
        column[0]                = pivot;
        for (unsigned int i = 1; i <= m; ++i)
          column[i] /= pivot;
        for (unsigned int k = 1; k <= m; ++k)
          {
            double *const target = column + static_cast<std::size_t>(k) * ldab;
            const double  lk     = column[k];
            if (lk == 0)
              continue;
            for (unsigned int i = k; i <= m; ++i)
              target[i - k] -= column[i] * lk;
          }
      }
    return true;
  }



  void
  BandCholesky::vmult(Vector<double> &x, const Vector<double> &f) const
  {
    forward_solve(x, f);
    backward_solve(x);
  }



  void
  BandCholesky::backward_solve(Vector<double>    &x,
                               const unsigned int first) const
  {
    AssertDimension(x.size(), n_rows);
    // Back substitution with L^T: row j of L^T is column j of L.
    const std::size_t ldab = kd + 1;
    double *const     xp   = x.begin();
    for (unsigned int j = n_rows; j-- > first;)
      {
        const double *const column = band.data() + j * ldab;
        const unsigned int  m      = std::min(kd, n_rows - 1 - j);
        double              sum    = xp[j];
        for (unsigned int i = 1; i <= m; ++i)
          sum -= column[i] * xp[j + i];
        xp[j] = sum / column[0];
      }
  }



  unsigned int
  BandCholesky::forward_solve(Vector<double> &y, const Vector<double> &f) const
  {
    AssertDimension(f.size(), n_rows);
    y                  = f;
    unsigned int first = 0;
    while (first < n_rows && y[first] == 0)
      ++first;
    const std::size_t ldab = kd + 1;
    for (unsigned int j = first; j < n_rows; ++j)
      {
        const double *const column = band.data() + j * ldab;
        const double        yj     = y[j] / column[0];
        y[j]                       = yj;
        if (yj == 0)
          continue;
        const unsigned int last = std::min(n_rows - 1, j + kd);
        double *const      yp   = y.begin();
        for (unsigned int i = j + 1; i <= last; ++i)
          yp[i] -= column[i - j] * yj;
      }
    return first;
  }



  unsigned int
  BandCholesky::n() const
  {
    return n_rows;
  }



  unsigned int
  BandCholesky::bandwidth() const
  {
    return kd;
  }
} // namespace mpmcd
