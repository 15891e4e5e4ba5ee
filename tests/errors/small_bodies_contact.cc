// Two disks smaller than a cell (radius 0.3 cells, one material point each)
// whose centres lie on a row of cell centres, so that the grid lines
// through the nodes they share miss both outlines, collide and bounce
// back, with either shape function (before, they passed through each other
// with no contact candidate). On a grid line they collide as before.

#include "error_test.h"

using namespace dealii;
using namespace error_test;

namespace
{
  const std::string scene = R"(
subsection Time
  set End time  = 5e-5
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 1e-4
  set Lower corner = 0, 0
  set Upper corner = 1.6e-3, 1.2e-3
end
subsection Bodies
  set Number of bodies = 2
  subsection Body 0
    set Shape    = disk
    set Center   = 6.5e-4, 6.5e-4
    set Radius   = 3e-5
    set Velocity = 5, 0
    set Points per cell = 1
  end
  subsection Body 1
    set Shape    = disk
    set Center   = 9.5e-4, 6.5e-4
    set Radius   = 3e-5
    set Velocity = -5, 0
    set Points per cell = 1
  end
end
subsection Output
  set Directory = out
  set Interval  = 0
  set Progress  = false
  set Timer summary = false
end
)";

  /** The column @p name of every row of the statistics @p csv. */
  std::vector<double>
  column(const std::string &csv, const std::string &name)
  {
    const auto               rows = lines(csv);
    std::vector<double>      values;
    std::vector<std::string> header;
    if (rows.empty())
      return values;
    std::istringstream h(rows[0]);
    for (std::string s; std::getline(h, s, ',');)
      header.push_back(s);
    const auto at = std::find(header.begin(), header.end(), name);
    if (at == header.end())
      return values;
    const auto k = at - header.begin();
    for (unsigned int r = 1; r < rows.size(); ++r)
      {
        std::istringstream in(rows[r]);
        std::string        s;
        for (long i = 0; i <= k; ++i)
          std::getline(in, s, ',');
        values.push_back(std::atof(s.c_str()));
      }
    return values;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  write_file("small.prm", scene);
  for (const std::string row : {"6.5e-4", "6e-4"})
    for (const std::string shape : {"linear", "gimp"})
      {
        deallog << "centres at y = " << row
                << (row == "6e-4" ? " (a grid line)" : " (cell centres)")
                << ", " << shape << std::endl;
        std::filesystem::remove_all("out");
        const Result r =
          run("small.prm --set 'Grid/Shape functions=" + shape +
              "' --set 'Bodies/Body 0/Center=6.5e-4," + row +
              "' --set 'Bodies/Body 1/Center=9.5e-4," + row + "'");
        mpmcd_tests::check("exit status 0, no error",
                           r.status == 0 && r.err.empty());
        const std::string csv        = read_file("out/statistics.csv");
        const auto        candidates = column(csv, "contact_candidates");
        const auto        x0         = column(csv, "body_0_cx");
        const auto        x1         = column(csv, "body_1_cx");
        const auto        v0         = column(csv, "body_0_vx");
        const auto        v1         = column(csv, "body_1_vx");
        mpmcd_tests::check("51 rows", x0.size() == 51 && v1.size() == 51);
        mpmcd_tests::check("contact candidates found",
                           !candidates.empty() &&
                             *std::max_element(candidates.begin(),
                                               candidates.end()) > 0);
        // Touching at a distance of 0.6 cells; nodal contact lets them
        // come a little closer, never past each other.
        double closest = 1;
        for (unsigned int i = 0; i < x0.size(); ++i)
          closest = std::min(closest, x1[i] - x0[i]);
        mpmcd_tests::check("the centres stay more than 0.1 cells apart",
                           closest > 1e-5);
        mpmcd_tests::check("both bounce back (velocities reversed)",
                           !v0.empty() && v0.back() < 0 && v1.back() > 0);
      }
}
