#ifndef mpmcd_scene_parameters_packing_output_h
#define mpmcd_scene_parameters_packing_output_h

#include <mpmcd/scene/packing.h>
#include <mpmcd/scene/parameters_bodies_walls.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>

#include <set>
#include <string>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * Where the disks of a packing come from ('Packing/Source').
   */
  enum class PackingSource
  {
    /** No packing ("none"). */
    none,
    /** One disk a line of 'Packing/File' ("file"). */
    file,
    /** Placed at random in a box ("random"). */
    random
  };



  /**
   * The parameters of the subsection 'Packing' (and its subsection
   * 'Grains'): disks added to the bodies of 'Bodies'. (Not to be confused
   * with PackingParameters, the input of generate_random_packing(), which
   * this holds as #random.)
   */
  template <int dim>
  struct ScenePackingParameters
  {
    /**
     * Declare the subsection 'Packing', its entries and its subsection
     * 'Grains' in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Packing' of @p prm, a relative #file taken from
     * @p input_directory; read or generate its disks and, if there are any,
     * read 'Packing/Grains'. Returns one body per disk (empty without a
     * packing). A violated rule throws with a message naming the parameter.
     */
    std::vector<BodyParameters<dim>>
    parse_parameters(ParameterHandler &prm, const std::string &input_directory);

    /** None, file or random: where the packing's disks come from. */
    PackingSource source;
    /** The packing file ('Packing/File'), with the input directory. */
    std::string file;
    /** The line of #file that each disk was read from (Source = file). */
    std::vector<unsigned int> file_lines;
    /** The file in the output directory the final packing is written to. */
    std::string output_file;
    /** The name of the wall placed on top of the packing, or empty. */
    std::string top_wall_name;
    /** Index in Parameters::walls of #top_wall_name, or invalid. */
    unsigned int top_wall = numbers::invalid_unsigned_int;
    /** The random packing's parameters (used with Source = random). */
    PackingParameters<dim> random;
    /** The entries every disk of the packing takes ('Packing/Grains'). */
    BodyParameters<dim> grains;
  };



  /**
   * The file format of the point clouds ('Output/Format').
   */
  enum class OutputFormat
  {
    /** One .vtu piece per rank, .pvtu and .pvd records ("vtu"). */
    vtu,
    /** One .h5 file per output by all ranks, an .xdmf series ("hdf5"). */
    hdf5
  };



  /**
   * The parameters of the subsection 'Output'.
   */
  struct OutputParameters
  {
    /**
     * Declare the subsection 'Output' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Output' of @p prm and check its rules.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /** Output directory. */
    std::string directory;
    /** Steps between field outputs; 0 for none. */
    unsigned int interval;
    /**
     * What a field output writes ('Output/Fields'): any of particles, grid,
     * contacts, outlines, bodies.
     */
    std::set<std::string> fields;
    /**
     * The file format of the point clouds: vtu (one .vtu piece per rank,
     * .pvtu and .pvd records) or hdf5 (one .h5 file per output written by
     * all ranks, an .xdmf time series).
     */
    OutputFormat format;
    /** Whether to print a progress line. */
    bool progress;
    /** Whether to print the timer summary. */
    bool timer_summary;
  };



  /**
   * The parameters of the subsection 'Checkpoint'.
   */
  struct CheckpointParameters
  {
    /**
     * Declare the subsection 'Checkpoint' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Checkpoint' of @p prm.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /** Steps between checkpoints ('Checkpoint/Interval'); 0 for none. */
    unsigned int interval;
    /**
     * Wall-clock seconds between checkpoints ('Checkpoint/Wall time
     * interval'); 0 for none.
     */
    double wall_time_interval;
  };



  /**
   * The parameters of the subsection 'Load balance'.
   */
  struct LoadBalanceParameters
  {
    /**
     * Declare the subsection 'Load balance' and its entries in @p prm.
     */
    static void
    declare_parameters(ParameterHandler &prm);

    /**
     * Read the subsection 'Load balance' of @p prm and check its rules.
     */
    void
    parse_parameters(ParameterHandler &prm);

    /**
     * Weight of a material point relative to an empty cell in the partition
     * of the grid ('Load balance/Point weight').
     */
    unsigned int point_weight;
    /**
     * Imbalance (largest rank's weight over the mean) above which the grid
     * is repartitioned ('Load balance/Imbalance threshold'); 0 for never.
     */
    double imbalance_threshold;
    /** Steps between checks of the imbalance ('Load balance/Interval'). */
    unsigned int interval;
  };
} // namespace mpmcd

#endif
