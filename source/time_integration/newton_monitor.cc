#include <mpmcd/time_integration/newton_monitor.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mpmcd
{
  void
  NewtonMonitor::reset(const double e1, const double e2)
  {
    eps1          = e1;
    eps2          = e2;
    max_increment = 0;
    first_energy  = 0;
    c1.clear();
    c2.clear();
    contact.clear();
  }



  bool
  NewtonMonitor::add_iteration(const double increment_norm,
                               const double displacement_norm,
                               const double energy,
                               const bool   contact_converged)
  {
    max_increment = std::max(max_increment, increment_norm);
    if (c1.empty())
      first_energy = std::abs(energy);
    c1.push_back(max_increment > 0 ? increment_norm / max_increment : 0);
    c2.push_back(first_energy > 0 ? std::abs(energy) / first_energy : 0);
    contact.push_back(contact_converged);

    if (!contact_converged)
      return false;
    if (increment_norm <= 1e-13 * displacement_norm || max_increment == 0)
      return true;
    if (c1.size() == 1)
      return false;
    return c1.back() < eps1 && c2.back() < eps2;
  }



  unsigned int
  NewtonMonitor::n_iterations() const
  {
    return c1.size();
  }



  double
  NewtonMonitor::last_c1() const
  {
    return c1.empty() ? 0 : c1.back();
  }



  double
  NewtonMonitor::last_c2() const
  {
    return c2.empty() ? 0 : c2.back();
  }



  std::string
  NewtonMonitor::history() const
  {
    std::ostringstream out;
    out.precision(3);
    for (unsigned int k = 0; k < c1.size(); ++k)
      out << "  iteration " << k + 1 << ": C1 = " << std::scientific << c1[k]
          << " (eps1 = " << eps1 << "), C2 = " << c2[k] << " (eps2 = " << eps2
          << ")" << (contact[k] ? "" : ", contact solve not converged") << "\n";
    return out.str();
  }
  const std::vector<double> &
  NewtonMonitor::c1_history() const
  {
    return c1;
  }



  const std::vector<double> &
  NewtonMonitor::c2_history() const
  {
    return c2;
  }
} // namespace mpmcd
