#include <mpmcd/base/utilities.h>
#include <mpmcd/time_integration/sparse_cholesky.h>

#include <deal.II/base/exceptions.h>

#include <cholmod.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace mpmcd
{
  struct SparseCholesky::Data
  {
    /** CHOLMOD's settings and workspace. */
    cholmod_common common;
    /** The factor, null while empty. */
    cholmod_factor *factor = nullptr;
    /** The right-hand side of a solve, n x 1. */
    cholmod_dense *rhs = nullptr;
    /** The solution of a solve and CHOLMOD's two work vectors. */
    cholmod_dense *x = nullptr, *y = nullptr, *e = nullptr;
    /** The entries of L that the analysis counted. */
    std::size_t n_factor_entries = 0;
  };



  SparseCholesky::SparseCholesky()
    : data(std::make_unique<Data>())
  {
    cholmod_start(&data->common);
    // L L^T, not L D L^T: forward_solve() returns y = L^{-1} P f.
    data->common.final_ll = 1;
    data->common.print    = 0;
  }



  SparseCholesky::~SparseCholesky()
  {
    clear();
    cholmod_finish(&data->common);
  }



  void
  SparseCholesky::clear()
  {
    cholmod_common *c = &data->common;
    if (data->factor)
      cholmod_free_factor(&data->factor, c);
    for (cholmod_dense **d : {&data->rhs, &data->x, &data->y, &data->e})
      if (*d)
        cholmod_free_dense(d, c);
  }



  bool
  SparseCholesky::factorize(const SparseMatrix<double> &matrix)
  {
    Assert(matrix.m() == matrix.n(), ExcNotQuadratic());
    clear();
    cholmod_common    *c = &data->common;
    const unsigned int n = matrix.m();
    if (n == 0)
      return true;

    // Row i of the lower triangle, sorted, is column i of the upper one
    // (stype = 1) in compressed-column storage.
    std::size_t nnz = 0;
    for (unsigned int i = 0; i < n; ++i)
      for (auto it = matrix.begin(i); it != matrix.end(i); ++it)
        nnz += it->column() <= i;
    cholmod_sparse *A =
      cholmod_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, c);
    AssertThrow(A != nullptr, ExcMessage("CHOLMOD could not allocate A"));
    int    *start = static_cast<int *>(A->p);
    int    *rows  = static_cast<int *>(A->i);
    double *value = static_cast<double *>(A->x);
    std::vector<std::pair<unsigned int, double>> column;
    std::size_t                                  k = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        start[i] = k;
        column.clear();
        for (auto it = matrix.begin(i); it != matrix.end(i); ++it)
          if (it->column() <= i)
            column.emplace_back(it->column(), it->value());
        std::sort(column.begin(), column.end());
        for (const auto &entry : column)
          {
            rows[k]    = entry.first;
            value[k++] = entry.second;
          }
      }
    start[n] = k;

    bool factorised = false;
    {
      const std::lock_guard<std::mutex> lock(blas_mutex());
      data->factor           = cholmod_analyze(A, c);
      data->n_factor_entries = c->lnz;
      factorised             = data->factor != nullptr &&
                   cholmod_factorize(A, data->factor, c) &&
                   c->status == CHOLMOD_OK;
    }
    cholmod_free_sparse(&A, c);
    if (!factorised)
      {
        clear();
        return false;
      }
    data->rhs = cholmod_zeros(n, 1, CHOLMOD_REAL, c);
    return true;
  }



  void
  SparseCholesky::solve(const std::vector<int> &systems,
                        const Vector<double>   &f,
                        Vector<double>         &x) const
  {
    Assert(data->factor != nullptr, ExcNotInitialized());
    std::copy(f.begin(), f.end(), static_cast<double *>(data->rhs->x));
    const std::lock_guard<std::mutex> lock(blas_mutex());
    for (unsigned int k = 0; k < systems.size(); ++k)
      {
        // The result of one system is the right-hand side of the next.
        if (k > 0)
          std::swap(data->x, data->rhs);
        cholmod_solve2(systems[k],
                       data->factor,
                       data->rhs,
                       nullptr,
                       &data->x,
                       nullptr,
                       &data->y,
                       &data->e,
                       &data->common);
      }
    x.reinit(f.size(), true);
    const double *result = static_cast<const double *>(data->x->x);
    std::copy(result, result + f.size(), x.begin());
  }



  void
  SparseCholesky::vmult(Vector<double> &x, const Vector<double> &f) const
  {
    solve({CHOLMOD_A}, f, x);
  }



  void
  SparseCholesky::forward_solve(Vector<double>       &y,
                                const Vector<double> &f) const
  {
    // P f, then L^{-1} of it.
    solve({CHOLMOD_P, CHOLMOD_L}, f, y);
  }



  unsigned int
  SparseCholesky::n() const
  {
    return data->factor ? data->factor->n : 0;
  }



  std::size_t
  SparseCholesky::n_factor_entries() const
  {
    return data->factor ? data->n_factor_entries : 0;
  }
} // namespace mpmcd
