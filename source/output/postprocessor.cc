#include <mpmcd/base/exact_sum.h>
#include <mpmcd/base/utilities.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/body/point_properties.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/contact_solver.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/output/point_output.h>
#include <mpmcd/output/postprocessor.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <regex>
#include <sstream>

namespace mpmcd
{
  template <int dim>
  Postprocessor<dim>::Postprocessor(const Parameters<dim> &parameters,
                                    const MPI_Comm         mpi_communicator)
    : parameters(parameters)
    , mpi_communicator(mpi_communicator)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
    , output_index(0)
  {}



  template <int dim>
  void
  Postprocessor<dim>::start_clock(
    const std::chrono::steady_clock::time_point &now)
  {
    start_wall_time = last_progress = now;
  }



  template <int dim>
  const Statistics &
  Postprocessor<dim>::get_statistics() const
  {
    return statistics;
  }



  template <int dim>
  Statistics &
  Postprocessor<dim>::get_statistics()
  {
    return statistics;
  }



  template <int dim>
  void
  Postprocessor<dim>::rewrite_statistics_file() const
  {
    std::string error;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        const std::string filename =
          parameters.output.directory + "/statistics.csv";
        std::ofstream out(filename);
        statistics.write_header(out);
        for (unsigned int r = 0; r < statistics.n_rows(); ++r)
          statistics.write_row(out, r);
        error = close_output_file(out, filename);
      }
    assert_written(error, mpi_communicator);
  }



  template <int dim>
  std::string
  Postprocessor<dim>::packing_file() const
  {
    const std::string &file = parameters.packing.output_file;
    return std::filesystem::path(file).is_absolute() ?
             file :
             parameters.output.directory + "/" + file;
  }



  template <int dim>
  bool
  Postprocessor<dim>::is_output_file(const std::string &name)
  {
    static const std::regex pattern(
      "parameters\\.prm|statistics\\.csv|checkpoint\\.bin(\\.new)?|"
      "bodies-[0-9]{5,}\\.csv|"
      "(particles|grid|contacts|outlines)(\\.pvd|\\.xdmf|-[0-9]{5,}"
      "(\\.[0-9]{4,})?\\.(vtu|pvtu|h5))");
    return std::regex_match(name, pattern);
  }



  template <int dim>
  void
  Postprocessor<dim>::prepare_directory(const bool remove_earlier_run) const
  {
    std::string  error;
    unsigned int n_removed = 0;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        namespace fs = std::filesystem;
        // The packing file: written (and removed again) if it does not
        // exist, opened to append to (nothing written) if it does.
        if (!parameters.packing.output_file.empty())
          {
            const std::string file    = packing_file();
            const bool        existed = fs::exists(file);
            errno                     = 0;
            std::ofstream out(file, std::ios::app);
            const bool    ok     = out.is_open() && !fs::is_directory(file);
            const int     reason = errno;
            out.close();
            if (!existed && fs::exists(file))
              fs::remove(file);
            if (!ok)
              error =
                "Parameter 'Packing/Write file': cannot write the "
                "packing file '" +
                file + "'" +
                (reason != 0 ? " (" + std::string(std::strerror(reason)) + ")" :
                               std::string()) +
                "; a relative name is in 'Output/Directory', an "
                "absolute one as it is: its directory must exist and "
                "be writable.";
          }
        // The files of an earlier run (parameters.prm is rewritten).
        std::error_code failure;
        if (error.empty() && remove_earlier_run)
          for (const auto &entry :
               fs::directory_iterator(parameters.output.directory, failure))
            {
              const std::string name = entry.path().filename().string();
              if (name != "parameters.prm" && entry.is_regular_file() &&
                  is_output_file(name))
                {
                  fs::remove(entry.path(), failure);
                  if (failure)
                    {
                      error = "Parameter 'Output/Directory': cannot remove "
                              "the file '" +
                              parameters.output.directory + "/" + name +
                              "' of an earlier run (" + failure.message() +
                              "); remove it or choose another directory.";
                      break;
                    }
                  ++n_removed;
                }
            }
      }
    assert_written(error, mpi_communicator);
    if (n_removed > 0)
      pcout << "Removed " << n_removed << " files of an earlier run from "
            << parameters.output.directory << "/" << std::endl;
  }



  template <int dim>
  void
  Postprocessor<dim>::record_statistics(const TimeStepper     &clock,
                                        const BodySystem<dim> &bodies,
                                        const ContactSet<dim> &contacts,
                                        const Walls<dim>      &walls,
                                        const StepCounters    &counters)
  {
    using P                     = PointProperty<dim>;
    const unsigned int nb       = bodies.n_bodies();
    const unsigned int nw       = parameters.walls.size();
    const bool         per_body = nb <= 8;

    // Sums over the points: energies, and per body mass, m x, m v, and the
    // moments m x^2, m y^2 and m (x v_y - y v_x) about the origin for the
    // angular velocity. Minima: the points' distance to each wall.
    // With 'Solver/Reproducible sums' they are exact, the same on any
    // number of ranks (the spin is a small difference of large moments).
    // 2D: m x^2, m y^2, m (x v_y - y v_x); 3D: the six m x_i x_j and the
    // three components of m x cross v.
    const unsigned int per = 1 + 2 * dim + (dim == 2 ? 3 : 9);
    TermSum            terms(3 + nb * per, parameters.solver.reproducible_sums);
    std::vector<double> minima(nw, std::numeric_limits<double>::max());
    for (const auto &particle : bodies.get_particle_handler())
      {
        const auto         props = particle.get_properties();
        const unsigned int b     = static_cast<unsigned int>(props[P::body_id]);
        const double       m     = props[P::mass];
        Tensor<1, dim>     v;
        Tensor<2, dim>     F;
        SymmetricTensor<2, dim> stress;
        for (unsigned int d = 0; d < dim; ++d)
          {
            v[d] = props[P::velocity + d];
            for (unsigned int e = 0; e < dim; ++e)
              F[d][e] = props[P::deformation_gradient + d * dim + e];
          }
        for (unsigned int k = 0;
             k < SymmetricTensor<2, dim>::n_independent_components;
             ++k)
          stress.access_raw_entry(k) = props[P::stress + k];
        terms.add(0, 0.5 * m * v.norm_square());
        terms.add(1,
                  props[P::volume] *
                    parameters.bodies[b].material->strain_energy_density(stress,
                                                                         F));
        terms.add(2, props[P::volume]);
        const unsigned int body = 3 + b * per;
        const Point<dim>   x    = particle.get_location();
        terms.add(body, m);
        for (unsigned int d = 0; d < dim; ++d)
          {
            terms.add(body + 1 + d, m * x[d]);
            terms.add(body + 1 + dim + d, m * v[d]);
          }
        if constexpr (dim == 2)
          {
            terms.add(body + 1 + 2 * dim, m * x[0] * x[0]);
            terms.add(body + 2 + 2 * dim, m * x[1] * x[1]);
            terms.add(body + 3 + 2 * dim, m * (x[0] * v[1] - x[1] * v[0]));
          }
        else
          {
            const Tensor<1, dim> r = x, L = cross_product_3d(r, v);
            for (unsigned int k = 0; k < 6; ++k)
              {
                const auto ij =
                  SymmetricTensor<2, dim>::unrolled_to_component_indices(k);
                terms.add(body + 1 + 2 * dim + k, m * x[ij[0]] * x[ij[1]]);
              }
            for (unsigned int d = 0; d < dim; ++d)
              terms.add(body + 7 + 2 * dim + d, m * L[d]);
          }
        for (unsigned int w = 0; w < nw; ++w)
          {
            minima[w] =
              std::min(minima[w],
                       (particle.get_location() - walls.state(w).point) *
                         parameters.walls[w].normal);
          }
      }
    std::vector<double> sums;
    terms.sum_over_ranks(mpi_communicator, sums);
    Utilities::MPI::min(ArrayView<const double>(minima.data(), minima.size()),
                        mpi_communicator,
                        ArrayView<double>(minima.data(), minima.size()));

    unsigned int n_dofs = 0;
    for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
      n_dofs += bodies.body(b).field.dofs.n_dofs();
    std::array<unsigned int, 3> n_status = {{0, 0, 0}};
    const bool                  have_forces =
      contacts.forces().size() == dim * contacts.n_contacts() &&
      contacts.problem().n_contacts() == contacts.n_contacts();
    for (unsigned int c = 0; c < contacts.n_contacts(); ++c)
      ++n_status[have_forces ? static_cast<unsigned int>(contact_status(
                                 contacts.problem(), contacts.forces(), c)) :
                               0];

    statistics.add_value("step", clock.step());
    statistics.add_value("time", clock.time());
    statistics.add_value("dt", clock.step_size());
    statistics.add_value("newton_iterations",
                         clock.step() > 0 ? counters.newton_iterations : 0);
    statistics.add_value("nlgs_sweeps",
                         clock.step() > 0 ? contacts.n_sweeps : 0);
    statistics.add_value("newton_halvings",
                         clock.step() > 0 ? counters.newton_halvings : 0);
    statistics.add_value("substeps", clock.step() > 0 ? clock.n_substeps() : 0);
    statistics.add_value("time_step_cuts",
                         clock.step() > 0 ? clock.n_time_step_cuts() : 0);
    statistics.add_value("max_point_displacement",
                         clock.step() > 0 ? counters.max_point_displacement :
                                            0.);
    statistics.add_value("dofs", n_dofs);
    statistics.add_value("contact_candidates", contacts.n_contacts());
    statistics.add_value("contact_nodes", n_status[1] + n_status[2]);
    statistics.add_value("contacts_open", n_status[0]);
    statistics.add_value("contacts_sticking", n_status[1]);
    statistics.add_value("contacts_sliding", n_status[2]);
    statistics.add_value("kinetic_energy", sums[0]);
    statistics.add_value("strain_energy", sums[1]);

    statistics.add_value("solid_volume", sums[2]);
    if (!parameters.box.walls.empty())
      {
        const double       height  = walls.box_height();
        const double       section = walls.box_cross_section();
        const double       volume  = walls.box_volume();
        const unsigned int top     = parameters.box.walls[3];
        statistics.add_value("box_height", height);
        statistics.add_value("vertical_strain",
                             std::log(walls.initial_box_height() / height));
        statistics.add_value("top_stress",
                             -(walls.force(top, contacts, clock.step_size()) *
                               parameters.walls[top].normal) /
                               section);
        statistics.add_value("packing_fraction", sums[2] / volume);
        if (nb > 1)
          statistics.add_value("overlap_area",
                               total_overlap_area(bodies, contacts) / volume);
      }
    if (nb > 1)
      {
        unsigned int touches = 0;
        for (const auto &list : touching_bodies(bodies, contacts))
          touches += list.size();
        statistics.add_value("coordination", double(touches) / nb);
      }

    for (unsigned int w = 0; w < nw; ++w)
      {
        const auto          &wall = parameters.walls[w];
        const Tensor<1, dim> force =
          walls.force(w, contacts, clock.step_size());
        const std::string prefix = "wall_" + wall.name + "_";
        statistics.add_value(prefix + "fx", force[0]);
        statistics.add_value(prefix + "fy", force[1]);
        if constexpr (dim == 3)
          statistics.add_value(prefix + "fz", force[2]);
        statistics.add_value(prefix + "position",
                             wall.control == WallControl::stress ?
                               (walls.state(w).point - wall.point) *
                                 wall.normal :
                               (wall.velocity * wall.normal) * clock.time());
        statistics.add_value(prefix + "min_distance", minima[w]);
      }

    if (per_body)
      for (unsigned int b = 0; b < nb; ++b)
        {
          const double     *body   = &sums[3 + b * per];
          const std::string prefix = "body_" + std::to_string(b) + "_";
          const double      m      = body[0];
          if constexpr (dim == 2)
            {
              const double cx = body[1] / m, cy = body[2] / m;
              const double vx = body[1 + dim] / m, vy = body[2 + dim] / m;
              // About the centre of mass: L = L_0 - m c x v_c,
              // I = I_0 - m |c|^2.
              const double inertia =
                body[1 + 2 * dim] + body[2 + 2 * dim] - m * (cx * cx + cy * cy);
              const double momentum =
                body[3 + 2 * dim] - m * (cx * vy - cy * vx);
              statistics.add_value(prefix + "mass", m);
              statistics.add_value(prefix + "cx", cx);
              statistics.add_value(prefix + "cy", cy);
              statistics.add_value(prefix + "vx", vx);
              statistics.add_value(prefix + "vy", vy);
              statistics.add_value(prefix + "omega",
                                   inertia > 0 ? momentum / inertia : 0.);
            }
          else
            {
              // About the centre of mass: L = L_0 - m c x v_c, and the
              // inertia tensor I = tr(S) 1 - S of the second moments
              // S = S_0 - m c c; omega = I^-1 L.
              Tensor<1, dim>          c, vc, L;
              SymmetricTensor<2, dim> S;
              for (unsigned int d = 0; d < dim; ++d)
                {
                  c[d]  = body[1 + d] / m;
                  vc[d] = body[1 + dim + d] / m;
                  L[d]  = body[7 + 2 * dim + d];
                }
              for (unsigned int k = 0; k < 6; ++k)
                S.access_raw_entry(k) = body[1 + 2 * dim + k];
              S -= m * symmetrize(outer_product(c, c));
              L -= m * cross_product_3d(c, vc);
              const SymmetricTensor<2, dim> inertia =
                trace(S) * unit_symmetric_tensor<dim>() - S;
              const Tensor<1, dim> omega = determinant(inertia) > 0 ?
                                             invert(inertia) * L :
                                             Tensor<1, dim>();
              statistics.add_value(prefix + "mass", m);
              const char *axes = "xyz";
              for (unsigned int d = 0; d < dim; ++d)
                statistics.add_value(prefix + "c" + axes[d], c[d]);
              for (unsigned int d = 0; d < dim; ++d)
                statistics.add_value(prefix + "v" + axes[d], vc[d]);
              for (unsigned int d = 0; d < dim; ++d)
                statistics.add_value(prefix + "omega_" + axes[d], omega[d]);
            }
        }

    Tensor<1, dim> mass_moment;
    for (unsigned int b = 0; b < nb; ++b)
      for (unsigned int d = 0; d < dim; ++d)
        mass_moment[d] += sums[3 + b * per + 1 + d];
    update_energy_balance(
      clock, contacts, walls, sums[0] + sums[1], mass_moment);
    statistics.add_value("energy_excess", energy_balance.relative_excess);

    for (const double value : sums)
      AssertThrow(std::isfinite(value),
                  ExcMessage("Numerical failure in step " +
                             std::to_string(clock.step()) +
                             " (t = " + format_number(clock.time()) +
                             "): the state holds a NaN or infinity. Reduce "
                             "'Time/Time step'."));
    statistics.end_row();

    std::string error;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        const std::string filename =
          parameters.output.directory + "/statistics.csv";
        std::ofstream out(filename,
                          statistics.n_rows() == 1 ? std::ios::trunc :
                                                     std::ios::app);
        if (statistics.n_rows() == 1)
          statistics.write_header(out);
        statistics.write_row(out, statistics.n_rows() - 1);
        error = close_output_file(out, filename);
      }
    assert_written(error, mpi_communicator);

    // After the row is written, so that the step that fails is in it.
    check_energy_balance(clock, sums[0] + sums[1]);
  }



  template <int dim>
  void
  Postprocessor<dim>::update_energy_balance(const TimeStepper     &clock,
                                            const ContactSet<dim> &contacts,
                                            const Walls<dim>      &walls,
                                            const double           energy,
                                            const Tensor<1, dim>  &mass_moment)
  {
    EnergyBalance     &e  = energy_balance;
    const unsigned int nw = parameters.walls.size();
    if (clock.step() == 0)
      e.initial_energy = energy;
    else
      {
        // Gravity: the trapezoidal rule's mean of the step's start and end
        // on the change of sum m x. A wall pushes the bodies with minus the
        // force on it, the step's own contact force (an impulse over the
        // step, not a value at an instant), along its displacement.
        double work = 0.5 *
                      (parameters.physics.gravity_at(e.time) +
                       parameters.physics.gravity_at(clock.time())) *
                      (mass_moment - e.mass_moment);
        for (unsigned int w = 0; w < nw; ++w)
          work -= walls.force(w, contacts, clock.step_size()) *
                  (walls.state(w).point - e.wall_points[w]);
        e.work += work;
        e.exchanged += std::abs(work);
      }
    e.time        = clock.time();
    e.mass_moment = mass_moment;
    e.wall_points.resize(nw);
    for (unsigned int w = 0; w < nw; ++w)
      e.wall_points[w] = walls.state(w).point;

    const double excess = energy - (e.initial_energy + e.work);
    const double scale  = e.initial_energy + e.exchanged;
    e.relative_excess   = scale > 0 ? excess / scale : 0;
  }



  template <int dim>
  void
  Postprocessor<dim>::check_energy_balance(const TimeStepper &clock,
                                           const double       energy) const
  {
    const EnergyBalance &e = energy_balance;
    AssertThrow(parameters.time.energy_growth_limit == 0 || clock.step() == 0 ||
                  !(e.relative_excess > parameters.time.energy_growth_limit),
                ExcMessage(
                  "Numerical failure in step " + std::to_string(clock.step()) +
                  " (t = " + format_number(clock.time()) +
                  " s): the kinetic plus strain energy of the bodies, " +
                  format_number(energy) +
                  " J/m, exceeds their initial energy plus the work done on "
                  "them, " +
                  format_number(e.initial_energy + e.work) + " J/m, by " +
                  format_number(100 * e.relative_excess) +
                  "% of the energy exchanged, more than 'Time/Energy growth "
                  "limit' = " +
                  format_number(parameters.time.energy_growth_limit) +
                  ": the time step is too long for what happens in it (an "
                  "impact within one step). Reduce 'Time/Time step' (or "
                  "'Time/Maximum time step' of an adaptive run)."));
  }



  template <int dim>
  void
  Postprocessor<dim>::report_progress(const bool             final,
                                      const TimeStepper     &clock,
                                      const ContactSet<dim> &contacts,
                                      const StepCounters    &counters)
  {
    if (!parameters.output.progress)
      return;
    const auto now = std::chrono::steady_clock::now();
    if (!final &&
        std::chrono::duration<double>(now - last_progress).count() < 1.0)
      return;
    last_progress = now;
    const double elapsed =
      std::chrono::duration<double>(now - start_wall_time).count();
    const double fraction =
      parameters.time.end_time > 0 ?
        std::min(1.0, clock.time() / parameters.time.end_time) :
        1;
    const double remaining =
      fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    std::ostringstream line;
    line << "step " << clock.step() << "  t = " << std::scientific
         << std::setprecision(4) << clock.time() << " s  " << std::fixed
         << std::setprecision(1) << 100 * fraction << "%  "
         << "left ~" << std::setprecision(0) << remaining << " s  "
         << "Newton " << counters.newton_iterations << "  sweeps "
         << contacts.n_sweeps;
    pcout << line.str() << std::endl;
  }



  template class Postprocessor<2>;
  template class Postprocessor<3>;
} // namespace mpmcd
