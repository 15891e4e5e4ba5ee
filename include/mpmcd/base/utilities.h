#ifndef mpmcd_base_utilities_h
#define mpmcd_base_utilities_h

#include <exception>
#include <string>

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
} // namespace mpmcd

#endif
