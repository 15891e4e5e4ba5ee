#ifndef mpmcd_time_integration_band_cholesky_h
#define mpmcd_time_integration_band_cholesky_h

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * A Cholesky factorisation K = L L^T of a symmetric positive definite
   * sparse matrix in band storage (the algorithm of LAPACK's dpbtf2). A body's
   * nodes are numbered in the grid's lexicographic order, so that the
   * tangent of a compact body has a narrow band: a few grid rows of nodes.
   * For such a band the factorisation and each of the contact compliance's
   * many solves cost far less than a general sparse LU.
   */
  class BandCholesky
  {
  public:
    /**
     * The half bandwidth max |i - j| over the stored entries of @p matrix.
     */
    static unsigned int
    half_bandwidth(const SparseMatrix<double> &matrix);

    /**
     * Factorise @p matrix, of half bandwidth @p kd (half_bandwidth(),
     * which the caller may have kept with the sparsity pattern), by
     * LAPACK's blocked dpbtrf if @p use_lapack (fast with an optimised
     * LAPACK such as OpenBLAS, whose bits may depend on the CPU), by the
     * code of this class otherwise (dpbtf2's algorithm: the same bits on
     * every machine). Returns false, and leaves the object empty, if the
     * matrix is not symmetric to a relative 1e-12 of its largest entry or
     * not positive definite (the caller then uses another solver).
     */
    bool
    factorize(const SparseMatrix<double> &matrix,
              const unsigned int          kd,
              const bool                  use_lapack = false);

    /** The same, with the half bandwidth computed from @p matrix. */
    bool
    factorize(const SparseMatrix<double> &matrix);

    /**
     * x = K^{-1} f.
     */
    void
    vmult(Vector<double> &x, const Vector<double> &f) const;

    /**
     * y = L^{-1} f, the forward half of a solve, so that
     * f_1 . K^{-1} f_2 = y_1 . y_2. Starts at the first nonzero entry of
     * @p f (the entries of y before it are zero); returns its index.
     */
    unsigned int
    forward_solve(Vector<double> &y, const Vector<double> &f) const;

    /**
     * forward_solve() in place for each vector *y[k] (which holds f on
     * entry and L^{-1} f on exit), four vectors at a time, the same
     * operations in the same order for each as alone: the same bits. The
     * index of each one's first nonzero entry goes to @p first[k].
     */
    void
    forward_solve(const std::vector<Vector<double> *> &y,
                  std::vector<unsigned int>           &first) const;

    /**
     * x = L^{-T} y in place, the backward half of a solve: after
     * forward_solve(x, f), backward_solve(x) leaves x = K^{-1} f. With
     * @p first > 0 the substitution stops there: only the entries from
     * @p first on are those of L^{-T} y, the ones before it are left as
     * they were.
     */
    void
    backward_solve(Vector<double> &x, const unsigned int first = 0) const;

    /**
     * backward_solve(*x[k], first) for each k, four vectors at a time:
     * their substitutions run side by side, so that the processor overlaps
     * the four chains of dependent multiply-adds that one substitution is.
     * Each vector sees the same operations in the same order as alone, so
     * the result is the same to the bit.
     */
    void
    backward_solve(const std::vector<Vector<double> *> &x,
                   const unsigned int                   first = 0) const;

    /**
     * Size of the matrix.
     */
    unsigned int
    n() const;

    /**
     * The half bandwidth of the factorised matrix.
     */
    unsigned int
    bandwidth() const;

  private:
    /** Number of rows. */
    unsigned int n_rows = 0;
    /** Half bandwidth kd. */
    unsigned int kd = 0;
    /** The factor L in LAPACK lower band storage, (kd + 1) x n. */
    std::vector<double> band;

    /**
     * Factorise band in place column by column (dpbtf2's algorithm);
     * false if it is not positive definite.
     */
    bool
    factorize_unblocked();
  };
} // namespace mpmcd

#endif
