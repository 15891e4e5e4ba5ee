#ifndef mpmcd_scene_parameters_h
#define mpmcd_scene_parameters_h

#include <mpmcd/base/utilities.h>
#include <mpmcd/scene/parameters_bodies_walls.h>
#include <mpmcd/scene/parameters_contact_physics.h>
#include <mpmcd/scene/parameters_packing_output.h>
#include <mpmcd/scene/parameters_time_grid_solver.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <utility>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * Every run-time parameter of a scene, one member per subsection of the
   * `.prm` file. The file is read in two passes: the first finds the number
   * of bodies and the names of the walls, which decide what the second pass
   * declares.
   */
  template <int dim>
  struct Parameters
  {
    /**
     * Declare all parameters for @p n_bodies bodies and the walls named
     * @p wall_names.
     */
    static void
    declare_parameters(ParameterHandler               &prm,
                       const unsigned int              n_bodies,
                       const std::vector<std::string> &wall_names);

    /**
     * Read all values from @p prm and check the rules that a Pattern cannot
     * express; a violated rule throws with a message naming the parameter.
     * Adds the bodies of a packing, places its top wall and applies the
     * incline.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /**
     * Body @p b and where the input gives it, for messages: "Body 2
     * ('Bodies/Body 2')", or its packing file and line, or its place in the
     * random packing.
     */
    std::string
    body_name(const unsigned int b) const;

    /** The subsection 'Time'. */
    TimeParameters time;
    /** The subsection 'Grid'. */
    GridParameters<dim> grid;
    /** The subsection 'Solver'. */
    SolverParameters solver;
    /** The subsection 'Contact'. */
    ContactParameters contact;
    /** The subsection 'Physics'. */
    PhysicsParameters<dim> physics;

    /**
     * The bodies: those of the subsections 'Bodies/Body k', then those of
     * the packing.
     */
    std::vector<BodyParameters<dim>> bodies;
    /** Number of bodies given one by one in 'Bodies'. */
    unsigned int n_listed_bodies;
    /** The walls, one per subsection 'Walls/<name>'. */
    std::vector<WallParameters<dim>> walls;
    /** The subsection 'Box'. */
    BoxParameters box;
    /** The subsection 'Packing'. */
    ScenePackingParameters<dim> packing;

    /** The subsection 'Output'. */
    OutputParameters output;
    /** The subsection 'Checkpoint'. */
    CheckpointParameters checkpoint;
    /** The subsection 'Load balance'. */
    LoadBalanceParameters load_balance;

    /**
     * The directory of the parameter file: relative file names in it are
     * taken from there.
     */
    std::string input_directory = ".";
  };



  /**
   * Read @p filename into @p prm (declared for the scene's bodies and
   * walls), apply the `--set Section/Name=value` overrides, and parse
   * everything into @p parameters. Every user error throws an exception
   * whose message names the file or parameter and the rule broken.
   */
  template <int dim>
  void
  read_parameters(
    const std::string                                      &filename,
    const std::vector<std::pair<std::string, std::string>> &overrides,
    ParameterHandler                                       &prm,
    Parameters<dim>                                        &parameters);

  /**
   * The value of 'Dimension' in @p filename, or in @p overrides if they set
   * it (2 if neither does): which instantiation of the program reads the
   * scene.
   */
  unsigned int
  read_dimension(
    const std::string                                      &filename,
    const std::vector<std::pair<std::string, std::string>> &overrides);

  /**
   * Set the entry at @p path ("Section/Subsection/Name") of @p prm to
   * @p value, checking it against its pattern.
   */
  void
  set_parameter(ParameterHandler  &prm,
                const std::string &path,
                const std::string &value);
} // namespace mpmcd

#endif
