#include <mpmcd/base/utilities.h>

#include <deal.II/base/parallel.h>

#include <cctype>
#include <iomanip>
#include <sstream>

namespace mpmcd
{
  std::string
  error_message(const std::exception &e)
  {
    std::string       text   = e.what();
    const std::string marker = "Additional information:";
    const auto        start  = text.find(marker);
    if (start != std::string::npos)
      {
        text           = text.substr(start + marker.size());
        const auto end = text.find("Stacktrace:");
        if (end != std::string::npos)
          text = text.substr(0, end);
        const auto dashes = text.find("--------------------");
        if (dashes != std::string::npos)
          text = text.substr(0, dashes);
      }
    // Collapse white space.
    std::string result;
    bool        space = false;
    for (const char c : text)
      if (std::isspace(static_cast<unsigned char>(c)))
        space = !result.empty();
      else
        {
          if (space)
            result += ' ';
          result += c;
          space = false;
        }
    return result;
  }



  std::string
  format_number(const double x)
  {
    std::ostringstream out;
    out << std::setprecision(6) << x;
    return out.str();
  }


  void
  make_vector_operations_serial()
  {
    // A vector goes parallel from 4 times this size on; 2^29 keeps that
    // product within an unsigned int.
    dealii::internal::VectorImplementation::minimum_parallel_grain_size = 1u
                                                                          << 29;
  }
  std::mutex &
  blas_mutex()
  {
    static std::mutex mutex;
    return mutex;
  }
} // namespace mpmcd
