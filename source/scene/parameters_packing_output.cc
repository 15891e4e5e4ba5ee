#include <mpmcd/base/utilities.h>
#include <mpmcd/scene/parameters_packing_output.h>

#include "parameter_tools.h"

namespace mpmcd
{
  using namespace ParameterTools;



  template <int dim>
  void
  ScenePackingParameters<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Packing");
    {
      prm.declare_entry(
        "Source",
        "none",
        Patterns::Selection("none|file|random"),
        "Disks (spheres in 3D) added to the bodies of 'Bodies': 'none'; "
        "'file', one disk a line 'x y r' ('x y z r' in 3D) from 'File' "
        "(lines starting with # are comments); "
        "'random', 'Number of disks' placed at random without overlap in "
        "the box from 'Box lower corner' to 'Box upper corner'. Every disk "
        "takes the entries of the subsection 'Grains'.");
      prm.declare_entry("File",
                        "",
                        Patterns::Anything(),
                        "The packing file (Source = file); a relative path "
                        "is taken from the directory of the parameter file.");
      prm.declare_entry("Number of disks",
                        "30",
                        Patterns::Integer(1),
                        "Number of disks (Source = random).");
      prm.declare_entry("Mean radius",
                        "5e-4",
                        Patterns::Double(0),
                        "Mean radius of the disks [m] (Source = random).");
      prm.declare_entry("Polydispersity",
                        "0.1",
                        Patterns::Double(0, 0.99),
                        "Radii uniform in [r(1-p), r(1+p)] (Source = random).");
      prm.declare_entry("Box lower corner",
                        zero_vector<dim>(),
                        vector_pattern<dim>(),
                        "Lower corner of the box the random disks are placed "
                        "in [m].");
      prm.declare_entry("Box upper corner",
                        constant_vector<dim>("1e-2"),
                        vector_pattern<dim>(),
                        "Upper corner of the box the random disks are placed "
                        "in [m].");
      prm.declare_entry("Minimum gap",
                        "0",
                        Patterns::Double(0),
                        "Least distance between two random disks and from a "
                        "disk to the box [m].");
      prm.declare_entry("Seed",
                        "1",
                        Patterns::Integer(0),
                        "Seed of the random placement: the same seed gives "
                        "the same packing on every machine.");
      prm.declare_entry("Top wall",
                        "",
                        Patterns::Anything(),
                        "Name of a wall that is moved along its normal, "
                        "before the run, until it touches the packing (the "
                        "box height h0 of a prepared packing); empty: none.");
      prm.declare_entry(
        "Write file",
        "",
        Patterns::Anything(),
        "File name, relative to the output directory unless absolute "
        "(checked before the first step), that the packing at the end of "
        "the run is written to (one disk a line 'x y r': the centroid of "
        "each body's outline and the radius of a disk of its area), to be "
        "read by another scene with Source = file; empty: none.");
      prm.enter_subsection("Grains");
      BodyParameters<dim>::declare_parameters(prm, false);
      prm.leave_subsection();
    }
    prm.leave_subsection();
  }



  template <int dim>
  std::vector<BodyParameters<dim>>
  ScenePackingParameters<dim>::parse_parameters(
    ParameterHandler  &prm,
    const std::string &input_directory)
  {
    prm.enter_subsection("Packing");
    source                     = parse_option<PackingSource>(prm.get("Source"),
                                         {{"none", PackingSource::none},
                                                              {"file", PackingSource::file},
                                                              {"random", PackingSource::random}},
                                         "Packing/Source");
    file                       = prm.get("File");
    output_file                = prm.get("Write file");
    top_wall_name              = prm.get("Top wall");
    random.n_disks             = prm.get_integer("Number of disks");
    random.mean_radius         = prm.get_double("Mean radius");
    random.polydispersity      = prm.get_double("Polydispersity");
    const Tensor<1, dim> lower = get_vector<dim>(prm, "Box lower corner");
    const Tensor<1, dim> upper = get_vector<dim>(prm, "Box upper corner");
    random.lower               = Point<dim>(lower);
    random.upper               = Point<dim>(upper);
    random.minimum_gap         = prm.get_double("Minimum gap");
    random.seed                = prm.get_integer("Seed");
    std::vector<PackedGrain<dim>> disks;
    if (source == PackingSource::file)
      {
        require(!file.empty(),
                "Parameter 'Packing/File' must name a file when "
                "'Packing/Source' = file.");
        if (!file.empty() && file[0] != '/')
          file = input_directory + "/" + file;
        try
          {
            disks = read_packing<dim>(file, &file_lines);
          }
        catch (const std::exception &e)
          {
            prm.leave_subsection();
            require(false, "Parameter 'Packing/File': " + error_message(e));
          }
      }
    else if (source == PackingSource::random)
      {
        try
          {
            disks = generate_random_packing(random);
          }
        catch (const std::exception &e)
          {
            prm.leave_subsection();
            require(false, "In subsection 'Packing': " + error_message(e));
          }
      }
    std::vector<BodyParameters<dim>> bodies;
    if (!disks.empty())
      {
        prm.enter_subsection("Grains");
        try
          {
            grains.parse_parameters(prm, "Packing/Grains/", false);
          }
        catch (...)
          {
            prm.leave_subsection();
            prm.leave_subsection();
            throw;
          }
        prm.leave_subsection();
        grains.shape = BodyShape::disk;
        for (const auto &disk : disks)
          {
            BodyParameters<dim> body = grains;
            body.center              = disk.center;
            body.radius              = disk.radius;
            bodies.push_back(body);
          }
      }
    prm.leave_subsection();
    return bodies;
  }



  void
  OutputParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    {
      prm.declare_entry("Directory",
                        "output",
                        Patterns::Anything(),
                        "Directory for statistics.csv, parameters.prm and "
                        "the ParaView files; created if missing.");
      prm.declare_entry("Interval",
                        "100",
                        Patterns::Integer(0),
                        "Steps between field outputs (ParaView files); 0 "
                        "for none.");
      prm.declare_entry(
        "Format",
        "vtu",
        Patterns::Selection("vtu|hdf5"),
        "File format of the particle, grid and contact point clouds. vtu: "
        "every rank writes its piece NAME-NNNNN.RANK.vtu, rank 0 the "
        "NAME-NNNNN.pvtu record and the time series NAME.pvd. hdf5: all "
        "ranks write one file NAME-NNNNN.h5 per output together (parallel "
        "HDF5), and NAME.xdmf lists every output so far with its time "
        "(open it in ParaView with the XDMF reader); the stress goes out "
        "as its components stress_xx, stress_xy, ...; an output without "
        "contacts adds no contacts file. NAME is particles, grid or "
        "contacts. The body outlines are small and written by rank "
        "0 as outlines-NNNNN.vtu with outlines.pvd in both formats.");
      prm.declare_entry(
        "Fields",
        "particles, grid, contacts, outlines, bodies",
        Patterns::MultipleSelection("particles|grid|contacts|outlines|bodies"),
        "What each field output (every 'Interval' steps) writes: particles "
        "(the material points and their fields), grid (each body's nodes: "
        "mass, velocity, contact force and status), contacts (the step's "
        "contact points and forces), outlines (each body's outline), "
        "bodies (the table bodies-NNNNN.csv, with several bodies). Leave "
        "out what is not needed: each costs time and disk at every output.");
      prm.declare_entry("Progress",
                        "true",
                        Patterns::Bool(),
                        "Print a one-line progress report while running.");
      prm.declare_entry("Timer summary",
                        "true",
                        Patterns::Bool(),
                        "Print the TimerOutput summary at the end.");
    }
    prm.leave_subsection();
  }



  void
  OutputParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    directory = prm.get("Directory");
    interval  = prm.get_integer("Interval");
    fields.clear();
    for (const auto &field : Utilities::split_string_list(prm.get("Fields")))
      fields.insert(field);
    format        = parse_option<OutputFormat>(prm.get("Format"),
                                        {{"vtu", OutputFormat::vtu},
                                                {"hdf5", OutputFormat::hdf5}},
                                        "Output/Format");
    progress      = prm.get_bool("Progress");
    timer_summary = prm.get_bool("Timer summary");
    prm.leave_subsection();
    require(!directory.empty(),
            "Parameter 'Output/Directory' must not be empty.");
  }



  void
  CheckpointParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    {
      prm.declare_entry(
        "Interval",
        "0",
        Patterns::Integer(0),
        "Steps between checkpoints; 0 for none. A checkpoint is the file "
        "checkpoint.bin in 'Output/Directory': everything a run needs to "
        "continue (the material points with all their properties, outlines, "
        "rigid bodies, walls, contact forces for the warm start, time-step "
        "control, energy balance, statistics and output history). It is "
        "written completely to checkpoint.bin.new before it replaces the "
        "last one, so that a crash while writing loses nothing. Continue a "
        "run with 'mpmcd FILE.prm --resume DIR'; only 'Time/End time', "
        "'Output/...' and 'Checkpoint/...' may differ from the run that "
        "wrote it, on any number of ranks.");
      prm.declare_entry("Wall time interval",
                        "0",
                        Patterns::Double(0),
                        "Wall-clock seconds between checkpoints; 0 for none. "
                        "With 'Interval' as well, whichever comes first.");
    }
    prm.leave_subsection();
  }



  void
  CheckpointParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    interval           = prm.get_integer("Interval");
    wall_time_interval = prm.get_double("Wall time interval");
    prm.leave_subsection();
  }



  void
  LoadBalanceParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Load balance");
    {
      prm.declare_entry(
        "Imbalance threshold",
        "1.1",
        Patterns::Double(0),
        "On several ranks, the grid's cells are partitioned by weight: an "
        "empty cell weighs 1, each material point in it 'Point weight'. "
        "The partition is made once the points are seeded and remade "
        "whenever the largest rank's weight exceeds this multiple of the "
        "mean (checked every 'Interval' steps); the material points travel "
        "with their cells. 0 keeps the partition of the cells alone, made "
        "once at the start (every cell weighs the same). The partition "
        "changes the order of sums over the ranks only (round-off).");
      prm.declare_entry("Point weight",
                        "100",
                        Patterns::Integer(0),
                        "Weight of a material point relative to an empty "
                        "cell; the cost of a step follows the points.");
      prm.declare_entry("Interval",
                        "10",
                        Patterns::Integer(1),
                        "Steps between checks of the imbalance.");
    }
    prm.leave_subsection();
  }



  void
  LoadBalanceParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Load balance");
    imbalance_threshold = prm.get_double("Imbalance threshold");
    point_weight        = prm.get_integer("Point weight");
    interval            = prm.get_integer("Interval");
    prm.leave_subsection();
    require(imbalance_threshold == 0 || imbalance_threshold >= 1,
            "Parameter 'Load balance/Imbalance threshold' must be 0 (never "
            "repartition) or at least 1 (the largest rank's weight over the "
            "mean), not " +
              format_number(imbalance_threshold) + ".");
  }



  template struct ScenePackingParameters<2>;
  template struct ScenePackingParameters<3>;
} // namespace mpmcd
