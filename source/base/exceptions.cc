#include <mpmcd/base/exceptions.h>
#include <mpmcd/scene/parameters.h>

namespace mpmcd
{
  ExcStepFailure::ExcStepFailure(const unsigned int step,
                                 const double       start,
                                 const double       end,
                                 const unsigned int iteration,
                                 const std::string &reason,
                                 const std::string &details)
    : short_reason((iteration > 0 ?
                      "Newton iteration " + std::to_string(iteration) + ": " :
                      std::string()) +
                   reason)
    , text("Numerical failure in step " + std::to_string(step) + " (t = " +
           format_number(start) + " s to " + format_number(end) + " s)" +
           (iteration > 0 ? ", Newton iteration " + std::to_string(iteration) :
                            std::string()) +
           ": " + reason + details)
  {}



  ExcStepFailure::ExcStepFailure(const std::string &message,
                                 const std::string &reason)
    : short_reason(reason)
    , text(message)
  {}



  const std::string &
  ExcStepFailure::reason() const
  {
    return short_reason;
  }



  const std::string &
  ExcStepFailure::message() const
  {
    return text;
  }



  void
  ExcStepFailure::print_info(std::ostream &out) const
  {
    out << "    " << text << std::endl;
  }
} // namespace mpmcd
