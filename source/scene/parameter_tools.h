#ifndef mpmcd_source_scene_parameter_tools_h
#define mpmcd_source_scene_parameter_tools_h

// Helpers shared by the files that declare and parse the parameters of a
// scene (source/scene/parameters*.cc); not part of the library's interface.

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/utilities.h>

#include <string>
#include <utility>
#include <vector>

namespace mpmcd
{
  /**
   * Helpers for declaring and parsing the parameters of a scene.
   */
  namespace ParameterTools
  {
    using namespace dealii;

    /**
     * A pattern for a list of exactly dim numbers.
     */
    template <int dim>
    inline Patterns::List
    vector_pattern()
    {
      return Patterns::List(Patterns::Double(), dim, dim, ",");
    }

    /**
     * The value of the entry @p name of the current subsection of @p prm, a
     * list of dim numbers (declared with vector_pattern()).
     */
    template <int dim>
    inline Tensor<1, dim>
    get_vector(ParameterHandler &prm, const std::string &name)
    {
      const std::vector<double> values = Utilities::string_to_double(
        Utilities::split_string_list(prm.get(name), ','));
      Tensor<1, dim> t;
      for (unsigned int d = 0; d < dim; ++d)
        t[d] = values[d];
      return t;
    }

    /**
     * The text of the unit vector along coordinate @p k, "0, 1" and so on.
     */
    template <int dim>
    inline std::string
    unit_vector(const unsigned int k)
    {
      std::string s;
      for (unsigned int d = 0; d < dim; ++d)
        s += (d == 0 ? "" : ", ") + std::string(d == k ? "1" : "0");
      return s;
    }

    /**
     * The text of a vector whose dim coordinates are all @p value.
     */
    template <int dim>
    inline std::string
    constant_vector(const std::string &value)
    {
      std::string s = value;
      for (unsigned int d = 1; d < dim; ++d)
        s += ", " + value;
      return s;
    }

    /**
     * The text of the zero vector.
     */
    template <int dim>
    inline std::string
    zero_vector()
    {
      return constant_vector<dim>("0");
    }

    /**
     * Throw @p message unless @p condition holds.
     */
    inline void
    require(const bool condition, const std::string &message)
    {
      AssertThrow(condition, ExcMessage(message));
    }

    /**
     * The option among @p options whose text is @p value, the value of the
     * parameter @p name (whose Patterns::Selection lists the same texts, so
     * that a value that has passed the pattern is always found).
     */
    template <typename Option>
    inline Option
    parse_option(const std::string                                 &value,
                 const std::vector<std::pair<std::string, Option>> &options,
                 const std::string                                 &name)
    {
      for (const auto &option : options)
        if (option.first == value)
          return option.second;
      AssertThrow(false,
                  ExcMessage("Parameter '" + name + "': unknown value '" +
                             value + "'."));
      return options.front().second;
    }

    /**
     * The index in @p walls of the wall named @p name; throws, naming the
     * parameter @p parameter, if there is none.
     */
    template <typename Walls>
    inline unsigned int
    find_wall(const Walls       &walls,
              const std::string &name,
              const std::string &parameter)
    {
      for (unsigned int w = 0; w < walls.size(); ++w)
        if (walls[w].name == name)
          return w;
      require(false,
              "Parameter '" + parameter + "': there is no wall named '" + name +
                "' in 'Walls/Names'.");
      return numbers::invalid_unsigned_int;
    }
  } // namespace ParameterTools
} // namespace mpmcd

#endif
