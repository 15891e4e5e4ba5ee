#ifndef mpmcd_time_integration_sparse_cholesky_h
#define mpmcd_time_integration_sparse_cholesky_h

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <memory>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * A sparse Cholesky factorisation P K P^T = L L^T of a symmetric positive
   * definite matrix by SuiteSparse's CHOLMOD (supernodal, with CHOLMOD's
   * fill-reducing ordering P: AMD, or METIS where AMD fills much). The
   * alternative to BandCholesky for bodies whose band is wide: the band
   * factorisation costs n kd^2, a sparse one on a 2D body about n^1.5 and on
   * a 3D body n^2. Each object has its own CHOLMOD workspace, so that
   * objects may be used on different threads at once.
   */
  class SparseCholesky
  {
  public:
    /** An empty factorisation. */
    SparseCholesky();

    /** Frees the factor and CHOLMOD's workspace. */
    ~SparseCholesky();

    /** Not copyable: it owns CHOLMOD objects. */
    SparseCholesky(const SparseCholesky &) = delete;

    /** Not copyable: it owns CHOLMOD objects. */
    SparseCholesky &
    operator=(const SparseCholesky &) = delete;

    /**
     * Factorise @p matrix (its lower triangle; the matrix must be
     * symmetric). Returns false, and leaves the object empty, if it is not
     * positive definite (the caller then uses another solver).
     */
    bool
    factorize(const SparseMatrix<double> &matrix);

    /** x = K^{-1} f. */
    void
    vmult(Vector<double> &x, const Vector<double> &f) const;

    /**
     * y = L^{-1} P f, the forward half of a solve, so that
     * f_1 . K^{-1} f_2 = y_1 . y_2.
     */
    void
    forward_solve(Vector<double> &y, const Vector<double> &f) const;

    /** Size of the factorised matrix (0 if empty). */
    unsigned int
    n() const;

    /**
     * Number of entries of the factor L (its fill), as CHOLMOD's analysis
     * counts them.
     */
    std::size_t
    n_factor_entries() const;

  private:
    /** CHOLMOD's workspace, the factor and the solve buffers. */
    struct Data;

    /**
     * x = the solution of CHOLMOD's systems @p systems (CHOLMOD_A, _P, _L,
     * ...) one after another, starting from @p f.
     */
    void
    solve(const std::vector<int> &systems,
          const Vector<double>   &f,
          Vector<double>         &x) const;

    /** Frees the factor (keeps the workspace). */
    void
    clear();

    /** The CHOLMOD objects (a pointer: cholmod.h stays out of this header). */
    std::unique_ptr<Data> data;
  };
} // namespace mpmcd

#endif
