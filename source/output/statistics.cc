#include <mpmcd/output/statistics.h>

#include <deal.II/base/exceptions.h>

#include <cmath>
#include <iomanip>
#include <limits>

namespace mpmcd
{
  void
  Statistics::add_value(const std::string &name, const double value)
  {
    auto it = index.find(name);
    if (it == index.end())
      {
        AssertThrow(rows.empty(),
                    dealii::ExcMessage("Statistics column '" + name +
                                       "' added after the first row."));
        it = index.emplace(name, names.size()).first;
        names.push_back(name);
        current.resize(names.size(), std::numeric_limits<double>::quiet_NaN());
      }
    current[it->second] = value;
  }



  void
  Statistics::end_row()
  {
    rows.push_back(current);
    current.assign(names.size(), std::numeric_limits<double>::quiet_NaN());
  }



  unsigned int
  Statistics::n_rows() const
  {
    return rows.size();
  }



  const std::vector<std::string> &
  Statistics::column_names() const
  {
    return names;
  }



  bool
  Statistics::has_column(const std::string &name) const
  {
    return index.find(name) != index.end();
  }



  double
  Statistics::get(const std::string &name, const unsigned int row) const
  {
    const auto it = index.find(name);
    AssertThrow(it != index.end(),
                dealii::ExcMessage("No statistics column '" + name + "'."));
    return rows.at(row)[it->second];
  }



  void
  Statistics::write_header(std::ostream &out) const
  {
    for (unsigned int i = 0; i < names.size(); ++i)
      out << (i ? "," : "") << names[i];
    out << '\n';
  }



  void
  Statistics::write_row(std::ostream &out, const unsigned int row) const
  {
    out << std::setprecision(12);
    for (unsigned int i = 0; i < names.size(); ++i)
      out << (i ? "," : "") << rows[row][i];
    out << '\n';
  }
} // namespace mpmcd
