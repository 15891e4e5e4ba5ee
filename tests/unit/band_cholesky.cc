// The band Cholesky factorisation of a body's tangent
// (time_integration/band_cholesky.h):
//  * on a tangent-like matrix (a grid's 2D elasticity-like stencil of
//    coupled nodes, plus a lumped mass, with random symmetric entries):
//    the half bandwidth is the pattern's, K x = f to 1e-12, and the
//    forward half gives f_1 . K^{-1} f_2 = y_1 . y_2 to 1e-12, y starting
//    at f's first nonzero;
//  * the back substitution of several vectors at once (six: a block of four
//    and two alone, stopping at row 30) gives the bits of each alone, and
//    so does the forward substitution of six sparse loads at once;
//  * a diagonal matrix is solved to round-off (x = f / d to 4e-16);
//  * a matrix that is not symmetric, or not positive definite, is refused,
//    so that the caller falls back to the sparse LU;
//  * each of these by mpmcd's own factorisation and by LAPACK's dpbtrf, and
//    the two solve a wide band (kd = 105, dpbtrf's blocked path) alike.

#include <mpmcd/time_integration/band_cholesky.h>

#include <deal.II/base/mpi.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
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
  test_tangent_like(std::mt19937 &rng, const bool lapack)
  {
    SparsityPattern sparsity;
    make_pattern(9, 7, 2, sparsity);
    SparseMatrix<double> K(sparsity);
    fill_spd(K, rng);

    mpmcd::BandCholesky L;
    const bool          ok =
      L.factorize(K, mpmcd::BandCholesky::half_bandwidth(K), lapack);
    mpmcd_tests::check("symmetric positive definite: factorised", ok);
    deallog << "n = " << L.n() << ", half bandwidth = " << L.bandwidth()
            << std::endl;
    mpmcd_tests::check("half bandwidth = the pattern's (2 (2 7 + 2) + 1)",
                       L.bandwidth() == sparsity.bandwidth() &&
                         L.bandwidth() == 2 * (2 * 7 + 2) + 1);

    std::uniform_real_distribution<double> u(-1, 1);
    Vector<double>                         f(K.m()), x(K.m()), Kx(K.m());
    for (auto &v : f)
      v = u(rng);
    L.vmult(x, f);
    K.vmult(Kx, x);
    Kx -= f;
    const double residual = Kx.linfty_norm() / f.linfty_norm();
    std::cout << "|K x - f| / |f| = " << residual << std::endl;
    mpmcd_tests::check("K x = f (1e-12)", residual < 1e-12);

    // Two sparse loads, as two unit contact forces on the nodes.
    Vector<double> f1(K.m()), f2(K.m()), y1, y2, x2;
    f1[40]                    = 1;
    f1[41]                    = -0.5;
    f2[95]                    = 2;
    const unsigned int first1 = L.forward_solve(y1, f1);
    const unsigned int first2 = L.forward_solve(y2, f2);
    L.vmult(x2, f2);
    const double exact = f1 * x2, factored = y1 * y2;
    std::cout << "f1 . K^-1 f2 = " << exact << ", y1 . y2 = " << factored
              << std::endl;
    mpmcd_tests::check("f1 . K^{-1} f2 = y1 . y2 (1e-12)",
                       std::abs(exact - factored) <=
                         1e-12 * y1.l2_norm() * y2.l2_norm());
    bool leading_zeros = true;
    for (unsigned int i = 0; i < 40; ++i)
      leading_zeros = leading_zeros && y1[i] == 0;
    mpmcd_tests::check("forward solve starts at the first nonzero (40, 95)",
                       first1 == 40 && first2 == 95 && leading_zeros);

    std::vector<Vector<double>>   alone(6, Vector<double>(K.m()));
    std::vector<Vector<double>>   together(6);
    std::vector<Vector<double> *> pointers;
    for (unsigned int k = 0; k < 6; ++k)
      {
        for (auto &v : alone[k])
          v = u(rng);
        together[k] = alone[k];
        pointers.push_back(&together[k]);
        L.backward_solve(alone[k], 30);
      }
    L.backward_solve(pointers, 30);
    bool same_bits = true;
    for (unsigned int k = 0; k < 6; ++k)
      for (unsigned int i = 0; i < K.m(); ++i)
        same_bits = same_bits && together[k][i] == alone[k][i];
    mpmcd_tests::check("six back substitutions at once = each alone (bits)",
                       same_bits);

    // Six sparse loads with their first nonzeros at different rows, one a
    // zero load: forward halves at once and alone.
    std::vector<Vector<double>> loads(6, Vector<double>(K.m()));
    const unsigned int          starts[6] = {50, 7, 100, 7, 0, 118};
    for (unsigned int k = 0; k < 6; ++k)
      if (k != 4)
        for (unsigned int i = starts[k]; i < starts[k] + 5; ++i)
          loads[k][i] = u(rng);
    std::vector<unsigned int> first;
    pointers.clear();
    for (unsigned int k = 0; k < 6; ++k)
      {
        together[k] = loads[k];
        pointers.push_back(&together[k]);
      }
    L.forward_solve(pointers, first);
    same_bits = true;
    for (unsigned int k = 0; k < 6; ++k)
      {
        const unsigned int first_alone = L.forward_solve(alone[k], loads[k]);
        same_bits                      = same_bits && first[k] == first_alone;
        for (unsigned int i = 0; i < K.m(); ++i)
          same_bits = same_bits && together[k][i] == alone[k][i];
      }
    mpmcd_tests::check(
      "six forward substitutions at once = each alone (bits, first nonzeros)",
      same_bits);
  }



  void
  test_diagonal(const bool lapack)
  {
    SparsityPattern sparsity;
    make_pattern(3, 3, 0, sparsity);
    SparseMatrix<double> K(sparsity);
    for (unsigned int i = 0; i < K.m(); ++i)
      for (auto it = K.begin(i); it != K.end(i); ++it)
        it->value() = it->column() == i ? 4. * (i + 1) : 0.;
    mpmcd::BandCholesky L;
    L.factorize(K, mpmcd::BandCholesky::half_bandwidth(K), lapack);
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
    mpmcd_tests::check("diagonal: x = f / d (4e-16), half bandwidth 1",
                       exact && L.bandwidth() == 1);
  }



  void
  test_refused(std::mt19937 &rng, const bool lapack)
  {
    SparsityPattern sparsity;
    make_pattern(5, 4, 1, sparsity);
    SparseMatrix<double> K(sparsity);
    fill_spd(K, rng);

    SparseMatrix<double> A(sparsity);
    A.copy_from(K);
    A.set(3, 5, A(3, 5) + 1e-3);
    mpmcd::BandCholesky L;
    mpmcd_tests::check("not symmetric (1e-3 in one entry): refused",
                       !L.factorize(A,
                                    mpmcd::BandCholesky::half_bandwidth(A),
                                    lapack) &&
                         L.n() == 0);

    A.copy_from(K);
    A.set(17, 17, -A(17, 17));
    mpmcd_tests::check("symmetric, not positive definite: refused",
                       !L.factorize(A,
                                    mpmcd::BandCholesky::half_bandwidth(A),
                                    lapack) &&
                         L.n() == 0);

    mpmcd_tests::check("the matrix itself: factorised",
                       L.factorize(K,
                                   mpmcd::BandCholesky::half_bandwidth(K),
                                   lapack));
  }


  // The two factorisations of a wide band (kd = 105, where LAPACK's dpbtrf
  // works in blocks) solve alike: x to 1e-12 relative.
  void
  test_agreement(std::mt19937 &rng)
  {
    SparsityPattern sparsity;
    make_pattern(30, 25, 2, sparsity);
    SparseMatrix<double> K(sparsity);
    fill_spd(K, rng);
    const unsigned int  kd = mpmcd::BandCholesky::half_bandwidth(K);
    mpmcd::BandCholesky built_in, lapack;
    const bool          ok =
      built_in.factorize(K, kd, false) && lapack.factorize(K, kd, true);
    std::uniform_real_distribution<double> u(-1, 1);
    Vector<double>                         f(K.m()), x1, x2;
    for (auto &v : f)
      v = u(rng);
    built_in.vmult(x1, f);
    lapack.vmult(x2, f);
    deallog << "n = " << K.m() << ", half bandwidth = " << kd << std::endl;
    const double linf = x1.linfty_norm();
    x1 -= x2;
    mpmcd_tests::check("wide band: built-in and LAPACK solve alike (1e-12)",
                       ok && x1.linfty_norm() <= 1e-12 * linf);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  for (const bool lapack : {false, true})
    {
      deallog.push(lapack ? "LAPACK" : "built-in");
      std::mt19937 rng(2718);
      test_tangent_like(rng, lapack);
      test_diagonal(lapack);
      test_refused(rng, lapack);
      deallog.pop();
    }
  std::mt19937 rng(3141);
  test_agreement(rng);
}
