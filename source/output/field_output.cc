#include <mpmcd/base/exact_sum.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/body/point_properties.h>
#include <mpmcd/contact/contact_set.h>
#include <mpmcd/contact/contact_solver.h>
#include <mpmcd/contact/walls.h>
#include <mpmcd/grid/background_grid.h>
#include <mpmcd/output/point_output.h>
#include <mpmcd/output/postprocessor.h>
#include <mpmcd/scene/packing.h>
#include <mpmcd/time_integration/time_stepper.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace mpmcd
{
  template <int dim>
  void
  Postprocessor<dim>::write_fields(const TimeStepper         &clock,
                                   const BackgroundGrid<dim> &grid,
                                   const BodySystem<dim>     &bodies,
                                   const ContactSet<dim>     &contacts)
  {
    using P                = PointProperty<dim>;
    const std::string &dir = parameters.output.directory;

    const bool hdf5 = parameters.output.format == OutputFormat::hdf5;

    if (parameters.output.fields.count("particles") > 0)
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
        for (const auto &particle : bodies.get_particle_handler())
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
                            clock.time(),
                            particle_xdmf_entries,
                            mpi_communicator);
        else
          particle_records.emplace_back(
            clock.time(),
            points.write(dir, "particles", output_index, mpi_communicator));
      }

    if (parameters.output.fields.count("grid") > 0)
      {
        // The nodes of each body's own mesh; each rank writes the nodes whose
        // dofs it owns.
        // Per node, the status of the contacts that act on it: -1 none, 0 open,
        // 1 sticking, 2 sliding (the highest of several).
        const bool have_status =
          contacts.forces().size() == dim * contacts.n_contacts() &&
          contacts.problem().n_contacts() == contacts.n_contacts();
        std::vector<std::vector<double>> node_status(bodies.n_bodies());
        for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
          node_status[b].assign(bodies.body(b).field.dofs.n_nodes(), -1.);
        contacts.for_each_side(
          [&](const unsigned int c,
              const unsigned int b,
              const double,
              const std::vector<std::pair<unsigned int, double>> &nodes) {
            const double status =
              have_status ?
                static_cast<double>(
                  contact_status(contacts.problem(), contacts.forces(), c)) :
                0.;
            for (const auto &[k, w] : nodes)
              node_status[b][k] = std::max(node_status[b][k], status);
          });

        PointOutput<dim> nodes;
        nodes.reinit({{"body_id", 1},
                      {"mass", 1},
                      {"velocity", dim},
                      {"contact_force", dim},
                      {"contact_status", 1}});
        for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
          {
            const BodyField<dim> &field = bodies.body(b).field;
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
                           clock.time(),
                           grid_xdmf_entries,
                           mpi_communicator);
        else
          grid_records.emplace_back(
            clock.time(),
            nodes.write(dir, "grid", output_index, mpi_communicator));
      }

    if (parameters.output.fields.count("contacts") > 0)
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
          contacts.forces().size() == dim * contacts.n_contacts() &&
          contacts.problem().n_contacts() == contacts.n_contacts();
        if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
          for (unsigned int c = 0; c < contacts.n_contacts(); ++c)
            {
              const ContactPoint<dim> &contact = contacts[c];
              const double fn = have_forces ? contacts.forces()[dim * c] : 0.;
              // In 3D the magnitude of the tangential force.
              double ft = have_forces ? contacts.forces()[dim * c + 1] : 0.;
              if constexpr (dim == 3)
                if (have_forces)
                  ft = std::hypot(ft, contacts.forces()[dim * c + 2]);
              const auto id = [](const unsigned int i) {
                return i == numbers::invalid_unsigned_int ? -1. : double(i);
              };
              std::vector<double> data = {id(contact.body_a),
                                          id(contact.body_b),
                                          id(contact.wall)};
              for (unsigned int d = 0; d < dim; ++d)
                data.push_back(contact.normal[d]);
              const Tensor<1, dim> f =
                have_forces ? contacts.force_vector(c, contacts.forces()) :
                              Tensor<1, dim>();
              for (unsigned int d = 0; d < dim; ++d)
                data.push_back(f[d]);
              data.push_back(fn);
              data.push_back(ft);
              data.push_back(contact.gap);
              data.push_back(
                have_forces ?
                  static_cast<double>(
                    contact_status(contacts.problem(), contacts.forces(), c)) :
                  0.);
              contact_points.add_point(contact.location, data);
            }
        if (hdf5)
          contact_points.write_hdf5(dir,
                                    "contacts",
                                    output_index,
                                    clock.time(),
                                    contact_xdmf_entries,
                                    mpi_communicator);
        else
          contact_records.emplace_back(clock.time(),
                                       contact_points.write(dir,
                                                            "contacts",
                                                            output_index,
                                                            mpi_communicator));
      }

    // The files rank 0 writes: a failure stops every rank.
    const auto &selected = parameters.output.fields;
    std::string error;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      try
        {
          if (selected.count("outlines") > 0)
            {
              std::vector<std::vector<Point<dim>>> lines;
              for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
                lines.push_back(bodies.body(b).outline.markers());
              const std::string name =
                "outlines-" + Utilities::int_to_string(output_index, 5) +
                ".vtu";
              std::vector<std::vector<std::array<unsigned int, 3>>> triangles;
              if constexpr (dim == 3)
                for (unsigned int b = 0; b < bodies.n_bodies(); ++b)
                  triangles.push_back(bodies.body(b).outline.facets());
              write_outlines(dir + "/" + name, lines, triangles);
              outline_records.emplace_back(clock.time(), name);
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
      catch (const std::exception &e)
        {
          error = error_message(e);
        }
    if (bodies.n_bodies() > 1 && selected.count("bodies") > 0)
      try
        {
          write_body_table(clock, bodies, contacts);
        }
      catch (const std::exception &e)
        {
          error = error_message(e);
        }
    assert_written(error, mpi_communicator);
    ++output_index;
  }



  template <int dim>
  void
  Postprocessor<dim>::write_body_table(const TimeStepper     &clock,
                                       const BodySystem<dim> &bodies,
                                       const ContactSet<dim> &contacts)
  {
    using P               = PointProperty<dim>;
    const unsigned int nb = bodies.n_bodies();
    // Per body: m, m x, m y, V, and the moments m x^2, m x y, m y^2.
    // With 'Solver/Reproducible sums', exact sums.
    constexpr unsigned int per = 7;
    TermSum                terms(nb * per, parameters.solver.reproducible_sums);
    for (const auto &particle : bodies.get_particle_handler())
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

    const auto         touching = touching_bodies(bodies, contacts);
    std::ostringstream name;
    name << parameters.output.directory << "/bodies-" << std::setw(5)
         << std::setfill('0') << output_index << ".csv";
    std::ofstream out(name.str());
    out << "# time = " << std::setprecision(12) << clock.time() << "\n"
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
    const std::string error = close_output_file(out, name.str());
    AssertThrow(error.empty(), ExcMessage(error));
  }



  template <int dim>
  void
  Postprocessor<dim>::write_final_packing(const TimeStepper     &clock,
                                          const BodySystem<dim> &bodies,
                                          const Walls<dim>      &walls) const
  {
    std::string error;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      try
        {
          write_packing_file(clock, bodies, walls);
        }
      catch (const std::exception &e)
        {
          error = error_message(e);
        }
    assert_written(error, mpi_communicator);
  }



  template <int dim>
  void
  Postprocessor<dim>::write_packing_file(const TimeStepper     &clock,
                                         const BodySystem<dim> &bodies,
                                         const Walls<dim>      &walls) const
  {
    std::vector<PackedGrain<dim>> disks;
    for (unsigned int k = 0; k < bodies.n_bodies(); ++k)
      {
        const auto &p = bodies.body(k).outline.markers();
        if constexpr (dim == 2)
          {
            // The centroid of the outline polygon and the radius of its
            // area.
            double area = 0, cx = 0, cy = 0;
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
        else
          {
            // The centroid of the closed surface (tetrahedra from its first
            // marker) and the radius of a sphere of its volume.
            double         volume = 0;
            Tensor<1, dim> moment;
            for (const auto &t : bodies.body(k).outline.facets())
              {
                const Tensor<1, dim> a = p[t[0]] - p[0], b = p[t[1]] - p[0],
                                     c = p[t[2]] - p[0];
                const double v = scalar_product(a, cross_product_3d(b, c)) / 6;
                volume += v;
                moment += v * (a + b + c) / 4;
              }
            disks.push_back({p[0] + moment / volume,
                             std::cbrt(3 * volume / (4 * numbers::PI))});
          }
      }
    // Rigid grains of a preparation may overlap a little (their contacts
    // hold velocities, not positions): shrink the disks so that they at
    // most touch each other and the walls, and say by how much.
    double largest_cut = 0;
    for (unsigned int w = 0; w < walls.n_walls(); ++w)
      for (auto &disk : disks)
        {
          const double distance =
            (disk.center - walls.state(w).point) * parameters.walls[w].normal;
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
    comment << "mpmcd packing: " << disks.size()
            << (dim == 2 ? " disks" : " spheres") << " at t = " << clock.time()
            << " s, step " << clock.step();
    if (!parameters.box.walls.empty())
      {
        comment << "\nbox width " << std::setprecision(12) << walls.box_width();
        if (dim == 3)
          comment << " m, depth " << walls.box_depth();
        comment << " m, height " << walls.box_height() << " m";
      }
    comment << "\nradii reduced by at most " << std::setprecision(3)
            << largest_cut << " m so that no two grains and no grain and wall "
            << "overlap";
    write_packing(packing_file(), disks, comment.str());
  }



  template class Postprocessor<2>;
  template class Postprocessor<3>;
} // namespace mpmcd
