#include <mpmcd/base/utilities.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/body/shape.h>
#include <mpmcd/contact/walls.h>

#include <deal.II/base/mpi.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace mpmcd
{
  template <int dim>
  void
  BodySystem<dim>::seed()
  {
    using P        = PointProperty<dim>;
    const double h = parameters.grid.cell_size;

    std::vector<Point<dim>>          positions;
    std::vector<std::vector<double>> properties;

    bodies.resize(parameters.bodies.size());
    for (unsigned int b = 0; b < parameters.bodies.size(); ++b)
      {
        const auto                       &body  = parameters.bodies[b];
        const std::unique_ptr<Shape<dim>> shape = body.create_shape();

        const auto seeds = seed_points(*shape,
                                       grid.lower_corner(),
                                       h,
                                       body.points_per_direction);
        // A body without points would have no mass: NaN in its statistics.
        AssertThrow(!seeds.empty(),
                    ExcMessage(
                      parameters.body_name(b) +
                      " is too small to hold a material point: a point is "
                      "seeded in each sub-cell (of size 'Grid/Cell size' / "
                      "'Points per cell' = " +
                      format_number(h / body.points_per_direction) +
                      " m) that the body covers by more than 0.1%, and it "
                      "covers none. Enlarge the body, "
                      "or reduce 'Grid/Cell size' or raise the body's 'Points "
                      "per cell'."));
        // The centre of the seeds, for the initial rotation.
        Point<dim> center;
        double     volume = 0;
        for (const auto &seed : seeds)
          {
            center += seed.volume * seed.location;
            volume += seed.volume;
          }
        if (volume > 0)
          center /= volume;
        for (const auto &seed : seeds)
          {
            std::vector<double> prop(P::n_properties, 0.);
            prop[P::mass]           = body.density * seed.volume;
            prop[P::volume]         = seed.volume;
            prop[P::initial_volume] = seed.volume;
            prop[P::body_id]        = b;
            for (unsigned int d = 0; d < dim; ++d)
              {
                prop[P::velocity + d] = body.velocity[d];
                // About the z axis through the centre (3D too).
                if (d < 2)
                  prop[P::velocity + d] +=
                    body.angular_velocity * (d == 0 ?
                                               -(seed.location[1] - center[1]) :
                                               seed.location[0] - center[0]);
                // The initial acceleration of the stress-free state, so that
                // the trapezoidal rule starts consistently.
                prop[P::acceleration + d] = parameters.physics.gravity_at(0)[d];
                prop[P::deformation_gradient + d * dim + d] = 1;
              }
            positions.push_back(seed.location);
            properties.push_back(prop);
          }
        const double spacing = parameters.contact.outline_spacing * h;
        if constexpr (dim == 3)
          bodies[b].outline.reinit(shape->outline(spacing),
                                   shape->surface_triangles(spacing));
        else
          bodies[b].outline.reinit(shape->outline(spacing));
        if (parameters.contact.outline_motion == OutlineMotion::points &&
            !body.rigid && !seeds.empty())
          {
            // Every rank has every seed: the nearest one needs no
            // communication. The ids are the indices in 'positions'.
            const std::size_t first = positions.size() - seeds.size();
            std::vector<types::particle_index> ids;
            std::vector<Tensor<1, dim>>        offsets;
            for (const auto &marker : bodies[b].outline.markers())
              {
                std::size_t best = first;
                for (std::size_t i = first; i < positions.size(); ++i)
                  if (positions[i].distance_square(marker) <
                      positions[best].distance_square(marker))
                    best = i;
                ids.push_back(best);
                offsets.push_back(marker - positions[best]);
              }
            bodies[b].outline.set_anchors(ids, offsets);
          }
      }

    // Every rank seeds every body the same way and inserts the points that
    // lie in its own cells.
    std::vector<types::particle_index> ids(positions.size());
    std::vector<double>                flat;
    flat.reserve(positions.size() * P::n_properties);
    for (unsigned int i = 0; i < positions.size(); ++i)
      {
        ids[i] = i;
        flat.insert(flat.end(), properties[i].begin(), properties[i].end());
      }
    insert_points(positions, ids, flat);
    n_initial_particles = particle_handler.n_global_particles();
    AssertThrow(n_initial_particles > 0,
                ExcMessage("The bodies have no material points: is 'Grid/"
                           "Cell size' larger than the bodies?"));
  }



  template <int dim>
  void
  BodySystem<dim>::insert_points(const std::vector<Point<dim>> &positions,
                                 const std::vector<types::particle_index> &ids,
                                 const std::vector<double> &properties)
  {
    const unsigned int n_properties = PointProperty<dim>::n_properties;
    AssertDimension(ids.size(), positions.size());
    AssertDimension(properties.size(), positions.size() * n_properties);
    // The owner of a point is found arithmetically on the uniform grid: a
    // table of the owned cells by their index (linear in the cells, where a
    // map cost a search per point).
    std::vector<typename Triangulation<dim>::active_cell_iterator> owned_cells(
      grid.n_cells());
    std::vector<bool> owned(grid.n_cells(), false);
    for (const auto &cell : grid.get_triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const std::uint64_t index =
            grid.cell_index(grid.cell_coordinates(cell->center()));
          owned_cells[index] = cell;
          owned[index]       = true;
        }
    for (unsigned int i = 0; i < positions.size(); ++i)
      {
        const std::uint64_t index =
          grid.cell_index(grid.cell_coordinates(positions[i]));
        if (!owned[index])
          continue;
        const auto      &cell = owned_cells[index];
        const Point<dim> reference =
          grid.get_mapping().transform_real_to_unit_cell(cell, positions[i]);
        particle_handler.insert_particle(
          positions[i],
          reference,
          ids[i],
          cell,
          ArrayView<const double>(properties.data() + i * n_properties,
                                  n_properties));
      }
    particle_handler.update_cached_numbers();
  }



  template <int dim>
  void
  BodySystem<dim>::set_walls(const Walls<dim> &walls)
  {
    this->walls = &walls;
  }



  template <int dim>
  bool
  BodySystem<dim>::point_domain_bounds(
    const Point<dim>                       &x,
    const double                            half_width,
    std::array<std::array<double, 2>, dim> &bounds) const
  {
    if (walls == nullptr)
      return false;
    bool cut = false;
    for (unsigned int d = 0; d < dim; ++d)
      bounds[d] = {{-std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity()}};
    for (unsigned int w = 0; w < walls->n_walls(); ++w)
      {
        const Tensor<1, dim> &n     = parameters.walls[w].normal;
        const Point<dim>     &plane = walls->state(w).point;
        unsigned int          m     = 0;
        for (unsigned int d = 1; d < dim; ++d)
          if (std::abs(n[d]) > std::abs(n[m]))
            m = d;
        // The plane's coordinate m above or below x.
        double y = plane[m];
        for (unsigned int e = 0; e < dim; ++e)
          if (e != m)
            y -= n[e] * (x[e] - plane[e]) / n[m];
        if (std::abs(x[m] - y) >= half_width)
          continue;
        cut = true;
        if (n[m] > 0)
          bounds[m][0] = std::max(bounds[m][0], y);
        else
          bounds[m][1] = std::min(bounds[m][1], y);
      }
    return cut;
  }



  template class BodySystem<2>;
  template class BodySystem<3>;
} // namespace mpmcd
