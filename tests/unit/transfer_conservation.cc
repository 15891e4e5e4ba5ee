// Conservation of the transfer between material points and the grid and of
// the time step:
//  * the nodal mass of the body's field is the sum of the point masses, the
//    same in every component, positive at every node, and the body's mass
//    never changes;
//  * the end-of-step nodal momentum is the points' momentum after the step;
//  * the points' momentum changes by J + dt/2 (F^n + F^{n+1}), J the
//    impulse of the inelastic impacts at the step's start and F the total
//    force on the body (gravity, the wall's contact forces), to round-off,
//    and the centre of mass moves by dt/2 (v^n + J/M + v^{n+1})
//    (trapezoidal rule) -- for a body falling freely and for one hitting a
//    frictional wall, with linear and with uGIMP shape functions;
//  * the wall force of the statistics is the sum of the contact forces and
//    impulses / dt, and each contact force and impulse lies in the Coulomb
//    cone.
// The same with 'Grid/Minimum node volume' (uGIMP with the nodes that get
// less than 2% of a cell's volume left out and the points' functions
// renormalised over the rest): the balances hold as before, the body has
// fewer nodes, and none of them has less than 2% of a cell's mass.

#include <mpmcd/body/point_properties.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <utility>

#include "../tests.h"

using namespace dealii;

namespace
{
  constexpr int dim = 2;
  using P           = mpmcd::PointProperty<dim>;

  // Sums over all material points (all ranks).
  struct PointSums
  {
    double         mass           = 0;
    double         initial_volume = 0;
    Tensor<1, dim> momentum;
    Tensor<1, dim> first_moment;
  };

  PointSums
  point_sums(const mpmcd::Simulator<dim> &sim)
  {
    std::vector<double> s(2 + 2 * dim, 0.);
    for (const auto &particle : sim.get_particle_handler())
      {
        const auto props = particle.get_properties();
        s[0] += props[P::mass];
        s[1] += props[P::initial_volume];
        for (unsigned int d = 0; d < dim; ++d)
          {
            s[2 + d] += props[P::mass] * props[P::velocity + d];
            s[2 + dim + d] += props[P::mass] * particle.get_location()[d];
          }
      }
    Utilities::MPI::sum(ArrayView<const double>(s.data(), s.size()),
                        MPI_COMM_WORLD,
                        ArrayView<double>(s.data(), s.size()));
    PointSums r;
    r.mass           = s[0];
    r.initial_volume = s[1];
    for (unsigned int d = 0; d < dim; ++d)
      {
        r.momentum[d]     = s[2 + d];
        r.first_moment[d] = s[2 + dim + d];
      }
    return r;
  }

  // The positions of all points (all ranks), by particle id.
  std::map<types::particle_index, Point<dim>>
  all_positions(const mpmcd::Simulator<dim> &sim)
  {
    std::vector<std::pair<types::particle_index, Point<dim>>> mine;
    for (const auto &particle : sim.get_particle_handler())
      mine.emplace_back(particle.get_id(), particle.get_location());
    std::map<types::particle_index, Point<dim>> all;
    for (const auto &from_rank :
         Utilities::MPI::all_gather(MPI_COMM_WORLD, mine))
      for (const auto &entry : from_rank)
        all.insert(entry);
    return all;
  }

  // The mass-weighted displacement of the points since @p old (all ranks),
  // and whether every point was found there.
  Tensor<1, dim>
  mass_displacement(const mpmcd::Simulator<dim>                       &sim,
                    const std::map<types::particle_index, Point<dim>> &old,
                    bool                                              &found)
  {
    std::vector<double> s(dim + 1, 0.);
    for (const auto &particle : sim.get_particle_handler())
      {
        const auto it = old.find(particle.get_id());
        if (it == old.end())
          {
            s[dim] += 1;
            continue;
          }
        for (unsigned int d = 0; d < dim; ++d)
          s[d] += particle.get_properties()[P::mass] *
                  (particle.get_location()[d] - it->second[d]);
      }
    Utilities::MPI::sum(ArrayView<const double>(s.data(), s.size()),
                        MPI_COMM_WORLD,
                        ArrayView<double>(s.data(), s.size()));
    found = s[dim] == 0;
    Tensor<1, dim> r;
    for (unsigned int d = 0; d < dim; ++d)
      r[d] = s[d];
    return r;
  }

  // Nodal mass and momentum of body 0's field (replicated on all ranks).
  void
  nodal_sums(const mpmcd::Simulator<dim> &sim,
             double                      &mass,
             Tensor<1, dim>              &momentum,
             bool                        &components_equal,
             bool                        &all_positive)
  {
    const auto &field = sim.get_body_field(0);
    mass              = 0;
    momentum          = 0;
    components_equal  = true;
    all_positive      = field.dofs.n_nodes() > 0;
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      {
        mass += field.mass[k * dim];
        all_positive = all_positive && field.mass[k * dim] > 0;
        for (unsigned int d = 0; d < dim; ++d)
          {
            components_equal = components_equal &&
                               field.mass[k * dim + d] == field.mass[k * dim];
            momentum[d] +=
              field.mass[k * dim + d] * field.velocity[k * dim + d];
          }
      }
  }

  // The total force on body 0 recorded in row @p row: gravity and minus the
  // force on the walls.
  Tensor<1, dim>
  body_force(const mpmcd::Statistics        &stats,
             const unsigned int              row,
             const std::vector<std::string> &walls,
             const Tensor<1, dim>           &gravity,
             const double                    mass)
  {
    Tensor<1, dim> f = mass * gravity;
    for (const auto &w : walls)
      {
        f[0] -= stats.get("wall_" + w + "_fx", row);
        f[1] -= stats.get("wall_" + w + "_fy", row);
      }
    return f;
  }

  // The least share of a cell's volume of a node in the variant
  // "sparse": uGIMP with 'Grid/Minimum node volume'.
  constexpr double minimum_node_volume = 0.02;

  // @p scene with the shape functions @p name ("linear", "gimp", or
  // "sparse").
  std::string
  with_shape_functions(const std::string &scene, const std::string &name)
  {
    const std::string key = "  set Cell size    = 5e-5\n";
    const auto        p   = scene.find(key);
    AssertThrow(p != std::string::npos, ExcInternalError());
    const std::string set = name == "sparse" ?
                              "  set Shape functions = gimp\n"
                              "  set Minimum node volume = " +
                                std::to_string(minimum_node_volume) + "\n" :
                              "  set Shape functions = " + name + "\n";
    return scene.substr(0, p + key.size()) + set + scene.substr(p + key.size());
  }

  // How a variant is named in the log.
  std::string
  label(const std::string &name)
  {
    return name == "sparse" ? "gimp shape functions, sparse nodes left out" :
                              name + " shape functions";
  }

  // The number of body 0's nodes and the least nodal mass over h^dim rho.
  std::pair<unsigned int, double>
  node_count_and_least_mass(const mpmcd::Simulator<dim> &sim,
                            const double                 h,
                            const double                 rho)
  {
    const auto &field = sim.get_body_field(0);
    double      least = std::numeric_limits<double>::max();
    for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
      least = std::min(least, field.mass[k * dim]);
    return {field.dofs.n_nodes(), least / (h * h * rho)};
  }

  // Run @p n_steps single steps and check the balances after each.
  void
  check_balances(mpmcd::Simulator<dim>          &sim,
                 const unsigned int              n_steps,
                 const std::vector<std::string> &walls,
                 const Tensor<1, dim>           &gravity,
                 const double                    dt,
                 const double                    friction)
  {
    const PointSums start          = point_sums(sim);
    const double    M              = start.mass;
    const double    scale          = start.momentum.norm();
    double          worst_momentum = 0, worst_centre = 0, worst_nodal = 0,
           worst_mass = 0, worst_statistic = 0, worst_cone = 0;
    bool       count_ok  = true;
    const auto n_points  = sim.get_particle_handler().n_global_particles();
    PointSums  before    = start;
    bool       all_found = true;
    const mpmcd::Statistics &stats = sim.get_statistics();

    // The step's force on the body at the start (the points start with the
    // acceleration of the initial forces).
    Tensor<1, dim> f_old;
    for (unsigned int n = 0; n < n_steps; ++n)
      {
        const auto positions = all_positions(sim);
        sim.run_steps(1);
        const PointSums    after = point_sums(sim);
        const unsigned int row   = stats.n_rows() - 1;
        if (n == 0)
          f_old = body_force(stats, row - 1, walls, gravity, M);

        // The impulse of the inelastic impacts at the start of the step, on
        // the body; the statistics' wall force holds it as impulse / dt.
        const auto    &contacts = sim.get_contacts();
        const auto    &forces   = sim.get_contact_forces();
        const auto    &impulses = sim.get_contact_impulses();
        Tensor<1, dim> impulse;
        for (unsigned int c = 0; c < contacts.size(); ++c)
          impulse += impulses[2 * c] * contacts[c].normal +
                     impulses[2 * c + 1] * contacts[c].tangent;

        // Momentum balance: the impulse, then the trapezoidal rule.
        const Tensor<1, dim> f_new =
          body_force(stats, row, walls, gravity, M) - impulse / dt;
        {
          const Tensor<1, dim> expected = impulse + dt / 2 * (f_old + f_new);
          worst_momentum =
            std::max(worst_momentum,
                     (after.momentum - before.momentum - expected).norm() /
                       scale);
        }
        f_old = f_new;

        // Centre of mass: trapezoidal in the centre-of-mass velocity, the
        // start velocity after the impulse.
        bool                 found;
        const Tensor<1, dim> dx = mass_displacement(sim, positions, found) / M;
        all_found               = all_found && found;
        const Tensor<1, dim> expected_dx =
          dt / 2 * (before.momentum + impulse + after.momentum) / M;
        worst_centre = std::max(worst_centre,
                                (dx - expected_dx).norm() / expected_dx.norm());

        // The end-of-step nodal momentum is the points' momentum.
        double         nodal_mass;
        Tensor<1, dim> nodal_momentum;
        bool           equal, positive;
        nodal_sums(sim, nodal_mass, nodal_momentum, equal, positive);
        worst_nodal =
          std::max(worst_nodal,
                   (nodal_momentum - after.momentum).norm() / scale);
        worst_mass =
          std::max({worst_mass,
                    std::abs(nodal_mass - M) / M,
                    std::abs(after.mass - M) / M,
                    std::abs(stats.get("body_0_mass", row) - M) / M});
        count_ok = count_ok && equal && positive &&
                   sim.get_particle_handler().n_global_particles() == n_points;

        // The statistics' wall force is the sum of the contact forces and
        // impulses / dt, each in the Coulomb cone.
        Tensor<1, dim> sum;
        for (unsigned int c = 0; c < contacts.size(); ++c)
          for (const auto *f : {&forces, &impulses})
            {
              const double scale_f = f == &impulses ? 1 / dt : 1.;
              sum -= scale_f * ((*f)[2 * c] * contacts[c].normal +
                                (*f)[2 * c + 1] * contacts[c].tangent);
              worst_cone = std::max(worst_cone,
                                    scale_f * (std::abs((*f)[2 * c + 1]) -
                                               friction * (*f)[2 * c] -
                                               1e-12 * std::abs((*f)[2 * c])));
              worst_cone = std::max(worst_cone, -scale_f * (*f)[2 * c]);
            }
        Tensor<1, dim> recorded;
        for (const auto &w : walls)
          {
            recorded[0] += stats.get("wall_" + w + "_fx", row);
            recorded[1] += stats.get("wall_" + w + "_fy", row);
          }
        worst_statistic =
          std::max(worst_statistic,
                   (sum - recorded).norm() / std::max(sum.norm(), 1e-300));
        before = after;
      }

    std::cout << "momentum balance " << worst_momentum << ", centre of mass "
              << worst_centre << ", nodal momentum " << worst_nodal << ", mass "
              << worst_mass << ", wall statistic " << worst_statistic
              << ", cone " << worst_cone << std::endl;
    mpmcd_tests::check("nodal mass = point mass = body_0_mass (1e-12)",
                       worst_mass < 1e-12);
    mpmcd_tests::check("nodal mass equal in both components, positive; "
                       "no point lost",
                       count_ok);
    mpmcd_tests::check(
      "end-of-step nodal momentum = points' momentum (1e-12 |P|)",
      worst_nodal < 1e-12);
    mpmcd_tests::check("dP = J + dt/2 (F^n + F^{n+1}) (1e-12 |P|)",
                       worst_momentum < 1e-12);
    // The positions are stored to eps |x|, i.e. 3e-12 of a step's motion.
    mpmcd_tests::check("d(centre) = dt/2 (v^n + J/M + v^{n+1}) (1e-9 relative)",
                       all_found && worst_centre < 1e-9);
    if (!walls.empty())
      {
        mpmcd_tests::check("wall force statistic = sum of contact forces "
                           "(1e-12)",
                           worst_statistic < 1e-12);
        mpmcd_tests::check("f_n >= 0 and |f_t| <= mu f_n at every contact",
                           worst_cone <= 0);
      }
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  mpmcd_tests::Log                 log;

  // Body 0's node count with uGIMP, per scene, after the first step.
  std::map<std::string, unsigned int> gimp_nodes;
  // With 'sparse', after the first step: fewer nodes than with uGIMP, none
  // lighter than the bound (less 1% for the points' volume change).
  const auto check_nodes = [&](const mpmcd::Simulator<dim> &sim,
                               const std::string           &scene,
                               const std::string           &shape_functions,
                               const double                 rho) {
    const auto [count, least] = node_count_and_least_mass(sim, 5e-5, rho);
    if (shape_functions == "gimp")
      gimp_nodes[scene] = count;
    if (shape_functions != "sparse")
      return;
    std::cout << scene << ": " << count << " nodes (uGIMP " << gimp_nodes[scene]
              << "), least nodal mass / (rho h^2) " << least << std::endl;
    mpmcd_tests::check("fewer nodes than with uGIMP, none below the bound",
                       count < gimp_nodes[scene] &&
                         least > 0.99 * minimum_node_volume);
  };

  for (const std::string shape_functions : {"linear", "gimp", "sparse"})
    {
      const double rho = 990, R = 5e-4, dt = 1e-7;
      {
        deallog << "free fall of a moving disk, " << label(shape_functions)
                << std::endl;
        ParameterHandler       prm;
        mpmcd::Parameters<dim> parameters;
        mpmcd_tests::read_scene<dim>(with_shape_functions(R"(
  subsection Time
    set Time step = 1e-7
  end
  subsection Grid
    set Cell size    = 5e-5
    set Lower corner = 0, 0
    set Upper corner = 2e-3, 2e-3
  end
  subsection Physics
    set Gravity = 0, -9.81
  end
  subsection Bodies
    subsection Body 0
      set Shape    = disk
      set Center   = 1.02e-3, 0.97e-3
      set Radius   = 5e-4
      set Velocity = 0.3, -0.2
      set Density  = 990
    end
  end
  subsection Output
    set Interval = 0
  end
  )",
                                                          shape_functions),
                                     prm,
                                     parameters,
                                     "run_free_" + shape_functions);
        mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
        const PointSums       s = point_sums(sim);
        std::cout << "mass / (rho pi R^2) - 1 = "
                  << s.mass / (rho * numbers::PI * R * R) - 1
                  << ", sum V0 / (pi R^2) - 1 = "
                  << s.initial_volume / (numbers::PI * R * R) - 1 << std::endl;
        mpmcd_tests::check(
          "point mass = rho pi R^2 (1e-3), sum V0 = pi R^2",
          std::abs(s.mass / (rho * numbers::PI * R * R) - 1) < 1e-3 &&
            std::abs(s.initial_volume / (numbers::PI * R * R) - 1) < 1e-3);
        check_balances(sim, 5, {}, parameters.physics.gravity, dt, 0);
        check_nodes(sim, "free fall", shape_functions, rho);
        const mpmcd::Statistics &stats = sim.get_statistics();
        mpmcd_tests::check("x momentum unchanged (1e-12)",
                           std::abs(stats.get("body_0_vx", 5) - 0.3) <
                             1e-12 * 0.3);
      }

      {
        deallog << "disk hitting a frictional floor, " << label(shape_functions)
                << std::endl;
        ParameterHandler       prm;
        mpmcd::Parameters<dim> parameters;
        mpmcd_tests::read_scene<dim>(with_shape_functions(R"(
  subsection Time
    set Time step = 1e-7
  end
  subsection Grid
    set Cell size    = 5e-5
    set Lower corner = 0, -1e-4
    set Upper corner = 1.2e-3, 1.2e-3
  end
  subsection Bodies
    subsection Body 0
      set Shape    = disk
      set Center   = 6e-4, 5e-4
      set Radius   = 5e-4
      set Velocity = 0.1, -0.5
    end
  end
  subsection Walls
    set Names = floor
    subsection floor
      set Point  = 0, 0
      set Normal = 0, 1
      set Friction coefficient = 0.3
    end
  end
  subsection Output
    set Interval = 0
  end
  )",
                                                          shape_functions),
                                     prm,
                                     parameters,
                                     "run_wall_" + shape_functions);
        mpmcd::Simulator<dim> sim(parameters, prm, MPI_COMM_WORLD);
        check_balances(sim, 10, {"floor"}, parameters.physics.gravity, dt, 0.3);
        check_nodes(sim, "floor", shape_functions, 990);
        const mpmcd::Statistics &stats   = sim.get_statistics();
        double                   impulse = 0;
        for (unsigned int row = 1; row < stats.n_rows(); ++row)
          impulse -= stats.get("wall_floor_fy", row);
        mpmcd_tests::check("the floor pushed the disk (sum of f_y > 0)",
                           impulse > 0);
      }
    }
}
