#include <mpmcd/material/material.h>

#include <deal.II/base/exceptions.h>

#include <cctype>

namespace mpmcd
{
  template <int dim>
  std::map<std::string, typename MaterialFactory<dim>::Entry> &
  MaterialFactory<dim>::registry()
  {
    static std::map<std::string, Entry> entries;
    return entries;
  }



  template <int dim>
  void
  MaterialFactory<dim>::register_material(const std::string &name,
                                          const std::string &description,
                                          const Declarer    &declare,
                                          const Creator     &create)
  {
    registry()[name] = Entry{description, declare, create};
  }



  template <int dim>
  std::string
  MaterialFactory<dim>::names()
  {
    std::string result;
    for (const auto &entry : registry())
      result += (result.empty() ? "" : "|") + entry.first;
    return result;
  }



  template <int dim>
  std::string
  MaterialFactory<dim>::descriptions()
  {
    std::string result;
    for (const auto &entry : registry())
      result += "'" + entry.first + "': " + entry.second.description + " ";
    return result;
  }



  template <int dim>
  std::string
  MaterialFactory<dim>::subsection_name(const std::string &name)
  {
    std::string s = name;
    if (!s.empty())
      s[0] = std::toupper(s[0]);
    return s;
  }



  template <int dim>
  void
  MaterialFactory<dim>::declare_parameters(ParameterHandler &prm)
  {
    for (const auto &entry : registry())
      {
        prm.enter_subsection(subsection_name(entry.first));
        entry.second.declare(prm);
        prm.leave_subsection();
      }
  }



  template <int dim>
  std::unique_ptr<Material<dim>>
  MaterialFactory<dim>::create(const std::string &name, ParameterHandler &prm)
  {
    const auto entry = registry().find(name);
    AssertThrow(entry != registry().end(),
                ExcMessage("Unknown material '" + name +
                           "'; known materials: " + names()));
    auto material = entry->second.create();
    prm.enter_subsection(subsection_name(name));
    material->parse_parameters(prm);
    prm.leave_subsection();
    return material;
  }



  template class MaterialFactory<2>;
  template class MaterialFactory<3>;
} // namespace mpmcd
