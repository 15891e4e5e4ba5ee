#include <mpmcd/base/utilities.h>
#include <mpmcd/time_integration/band_cholesky.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>

// LAPACK's band Cholesky factorisation (Fortran interface; deal.II 9.4's
// lapack_templates.h has no wrapper for it).
extern "C" void
dpbtrf_(const char *uplo,
        const int  *n,
        const int  *kd,
        double     *ab,
        const int  *ldab,
        int        *info);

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
    return factorize(matrix, half_bandwidth(matrix));
  }



  bool
  BandCholesky::factorize(const SparseMatrix<double> &matrix,
                          const unsigned int          half_bandwidth,
                          const bool                  use_lapack)
  {
    Assert(matrix.m() == matrix.n(), ExcNotQuadratic());
    Assert(half_bandwidth == BandCholesky::half_bandwidth(matrix),
           ExcInternalError());
    n_rows = matrix.m();
    kd     = half_bandwidth;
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

    bool positive_definite = false;
    if (use_lapack)
      {
        const int n = n_rows, k = kd, ld = ldab;
        int       info = 0;
        if (n > 0)
          {
            const std::lock_guard<std::mutex> lock(blas_mutex());
            dpbtrf_("L", &n, &k, band.data(), &ld, &info);
          }
        // info > 0 for a matrix that is not positive definite; a NaN may
        // pass through with info = 0, but not through the pivots' check.
        positive_definite = info == 0;
        for (unsigned int j = 0; positive_definite && j < n_rows; ++j)
          positive_definite = band[static_cast<std::size_t>(j) * ldab] > 0;
      }
    else
      positive_definite = factorize_unblocked();
    if (!positive_definite)
      *this = BandCholesky();
    return positive_definite;
  }



  bool
  BandCholesky::factorize_unblocked()
  {
    const unsigned int ldab = kd + 1;
    // Column by column as LAPACK's dpbtf2 (the pivot, the column below it,
    // the rank-one update of the kd x kd triangle that follows), in blocks
    // of four columns: a block's updates of the columns after it are made
    // together, so that the triangle is read and written once per block
    // instead of once per column. Every entry receives the same updates in
    // the same order as column by column: the factor is the same to the
    // bit.
    constexpr unsigned int block = 4;
    for (unsigned int j0 = 0; j0 < n_rows; j0 += block)
      {
        const unsigned int nb = std::min(block, n_rows - j0);
        for (unsigned int p = 0; p < nb; ++p)
          {
            const unsigned int j = j0 + p;
            double *const      column =
              band.data() + static_cast<std::size_t>(j) * ldab;
            if (!(column[0] > 0))
              return false;
            const double       pivot = std::sqrt(column[0]);
            const unsigned int m     = std::min(kd, n_rows - 1 - j);
            column[0]                = pivot;
            for (unsigned int i = 1; i <= m; ++i)
              column[i] /= pivot;
            // The block's later columns at once.
            for (unsigned int k = 1; k <= std::min(m, nb - 1 - p); ++k)
              {
                double *const target =
                  column + static_cast<std::size_t>(k) * ldab;
                const double lk = column[k];
                if (lk == 0)
                  continue;
                for (unsigned int i = k; i <= m; ++i)
                  target[i - k] -= column[i] * lk;
              }
          }

        // The columns t after the block: entry i of column t (row t + i)
        // gets -L(t + i, j0 + p) L(t, j0 + p) for the block's columns p
        // that reach row t + i, i.e. for i <= lim[p] = min(kd - (t - j0 -
        // p), n - 1 - t); lim grows with p.
        const unsigned int last = std::min(n_rows - 1, j0 + nb - 1 + kd);
        for (unsigned int t = j0 + nb; t <= last; ++t)
          {
            double *__restrict target =
              band.data() + static_cast<std::size_t>(t) * ldab;
            const double *source[block];
            double        lk[block];
            int           lim[block];
            for (unsigned int p = 0; p < nb; ++p)
              {
                const unsigned int offset = t - j0 - p;
                lim[p] =
                  std::min(static_cast<int>(kd) - static_cast<int>(offset),
                           static_cast<int>(n_rows - 1 - t));
                source[p] = band.data() +
                            static_cast<std::size_t>(j0 + p) * ldab + offset;
                lk[p] = lim[p] >= 0 ? source[p][0] : 0.;
              }
            int i = 0;
            if (nb == block && lim[0] >= 0)
              {
                const double *__restrict s0 = source[0];
                const double *__restrict s1 = source[1];
                const double *__restrict s2 = source[2];
                const double *__restrict s3 = source[3];
                const double l0 = lk[0], l1 = lk[1], l2 = lk[2], l3 = lk[3];
                const int    end = lim[0];
                for (; i <= end; ++i)
                  {
                    double x = target[i];
                    x -= s0[i] * l0;
                    x -= s1[i] * l1;
                    x -= s2[i] * l2;
                    x -= s3[i] * l3;
                    target[i] = x;
                  }
              }
            // The rest: entries that fewer of the block's columns reach.
            for (unsigned int q = 0; q < nb; ++q)
              for (; i <= lim[q]; ++i)
                {
                  double x = target[i];
                  for (unsigned int p = q; p < nb; ++p)
                    x -= source[p][i] * lk[p];
                  target[i] = x;
                }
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



  void
  BandCholesky::backward_solve(const std::vector<Vector<double> *> &x,
                               const unsigned int                   first) const
  {
    const std::size_t  ldab    = kd + 1;
    const unsigned int n_x     = x.size();
    unsigned int       k_start = 0;
    for (; k_start + 4 <= n_x; k_start += 4)
      {
        double *const x0 = x[k_start]->begin();
        double *const x1 = x[k_start + 1]->begin();
        double *const x2 = x[k_start + 2]->begin();
        double *const x3 = x[k_start + 3]->begin();
        for (unsigned int k = 0; k < 4; ++k)
          AssertDimension(x[k_start + k]->size(), n_rows);
        for (unsigned int j = n_rows; j-- > first;)
          {
            const double *const column = band.data() + j * ldab;
            const unsigned int  m      = std::min(kd, n_rows - 1 - j);
            double              s0 = x0[j], s1 = x1[j], s2 = x2[j], s3 = x3[j];
            for (unsigned int i = 1; i <= m; ++i)
              {
                const double c = column[i];
                s0 -= c * x0[j + i];
                s1 -= c * x1[j + i];
                s2 -= c * x2[j + i];
                s3 -= c * x3[j + i];
              }
            x0[j] = s0 / column[0];
            x1[j] = s1 / column[0];
            x2[j] = s2 / column[0];
            x3[j] = s3 / column[0];
          }
      }
    for (; k_start < n_x; ++k_start)
      backward_solve(*x[k_start], first);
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



  void
  BandCholesky::forward_solve(const std::vector<Vector<double> *> &y,
                              std::vector<unsigned int>           &first) const
  {
    const std::size_t  ldab = kd + 1;
    const unsigned int n_y  = y.size();
    first.assign(n_y, 0);
    for (unsigned int k = 0; k < n_y; ++k)
      {
        AssertDimension(y[k]->size(), n_rows);
        while (first[k] < n_rows && (*y[k])[first[k]] == 0)
          ++first[k];
      }
    unsigned int k_start = 0;
    for (; k_start + 4 <= n_y; k_start += 4)
      {
        double *const y0    = y[k_start]->begin();
        double *const y1    = y[k_start + 1]->begin();
        double *const y2    = y[k_start + 2]->begin();
        double *const y3    = y[k_start + 3]->begin();
        double *const yk[4] = {y0, y1, y2, y3};
        // Before its first nonzero a vector's entries stay zero: dividing
        // them by the pivot and skipping them is what a solve alone does.
        const unsigned int start =
          *std::min_element(first.begin() + k_start,
                            first.begin() + k_start + 4);
        for (unsigned int j = start; j < n_rows; ++j)
          {
            const double *const column = band.data() + j * ldab;
            const double        a0 = y0[j] / column[0], a1 = y1[j] / column[0],
                         a2 = y2[j] / column[0], a3 = y3[j] / column[0];
            y0[j]                   = a0;
            y1[j]                   = a1;
            y2[j]                   = a2;
            y3[j]                   = a3;
            const unsigned int last = std::min(n_rows - 1, j + kd);
            if (a0 != 0 && a1 != 0 && a2 != 0 && a3 != 0)
              for (unsigned int i = j + 1; i <= last; ++i)
                {
                  const double c = column[i - j];
                  y0[i] -= c * a0;
                  y1[i] -= c * a1;
                  y2[i] -= c * a2;
                  y3[i] -= c * a3;
                }
            else
              {
                const double a[4] = {a0, a1, a2, a3};
                for (unsigned int k = 0; k < 4; ++k)
                  if (a[k] != 0)
                    for (unsigned int i = j + 1; i <= last; ++i)
                      yk[k][i] -= column[i - j] * a[k];
              }
          }
      }
    for (; k_start < n_y; ++k_start)
      {
        const Vector<double> f(*y[k_start]);
        forward_solve(*y[k_start], f);
      }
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
