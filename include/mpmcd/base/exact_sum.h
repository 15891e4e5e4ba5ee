#ifndef mpmcd_base_exact_sum_h
#define mpmcd_base_exact_sum_h

#include <deal.II/base/mpi.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * Sums of floating-point numbers whose results do not depend on the order
   * of the terms, nor on how the terms are split among MPI ranks: a run on
   * one rank and the same run on two give the same bits. Each entry has a
   * bound B on its terms (the same on every rank: a maximum over all ranks,
   * say); a term is rounded to a multiple of the quantum q = 2^(e - 96),
   * with 2^(e - 1) <= B < 2^e (truncated toward zero), and the multiples are
   * added as integers, in
   * three 32-bit limbs held in 64-bit integers (room for 2^31 terms of size
   * B). Integer addition is associative, so the result depends only on the
   * terms: it is their sum to about 1e-29 of B, rounded once to a double.
   *
   * The mpmcd runs use it wherever a sum over the material points is split
   * over the ranks (the transfer to the grid, the internal forces, the
   * tangents, the statistics).
   */
  class ExactSum
  {
  public:
    /**
     * Size the sums for the bounds @p bounds (one per entry, each the same
     * on every rank) and set them to zero. A bound of zero (all terms zero)
     * or below 2^-900 is taken as 2^-900.
     */
    void
    reinit(const std::vector<double> &bounds);

    /**
     * Size the sums for @p n entries with the same @p bound and set them to
     * zero. With @p exact false, the sums are plain floating-point sums in
     * the order of the terms (and sum_over_ranks() an MPI sum of doubles):
     * faster, but dependent on the order and the ranks by round-off.
     */
    void
    reinit(const std::size_t n, const double bound, const bool exact);

    /**
     * Size the sums for @p n entries with the same @p bound and set them to
     * zero.
     */
    void
    reinit(const std::size_t n, const double bound);

    /**
     * Number of entries.
     */
    std::size_t
    size() const;

    /**
     * Add @p x to entry @p i.
     */
    void
    add(const std::size_t i, const double x);

    /**
     * Add the sums of the other ranks of @p comm to this rank's (one
     * MPI_Allreduce of integers): afterwards every rank holds the total.
     */
    void
    sum_over_ranks(const MPI_Comm comm);

    /**
     * The sum in entry @p i, rounded to a double.
     */
    double
    value(const std::size_t i) const;

    /**
     * All sums, rounded to doubles, into @p values (resized).
     */
    void
    values(std::vector<double> &values) const;

  private:
    /**
     * Whether the sums are exact (else plain, in @p plain).
     */
    bool exact = true;

    /**
     * The plain sums.
     */
    std::vector<double> plain;

    /**
     * Per entry, 2^96 / 2^e: a term times this is below 2^96 in size.
     */
    std::vector<double> scale;

    /**
     * Three limbs per entry: the sum in quanta is limb[3i] 2^64 +
     * limb[3i+1] 2^32 + limb[3i+2].
     */
    std::vector<std::int64_t> limbs;
  };



  /**
   * The sums over the ranks of @p comm of the terms that each rank gives in
   * @p terms as (entry, value), for @p n entries, into @p sums (resized):
   * with an ExactSum whose bounds are each entry's largest term over all
   * ranks, so that the sums do not depend on the terms' order or ranks.
   */
  void
  sum_terms_exactly(const std::vector<std::pair<unsigned int, double>> &terms,
                    const std::size_t                                   n,
                    const MPI_Comm                                      comm,
                    std::vector<double>                                &sums);



  /**
   * Sums of terms that come one at a time, for a few entries (a run's
   * statistics): plain floating-point sums, or, with @p exact, the terms
   * kept and summed by sum_terms_exactly() once all are known.
   */
  class TermSum
  {
  public:
    /**
     * @p n entries, all zero; exact sums if @p exact.
     */
    TermSum(const std::size_t n, const bool exact);

    /**
     * Add @p x to entry @p i.
     */
    void
    add(const unsigned int i, const double x)
    {
      if (exact)
        terms.emplace_back(i, x);
      else
        plain[i] += x;
    }

    /**
     * The sums over all ranks of @p comm, into @p sums.
     */
    void
    sum_over_ranks(const MPI_Comm comm, std::vector<double> &sums) const;

  private:
    /** Whether the sums are exact. */
    const bool exact;
    /** The plain sums. */
    std::vector<double> plain;
    /** The terms of the exact sums. */
    std::vector<std::pair<unsigned int, double>> terms;
  };



  inline std::size_t
  ExactSum::size() const
  {
    return exact ? scale.size() : plain.size();
  }



  inline void
  ExactSum::add(const std::size_t i, const double x)
  {
    // y = x / q, below 2^96 in size, split into its bits from 2^64 up, from
    // 2^32 up, and below (truncated: the rest is below one quantum). Each
    // subtraction removes leading bits of y, so it is exact, and the
    // conversions truncate toward zero: the limbs share y's sign.
    if (!exact)
      {
        plain[i] += x;
        return;
      }
    const double        y   = x * scale[i];
    const std::int64_t  hi  = static_cast<std::int64_t>(y * 0x1p-64);
    const double        r   = y - static_cast<double>(hi) * 0x1p64;
    const std::int64_t  mid = static_cast<std::int64_t>(r * 0x1p-32);
    std::int64_t *const l   = &limbs[3 * i];
    l[0] += hi;
    l[1] += mid;
    l[2] += static_cast<std::int64_t>(r - static_cast<double>(mid) * 0x1p32);
  }
} // namespace mpmcd

#endif
