// The ParaView output of a short Hertz run (coarse, three steps, fields
// every step), read back with VTK's own readers by
// tests/python/check_vtk_output.py: the collections list existing files,
// the last particle dataset has every material point and the named arrays,
// the grid and outline files are complete, nothing is NaN. The totals of the
// last datasets agree with the run's statistics: the particles' and the
// grid nodes' mass is the body's mass and their momentum its momentum (to
// the Float32 precision of the files); each rank wrote one piece.
//
// With .mpirun=2 the points are distributed over two ranks, so the .pvtu
// records have two pieces, and the output is the same as on one rank.

#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <cstdio>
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
  const char *scene = R"(
subsection Time
  set Time step = 1e-7
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 1.1e-3, 1.05e-3
end
subsection Bodies
  subsection Body 0
    set Shape    = disk
    set Center   = 5.5e-4, 5e-4
    set Radius   = 5e-4
    set Velocity = 0, -0.025
    subsection Linear elastic
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
    end
  end
end
subsection Walls
  set Names = bottom, top
  subsection bottom
    set Point    = 0, 0
    set Normal   = 0, 1
  end
  subsection top
    set Point    = 0, 1e-3
    set Normal   = 0, -1
    set Velocity = 0, -0.05
  end
end
subsection Output
  set Interval = 1
end
)";

  // Sums over the last dataset of a collection, computed by VTK: the
  // script prints "name: mass momentum_x momentum_y points".
  const char *sums_script = R"(
import os, sys, xml.etree.ElementTree as ET
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
directory = sys.argv[1]
for name in ("particles", "grid"):
    datasets = ET.parse(os.path.join(directory, name + ".pvd")).getroot().findall("./Collection/DataSet")
    reader = vtk.vtkXMLPUnstructuredGridReader()
    reader.SetFileName(os.path.join(directory, datasets[-1].get("file")))
    reader.Update()
    data = reader.GetOutput().GetPointData()
    m = vtk_to_numpy(data.GetArray("mass")).astype(np.float64)
    v = vtk_to_numpy(data.GetArray("velocity")).astype(np.float64)
    print("%s: %.17g %.17g %.17g %d" % (name, m.sum(), (m * v[:, 0]).sum(),
                                        (m * v[:, 1]).sum(), m.size))
)";

  // Run @p command, returning its exit status and appending its standard
  // output to @p out.
  int
  run(const std::string &command, std::vector<std::string> &out)
  {
    FILE *pipe = popen(command.c_str(), "r");
    if (pipe == nullptr)
      return -1;
    char        buffer[4096];
    std::string text;
    while (fgets(buffer, sizeof(buffer), pipe) != nullptr)
      text += buffer;
    const int          status = pclose(pipe);
    std::istringstream lines(text);
    std::string        line;
    while (std::getline(lines, line))
      out.push_back(line);
    return status;
  }

  // The pieces of a .pvtu record (their Source attributes).
  std::vector<std::string>
  pieces(const std::string &filename)
  {
    std::ifstream            in(filename);
    std::string              line;
    std::vector<std::string> result;
    while (std::getline(in, line))
      {
        const auto p = line.find("<Piece Source=\"");
        if (p != std::string::npos)
          {
            const auto start = p + 15;
            result.push_back(line.substr(start, line.find('"', start) - start));
          }
      }
    return result;
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  if (root)
    std::filesystem::remove_all("run");
  MPI_Barrier(MPI_COMM_WORLD);
  ParameterHandler     prm;
  mpmcd::Parameters<2> parameters;
  mpmcd_tests::read_scene<2>(scene, prm, parameters, "run");
  mpmcd::Simulator<2> sim(parameters, prm, MPI_COMM_WORLD);
  sim.run_steps(3);
  const auto         n_points = sim.get_particle_handler().n_global_particles();
  const unsigned int local_points =
    sim.get_particle_handler().n_locally_owned_particles();
  const unsigned int min_local =
    Utilities::MPI::min(local_points, MPI_COMM_WORLD);
  const mpmcd::Statistics &stats = sim.get_statistics();
  const unsigned int       last  = stats.n_rows() - 1;
  const double             mass  = stats.get("body_0_mass", last);
  const double             px    = mass * stats.get("body_0_vx", last);
  const double             py    = mass * stats.get("body_0_vy", last);
  MPI_Barrier(MPI_COMM_WORLD);

  if (root)
    {
      mpmcd_tests::check("every rank owns material points", min_local > 0);

      // The checker, with the number of points from the particle handler.
      const std::string        repository = SOURCE_DIR "/../..";
      std::vector<std::string> lines;
      const int                status =
        run("/usr/bin/python3 " + repository +
              "/tests/python/check_vtk_output.py run --particles " +
              std::to_string(n_points) +
              " --particle-arrays body_id,velocity,stress,von_mises,J"
              " --grid-arrays body_id,mass,velocity,contact_force"
              " --outline-bodies 1 2>&1",
            lines);
      for (const auto &line : lines)
        deallog << "check_vtk_output: " << line << std::endl;
      mpmcd_tests::check("check_vtk_output.py exits with 0", status == 0);

      // One piece per rank in every record of the last output.
      bool pieces_ok = true;
      for (const std::string name : {"particles", "grid"})
        {
          const auto p = pieces("run/" + name + "-00003.pvtu");
          pieces_ok    = pieces_ok && p.size() == n_ranks;
          for (const auto &source : p)
            pieces_ok = pieces_ok && std::filesystem::exists("run/" + source);
        }
      mpmcd_tests::check("the last .pvtu records have one piece per rank",
                         pieces_ok);

      // Totals of the last datasets against the statistics.
      {
        std::ofstream out("sums.py");
        out << sums_script;
      }
      std::vector<std::string> sums;
      const int sums_status = run("/usr/bin/python3 sums.py run 2>&1", sums);
      bool      totals_ok   = sums_status == 0 && sums.size() == 2;
      for (const auto &line : sums)
        {
          std::istringstream in(line);
          std::string        name;
          double             m = 0, mx = 0, my = 0;
          unsigned long      n = 0;
          in >> name >> m >> mx >> my >> n;
          std::cout << line << " (statistics: " << mass << ' ' << px << ' '
                    << py << ' ' << n_points << ")" << std::endl;
          const double p = std::sqrt(px * px + py * py);
          totals_ok =
            totals_ok && !in.fail() && std::abs(m - mass) < 1e-6 * mass &&
            std::abs(mx - px) < 1e-6 * p && std::abs(my - py) < 1e-6 * p &&
            (name != "particles:" || n == n_points);
        }
      mpmcd_tests::check("particle and grid files: total mass and momentum = "
                         "the body's (1e-6)",
                         totals_ok);
    }
}
