#include <mpmcd/base/exact_sum.h>

#include <algorithm>
#include <limits>

namespace mpmcd
{
  void
  ExactSum::reinit(const std::vector<double> &bounds)
  {
    exact = true;
    plain.clear();
    scale.resize(bounds.size());
    for (std::size_t i = 0; i < bounds.size(); ++i)
      {
        const double b = std::isfinite(bounds[i]) && bounds[i] > 0 ?
                           bounds[i] :
                           std::numeric_limits<double>::min();
        // b < 2^e with e = ilogb(b) + 1; at least 2^-900, so that the scale
        // stays finite (a bound of 0 means that every term is 0).
        scale[i] = std::ldexp(1., 96 - std::max(std::ilogb(b) + 1, -900));
      }
    limbs.assign(3 * bounds.size(), 0);
  }



  void
  ExactSum::reinit(const std::size_t n, const double bound, const bool exact)
  {
    if (!exact)
      {
        this->exact = false;
        plain.assign(n, 0.);
        scale.clear();
        limbs.clear();
        return;
      }
    reinit(n, bound);
  }



  void
  ExactSum::reinit(const std::size_t n, const double bound)
  {
    reinit(std::vector<double>(1, bound));
    scale.assign(n, scale[0]);
    limbs.assign(3 * n, 0);
  }



  void
  ExactSum::sum_over_ranks(const MPI_Comm comm)
  {
    if (Utilities::MPI::n_mpi_processes(comm) == 1 || size() == 0)
      return;
    if (!exact)
      {
        Utilities::MPI::sum(ArrayView<const double>(plain.data(), plain.size()),
                            comm,
                            ArrayView<double>(plain.data(), plain.size()));
        return;
      }
    const int ierr = MPI_Allreduce(MPI_IN_PLACE,
                                   limbs.data(),
                                   static_cast<int>(limbs.size()),
                                   MPI_INT64_T,
                                   MPI_SUM,
                                   comm);
    AssertThrowMPI(ierr);
  }



  double
  ExactSum::value(const std::size_t i) const
  {
    Assert(i < size(), ExcIndexRange(i, 0, size()));
    if (!exact)
      return plain[i];
    // The integer sum limb0 2^64 + limb1 2^32 + limb2, written with
    // non-negative lower limbs below 2^32 (limbs a, b, c below), of its
    // absolute value so that the conversion does not cancel.
    // (Arithmetic shifts: the carries round toward minus infinity.)
    const auto normalise =
      [](std::int64_t &a, std::int64_t &b, std::int64_t &c) {
        b += c >> 32;
        c &= 0xffffffff;
        a += b >> 32;
        b &= 0xffffffff;
      };
    std::int64_t a = limbs[3 * i], b = limbs[3 * i + 1], c = limbs[3 * i + 2];
    normalise(a, b, c);
    double sign = 1;
    if (a < 0)
      {
        a = -a;
        b = -b;
        c = -c;
        normalise(a, b, c);
        sign = -1;
      }
    return sign *
           (static_cast<double>(a) * 0x1p64 +
            (static_cast<double>(b) * 0x1p32 + static_cast<double>(c))) /
           scale[i];
  }



  void
  ExactSum::values(std::vector<double> &v) const
  {
    v.resize(size());
    for (std::size_t i = 0; i < size(); ++i)
      v[i] = value(i);
  }


  void
  sum_terms_exactly(const std::vector<std::pair<unsigned int, double>> &terms,
                    const std::size_t                                   n,
                    const MPI_Comm                                      comm,
                    std::vector<double>                                &sums)
  {
    std::vector<double> bounds(n, 0.);
    for (const auto &[i, x] : terms)
      {
        AssertIndexRange(i, n);
        bounds[i] = std::max(bounds[i], std::abs(x));
      }
    if (Utilities::MPI::n_mpi_processes(comm) > 1 && n > 0)
      Utilities::MPI::max(ArrayView<const double>(bounds.data(), n),
                          comm,
                          ArrayView<double>(bounds.data(), n));
    ExactSum sum;
    sum.reinit(bounds);
    for (const auto &[i, x] : terms)
      sum.add(i, x);
    sum.sum_over_ranks(comm);
    sum.values(sums);
  }



  TermSum::TermSum(const std::size_t n, const bool exact)
    : exact(exact)
    , plain(exact ? 0 : n, 0.)
  {
    if (exact)
      plain.resize(n);
  }



  void
  TermSum::sum_over_ranks(const MPI_Comm comm, std::vector<double> &sums) const
  {
    if (exact)
      {
        sum_terms_exactly(terms, plain.size(), comm, sums);
        return;
      }
    sums = plain;
    if (Utilities::MPI::n_mpi_processes(comm) > 1 && !sums.empty())
      Utilities::MPI::sum(ArrayView<const double>(sums.data(), sums.size()),
                          comm,
                          ArrayView<double>(sums.data(), sums.size()));
  }
} // namespace mpmcd
