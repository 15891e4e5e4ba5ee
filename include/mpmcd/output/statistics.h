#ifndef mpmcd_output_statistics_h
#define mpmcd_output_statistics_h

#include <boost/serialization/map.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace mpmcd
{
  /**
   * A table of per-step measurements: named columns in the order they were
   * first added, one row per step, written as `statistics.csv`.
   */
  class Statistics
  {
  public:
    /**
     * Set the value of column @p name in the current row.
     */
    void
    add_value(const std::string &name, const double value);

    /**
     * Close the current row.
     */
    void
    end_row();

    /**
     * Number of closed rows.
     */
    unsigned int
    n_rows() const;

    /**
     * The column names.
     */
    const std::vector<std::string> &
    column_names() const;

    /**
     * Value of column @p name in row @p row.
     */
    double
    get(const std::string &name, const unsigned int row) const;

    /**
     * Whether a column exists.
     */
    bool
    has_column(const std::string &name) const;

    /**
     * Write the header line.
     */
    void
    write_header(std::ostream &out) const;

    /**
     * Write row @p row.
     */
    void
    write_row(std::ostream &out, const unsigned int row) const;

    /**
     * Write the statistics to or read them from a boost archive (for
     * checkpoints).
     */
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int version);

  private:
    std::vector<std::string>            names;
    std::map<std::string, unsigned int> index;
    std::vector<std::vector<double>>    rows;
    std::vector<double>                 current;
  };



  template <class Archive>
  void
  Statistics::serialize(Archive &ar, const unsigned int)
  {
    ar &names &index &rows &current;
  }
} // namespace mpmcd

#endif
