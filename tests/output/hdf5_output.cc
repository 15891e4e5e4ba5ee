// 'Output/Format = hdf5': two disks of prm/two-disks.prm, 2e-5 m apart and
// closing at 2 m/s, with fields every 4 steps, run for 8 steps with a
// checkpoint and resumed for 9 more (outputs at steps 0, 4, ..., 16 and the
// last one at 17). Read back with the HDF5 C API: particles.xdmf and
// grid.xdmf list one entry per output with its time and its own .h5 file;
// each particle file holds every material point, and the last ones hold the
// bodies' mass (the sum of the `mass` fields of the points and of the grid
// nodes) to 1e-6, the precision of deal.II's patches, which store floats
// (the particle file's sum is that of the points' masses rounded to float,
// to 1e-12); contacts.xdmf lists the outputs that had contacts (none
// before the disks come close) and its last file every contact; the
// outlines are still .vtu with outlines.pvd, and no .pvtu is written.
//
// With .mpirun=2 both ranks write every particle file (each owns points)
// and rank 0 alone the contacts; the output is the same as on one rank.

#include <mpmcd/body/point_properties.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "../tests.h"

using namespace dealii;

namespace
{
  /**
   * One entry of an .xdmf time series as the file lists it.
   */
  struct Entry
  {
    /** Its time. */
    double time = -1;
    /** The .h5 file of its points. */
    std::string file;
    /** The number of points its topology names. */
    unsigned long n_points = 0;
    /** Its attributes' names. */
    std::vector<std::string> attributes;
  };

  /**
   * The value of the XML attribute @p name in @p line (empty if none).
   */
  std::string
  attribute(const std::string &line, const std::string &name)
  {
    const auto p = line.find(name + "=\"");
    if (p == std::string::npos)
      return "";
    const auto start = p + name.size() + 2;
    return line.substr(start, line.find('"', start) - start);
  }

  /**
   * The entries of the .xdmf file @p filename.
   */
  std::vector<Entry>
  read_xdmf(const std::string &filename)
  {
    std::ifstream      in(filename);
    std::vector<Entry> entries;
    std::string        line;
    bool               in_geometry = false;
    while (std::getline(in, line))
      {
        if (line.find("<Grid Name=\"mesh\"") != std::string::npos)
          entries.emplace_back();
        else if (entries.empty())
          continue;
        else if (line.find("<Time Value=") != std::string::npos)
          entries.back().time = std::stod(attribute(line, "Value"));
        else if (line.find("<Geometry") != std::string::npos)
          in_geometry = true;
        else if (line.find("</Geometry>") != std::string::npos)
          in_geometry = false;
        else if (in_geometry && line.find(":/nodes") != std::string::npos)
          {
            const auto first = line.find_first_not_of(' ');
            entries.back().file =
              line.substr(first, line.find(":/nodes") - first);
          }
        else if (line.find("TopologyType=\"Polyvertex\"") != std::string::npos)
          entries.back().n_points =
            std::stoul(attribute(line, "NumberOfElements"));
        else if (line.find("<Attribute Name=") != std::string::npos)
          entries.back().attributes.push_back(attribute(line, "Name"));
      }
    return entries;
  }

  /**
   * The data set @p name of the HDF5 file @p filename as doubles, with its
   * number of rows in @p n_rows (empty, 0 rows, if it cannot be read).
   */
  std::vector<double>
  read_dataset(const std::string &filename,
               const std::string &name,
               unsigned long     &n_rows)
  {
    n_rows = 0;
    std::vector<double> values;
    const hid_t file = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
      return values;
    const hid_t dataset = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    if (dataset >= 0)
      {
        const hid_t space   = H5Dget_space(dataset);
        hsize_t     dims[2] = {0, 0};
        const int   rank    = H5Sget_simple_extent_dims(space, dims, nullptr);
        if (rank == 2)
          {
            values.resize(dims[0] * dims[1]);
            if (H5Dread(dataset,
                        H5T_NATIVE_DOUBLE,
                        H5S_ALL,
                        H5S_ALL,
                        H5P_DEFAULT,
                        values.data()) >= 0)
              n_rows = dims[0];
            else
              values.clear();
          }
        H5Sclose(space);
        H5Dclose(dataset);
      }
    H5Fclose(file);
    return values;
  }

  /**
   * Read the scene into @p prm and @p parameters: output into "run" every 4
   * steps as HDF5, with @p checkpoint_interval steps between checkpoints.
   */
  void
  read_scene(const unsigned int    checkpoint_interval,
             ParameterHandler     &prm,
             mpmcd::Parameters<2> &parameters)
  {
    mpmcd::read_parameters<2>(SOURCE_DIR "/../../prm/two-disks.prm",
                              {{"Bodies/Body 1/Center", "1.62e-3, 6e-4"},
                               {"Output/Directory", "run"},
                               {"Output/Format", "hdf5"},
                               {"Output/Interval", "4"},
                               {"Output/Progress", "false"},
                               {"Output/Timer summary", "false"},
                               {"Checkpoint/Interval",
                                std::to_string(checkpoint_interval)}},
                              prm,
                              parameters);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  if (root)
    std::filesystem::remove_all("run");
  MPI_Barrier(MPI_COMM_WORLD);

  // The first part, with a checkpoint at step 8.
  {
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    read_scene(8, prm, parameters);
    mpmcd::Simulator<2> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run_steps(8);
  }

  // The second part, resumed: the time series go on.
  ParameterHandler     prm;
  mpmcd::Parameters<2> parameters;
  read_scene(0, prm, parameters);
  mpmcd::Simulator<2> sim(parameters, prm, MPI_COMM_WORLD);
  sim.resume("run");
  sim.run_steps(9);

  const auto         n_points = sim.get_particle_handler().n_global_particles();
  const unsigned int min_local =
    Utilities::MPI::min(sim.get_particle_handler().n_locally_owned_particles(),
                        MPI_COMM_WORLD);
  const mpmcd::Statistics &stats = sim.get_statistics();
  const unsigned int       last  = stats.n_rows() - 1;
  const double             mass =
    stats.get("body_0_mass", last) + stats.get("body_1_mass", last);
  const std::size_t n_contacts = sim.get_contacts().size();
  // The points' masses as deal.II's patches hold them (as floats).
  double float_mass = 0;
  for (const auto &particle : sim.get_particle_handler())
    float_mass += static_cast<float>(
      particle.get_properties()[mpmcd::PointProperty<2>::mass]);
  float_mass = Utilities::MPI::sum(float_mass, MPI_COMM_WORLD);
  MPI_Barrier(MPI_COMM_WORLD);
  if (!root)
    return 0;

  mpmcd_tests::check("every rank owns material points", min_local > 0);
  const std::vector<unsigned int> output_steps = {0, 4, 8, 12, 16, 17};
  const double                    dt           = 1e-6;

  for (const std::string name : {"particles", "grid"})
    {
      const auto entries = read_xdmf("run/" + name + ".xdmf");
      deallog << name << ".xdmf: " << entries.size() << " entries" << std::endl;
      bool times_ok = entries.size() == output_steps.size();
      bool files_ok = times_ok;
      for (unsigned int i = 0; i < entries.size() && times_ok; ++i)
        {
          times_ok = times_ok && std::abs(entries[i].time -
                                          output_steps[i] * dt) <= 1e-5 * dt;
          files_ok =
            files_ok && entries[i].file ==
                          name + "-" + Utilities::int_to_string(i, 5) + ".h5";
        }
      mpmcd_tests::check("  one entry per output (steps 0, 4, 8, 12, 16, 17) "
                         "with its time",
                         times_ok);
      mpmcd_tests::check("  each entry names its own file " + name +
                           "-NNNNN.h5",
                         files_ok);

      // Each file holds the points its entry names, and the particle files
      // every material point.
      bool counts_ok = files_ok;
      for (const auto &entry : entries)
        {
          unsigned long rows = 0;
          read_dataset("run/" + entry.file, "/nodes", rows);
          counts_ok = counts_ok && rows == entry.n_points && rows > 0 &&
                      (name != "particles" || rows == n_points);
        }
      mpmcd_tests::check(std::string("  every file holds its entry's points") +
                           (name == "particles" ? ", all material points" : ""),
                         counts_ok);
      if (!entries.empty())
        {
          std::string names;
          for (const auto &a : entries.back().attributes)
            names += " " + a;
          deallog << "  fields:" << names << std::endl;
        }

      // The total mass of the last file.
      unsigned long rows = 0;
      const auto m   = read_dataset("run/" + name + "-00005.h5", "/mass", rows);
      double     sum = 0;
      for (const double x : m)
        sum += x;
      std::cout << name << ": " << rows << " points, mass "
                << std::setprecision(17) << sum << " (bodies " << mass
                << ", as floats " << float_mass << ")" << std::endl;
      mpmcd_tests::check("  the last file's total mass is the bodies' (to "
                         "the float precision of the patches, 1e-6)",
                         rows > 0 && m.size() == rows &&
                           std::abs(sum - mass) <= 1e-6 * mass);
      if (name == "particles")
        mpmcd_tests::check("  ... and the sum of the points' masses rounded "
                           "to float (1e-12)",
                           std::abs(sum - float_mass) <= 1e-12 * mass);
    }

  // Contacts: only the outputs that had some, the last with every contact.
  {
    const auto entries = read_xdmf("run/contacts.xdmf");
    deallog << "contacts.xdmf: " << entries.size() << " entries, at steps";
    for (const auto &entry : entries)
      deallog << ' ' << std::lround(entry.time / dt);
    deallog << std::endl;
    bool files_ok = !entries.empty();
    for (const auto &entry : entries)
      {
        unsigned long rows = 0;
        read_dataset("run/" + entry.file, "/nodes", rows);
        files_ok = files_ok && rows == entry.n_points && rows > 0;
      }
    mpmcd_tests::check("  every file holds its entry's contact points",
                       files_ok);
    unsigned long rows = 0;
    read_dataset("run/contacts-00005.h5", "/nodes", rows);
    deallog << "  contacts at the end: " << n_contacts << std::endl;
    mpmcd_tests::check("  the last file holds every contact",
                       n_contacts > 0 && rows == n_contacts);
    bool skipped_ok = true;
    for (unsigned int i = 0; i < output_steps.size(); ++i)
      {
        bool listed = false;
        for (const auto &entry : entries)
          listed =
            listed ||
            entry.file == "contacts-" + Utilities::int_to_string(i, 5) + ".h5";
        skipped_ok =
          skipped_ok &&
          listed == std::filesystem::exists(
                      "run/contacts-" + Utilities::int_to_string(i, 5) + ".h5");
      }
    mpmcd_tests::check("  an output without contacts has no file and no entry",
                       skipped_ok);
  }

  // The outlines stay VTU; no VTU pieces of the clouds.
  bool outlines_ok = std::filesystem::exists("run/outlines.pvd");
  for (unsigned int i = 0; i < output_steps.size(); ++i)
    outlines_ok = outlines_ok &&
                  std::filesystem::exists(
                    "run/outlines-" + Utilities::int_to_string(i, 5) + ".vtu");
  mpmcd_tests::check("outlines-NNNNN.vtu and outlines.pvd are written",
                     outlines_ok);
  bool no_vtu = true;
  for (const auto &file : std::filesystem::directory_iterator("run"))
    {
      const std::string n = file.path().filename().string();
      no_vtu              = no_vtu && file.path().extension() != ".pvtu" &&
               n != "particles.pvd" && n != "grid.pvd" && n != "contacts.pvd";
    }
  mpmcd_tests::check("no .pvtu files and no particles/grid/contacts .pvd",
                     no_vtu);
}
