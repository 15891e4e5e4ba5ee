// Stability at the extremes: a matrix of short runs of two disks pressed
// together (R = 4 h, touching at the start, approaching at v each, a floor
// one cell below them), varied one axis at a time around E = 10 MPa,
// nu = 0.3, dt = h/c, v = 0.01 c, mu = 0.3 (c = sqrt(E/rho), plane strain):
// Young's modulus from 1e3 to 1e11 Pa at a fixed dt and v; Poisson's
// ratio 0 to 0.499 for the linear and the neo-Hookean law; time steps from
// 1e-3 to 1e4 h/c, fixed (10 steps) and adaptive (starting there, to
// t = 100 h/c); mu = 0 and 10 in an oblique
// contact; approach speeds up to c from a gap of two cells; bodies of one
// material point; a body that reaches the grid's edge.
// Each case either completes sanely (every value finite; no
// interpenetration: after every step no outline marker of one disk lies
// more than h/2 inside the other, the known resolution error of nodal
// contact being about 0.1-0.25 h, and no point more than h/2 below the
// floor; kinetic plus strain energy at most 'Time/Energy growth limit' of
// the energy exchanged above the initial energy plus the work done, column
// energy_excess) or stops with a message that names the parameter to
// change. Never a crash or a hang.
// The outcome of each case is part of the output: the stable region found.

#include <regex>

#include "../compaction/compaction_common.h"

namespace
{
  constexpr double h = 5e-5, R = 4 * h, rho = 990;

  struct Case
  {
    std::string name;
    double      E           = 1e7;
    double      nu          = 0.3;
    std::string material    = "linear elastic";
    double      dt_over_hc  = 1;
    double      dt          = 0; // if > 0: the step in seconds
    double      v_over_c    = 0.01;
    double      v           = 0; // if > 0: the speed in m/s
    double      mu          = 0.3;
    double      gap         = 0; // between the disks, in cells
    double      offset      = 0; // of disk 1 upwards, in radii
    double      radius      = R; // of each disk
    unsigned    points      = 2; // per cell and direction
    bool        adaptive    = false;
    bool        to_the_edge = false; // disk 1 moves away, out of the grid
    unsigned    n_steps     = 10;
  };

  std::string
  number(const double x)
  {
    return mpmcd::format_number(x);
  }

  std::string
  scene(const Case &c, double &dt_out, double &v_out)
  {
    const double wave         = std::sqrt(c.E / rho);
    const double dt           = c.dt > 0 ? c.dt : c.dt_over_hc * h / wave;
    const double v            = c.v > 0 ? c.v : c.v_over_c * wave;
    dt_out                    = dt;
    v_out                     = v;
    const double      y       = 8 * h;
    const double      x0      = 12 * h - c.radius - 0.5 * c.gap * h;
    const double      x1      = 12 * h + c.radius + 0.5 * c.gap * h;
    const double      y1      = y + c.offset * c.radius;
    const double      floor_y = y - c.radius - h;
    const std::string body_common =
      "    set Density = " + number(rho) + "\n" +
      "    set Points per cell = " + std::to_string(c.points) + "\n" +
      "    set Material = " + c.material + "\n" + "    subsection " +
      (c.material == "neo-Hookean" ? std::string("Neo-Hookean") :
                                     std::string("Linear elastic")) +
      "\n"
      "      set Young's modulus = " +
      number(c.E) +
      "\n"
      "      set Poisson's ratio = " +
      number(c.nu) +
      "\n"
      "      set Plane = strain\n"
      "    end\n";
    return "subsection Time\n"
           "  set End time = " +
           number((c.adaptive ? 100 * h / wave : c.n_steps * dt) * (1 + 1e-9)) +
           "\n"
           "  set Time step = " +
           number(dt) + "\n" +
           "  set Adaptive = " + (c.adaptive ? "true" : "false") +
           "\n"
           "  set Minimum time step = " +
           number(std::min(dt, 1e-3 * h / wave)) +
           "\n"
           "end\n"
           "subsection Grid\n"
           "  set Cell size = " +
           number(h) +
           "\n"
           "  set Lower corner = 0, 0\n"
           "  set Upper corner = " +
           number(c.to_the_edge ? x1 + c.radius + 1.5 * h : 24 * h) + ", " +
           number(16 * h) +
           "\n"
           "  set Shape functions = gimp\n"
           "end\n"
           "subsection Output\n"
           "  set Interval = 0\n"
           "end\n"
           "subsection Solver\n"
           "  set Max Newton iterations = 30\n"
           "end\n"
           "subsection Contact\n"
           "  set Friction coefficient = " +
           number(c.mu) +
           "\n"
           "  set Max sweeps = 10000\n"
           "end\n"
           "subsection Bodies\n"
           "  set Number of bodies = 2\n"
           "  subsection Body 0\n"
           "    set Center = " +
           number(x0) + ", " + number(y) +
           "\n"
           "    set Radius = " +
           number(c.radius) +
           "\n"
           "    set Velocity = " +
           number(c.to_the_edge ? 0. : v) + ", " + number(-0.5 * v) + "\n" +
           body_common +
           "  end\n"
           "  subsection Body 1\n"
           "    set Center = " +
           number(x1) + ", " + number(y1) +
           "\n"
           "    set Radius = " +
           number(c.radius) +
           "\n"
           "    set Velocity = " +
           number(c.to_the_edge ? v : -v) + ", " + number(-0.5 * v) + "\n" +
           body_common +
           "  end\n"
           "end\n"
           "subsection Walls\n"
           "  set Names = floor\n"
           "  subsection floor\n"
           "    set Point = 0, " +
           number(floor_y) +
           "\n"
           "    set Normal = 0, 1\n"
           "    set Friction coefficient = " +
           number(c.mu) +
           "\n"
           "  end\n"
           "end\n";
  }

  /** The parameters a message tells the user to change ('A/B'). */
  std::string
  named_parameters(const std::string &message)
  {
    // 'Section/Parameter': a quote that closes is not followed by a letter
    // (as the one of "Young's modulus" is).
    static const std::regex quoted(
      "'([A-Z][A-Za-z ]*/[A-Za-z0-9' /]+?)'(?![A-Za-z])");
    std::string names;
    for (std::sregex_iterator it(message.begin(), message.end(), quoted), end;
         it != end;
         ++it)
      if (names.find((*it)[1].str()) == std::string::npos)
        names += (names.empty() ? "'" : ", '") + (*it)[1].str() + "'";
    return names;
  }

  void
  run_case(const Case &c, const unsigned int index, std::ostream &table)
  {
    double            dt = 0, v = 0;
    const std::string text = scene(c, dt, v);
    // Each case's scene stays in the run directory, to be run by hand.
    {
      std::ofstream out("case-" + std::to_string(index) + ".prm");
      out << text;
    }
    ParameterHandler     prm;
    mpmcd::Parameters<2> parameters;
    std::string          outcome, message;
    bool                 sane   = true;
    double               excess = 0, marker_depth = 0, floor_depth = 0;
    const double         wave = std::sqrt(c.E / rho);
    try
      {
        mpmcd_tests::read_scene(text, prm, parameters);
        mpmcd::Simulator<2> simulator(parameters, prm, MPI_COMM_WORLD);
        // Step by step, to measure the outlines' overlap after each step.
        const double end = parameters.time.end_time * (1 - 1e-12);
        for (unsigned int n = 0; n < 1000; ++n)
          {
            simulator.run_steps(1);
            marker_depth =
              std::max(marker_depth, mpmcd_tests::deepest_marker(simulator, 2));
            const mpmcd::Statistics &s = simulator.get_statistics();
            if (s.get("time", s.n_rows() - 1) >= end)
              break;
          }
        const mpmcd::Statistics &s = simulator.get_statistics();
        for (unsigned int r = 0; r < s.n_rows(); ++r)
          {
            for (const auto &name : s.column_names())
              sane = sane && std::isfinite(s.get(name, r));
            excess = std::max(excess, s.get("energy_excess", r));
            floor_depth =
              std::max(floor_depth, -s.get("wall_floor_min_distance", r));
          }
        const bool finite  = sane;
        const bool apart   = marker_depth <= 0.5 * h && floor_depth <= 0.5 * h;
        const bool bounded = excess <= parameters.time.energy_growth_limit;
        sane               = finite && apart && bounded;
        outcome            = std::string("completed: finite ") +
                  (finite ? "OK" : "FAILED") + ", no interpenetration " +
                  (apart ? "OK" : "FAILED") + ", energy bounded " +
                  (bounded ? "OK" : "FAILED");
      }
    catch (const dealii::ExceptionBase &e)
      {
        message                 = mpmcd::error_message(e);
        const std::string names = named_parameters(message);
        outcome                 = "stopped: " + std::string(names.empty() ?
                                              "names no parameter: FAILED" :
                                              "names " + names);
        sane                    = !names.empty();
      }
    catch (const std::exception &e)
      {
        outcome = std::string("crashed: FAILED (") + e.what() + ")";
        sane    = false;
      }
    deallog << c.name << ": " << outcome << std::endl;
    std::cerr << c.name << ": " << outcome << "  [dt/(h/c) " << dt / (h / wave)
              << ", v/c " << v / wave << ", energy excess " << excess
              << ", deepest marker/h " << marker_depth / h << ", floor depth/h "
              << floor_depth / h << "] " << message.substr(0, 160) << std::endl;
    table << "| " << c.name << " | " << number(dt / (h / wave)) << " | "
          << number(v / wave) << " | "
          << (message.empty() ? (sane ? "sane" : "NOT SANE") : "stops") << " | "
          << (message.empty() ?
                "energy excess " + number(excess) + ", deepest marker " +
                  number(marker_depth / h) + " h" :
                message.substr(0, message.find(". ") + 1) + " *" +
                  named_parameters(message) + "*")
          << " |\n";
  }
} // namespace

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                         log;

  std::vector<Case> cases;
  for (const double E : {1e3, 1e5, 1e7, 1e9, 1e11})
    {
      Case c;
      c.name = "E = " + number(E) + " Pa, dt = 0.5 us, v = 1 m/s";
      c.E    = E;
      c.dt   = 5e-7;
      c.v    = 1;
      cases.push_back(c);
    }
  for (const std::string material : {"linear elastic", "neo-Hookean"})
    for (const double nu : {0., 0.3, 0.49, 0.499})
      {
        Case c;
        c.name     = material + ", nu = " + number(nu);
        c.material = material;
        c.nu       = nu;
        cases.push_back(c);
      }
  for (const bool adaptive : {false, true})
    for (const double f : {1e-3, 1e-2, 1e-1, 1e1, 1e2, 1e3, 1e4})
      {
        Case c;
        c.name = "dt = " + number(f) + " h/c" + (adaptive ? ", adaptive" : "");
        c.dt_over_hc = f;
        c.adaptive   = adaptive;
        cases.push_back(c);
      }
  for (const double mu : {0., 10.})
    {
      Case c;
      c.name     = "mu = " + number(mu) + ", oblique (offset R/2)";
      c.mu       = mu;
      c.offset   = 0.5;
      c.v_over_c = 0.1;
      cases.push_back(c);
    }
  for (const double s : {0.01, 0.1, 1.})
    {
      Case c;
      c.name       = "approach at v = " + number(s) + " c from 2 cells";
      c.v_over_c   = s;
      c.gap        = 2;
      c.dt_over_hc = 0.1;
      c.n_steps = static_cast<unsigned int>(std::ceil(2 / (2 * s * 0.1))) + 5;
      c.n_steps = std::min(c.n_steps, 110u);
      cases.push_back(c);
    }
  {
    Case c;
    c.name     = "one material point per body, v = 0.1 c";
    c.radius   = 0.3 * h;
    c.points   = 1;
    c.gap      = 0.4;
    c.v_over_c = 0.1;
    c.n_steps  = 20;
    cases.push_back(c);
  }
  {
    Case c;
    c.name        = "a body reaching the grid's edge";
    c.to_the_edge = true;
    c.v_over_c    = 0.1;
    c.n_steps     = 40;
    cases.push_back(c);
  }

  std::ofstream table("stability_table.md");
  table << "| case | dt / (h/c) | v / c | outcome | measured or message |\n"
        << "|---|---|---|---|---|\n";
  for (unsigned int i = 0; i < cases.size(); ++i)
    run_case(cases[i], i, table);
}
