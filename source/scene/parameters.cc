#include <mpmcd/body/shape.h>
#include <mpmcd/scene/parameters.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "parameter_tools.h"

namespace mpmcd
{
  using namespace ParameterTools;

  namespace
  {
    /**
     * A name as ParameterHandler stores it in its paths (deal.II's mangling:
     * letters and digits kept, every other byte as '_' and two hex digits).
     */
    std::string
    mangled(const std::string &name)
    {
      static const char hex[] = "0123456789abcdef";
      std::string       result;
      for (const char c : name)
        if (std::isalnum(static_cast<unsigned char>(c)))
          result.push_back(c);
        else
          {
            result.push_back('_');
            result.push_back(hex[static_cast<unsigned char>(c) / 16]);
            result.push_back(hex[static_cast<unsigned char>(c) % 16]);
          }
      return result;
    }

    /**
     * How many of @p unset (paths of entries that the input did not set, as
     * ParameterHandler::get_entries_wrongly_not_set() gives them) lie in
     * the subsection @p section/@p name.
     */
    std::size_t
    n_unset_in(const std::set<std::string> &unset,
               const std::string           &section,
               const std::string           &name)
    {
      const std::string prefix = mangled(section) + "." + mangled(name) + ".";
      std::size_t       n      = 0;
      for (auto it = unset.lower_bound(prefix);
           it != unset.end() && it->compare(0, prefix.size(), prefix) == 0;
           ++it)
        ++n;
      return n;
    }



    /**
     * Refuse a body counted by 'Bodies/Number of bodies' or a wall named in
     * 'Walls/Names' whose subsection the input (file and --set) never
     * writes: it would silently be a body or wall of default values. Their
     * entries are declared 'has to be set', so @p prm knows which entries
     * the input set; a subsection none of whose own entries is set is not
     * in the input (or empty).
     */
    template <int dim>
    void
    check_subsections_written(const ParameterHandler         &prm,
                              const std::string              &filename,
                              const unsigned int              n_bodies,
                              const std::vector<std::string> &wall_names)
    {
      const std::set<std::string> unset = prm.get_entries_wrongly_not_set();
      // The number of tracked entries of one body and one wall.
      ParameterHandler scratch;
      scratch.enter_subsection("Body");
      BodyParameters<dim>::declare_parameters(scratch, true);
      scratch.leave_subsection();
      const std::size_t n_body_entries =
        scratch.get_entries_wrongly_not_set().size();
      WallParameters<dim>::declare_parameters(scratch, "wall");
      const std::size_t n_wall_entries =
        scratch.get_entries_wrongly_not_set().size() - n_body_entries;

      for (unsigned int b = 0; b < n_bodies; ++b)
        {
          const std::string name = "Body " + std::to_string(b);
          AssertThrow(n_unset_in(unset, "Bodies", name) < n_body_entries,
                      ExcMessage(
                        "Parameter 'Bodies/Number of bodies' = " +
                        std::to_string(n_bodies) + " counts the body '" + name +
                        "', but '" + filename + "' has no 'subsection " + name +
                        "' in 'subsection Bodies' (or sets none of its "
                        "entries): it would be a default body. Add the "
                        "subsection or lower 'Bodies/Number of bodies'."));
        }
      for (const auto &name : wall_names)
        AssertThrow(n_unset_in(unset, "Walls", name) < n_wall_entries,
                    ExcMessage("Parameter 'Walls/Names' lists the wall '" +
                               name + "', but '" + filename +
                               "' has no 'subsection " + name +
                               "' in 'subsection Walls' (or sets none of its "
                               "entries): it would be a default wall. Add "
                               "the subsection or remove the name."));
    }
  } // namespace



  template <int dim>
  void
  Parameters<dim>::declare_parameters(
    ParameterHandler               &prm,
    const unsigned int              n_bodies,
    const std::vector<std::string> &wall_names)
  {
    prm.declare_entry("Dimension",
                      "2",
                      Patterns::Integer(2, 3),
                      "The space dimension of the scene: 2 (disks and "
                      "rectangles in plane strain or plane stress) or 3 "
                      "(balls and boxes). Every point and vector of the file "
                      "has this many components.");
    TimeParameters::declare_parameters(prm);
    GridParameters<dim>::declare_parameters(prm);
    SolverParameters::declare_parameters(prm);
    ContactParameters::declare_parameters(prm);
    PhysicsParameters<dim>::declare_parameters(prm);

    prm.enter_subsection("Bodies");
    {
      prm.declare_entry("Number of bodies",
                        "1",
                        Patterns::Integer(0),
                        "Number of bodies given one by one; each has a "
                        "subsection 'Body k', k = 0, 1, ... Bodies of a "
                        "'Packing' follow them.");
      for (unsigned int b = 0; b < n_bodies; ++b)
        {
          prm.enter_subsection("Body " + std::to_string(b));
          BodyParameters<dim>::declare_parameters(prm, true);
          prm.leave_subsection();
        }
    }
    prm.leave_subsection();

    prm.enter_subsection("Walls");
    {
      prm.declare_entry("Names",
                        "",
                        Patterns::List(Patterns::Anything()),
                        "Comma-separated names of the rigid walls; each has a "
                        "subsection of its name. Statistics columns are "
                        "named wall_<name>_fx and so on.");
      for (const auto &name : wall_names)
        WallParameters<dim>::declare_parameters(prm, name);
    }
    prm.leave_subsection();

    BoxParameters::declare_parameters(prm);
    ScenePackingParameters<dim>::declare_parameters(prm);
    OutputParameters::declare_parameters(prm);
    CheckpointParameters::declare_parameters(prm);
    LoadBalanceParameters::declare_parameters(prm);
  }



  template <int dim>
  void
  Parameters<dim>::parse_parameters(ParameterHandler &prm)
  {
    AssertThrow(prm.get_integer("Dimension") == dim,
                ExcMessage("Parameter 'Dimension' is " + prm.get("Dimension") +
                           ", but the scene is read as " + std::to_string(dim) +
                           "-dimensional."));
    time.parse_parameters(prm);
    grid.parse_parameters(prm);
    solver.parse_parameters(prm);
    contact.parse_parameters(prm);
    physics.parse_parameters(prm);

    prm.enter_subsection("Bodies");
    const unsigned int n_bodies = prm.get_integer("Number of bodies");
    bodies.resize(n_bodies);
    for (unsigned int b = 0; b < n_bodies; ++b)
      {
        const std::string section = "Bodies/Body " + std::to_string(b) + "/";
        prm.enter_subsection("Body " + std::to_string(b));
        try
          {
            bodies[b].parse_parameters(prm, section, true);
          }
        catch (...)
          {
            prm.leave_subsection();
            prm.leave_subsection();
            throw;
          }
        prm.leave_subsection();
      }
    prm.leave_subsection();

    prm.enter_subsection("Walls");
    const std::vector<std::string> names =
      Utilities::split_string_list(prm.get("Names"), ',');
    walls.clear();
    for (const auto &name : names)
      {
        WallParameters<dim> wall;
        wall.parse_parameters(prm, name);
        walls.push_back(wall);
      }
    prm.leave_subsection();

    box.parse_parameters(prm, walls);

    n_listed_bodies = bodies.size();
    const std::vector<BodyParameters<dim>> packed =
      packing.parse_parameters(prm, input_directory);
    bodies.insert(bodies.end(), packed.begin(), packed.end());
    require(!bodies.empty(),
            "The scene has no bodies: set 'Bodies/Number of bodies' to at "
            "least 1 or give a packing ('Packing/Source').");

    // A wall moved onto the packing: along its normal until it touches.
    packing.top_wall = numbers::invalid_unsigned_int;
    if (!packing.top_wall_name.empty())
      {
        packing.top_wall =
          find_wall(walls, packing.top_wall_name, "Packing/Top wall");
        require(!packed.empty(),
                "Parameter 'Packing/Top wall' needs a packing "
                "('Packing/Source').");
        WallParameters<dim> &wall  = walls[packing.top_wall];
        double               shift = std::numeric_limits<double>::max();
        for (unsigned int b = n_listed_bodies; b < bodies.size(); ++b)
          shift = std::min(shift,
                           (bodies[b].center - wall.point) * wall.normal -
                             bodies[b].radius);
        wall.point += shift * wall.normal;
      }

    // The incline: the geometry was given in the incline's frame.
    const double angle = physics.incline_angle;
    if (angle != 0)
      {
        if (physics.incline_method == InclineMethod::rotate_geometry)
          {
            for (auto &body : bodies)
              {
                body.center   = Point<dim>(rotate_about_z(body.center, angle));
                body.velocity = rotate_about_z(body.velocity, angle);
                body.rotation = angle;
              }
            for (auto &wall : walls)
              {
                wall.point    = Point<dim>(rotate_about_z(wall.point, angle));
                wall.normal   = rotate_about_z(wall.normal, angle);
                wall.velocity = rotate_about_z(wall.velocity, angle);
              }
          }
        else
          physics.gravity = rotate_about_z(physics.gravity, -angle);
      }

    if (dim == 3)
      {
        // What 3D does not have yet (issue 22).
        require(contact.wall_contacts == WallContacts::outline ||
                  (contact.wall_contacts == WallContacts::grid_lines &&
                   contact.wall_points_per_cell == 1),
                "Parameter 'Contact/Wall contacts': with 'Dimension' = 3 "
                "only 'outline', and 'grid lines' with 'Wall points per "
                "cell' = 1, are implemented.");
      }

    // 'Output' last: its rule is checked after those of 'Load balance'.
    checkpoint.parse_parameters(prm);
    load_balance.parse_parameters(prm);
    output.parse_parameters(prm);
  }



  template <int dim>
  std::string
  Parameters<dim>::body_name(const unsigned int b) const
  {
    const std::string name = "Body " + std::to_string(b);
    if (b < n_listed_bodies)
      return name + " ('Bodies/" + name + "')";
    const unsigned int k = b - n_listed_bodies;
    if (packing.source == PackingSource::file && k < packing.file_lines.size())
      return name + " (packing file '" + packing.file + "', line " +
             std::to_string(packing.file_lines[k]) + ", 'Packing/File')";
    return name + " (disk " + std::to_string(k) +
           " of the random packing, 'Packing/Source')";
  }



  void
  set_parameter(ParameterHandler  &prm,
                const std::string &path,
                const std::string &value)
  {
    const std::vector<std::string> parts =
      Utilities::split_string_list(path, '/');
    AssertThrow(parts.size() >= 1 && !parts.back().empty(),
                ExcMessage("--set '" + path +
                           "': expected Section/Parameter=value."));
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.enter_subsection(parts[i]);
    try
      {
        prm.set(parts.back(), value);
      }
    catch (const std::exception &e)
      {
        for (unsigned int i = 0; i + 1 < parts.size(); ++i)
          prm.leave_subsection();
        AssertThrow(false,
                    ExcMessage("--set '" + path + "=" + value +
                               "': " + error_message(e)));
      }
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.leave_subsection();
  }



  template <int dim>
  void
  read_parameters(
    const std::string                                      &filename,
    const std::vector<std::pair<std::string, std::string>> &overrides,
    ParameterHandler                                       &prm,
    Parameters<dim>                                        &parameters)
  {
    {
      std::ifstream in(filename);
      AssertThrow(std::filesystem::is_regular_file(filename) && in.good(),
                  ExcMessage("Cannot open the parameter file '" + filename +
                             "': no such file, or not readable."));
    }

    // First pass: how many bodies, which walls.
    unsigned int             n_bodies = 1;
    std::vector<std::string> wall_names;
    {
      ParameterHandler first;
      Parameters<dim>::declare_parameters(first, 0, {});
      first.parse_input(filename, "", true);
      for (const auto &o : overrides)
        if (o.first == "Bodies/Number of bodies" || o.first == "Walls/Names")
          set_parameter(first, o.first, o.second);
      n_bodies = first.get_integer({"Bodies"}, "Number of bodies");
      wall_names =
        Utilities::split_string_list(first.get({"Walls"}, "Names"), ',');
      for (unsigned int i = 0; i < wall_names.size(); ++i)
        {
          AssertThrow(wall_names[i].find('/') == std::string::npos,
                      ExcMessage("Parameter 'Walls/Names': a wall name must "
                                 "not contain '/'."));
          for (unsigned int j = 0; j < i; ++j)
            AssertThrow(wall_names[i] != wall_names[j],
                        ExcMessage("Parameter 'Walls/Names': the wall name '" +
                                   wall_names[i] + "' appears twice."));
        }
    }

    // Second pass: every parameter, strictly.
    Parameters<dim>::declare_parameters(prm, n_bodies, wall_names);
    prm.parse_input(filename, "", false);
    for (const auto &o : overrides)
      set_parameter(prm, o.first, o.second);
    check_subsections_written<dim>(prm, filename, n_bodies, wall_names);
    parameters.input_directory =
      std::filesystem::path(filename).parent_path().string();
    if (parameters.input_directory.empty())
      parameters.input_directory = ".";
    parameters.parse_parameters(prm);
  }



  unsigned int
  read_dimension(
    const std::string                                      &filename,
    const std::vector<std::pair<std::string, std::string>> &overrides)
  {
    {
      std::ifstream in(filename);
      AssertThrow(std::filesystem::is_regular_file(filename) && in.good(),
                  ExcMessage("Cannot open the parameter file '" + filename +
                             "': no such file, or not readable."));
    }
    // Only 'Dimension' is declared: the rest, whose patterns depend on it,
    // is skipped.
    ParameterHandler first;
    first.declare_entry("Dimension", "2", Patterns::Integer(2, 3));
    first.parse_input(filename, "", true);
    for (const auto &o : overrides)
      if (o.first == "Dimension")
        set_parameter(first, o.first, o.second);
    return first.get_integer("Dimension");
  }



  template struct Parameters<2>;
  template struct Parameters<3>;
  template void
  read_parameters(const std::string &,
                  const std::vector<std::pair<std::string, std::string>> &,
                  ParameterHandler &,
                  Parameters<2> &);
  template void
  read_parameters(const std::string &,
                  const std::vector<std::pair<std::string, std::string>> &,
                  ParameterHandler &,
                  Parameters<3> &);
} // namespace mpmcd
