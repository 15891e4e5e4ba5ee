// The sparse Cholesky factorisation by CHOLMOD
// (time_integration/sparse_cholesky.h), on the tangent-like matrices of
// tests/unit/band_cholesky:
//  * K x = f to 1e-12 and the forward half f_1 . K^{-1} f_2 = y_1 . y_2 to
//    1e-12 (y = L^{-1} P f, with CHOLMOD's ordering P);
//  * a diagonal matrix is solved to round-off (x = f / d to 4e-16);
//  * a symmetric matrix that is not positive definite is refused and leaves
//    the object empty; the same object then factorises the matrix itself;
//  * on a wide band (kd = 105) it solves as the band Cholesky does (1e-12),
//    with a fill-reducing ordering: fewer entries in its factor than the
//    band's (kd + 1) n.

#include <mpmcd/time_integration/band_cholesky.h>
#include <mpmcd/time_integration/sparse_cholesky.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <iostream>
#include <random>

#include "../tests_base.h"
#include "spd_matrices.h"

using namespace dealii;
using spd_matrices::fill_spd;
using spd_matrices::make_pattern;

namespace
{
  void
  test_tangent_like(std::mt19937 &rng)
  {
    SparsityPattern sparsity;
    make_pattern(9, 7, 2, sparsity);
    SparseMatrix<double> K(sparsity);
    fill_spd(K, rng);

    mpmcd::SparseCholesky L;
    mpmcd_tests::check("symmetric positive definite: factorised",
                       L.factorize(K) && L.n() == K.m());

    std::uniform_real_distribution<double> u(-1, 1);
    Vector<double>                         f(K.m()), x, Kx(K.m());
    for (auto &v : f)
      v = u(rng);
    L.vmult(x, f);
    K.vmult(Kx, x);
    Kx -= f;
    const double residual = Kx.linfty_norm() / f.linfty_norm();
    std::cout << "|K x - f| / |f| = " << residual << std::endl;
    mpmcd_tests::check("K x = f (1e-12)", residual < 1e-12);

    Vector<double> f1(K.m()), f2(K.m()), y1, y2, x2;
    f1[40] = 1;
    f1[41] = -0.5;
    f2[95] = 2;
    L.forward_solve(y1, f1);
    L.forward_solve(y2, f2);
    L.vmult(x2, f2);
    const double exact = f1 * x2, factored = y1 * y2;
    std::cout << "f1 . K^-1 f2 = " << exact << ", y1 . y2 = " << factored
              << std::endl;
    mpmcd_tests::check("f1 . K^{-1} f2 = y1 . y2 (1e-12)",
                       std::abs(exact - factored) <=
                         1e-12 * y1.l2_norm() * y2.l2_norm());
  }



  void
  test_diagonal()
  {
    SparsityPattern sparsity;
    make_pattern(3, 3, 0, sparsity);
    SparseMatrix<double> K(sparsity);
    for (unsigned int i = 0; i < K.m(); ++i)
      for (auto it = K.begin(i); it != K.end(i); ++it)
        it->value() = it->column() == i ? 4. * (i + 1) : 0.;
    mpmcd::SparseCholesky L;
    L.factorize(K);
    Vector<double> f(K.m()), x;
    for (unsigned int i = 0; i < f.size(); ++i)
      f[i] = 3. * i - 1;
    L.vmult(x, f);
    bool exact = true;
    for (unsigned int i = 0; i < f.size(); ++i)
      {
        const double expected = f[i] / (4. * (i + 1));
        exact =
          exact && std::abs(x[i] - expected) <= 4e-16 * std::abs(expected);
      }
    mpmcd_tests::check("diagonal: x = f / d (4e-16)", exact);
  }



  void
  test_refused(std::mt19937 &rng)
  {
    SparsityPattern sparsity;
    make_pattern(5, 4, 1, sparsity);
    SparseMatrix<double> K(sparsity);
    fill_spd(K, rng);

    SparseMatrix<double> A(sparsity);
    A.copy_from(K);
    A.set(17, 17, -A(17, 17));
    mpmcd::SparseCholesky L;
    mpmcd_tests::check("symmetric, not positive definite: refused",
                       !L.factorize(A) && L.n() == 0);
    mpmcd_tests::check("the matrix itself: factorised by the same object",
                       L.factorize(K) && L.n() == K.m());
  }



  void
  test_wide_band(std::mt19937 &rng)
  {
    SparsityPattern sparsity;
    make_pattern(30, 25, 2, sparsity);
    SparseMatrix<double> K(sparsity);
    fill_spd(K, rng);
    const unsigned int    kd = mpmcd::BandCholesky::half_bandwidth(K);
    mpmcd::BandCholesky   band;
    mpmcd::SparseCholesky sparse;
    const bool            ok = band.factorize(K) && sparse.factorize(K);
    std::uniform_real_distribution<double> u(-1, 1);
    Vector<double>                         f(K.m()), x1, x2;
    for (auto &v : f)
      v = u(rng);
    band.vmult(x1, f);
    sparse.vmult(x2, f);
    const double linf = x1.linfty_norm();
    x1 -= x2;
    deallog << "n = " << K.m() << ", half bandwidth = " << kd << std::endl;
    mpmcd_tests::check("wide band: CHOLMOD and the band Cholesky solve alike "
                       "(1e-12)",
                       ok && x1.linfty_norm() <= 1e-12 * linf);
    const std::size_t band_entries = std::size_t(kd + 1) * K.m();
    std::cout << "factor entries: CHOLMOD " << sparse.n_factor_entries()
              << ", band " << band_entries << std::endl;
    mpmcd_tests::check("fill-reducing: fewer factor entries than the band's",
                       sparse.n_factor_entries() < band_entries);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  std::mt19937                     rng(2718);
  test_tangent_like(rng);
  test_diagonal();
  test_refused(rng);
  test_wide_band(rng);
}
