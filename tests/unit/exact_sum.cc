// Exact sums (base/exact_sum.h), which make a run's results the same bits on
// any number of ranks:
//  * 1e16 + 1 - 1e16 is 1 (in doubles, 0), and terms of opposite sign
//    cancel to exactly 0;
//  * the sum of 10^5 random terms of mixed sizes and signs is the same bits
//    in 20 random orders, and equals the sum in long double (80 bits, with
//    Kahan compensation) to 1e-15 of the sum of the terms' sizes;
//  * a term below the quantum (2^-96 of the bound) is dropped, a term
//    above the bound still counts, a bound of 0 (all terms 0) is safe;
//  * on two ranks, the terms split between them (in 3 different ways) give
//    the same bits as all terms on one rank, for ExactSum and for
//    sum_terms_exactly (bounds from the largest term on any rank).

#include <mpmcd/base/exact_sum.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

#include "../tests_base.h"

using namespace dealii;

namespace
{
  bool
  same_bits(const double a, const double b)
  {
    return std::memcmp(&a, &b, sizeof(double)) == 0;
  }



  // 10^5 terms: sizes from 1e-8 to 1e8, both signs.
  std::vector<double>
  random_terms(const unsigned int seed)
  {
    std::mt19937                           generator(seed);
    std::uniform_real_distribution<double> exponent(-8, 8), sign(-1, 1);
    std::vector<double>                    terms(100000);
    for (auto &t : terms)
      t = std::pow(10., exponent(generator)) * (sign(generator) < 0 ? -1 : 1);
    return terms;
  }



  double
  largest_size(const std::vector<double> &terms)
  {
    double b = 0;
    for (const double t : terms)
      b = std::max(b, std::abs(t));
    return b;
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  using mpmcd_tests::check;
  const MPI_Comm     comm    = MPI_COMM_WORLD;
  const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);

  {
    mpmcd::ExactSum sum;
    sum.reinit(2, 1e16);
    for (const double t : {1e16, 1., -1e16})
      sum.add(0, t);
    for (const double t : {0.1, -0.3, 0.2, -0.1, 0.3, -0.2})
      sum.add(1, t);
    check("1e16 + 1 - 1e16 = 1 (doubles: " + std::to_string(1e16 + 1. - 1e16) +
            ")",
          sum.value(0) == 1.);
    check("0.1 - 0.3 + 0.2 - 0.1 + 0.3 - 0.2 = 0 exactly", sum.value(1) == 0.);
  }

  const std::vector<double> terms = random_terms(1);
  const double              bound = largest_size(terms);
  {
    std::mt19937        generator(2);
    std::vector<double> order = terms;
    bool                same  = true;
    double              first = 0;
    for (unsigned int r = 0; r < 20; ++r)
      {
        std::shuffle(order.begin(), order.end(), generator);
        mpmcd::ExactSum sum;
        sum.reinit(1, bound);
        for (const double t : order)
          sum.add(0, t);
        if (r == 0)
          first = sum.value(0);
        same = same && same_bits(first, sum.value(0));
      }
    check("10^5 terms in 20 random orders: the same bits", same);

    long double s = 0, compensation = 0, size = 0;
    for (const double t : terms)
      {
        const long double y = t - compensation, u = s + y;
        compensation = (u - s) - y;
        s            = u;
        size += std::abs(t);
      }
    check("the sum of 10^5 terms equals the compensated long double sum to "
          "1e-15 of the sum of their sizes",
          std::abs(first - static_cast<double>(s)) <
            1e-15 * static_cast<double>(size));
  }

  {
    mpmcd::ExactSum sum;
    sum.reinit(2, 1.);
    sum.add(0, 1.);
    sum.add(0, std::ldexp(1., -100));
    sum.add(1, 1e6);
    sum.add(1, 1.);
    check("a term below the quantum 2^-96 dropped: 1 + 2^-100 = 1",
          sum.value(0) == 1.);
    check("terms above the bound 1 still count: 1e6 + 1",
          sum.value(1) == 1e6 + 1);

    mpmcd::ExactSum zero;
    zero.reinit(2, 0.);
    zero.add(0, 0.);
    zero.add(1, 1e-280);
    check("a bound of 0: a sum of zeros is 0, a tiny term still counts",
          zero.value(0) == 0. && zero.value(1) == 1e-280);
  }

  if (n_ranks > 1)
    {
      // Reference: every term on this rank alone.
      mpmcd::ExactSum whole;
      whole.reinit(1, bound);
      for (const double t : terms)
        whole.add(0, t);
      const double reference = whole.value(0);

      bool same = true, same_terms = true;
      for (unsigned int split = 0; split < 3; ++split)
        {
          // Term i goes to a rank by one of three rules.
          const auto owner = [&](const std::size_t i) {
            return split == 0 ? i % n_ranks :
                   split == 1 ? (i < terms.size() / 3 ? 0 : 1) % n_ranks :
                                (i * 7919 / 13) % n_ranks;
          };
          mpmcd::ExactSum                              part;
          std::vector<std::pair<unsigned int, double>> mine;
          part.reinit(1, bound);
          for (std::size_t i = 0; i < terms.size(); ++i)
            if (owner(i) == rank)
              {
                part.add(0, terms[i]);
                mine.emplace_back(0, terms[i]);
              }
          part.sum_over_ranks(comm);
          same = same && same_bits(part.value(0), reference);
          std::vector<double> sums;
          mpmcd::sum_terms_exactly(mine, 1, comm, sums);
          same_terms = same_terms && same_bits(sums[0], reference);
        }
      check("terms split over 2 ranks in 3 ways: the same bits as on one",
            Utilities::MPI::min(same ? 1 : 0, comm) == 1);
      check("sum_terms_exactly over 2 ranks: the same bits as on one",
            Utilities::MPI::min(same_terms ? 1 : 0, comm) == 1);
    }
}
