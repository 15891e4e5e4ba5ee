#include <mpmcd/base/exact_sum.h>
#include <mpmcd/contact/polygon_overlap.h>
#include <mpmcd/output/point_output.h>
#include <mpmcd/scene/packing.h>
#include <mpmcd/simulator.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace mpmcd
{
  template <int dim>
  void
  Simulator<dim>::record_statistics()
  {
    using P                     = PointProperty<dim>;
    const unsigned int nb       = fields.size();
    const unsigned int nw       = parameters.walls.size();
    const bool         per_body = nb <= 8;

    // Sums over the points: energies, and per body mass, m x, m v, and the
    // moments m x^2, m y^2 and m (x v_y - y v_x) about the origin for the
    // angular velocity. Minima: the points' distance to each wall.
    // With 'Solver/Reproducible sums' they are exact, the same on any
    // number of ranks (the spin is a small difference of large moments).
    const unsigned int  per = 1 + 2 * dim + 3;
    TermSum             terms(3 + nb * per, parameters.reproducible_sums);
    std::vector<double> minima(nw, std::numeric_limits<double>::max());
    for (const auto &particle : particle_handler)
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
        terms.add(body + 1 + 2 * dim, m * x[0] * x[0]);
        terms.add(body + 2 + 2 * dim, m * x[1] * x[1]);
        terms.add(body + 3 + 2 * dim, m * (x[0] * v[1] - x[1] * v[0]));
        for (unsigned int w = 0; w < nw; ++w)
          {
            minima[w] =
              std::min(minima[w],
                       (particle.get_location() - wall_states[w].point) *
                         parameters.walls[w].normal);
          }
      }
    std::vector<double> sums;
    terms.sum_over_ranks(mpi_communicator, sums);
    Utilities::MPI::min(ArrayView<const double>(minima.data(), minima.size()),
                        mpi_communicator,
                        ArrayView<double>(minima.data(), minima.size()));

    unsigned int n_dofs = 0;
    for (const auto &field : fields)
      n_dofs += field.dofs.n_dofs();
    std::array<unsigned int, 3> n_status = {{0, 0, 0}};
    const bool have_forces = contact_forces.size() == 2 * contacts.size() &&
                             contact_problem.n_contacts() == contacts.size();
    for (unsigned int c = 0; c < contacts.size(); ++c)
      ++n_status[have_forces ? static_cast<unsigned int>(contact_status(
                                 contact_problem, contact_forces, c)) :
                               0];

    statistics.add_value("step", step);
    statistics.add_value("time", time);
    statistics.add_value("dt", dt);
    statistics.add_value("newton_iterations", step > 0 ? newton_iterations : 0);
    statistics.add_value("nlgs_sweeps", step > 0 ? contact_sweeps : 0);
    statistics.add_value("newton_halvings", step > 0 ? newton_halvings : 0);
    statistics.add_value("substeps", step > 0 ? n_substeps : 0);
    statistics.add_value("time_step_cuts", step > 0 ? n_time_step_cuts : 0);
    statistics.add_value("max_point_displacement",
                         step > 0 ? max_point_displacement : 0.);
    statistics.add_value("dofs", n_dofs);
    statistics.add_value("contact_candidates", contacts.size());
    statistics.add_value("contact_nodes", n_status[1] + n_status[2]);
    statistics.add_value("contacts_open", n_status[0]);
    statistics.add_value("contacts_sticking", n_status[1]);
    statistics.add_value("contacts_sliding", n_status[2]);
    statistics.add_value("kinetic_energy", sums[0]);
    statistics.add_value("strain_energy", sums[1]);

    statistics.add_value("solid_volume", sums[2]);
    if (!parameters.box_walls.empty())
      {
        const double       width = box_width(), height = box_height();
        const unsigned int top = parameters.box_walls[3];
        statistics.add_value("box_height", height);
        statistics.add_value("vertical_strain",
                             std::log(initial_box_height / height));
        statistics.add_value("top_stress",
                             -(wall_force(top) * parameters.walls[top].normal) /
                               width);
        statistics.add_value("packing_fraction", sums[2] / (width * height));
        if (nb > 1)
          statistics.add_value("overlap_area",
                               total_overlap_area() / (width * height));
      }
    if (nb > 1)
      {
        unsigned int touches = 0;
        for (const auto &list : touching_bodies())
          touches += list.size();
        statistics.add_value("coordination", double(touches) / nb);
      }

    for (unsigned int w = 0; w < nw; ++w)
      {
        const auto          &wall   = parameters.walls[w];
        const Tensor<1, dim> force  = wall_force(w);
        const std::string    prefix = "wall_" + wall.name + "_";
        statistics.add_value(prefix + "fx", force[0]);
        statistics.add_value(prefix + "fy", force[1]);
        statistics.add_value(prefix + "position",
                             wall.control == "stress" ?
                               (wall_states[w].point - wall.point) *
                                 wall.normal :
                               (wall.velocity * wall.normal) * time);
        statistics.add_value(prefix + "min_distance", minima[w]);
      }

    if (per_body)
      for (unsigned int b = 0; b < nb; ++b)
        {
          const double     *body   = &sums[3 + b * per];
          const std::string prefix = "body_" + std::to_string(b) + "_";
          const double      m      = body[0];
          const double      cx = body[1] / m, cy = body[2] / m;
          const double      vx = body[1 + dim] / m, vy = body[2 + dim] / m;
          // About the centre of mass: L = L_0 - m c x v_c, I = I_0 - m |c|^2.
          const double inertia =
            body[1 + 2 * dim] + body[2 + 2 * dim] - m * (cx * cx + cy * cy);
          const double momentum = body[3 + 2 * dim] - m * (cx * vy - cy * vx);
          statistics.add_value(prefix + "mass", m);
          statistics.add_value(prefix + "cx", cx);
          statistics.add_value(prefix + "cy", cy);
          statistics.add_value(prefix + "vx", vx);
          statistics.add_value(prefix + "vy", vy);
          statistics.add_value(prefix + "omega",
                               inertia > 0 ? momentum / inertia : 0.);
        }

    Tensor<1, dim> mass_moment;
    for (unsigned int b = 0; b < nb; ++b)
      for (unsigned int d = 0; d < dim; ++d)
        mass_moment[d] += sums[3 + b * per + 1 + d];
    update_energy_balance(sums[0] + sums[1], mass_moment);
    statistics.add_value("energy_excess", energy_balance.relative_excess);

    for (const double value : sums)
      AssertThrow(std::isfinite(value),
                  ExcMessage("Numerical failure in step " +
                             std::to_string(step) +
                             " (t = " + format_number(time) +
                             "): the state holds a NaN or infinity. Reduce "
                             "'Time/Time step'."));
    statistics.end_row();

    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        const std::string filename =
          parameters.output_directory + "/statistics.csv";
        std::ofstream out(filename,
                          statistics.n_rows() == 1 ? std::ios::trunc :
                                                     std::ios::app);
        if (statistics.n_rows() == 1)
          statistics.write_header(out);
        statistics.write_row(out, statistics.n_rows() - 1);
        AssertThrow(out.good(), ExcMessage("Cannot write '" + filename + "'."));
      }

    // After the row is written, so that the step that fails is in it.
    check_energy_balance(sums[0] + sums[1]);
  }



  template <int dim>
  void
  Simulator<dim>::update_energy_balance(const double          energy,
                                        const Tensor<1, dim> &mass_moment)
  {
    EnergyBalance     &e  = energy_balance;
    const unsigned int nw = parameters.walls.size();
    if (step == 0)
      e.initial_energy = energy;
    else
      {
        // Gravity: the trapezoidal rule's mean of the step's start and end
        // on the change of sum m x. A wall pushes the bodies with minus the
        // force on it, the step's own contact force (an impulse over the
        // step, not a value at an instant), along its displacement.
        double work =
          0.5 * (parameters.gravity_at(e.time) + parameters.gravity_at(time)) *
          (mass_moment - e.mass_moment);
        for (unsigned int w = 0; w < nw; ++w)
          work -= wall_force(w) * (wall_states[w].point - e.wall_points[w]);
        e.work += work;
        e.exchanged += std::abs(work);
      }
    e.time        = time;
    e.mass_moment = mass_moment;
    e.wall_points.resize(nw);
    for (unsigned int w = 0; w < nw; ++w)
      e.wall_points[w] = wall_states[w].point;

    const double excess = energy - (e.initial_energy + e.work);
    const double scale  = e.initial_energy + e.exchanged;
    e.relative_excess   = scale > 0 ? excess / scale : 0;
  }



  template <int dim>
  void
  Simulator<dim>::check_energy_balance(const double energy) const
  {
    const EnergyBalance &e = energy_balance;
    AssertThrow(parameters.energy_growth_limit == 0 || step == 0 ||
                  !(e.relative_excess > parameters.energy_growth_limit),
                ExcMessage(
                  "Numerical failure in step " + std::to_string(step) +
                  " (t = " + format_number(time) +
                  " s): the kinetic plus strain energy of the bodies, " +
                  format_number(energy) +
                  " J/m, exceeds their initial energy plus the work done on "
                  "them, " +
                  format_number(e.initial_energy + e.work) + " J/m, by " +
                  format_number(100 * e.relative_excess) +
                  "% of the energy exchanged, more than 'Time/Energy growth "
                  "limit' = " +
                  format_number(parameters.energy_growth_limit) +
                  ": the time step is too long for what happens in it (an "
                  "impact within one step). Reduce 'Time/Time step' (or "
                  "'Time/Maximum time step' of an adaptive run)."));
  }



  template <int dim>
  void
  Simulator<dim>::write_fields()
  {
    using P                = PointProperty<dim>;
    const std::string &dir = parameters.output_directory;

    const bool hdf5 = parameters.output_format == "hdf5";

    if (parameters.output_fields.count("particles") > 0)
      {
        // deal.II 9.4's HDF5 writer keeps at most three components of a field,
        // so there the stress goes out as its dim*dim components stress_xx,
        // stress_xy, ... (in the order of the tensor's rows).
        std::vector<typename PointOutput<dim>::Field> particle_fields = {
          {"body_id", 1}, {"velocity", dim}};
        if (hdf5)
          for (unsigned int d = 0; d < dim; ++d)
            for (unsigned int e = 0; e < dim; ++e)
              particle_fields.emplace_back(std::string("stress_") + "xyz"[d] +
                                             "xyz"[e],
                                           1);
        else
          particle_fields.emplace_back("stress", dim * dim);
        particle_fields.insert(particle_fields.end(),
                               {{"von_mises", 1}, {"J", 1}, {"mass", 1}});
        PointOutput<dim> points;
        points.reinit(particle_fields);
        for (const auto &particle : particle_handler)
          {
            const auto         props = particle.get_properties();
            const unsigned int b = static_cast<unsigned int>(props[P::body_id]);
            std::vector<double> data;
            data.push_back(b);
            for (unsigned int d = 0; d < dim; ++d)
              data.push_back(props[P::velocity + d]);
            SymmetricTensor<2, dim> stress;
            for (unsigned int k = 0;
                 k < SymmetricTensor<2, dim>::n_independent_components;
                 ++k)
              stress.access_raw_entry(k) = props[P::stress + k];
            for (unsigned int d = 0; d < dim; ++d)
              for (unsigned int e = 0; e < dim; ++e)
                data.push_back(stress[d][e]);
            Tensor<2, dim> F;
            for (unsigned int d = 0; d < dim; ++d)
              for (unsigned int e = 0; e < dim; ++e)
                F[d][e] = props[P::deformation_gradient + d * dim + e];
            data.push_back(
              parameters.bodies[b].material->von_mises_stress(stress, F));
            data.push_back(props[P::volume] / props[P::initial_volume]);
            data.push_back(props[P::mass]);
            points.add_point(particle.get_location(), data);
          }
        if (hdf5)
          points.write_hdf5(dir,
                            "particles",
                            output_index,
                            time,
                            particle_xdmf_entries,
                            mpi_communicator);
        else
          particle_records.emplace_back(
            time,
            points.write(dir, "particles", output_index, mpi_communicator));
      }

    if (parameters.output_fields.count("grid") > 0)
      {
        // The nodes of each body's own mesh; each rank writes the nodes whose
        // dofs it owns.
        // Per node, the status of the contacts that act on it: -1 none, 0 open,
        // 1 sticking, 2 sliding (the highest of several).
        const bool have_status =
          contact_forces.size() == 2 * contacts.size() &&
          contact_problem.n_contacts() == contacts.size();
        std::vector<std::vector<double>> node_status(fields.size());
        for (unsigned int b = 0; b < fields.size(); ++b)
          node_status[b].assign(fields[b].dofs.n_nodes(), -1.);
        for (unsigned int c = 0; c < contacts.size(); ++c)
          {
            const double status =
              have_status ?
                static_cast<double>(
                  contact_status(contact_problem, contact_forces, c)) :
                0.;
            for (const auto &[k, w] : contacts[c].nodes_a)
              node_status[contacts[c].body_a][k] =
                std::max(node_status[contacts[c].body_a][k], status);
            for (const auto &[k, w] : contacts[c].nodes_b)
              node_status[contacts[c].body_b][k] =
                std::max(node_status[contacts[c].body_b][k], status);
          }

        PointOutput<dim> nodes;
        nodes.reinit({{"body_id", 1},
                      {"mass", 1},
                      {"velocity", dim},
                      {"contact_force", dim},
                      {"contact_status", 1}});
        for (unsigned int b = 0; b < fields.size(); ++b)
          {
            const BodyField<dim> &field = fields[b];
            for (unsigned int k = 0; k < field.dofs.n_nodes(); ++k)
              {
                if (!field.dofs.locally_owned_dofs().is_element(k * dim))
                  continue;
                std::vector<double> data = {double(b), field.mass[k * dim]};
                for (unsigned int d = 0; d < dim; ++d)
                  data.push_back(field.velocity[k * dim + d]);
                for (unsigned int d = 0; d < dim; ++d)
                  data.push_back(field.contact_force.size() > 0 ?
                                   field.contact_force[k * dim + d] :
                                   0.);
                data.push_back(node_status[b][k]);
                nodes.add_point(grid.node_location(field.dofs.global_node(k)),
                                data);
              }
          }
        if (hdf5)
          nodes.write_hdf5(dir,
                           "grid",
                           output_index,
                           time,
                           grid_xdmf_entries,
                           mpi_communicator);
        else
          grid_records.emplace_back(
            time, nodes.write(dir, "grid", output_index, mpi_communicator));
      }

    if (parameters.output_fields.count("contacts") > 0)
      {
        // The contact points of the step (the same on every rank; rank 0
        // writes them): forces, gap and status (0 open, 1 sticking, 2 sliding).
        PointOutput<dim> contact_points;
        contact_points.reinit({{"body_a", 1},
                               {"body_b", 1},
                               {"wall", 1},
                               {"normal", dim},
                               {"force", dim},
                               {"normal_force", 1},
                               {"tangential_force", 1},
                               {"gap", 1},
                               {"status", 1}});
        const bool have_forces =
          contact_forces.size() == 2 * contacts.size() &&
          contact_problem.n_contacts() == contacts.size();
        if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
          for (unsigned int c = 0; c < contacts.size(); ++c)
            {
              const ContactPoint<dim> &contact = contacts[c];
              const double fn = have_forces ? contact_forces[2 * c] : 0.;
              const double ft = have_forces ? contact_forces[2 * c + 1] : 0.;
              const auto   id = [](const unsigned int i) {
                return i == numbers::invalid_unsigned_int ? -1. : double(i);
              };
              std::vector<double> data = {id(contact.body_a),
                                          id(contact.body_b),
                                          id(contact.wall)};
              for (unsigned int d = 0; d < dim; ++d)
                data.push_back(contact.normal[d]);
              const Tensor<1, dim> f =
                fn * contact.normal + ft * contact.tangent;
              for (unsigned int d = 0; d < dim; ++d)
                data.push_back(f[d]);
              data.push_back(fn);
              data.push_back(ft);
              data.push_back(contact.gap);
              data.push_back(
                have_forces ?
                  static_cast<double>(
                    contact_status(contact_problem, contact_forces, c)) :
                  0.);
              contact_points.add_point(contact.location, data);
            }
        if (hdf5)
          contact_points.write_hdf5(dir,
                                    "contacts",
                                    output_index,
                                    time,
                                    contact_xdmf_entries,
                                    mpi_communicator);
        else
          contact_records.emplace_back(time,
                                       contact_points.write(dir,
                                                            "contacts",
                                                            output_index,
                                                            mpi_communicator));
      }

    const auto &selected = parameters.output_fields;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        if (selected.count("outlines") > 0)
          {
            std::vector<std::vector<Point<dim>>> lines;
            for (const auto &outline : outlines)
              lines.push_back(outline.markers());
            const std::string name =
              "outlines-" + Utilities::int_to_string(output_index, 5) + ".vtu";
            write_outlines(dir + "/" + name, lines);
            outline_records.emplace_back(time, name);
            // The outlines are .vtu files in either format.
            write_pvd(dir + "/outlines.pvd", outline_records);
          }
        // The clouds' records only list their .pvtu files ('Output/Format
        // = vtu').
        if (!hdf5 && selected.count("particles") > 0)
          write_pvd(dir + "/particles.pvd", particle_records);
        if (!hdf5 && selected.count("grid") > 0)
          write_pvd(dir + "/grid.pvd", grid_records);
        if (!hdf5 && selected.count("contacts") > 0)
          write_pvd(dir + "/contacts.pvd", contact_records);
      }
    if (fields.size() > 1 && selected.count("bodies") > 0)
      write_body_table();
    ++output_index;
  }



  template <int dim>
  void
  Simulator<dim>::report_progress(const bool final)
  {
    if (!parameters.progress)
      return;
    const auto now = std::chrono::steady_clock::now();
    if (!final &&
        std::chrono::duration<double>(now - last_progress).count() < 1.0)
      return;
    last_progress = now;
    const double elapsed =
      std::chrono::duration<double>(now - start_wall_time).count();
    const double fraction =
      parameters.end_time > 0 ? std::min(1.0, time / parameters.end_time) : 1;
    const double remaining =
      fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    std::ostringstream line;
    line << "step " << step << "  t = " << std::scientific
         << std::setprecision(4) << time << " s  " << std::fixed
         << std::setprecision(1) << 100 * fraction << "%  "
         << "left ~" << std::setprecision(0) << remaining << " s  "
         << "Newton " << newton_iterations << "  sweeps " << contact_sweeps;
    pcout << line.str() << std::endl;
  }



  template <int dim>
  std::vector<std::vector<unsigned int>>
  Simulator<dim>::touching_bodies() const
  {
    std::vector<std::vector<unsigned int>> touching(fields.size());
    const bool have_forces   = contact_forces.size() == 2 * contacts.size();
    const bool have_impulses = contact_impulses.size() == 2 * contacts.size();
    for (unsigned int c = 0; c < contacts.size(); ++c)
      {
        const ContactPoint<dim> &contact = contacts[c];
        if (contact.body_b == numbers::invalid_unsigned_int)
          continue;
        const bool closed = (have_forces && contact_forces[2 * c] > 0) ||
                            (have_impulses && contact_impulses[2 * c] > 0);
        if (!closed)
          continue;
        touching[contact.body_a].push_back(contact.body_b);
        touching[contact.body_b].push_back(contact.body_a);
      }
    for (auto &list : touching)
      {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
      }
    return touching;
  }



  template <int dim>
  double
  Simulator<dim>::total_overlap_area() const
  {
    std::vector<std::pair<unsigned int, unsigned int>> pairs;
    for (const auto &contact : contacts)
      if (contact.body_b != numbers::invalid_unsigned_int)
        pairs.emplace_back(std::min(contact.body_a, contact.body_b),
                           std::max(contact.body_a, contact.body_b));
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    // The outlines are the same on every rank: no communication.
    double area = 0;
    for (const auto &[a, b] : pairs)
      area += overlap_area(outlines[a].markers(), outlines[b].markers());
    return area;
  }



  template <int dim>
  void
  Simulator<dim>::write_body_table()
  {
    using P               = PointProperty<dim>;
    const unsigned int nb = fields.size();
    // Per body: m, m x, m y, V, and the moments m x^2, m x y, m y^2.
    // With 'Solver/Reproducible sums', exact sums.
    constexpr unsigned int per = 7;
    TermSum                terms(nb * per, parameters.reproducible_sums);
    for (const auto &particle : particle_handler)
      {
        const auto         props = particle.get_properties();
        const unsigned int b     = static_cast<unsigned int>(props[P::body_id]);
        const double       m     = props[P::mass];
        const Point<dim>   x     = particle.get_location();
        const unsigned int s     = b * per;
        terms.add(s, m);
        terms.add(s + 1, m * x[0]);
        terms.add(s + 2, m * x[1]);
        terms.add(s + 3, props[P::volume]);
        terms.add(s + 4, m * x[0] * x[0]);
        terms.add(s + 5, m * x[0] * x[1]);
        terms.add(s + 6, m * x[1] * x[1]);
      }
    std::vector<double> sums;
    terms.sum_over_ranks(mpi_communicator, sums);
    if (Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
      return;

    const auto         touching = touching_bodies();
    std::ostringstream name;
    name << parameters.output_directory << "/bodies-" << std::setw(5)
         << std::setfill('0') << output_index << ".csv";
    std::ofstream out(name.str());
    out << "# time = " << std::setprecision(12) << time << "\n"
        << "id,cx,cy,area,contacts,elongation\n";
    out << std::setprecision(10);
    for (unsigned int b = 0; b < nb; ++b)
      {
        const double *s  = &sums[b * per];
        const double  m  = s[0];
        const double  cx = s[1] / m, cy = s[2] / m;
        // The points' inertia ellipse: elongation = a/b, its axes' ratio.
        const double xx = s[4] / m - cx * cx, xy = s[5] / m - cx * cy,
                     yy   = s[6] / m - cy * cy;
        const double mean = (xx + yy) / 2;
        const double radius =
          std::sqrt(std::max(0., (xx - yy) * (xx - yy) / 4 + xy * xy));
        const double lmin = mean - radius, lmax = mean + radius;
        out << b << ',' << cx << ',' << cy << ',' << s[3] << ','
            << touching[b].size() << ','
            << (lmin > 0 ? std::sqrt(lmax / lmin) : 0.) << '\n';
      }
    AssertThrow(out.good(), ExcMessage("Cannot write '" + name.str() + "'."));
  }



  template <int dim>
  void
  Simulator<dim>::write_final_packing() const
  {
    if (Utilities::MPI::this_mpi_process(mpi_communicator) != 0)
      return;
    std::vector<PackedDisk> disks;
    for (const auto &outline : outlines)
      {
        // The centroid of the outline polygon and the radius of its area.
        const auto &p    = outline.markers();
        double      area = 0, cx = 0, cy = 0;
        for (unsigned int i = 0; i < p.size(); ++i)
          {
            const Point<dim> &a     = p[i];
            const Point<dim> &b     = p[(i + 1) % p.size()];
            const double      cross = a[0] * b[1] - b[0] * a[1];
            area += cross / 2;
            cx += (a[0] + b[0]) * cross / 6;
            cy += (a[1] + b[1]) * cross / 6;
          }
        disks.push_back(
          {Point<2>(cx / area, cy / area), std::sqrt(area / numbers::PI)});
      }
    // Rigid grains of a preparation may overlap a little (their contacts
    // hold velocities, not positions): shrink the disks so that they at
    // most touch each other and the walls, and say by how much.
    double largest_cut = 0;
    for (unsigned int w = 0; w < wall_states.size(); ++w)
      for (auto &disk : disks)
        {
          Point<dim> c;
          c[0] = disk.center[0];
          c[1] = disk.center[1];
          const double distance =
            (c - wall_states[w].point) * parameters.walls[w].normal;
          if (distance < disk.radius)
            {
              largest_cut = std::max(largest_cut, disk.radius - distance);
              disk.radius = distance;
            }
        }
    std::vector<double> cut(disks.size(), 0.);
    for (unsigned int i = 0; i < disks.size(); ++i)
      for (unsigned int j = i + 1; j < disks.size(); ++j)
        {
          const double overlap = disks[i].radius + disks[j].radius -
                                 disks[i].center.distance(disks[j].center);
          cut[i] = std::max(cut[i], overlap / 2);
          cut[j] = std::max(cut[j], overlap / 2);
        }
    for (unsigned int i = 0; i < disks.size(); ++i)
      {
        disks[i].radius -= cut[i];
        largest_cut = std::max(largest_cut, cut[i]);
      }

    std::ostringstream comment;
    comment << "mpmcd packing: " << disks.size() << " disks at t = " << time
            << " s, step " << step;
    if (!parameters.box_walls.empty())
      comment << "\nbox width " << std::setprecision(12) << box_width()
              << " m, height " << box_height() << " m";
    comment << "\nradii reduced by at most " << std::setprecision(3)
            << largest_cut << " m so that no two disks and no disk and wall "
            << "overlap";
    write_packing(parameters.output_directory + "/" +
                    parameters.packing_output_file,
                  disks,
                  comment.str());
  }



  template class Simulator<2>;
} // namespace mpmcd
