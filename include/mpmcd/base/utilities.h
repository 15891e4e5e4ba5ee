#ifndef mpmcd_base_utilities_h
#define mpmcd_base_utilities_h

#include <deal.II/base/multithread_info.h>
#include <deal.II/base/parallel.h>

#include <exception>
#include <mutex>
#include <string>
#include <vector>

namespace mpmcd
{
  /**
   * The part of a deal.II exception's text that says what went wrong
   * (without the source location and stack trace).
   */
  std::string
  error_message(const std::exception &e);

  /**
   * A number for a message, with six significant digits.
   */
  std::string
  format_number(const double x);

  /**
   * Make deal.II's own vector operations serial: their reductions (norms,
   * dot products) split a long vector into chunks by the number of threads,
   * so that their last bits would depend on it. The threads of mpmcd are
   * over bodies (for_each_index()) instead. Called once, before any vector
   * is made.
   */
  void
  make_vector_operations_serial();

  /**
   * The lock that every call into BLAS and LAPACK (through CHOLMOD, UMFPACK
   * or LAPACK's dpbtrf) holds: Debian's serial OpenBLAS (0.3.21, which
   * scripts/setup installs) is not safe for calls from two threads at once.
   * Two 3D bodies factorised by CHOLMOD on two threads gave different bits
   * from run to run, and once a failed step, and the same on one thread
   * with the reference BLAS (2026-12-21). With it the bodies' factorisations
   * that use BLAS run one at a time; the rest of their work stays parallel.
   */
  std::mutex &
  blas_mutex();

  /**
   * Call @p f(i) for every i in [0, n), on deal.II's threads (TBB tasks, at
   * most MultithreadInfo::n_threads() at a time) if @p parallel, else one
   * after another. Each call must write only what belongs to its i. If
   * calls throw, the exception of the lowest i is rethrown once all calls
   * have run, so that what fails does not depend on the schedule.
   */
  template <typename Function>
  void
  for_each_index(const unsigned int n,
                 const Function    &f,
                 const bool         parallel = true)
  {
    if (!parallel || n < 2 || dealii::MultithreadInfo::n_threads() == 1)
      {
        for (unsigned int i = 0; i < n; ++i)
          f(i);
        return;
      }
    std::vector<std::exception_ptr> failures(n);
    dealii::parallel::apply_to_subranges(
      0u,
      n,
      [&](const unsigned int begin, const unsigned int end) {
        for (unsigned int i = begin; i < end; ++i)
          try
            {
              f(i);
            }
          catch (...)
            {
              failures[i] = std::current_exception();
            }
      },
      1);
    for (const auto &failure : failures)
      if (failure)
        std::rethrow_exception(failure);
  }
} // namespace mpmcd

#endif
