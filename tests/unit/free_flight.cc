// A free body moves rigidly:
//  * in uniform motion without forces, every step keeps each point's
//    velocity, moves it by v t, and leaves no stress, no strain energy and
//    the momentum and kinetic energy unchanged;
//  * falling under gravity, the body has v = v0 + g t and
//    x = x0 + v0 t + g t^2 / 2 after every step (the trapezoidal rule is
//    exact for a constant force), still without stress;
// with linear and with uGIMP shape functions.

#include <mpmcd/body/point_properties.h>
#include <mpmcd/scene/parameters.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../tests.h"

using namespace dealii;

namespace
{
  constexpr int dim = 2;
  using P           = mpmcd::PointProperty<dim>;

  const char *scene = R"(
subsection Time
  set Time step = 1e-7
end
subsection Grid
  set Shape functions = SHAPE
  set Cell size    = 5e-5
  set Lower corner = 0, 0
  set Upper corner = 2e-3, 2e-3
end
subsection Bodies
  subsection Body 0
    set Shape    = disk
    set Center   = 1.02e-3, 0.97e-3
    set Radius   = 5e-4
    set Velocity = 0.3, -0.2
    subsection Linear elastic
      set Young's modulus = 1e7
    end
  end
end
subsection Output
  set Interval = 0
end
)";

  // The scene with the shape functions @p name.
  std::string
  with_shape_functions(const std::string &name)
  {
    std::string text(scene);
    text.replace(text.find("SHAPE"), 5, name);
    return text;
  }

  // Largest deviations of the points from the rigid motion x0 + v0 t +
  // g t^2 / 2, and the largest stress.
  struct RigidDeviation
  {
    double velocity = 0, position = 0, stress = 0;
  };

  RigidDeviation
  deviation(const mpmcd::Simulator<dim>                       &sim,
            const std::map<types::particle_index, Point<dim>> &x0,
            const Tensor<1, dim>                              &v0,
            const Tensor<1, dim>                              &g,
            const double                                       t)
  {
    RigidDeviation r;
    for (const auto &particle : sim.get_particle_handler())
      {
        const auto     props = particle.get_properties();
        Tensor<1, dim> v;
        for (unsigned int d = 0; d < dim; ++d)
          v[d] = props[P::velocity + d];
        r.velocity = std::max(r.velocity, (v - (v0 + g * t)).norm());
        const Point<dim> expected =
          x0.at(particle.get_id()) + v0 * t + 0.5 * g * t * t;
        r.position =
          std::max(r.position, particle.get_location().distance(expected));
        SymmetricTensor<2, dim> sigma;
        for (unsigned int k = 0;
             k < SymmetricTensor<2, dim>::n_independent_components;
             ++k)
          sigma.access_raw_entry(k) = props[P::stress + k];
        r.stress = std::max(r.stress, sigma.norm());
      }
    return r;
  }

  std::map<types::particle_index, Point<dim>>
  positions(const mpmcd::Simulator<dim> &sim)
  {
    std::map<types::particle_index, Point<dim>> x;
    for (const auto &particle : sim.get_particle_handler())
      x[particle.get_id()] = particle.get_location();
    return x;
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  const double         E = 1e7, h = 5e-5, dt = 1e-7;
  const unsigned int   n_steps = 5;
  const Tensor<1, dim> v0({0.3, -0.2});

  for (const std::string shape_functions : {"linear", "gimp"})
    {
      // Uniform motion of disks at a few positions and velocities (whether the
      // predictor's residual is exactly zero or round-off depends on them).
      for (const auto &[centre, v] :
           std::vector<std::pair<std::string, Tensor<1, dim>>>{
             {"1.02e-3, 0.97e-3", v0},
             {"1e-3, 1e-3", v0},
             {"0.93e-3, 1.07e-3", Tensor<1, dim>({-0.05, 0.4})}})
        {
          deallog << shape_functions
                  << " shape functions: uniform motion, no forces, centre "
                  << centre << ", velocity " << v << std::endl;
          ParameterHandler       prm;
          mpmcd::Parameters<dim> parameters;
          std::ostringstream     text;
          text << with_shape_functions(shape_functions)
               << "subsection Bodies\n  subsection Body 0\n"
               << "    set Center = " << centre
               << "\n    set Velocity = " << v[0] << ", " << v[1]
               << "\n  end\nend\n";
          mpmcd_tests::read_scene<dim>(text.str(),
                                       prm,
                                       parameters,
                                       "run_uniform");
          mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
          const auto            x0 = positions(sim);

          bool        ran = true;
          std::string what;
          try
            {
              sim.run_steps(n_steps);
            }
          catch (const std::exception &e)
            {
              ran  = false;
              what = mpmcd::error_message(e);
            }
          std::cout << "run: " << (ran ? "ok" : what.substr(0, 200))
                    << std::endl;
          mpmcd_tests::check("5 steps run (Newton converges)", ran);

          const mpmcd::Statistics &stats    = sim.get_statistics();
          const unsigned int       rows     = stats.n_rows();
          const bool               steps_ok = ran && rows == n_steps + 1;
          const double             scale    = E * v.norm() * dt / h;
          double                   momentum = 0, kinetic = 0, strain = 0;
          for (unsigned int row = 1; steps_ok && row < rows; ++row)
            {
              for (const std::string c : {"body_0_vx", "body_0_vy"})
                momentum =
                  std::max(momentum,
                           std::abs(stats.get(c, row) - stats.get(c, 0)) /
                             v.norm());
              kinetic = std::max(kinetic,
                                 std::abs(stats.get("kinetic_energy", row) /
                                            stats.get("kinetic_energy", 0) -
                                          1));
              strain  = std::max(strain,
                                stats.get("strain_energy", row) /
                                  stats.get("kinetic_energy", 0));
            }
          const RigidDeviation dev = deviation(
            sim, x0, v, Tensor<1, dim>(), steps_ok ? n_steps * dt : 0);
          std::cout << "momentum " << momentum << ", kinetic energy " << kinetic
                    << ", strain energy / kinetic " << strain << ", velocity "
                    << dev.velocity / v.norm() << ", position "
                    << dev.position / (v.norm() * n_steps * dt) << ", stress "
                    << dev.stress / scale << std::endl;
          mpmcd_tests::check("momentum unchanged (1e-12 relative)",
                             steps_ok && momentum < 1e-12);
          mpmcd_tests::check("kinetic energy unchanged (1e-12 relative)",
                             steps_ok && kinetic < 1e-12);
          mpmcd_tests::check("strain energy = 0 (1e-12 of the kinetic energy)",
                             steps_ok && strain < 1e-12);
          mpmcd_tests::check("every point has v = v0 (1e-12 |v0|)",
                             steps_ok && dev.velocity < 1e-12 * v.norm());
          mpmcd_tests::check("every point moved by v0 t (1e-9 |v0| t)",
                             steps_ok &&
                               dev.position < 1e-9 * v.norm() * n_steps * dt);
          mpmcd_tests::check("stress = 0 at every point (1e-9 E |v0| dt / h)",
                             steps_ok && dev.stress < 1e-9 * scale);
        }

      {
        deallog << shape_functions << " shape functions: free fall"
                << std::endl;
        ParameterHandler       prm;
        mpmcd::Parameters<dim> parameters;
        mpmcd_tests::read_scene<dim>(with_shape_functions(shape_functions) +
                                       "subsection Physics\n"
                                       "  set Gravity = 0, -9.81\n"
                                       "end\n",
                                     prm,
                                     parameters,
                                     "run_fall");
        const Tensor<1, dim>  g = parameters.physics.gravity;
        mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
        const auto            x0 = positions(sim);
        sim.run_steps(1);
        const mpmcd::Statistics &stats = sim.get_statistics();
        const double             y0    = stats.get("body_0_cy", 0);
        const double             x0c   = stats.get("body_0_cx", 0);

        // The stress scale of a strain of one step's motion over a cell.
        const double stress_scale = E * v0.norm() * dt / h;
        double       vy = 0, vx = 0, cy = 0, cx = 0, spread = 0, stress = 0;
        for (unsigned int n = 1; n <= n_steps; ++n)
          {
            if (n > 1)
              sim.run_steps(1);
            const double t = stats.get("time", n);
            vy             = std::max(vy,
                          std::abs(stats.get("body_0_vy", n) -
                                   (v0[1] + g[1] * t)) /
                            std::abs(v0[1] + g[1] * t));
            vx =
              std::max(vx, std::abs(stats.get("body_0_vx", n) - v0[0]) / v0[0]);
            const double fall = v0[1] * t + 0.5 * g[1] * t * t;
            cy                = std::max(cy,
                          std::abs(stats.get("body_0_cy", n) - (y0 + fall)) /
                            std::abs(fall));
            cx =
              std::max(cx,
                       std::abs(stats.get("body_0_cx", n) - (x0c + v0[0] * t)) /
                         (v0[0] * t));
            const RigidDeviation dev = deviation(sim, x0, v0, g, t);
            spread = std::max(spread, dev.velocity / v0.norm());
            stress = std::max(stress, dev.stress / stress_scale);
          }
        std::cout << "vy " << vy << ", vx " << vx << ", cy " << cy << ", cx "
                  << cx << ", point velocities " << spread << ", stress "
                  << stress << std::endl;
        mpmcd_tests::check("body_0_vy = v0 - g t (1e-9 relative)", vy < 1e-9);
        mpmcd_tests::check("body_0_vx = v0 (1e-12 relative)", vx < 1e-12);
        mpmcd_tests::check("body_0_cy = y0 + v0 t - g t^2/2 (1e-9 of the fall)",
                           cy < 1e-9);
        mpmcd_tests::check("body_0_cx = x0 + v0 t (1e-9 of the motion)",
                           cx < 1e-9);
        mpmcd_tests::check("every point has v = v0 + g t (1e-9 |v0|)",
                           spread < 1e-9);
        mpmcd_tests::check("stress = 0 at every point (1e-9 E |v0| dt / h)",
                           stress < 1e-9);
      }
    }
}
