// The parameters of a scene without a simulator: a .prm text read by
// read_parameters() lands in the struct of its subsection (Time, Grid,
// Solver, Contact, Bodies, Walls) with every option parsed into its
// enum once; a --set override replaces the file's value; the defaults of
// unset entries are those declared; an option outside its pattern and a
// rule that a pattern cannot express are refused with a message naming the
// parameter; and the parameters written back (print_parameters) read in
// again give the same values.

#include <mpmcd/base/utilities.h>
#include <mpmcd/scene/parameters.h>

#include <deal.II/base/logstream.h>
#include <deal.II/base/mpi.h>

#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

using namespace dealii;

namespace
{
  const std::string scene = R"(
subsection Time
  set End time  = 3e-4
  set Time step = 1e-6
end
subsection Grid
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 2.4e-3, 1.8e-3
  set Shape functions = gimp
end
subsection Solver
  set Tangent update = when needed
end
subsection Contact
  set Gap rule             = inelastic
  set Compliance           = all candidates
  set Friction coefficient = 0.3
end
subsection Walls
  set Names = bottom, top
  subsection bottom
    set Point  = 0, 0
    set Normal = 0, 1
  end
  subsection top
    set Point         = 0, 1.8e-3
    set Normal        = 0, -1
    set Velocity      = 0, -5
  end
end
subsection Bodies
  set Number of bodies = 1
  subsection Body 0
    set Shape    = disk
    set Center   = 6e-4, 6e-4
    set Radius   = 5e-4
    set Density  = 990
    set Material = linear elastic
  end
end
)";

  void
  check(const std::string &what, const bool condition)
  {
    deallog << what << ": " << (condition ? "OK" : "FAILED") << std::endl;
  }

  // Read @p text with @p overrides; the error message if it is refused.
  std::string
  read(const std::string                                      &text,
       const std::vector<std::pair<std::string, std::string>> &overrides,
       mpmcd::Parameters<2>                                   &parameters)
  {
    {
      std::ofstream out("scene.prm");
      out << text;
    }
    try
      {
        ParameterHandler prm;
        mpmcd::read_parameters<2>("scene.prm", overrides, prm, parameters);
        std::ofstream out("written.prm");
        prm.print_parameters(out, ParameterHandler::PRM);
      }
    catch (const std::exception &e)
      {
        return mpmcd::error_message(e);
      }
    return "";
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ofstream                    log("output");
  deallog.attach(log, false);
  deallog.depth_console(0);
  deallog << std::setprecision(6);

  mpmcd::Parameters<2> p;
  const std::string    error = read(scene, {{"Time/Time step", "2e-6"}}, p);
  if (!error.empty())
    deallog << "error: " << error << std::endl;
  check("the scene is read", error.empty());
  check("Time: end time from the file, step from --set",
        p.time.end_time == 3e-4 && p.time.time_step == 2e-6);
  check("Grid: cell size, corners and shape functions",
        p.grid.cell_size == 5e-5 && p.grid.upper[0] == 2.4e-3 &&
          p.grid.upper[1] == 1.8e-3 &&
          p.grid.shape_functions == mpmcd::ShapeFunctions::gimp);
  check("Solver: the tangent update parsed once into its enum",
        p.solver.tangent_update == mpmcd::TangentUpdate::when_needed);
  check("Contact: gap rule, compliance and friction",
        p.contact.gap_rule == mpmcd::GapRule::inelastic &&
          p.contact.compliance == mpmcd::ComplianceColumns::all_candidates &&
          p.contact.body_friction == 0.3);
  check("Contact: unset entries keep their declared defaults",
        p.contact.gap_patch == 0.5 &&
          p.contact.outline_motion == mpmcd::OutlineMotion::nodes);
  check("Walls: two, in the order named, velocity-controlled, the top one "
        "moving",
        p.walls.size() == 2 && p.walls[0].name == "bottom" &&
          p.walls[1].name == "top" &&
          p.walls[0].control == mpmcd::WallControl::velocity &&
          p.walls[1].control == mpmcd::WallControl::velocity &&
          p.walls[1].velocity[1] == -5 && p.walls[1].normal[1] == -1);
  check("Bodies: one disk of its radius and density",
        p.bodies.size() == 1 && p.bodies[0].radius == 5e-4 &&
          p.bodies[0].density == 990 && p.bodies[0].material != nullptr);

  // What was written reads back to the same values.
  {
    std::ifstream     in("written.prm");
    std::stringstream written;
    written << in.rdbuf();
    mpmcd::Parameters<2> q;
    const std::string    again = read(written.str(), {}, q);
    check("parameters.prm read back: the same values",
          again.empty() && q.time.time_step == p.time.time_step &&
            q.grid.shape_functions == p.grid.shape_functions &&
            q.solver.tangent_update == p.solver.tangent_update &&
            q.contact.gap_rule == p.contact.gap_rule && q.walls.size() == 2 &&
            q.walls[1].velocity[1] == -5 &&
            q.bodies[0].radius == p.bodies[0].radius);
  }

  // Refusals name the parameter.
  {
    mpmcd::Parameters<2> q;
    const std::string    bad_option =
      read(scene, {{"Solver/Tangent update", "sometimes"}}, q);
    deallog << "unknown option: " << bad_option << std::endl;
    check("an option outside its pattern is refused, naming it",
          bad_option.find("Tangent update") != std::string::npos);
    const std::string bad_rule = read(scene, {{"Grid/Cell size", "-1"}}, q);
    deallog << "negative cell size: " << bad_rule << std::endl;
    check("a negative cell size is refused, naming it",
          bad_rule.find("Cell size") != std::string::npos);
  }
  deallog.detach();
}
