// The short compaction shared by the tests of this folder: five soft
// neo-Hookean disks (radii 0.45-0.5 mm, E = 10 MPa, nu = 0.45, plane stress,
// rho = 990, no gravity) stacked by hand in a box 2 mm wide (packing
// fraction 0.67), read from a packing file, and compressed by the top wall
// at 5 m/s for 140 us (dt = 1 us, h = 1e-4 m = R/5, GIMP) to a vertical
// strain of 0.3. Checked: no step fails, the packing fraction rises with
// the strain at every step, no outline marker of a body lies deeper than
// h/4 inside another body (the outlines overlap by a resolution error that
// falls with h: overlap_convergence), the solid volume stays within 10% of
// the start and the mass is exact.

#ifndef mpmcd_tests_compaction_common_h
#define mpmcd_tests_compaction_common_h

#include <mpmcd/geometry/overlap.h>

#include <sstream>

#include "../tests.h"

namespace mpmcd_tests
{
  /**
   * What a short compaction measured.
   */
  struct CompactionResult
  {
    /** Largest overlap_area over the run (fraction of the box area). */
    double max_overlap;
    /** Deepest outline marker of a body inside another's outline at the end
     * [m]. */
    double max_depth;
  };

  /**
   * The depth of the deepest marker of one body's outline inside another
   * body's outline: its distance to that outline.
   */
  inline double
  deepest_marker(const mpmcd::Simulator<2> &sim, const unsigned int n_bodies)
  {
    double depth = 0;
    for (unsigned int a = 0; a < n_bodies; ++a)
      for (unsigned int b = 0; b < n_bodies; ++b)
        {
          if (a == b)
            continue;
          const auto &pa = sim.get_outline(a).markers();
          const auto &pb = sim.get_outline(b).markers();
          for (const auto &x : pa)
            if (mpmcd::point_in_polygon(x, pb))
              {
                double d = std::numeric_limits<double>::max();
                for (unsigned int k = 0; k < pb.size(); ++k)
                  {
                    const Point<2>    &p = pb[k], &q = pb[(k + 1) % pb.size()];
                    const Tensor<1, 2> e = q - p;
                    const double       t = std::clamp(
                      (x - p) * e / std::max(e.norm_square(), 1e-300), 0., 1.);
                    d = std::min(d, x.distance(p + t * e));
                  }
                depth = std::max(depth, d);
              }
        }
    return depth;
  }

  /**
   * Run the five-disk compaction with friction coefficient @p mu (grains
   * and walls) at cell size @p h, the outlines moved by
   * @p outline_motion ('Contact/Outline motion'), check what holds at any
   * resolution, and return the overlap measures.
   */
  inline CompactionResult
  run_short_compaction(const double       mu,
                       const double       h              = 1e-4,
                       const std::string &outline_motion = "points")
  {
    if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      {
        std::ofstream out("five-disks.txt");
        out << "# x y r [m]: five disks in a box 2 mm wide\n"
               "0.5e-3  0.5e-3  0.5e-3\n"
               "1.5e-3  0.48e-3 0.48e-3\n"
               "1.0e-3  1.38e-3 0.5e-3\n"
               "0.45e-3 2.2e-3  0.45e-3\n"
               "1.53e-3 2.22e-3 0.46e-3\n";
      }
    const std::string mu_s  = std::to_string(mu);
    const std::string scene = R"(
subsection Time
  set End time  = 1.4e-4
  set Time step = 1e-6
end
subsection Grid
  set Cell size       = )" + std::to_string(h) +
                              R"(
  set Lower corner    = -3e-4, -3e-4
  set Upper corner    = 2.3e-3, 3.1e-3
  set Shape functions = gimp
end
subsection Solver
  set Displacement tolerance = 1e-3
  set Energy tolerance       = 1e-6
end
subsection Contact
  set Outline motion       = )" +
                              outline_motion + R"(
  set Tolerance            = 1e-6
  set Max sweeps           = 100000
  set Friction coefficient = )" +
                              mu_s + R"(
end
subsection Walls
  set Names = left, right, bottom, top
  subsection left
    set Point  = 0, 0
    set Normal = 1, 0
    set Friction coefficient = )" +
                              mu_s + R"(
  end
  subsection right
    set Point  = 2e-3, 0
    set Normal = -1, 0
    set Friction coefficient = )" +
                              mu_s + R"(
  end
  subsection bottom
    set Point  = 0, 0
    set Normal = 0, 1
    set Friction coefficient = )" +
                              mu_s + R"(
  end
  subsection top
    set Point    = 0, 2.9e-3
    set Normal   = 0, -1
    set Velocity = 0, -5
    set Friction coefficient = )" +
                              mu_s + R"(
  end
end
subsection Box
  set Walls = left, right, bottom, top
end
subsection Bodies
  set Number of bodies = 0
end
subsection Packing
  set Source   = file
  set File     = five-disks.txt
  set Top wall = top
  subsection Grains
    set Material = neo-Hookean
    subsection Neo-Hookean
      set Young's modulus = 1e7
      set Poisson's ratio = 0.45
      set Plane           = stress
    end
  end
end
subsection Output
  set Interval = 0
end
)";
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    read_scene<2>(scene, prm, parameters);
    mpmcd::Simulator<2> sim(parameters, prm, MPI_COMM_WORLD);
    sim.run();
    const mpmcd::Statistics &s = sim.get_statistics();
    const unsigned int       n = s.n_rows();

    const auto total_mass = [&s](const unsigned int r) {
      double m = 0;
      for (const auto &name : s.column_names())
        if (name.rfind("body_", 0) == 0 && name.size() > 5 &&
            name.substr(name.size() - 5) == "_mass")
          m += s.get(name, r);
      return m;
    };
    double       max_mass_change = 0;
    bool         monotone        = true;
    double       max_overlap = 0, max_volume_change = 0;
    unsigned int max_newton = 0, max_coordination_row = 0;
    for (unsigned int r = 0; r < n; ++r)
      {
        if (r > 0)
          monotone =
            monotone &&
            (s.get("packing_fraction", r) > s.get("packing_fraction", r - 1) &&
             s.get("vertical_strain", r) > s.get("vertical_strain", r - 1));
        max_mass_change = std::max(max_mass_change,
                                   std::abs(total_mass(r) / total_mass(0) - 1));
        max_overlap     = std::max(max_overlap, s.get("overlap_area", r));
        max_volume_change =
          std::max(max_volume_change,
                   std::abs(std::log(s.get("solid_volume", r) /
                                     s.get("solid_volume", 0))));
        max_newton =
          std::max(max_newton,
                   static_cast<unsigned int>(s.get("newton_iterations", r)));
        if (s.get("coordination", r) >
            s.get("coordination", max_coordination_row))
          max_coordination_row = r;
      }
    const double eps = s.get("vertical_strain", n - 1);
    std::cerr << "mu = " << mu << ": phi " << s.get("packing_fraction", 0)
              << " -> " << s.get("packing_fraction", n - 1) << " at eps " << eps
              << ", ln(Vs/Vs0) "
              << std::log(s.get("solid_volume", n - 1) /
                          s.get("solid_volume", 0))
              << ", max overlap " << max_overlap << ", Newton max "
              << max_newton << ", coordination max "
              << s.get("coordination", max_coordination_row) << std::endl;

    const double depth = deepest_marker(sim, 5);
    std::cerr << "deepest marker inside another body: " << depth / h << " h"
              << std::endl;
    std::ostringstream what;
    what << "mu = " << mu << ", h = " << h << ", outlines moved by "
         << outline_motion;
    deallog << what.str() << std::endl;
    deallog << "steps = " << n - 1 << std::endl;
    deallog << "final vertical strain = " << std::setprecision(2) << eps
            << std::endl;
    check("final vertical strain above 0.25", eps > 0.25);
    check("packing fraction and strain rise at every step", monotone);
    check("no body passes into another: no outline marker deeper than h/4 "
          "inside another body at the end",
          depth < 0.25 * h);
    check("solid volume within 10% of its start", max_volume_change < 0.1);
    check("total mass exact (1e-12)",
          total_mass(0) > 0 && max_mass_change < 1e-12);
    check("Newton converges within 10 iterations", max_newton <= 10);
    return {max_overlap, depth};
  }
} // namespace mpmcd_tests

#endif
