#include <mpmcd/base/utilities.h>
#include <mpmcd/body/body_system.h>
#include <mpmcd/time_integration/newmark.h>

#include <deal.II/base/mpi.h>

#include <algorithm>

namespace mpmcd
{
  template <int dim>
  BodySystem<dim>::BodySystem(const Parameters<dim>     &parameters,
                              const BackgroundGrid<dim> &grid,
                              const TimeStepper         &clock,
                              const MPI_Comm             mpi_communicator)
    : parameters(parameters)
    , grid(grid)
    , clock(clock)
    , mpi_communicator(mpi_communicator)
    , particle_handler(grid.get_triangulation(),
                       grid.get_mapping(),
                       PointProperty<dim>::n_properties)
    , this_rank(Utilities::MPI::this_mpi_process(mpi_communicator))
  {
    make_vector_operations_serial();
  }



  template <int dim>
  bool
  BodySystem<dim>::tangent_is_constant() const
  {
    bool tangent_constant = true;
    for (const auto &body : parameters.bodies)
      tangent_constant = tangent_constant &&
                         (body.rigid || body.material->tangent_is_constant());
    return tangent_constant;
  }



  template <int dim>
  void
  BodySystem<dim>::predict()
  {
    const double dt = clock.step_size();
    // The trapezoidal displacement with a zero end acceleration.
    for (auto &body : bodies)
      {
        BodyField<dim> &field = body.field;
        for (unsigned int i = 0; i < field.displacement.size(); ++i)
          field.displacement[i] =
            Newmark::predicted_displacement(dt,
                                            field.velocity[i],
                                            field.acceleration[i]);
      }
  }



  template <int dim>
  void
  BodySystem<dim>::select_tangents_to_renew(const unsigned int k)
  {
    const unsigned int  nb               = bodies.size();
    const unsigned int  step             = clock.step();
    const bool          tangent_constant = tangent_is_constant();
    const TangentUpdate update           = parameters.solver.tangent_update;
    // A kept tangent whose mass term has drifted by more than 'Solver/
    // Tangent drift' of its diagonal anywhere is renewed. (The owners know
    // the diagonal: one exchange of the maxima.)
    if (k == 1 && update == TangentUpdate::when_needed)
      {
        std::vector<double> drift(nb, 0.);
        for (unsigned int b = 0; b < nb; ++b)
          if (bodies[b].field.factorised && !is_rigid(b) &&
              bodies[b].field.factorised_step != step &&
              bodies[b].owner ==
                Utilities::MPI::this_mpi_process(mpi_communicator))
            drift[b] = mass_drift(b);
        Utilities::MPI::max(drift, mpi_communicator, drift);
        for (unsigned int b = 0; b < nb; ++b)
          if (drift[b] > parameters.solver.tangent_drift)
            bodies[b].field.factorised = false;
      }
    if (k > 1)
      for (unsigned int b = 0; b < nb; ++b)
        if (!is_rigid(b) &&
            ((update == TangentUpdate::every_iteration && !tangent_constant) ||
             (update == TangentUpdate::when_needed && k == 3 &&
              bodies[b].field.factorised_step != step) ||
             (update == TangentUpdate::when_needed && k >= 4 &&
              !tangent_constant)))
          bodies[b].field.factorised = false;
  }



  template <int dim>
  typename BodySystem<dim>::StepStart
  BodySystem<dim>::save_step_start() const
  {
    StepStart start;
    for (const auto &body : bodies)
      start.push_back(body.rigid_state);
    return start;
  }



  template <int dim>
  void
  BodySystem<dim>::restore_step_start(const StepStart &start)
  {
    AssertDimension(start.size(), bodies.size());
    for (unsigned int b = 0; b < bodies.size(); ++b)
      bodies[b].rigid_state = start[b];
  }



  template <int dim>
  unsigned int
  BodySystem<dim>::n_bodies() const
  {
    return bodies.size();
  }



  template <int dim>
  const Body<dim> &
  BodySystem<dim>::body(const unsigned int b) const
  {
    AssertIndexRange(b, bodies.size());
    return bodies[b];
  }



  template <int dim>
  Body<dim> &
  BodySystem<dim>::body(const unsigned int b)
  {
    AssertIndexRange(b, bodies.size());
    return bodies[b];
  }



  template <int dim>
  const Particles::ParticleHandler<dim> &
  BodySystem<dim>::get_particle_handler() const
  {
    return particle_handler;
  }



  template <int dim>
  Particles::ParticleHandler<dim> &
  BodySystem<dim>::get_particle_handler()
  {
    return particle_handler;
  }



  template <int dim>
  unsigned int
  BodySystem<dim>::n_dofs() const
  {
    unsigned int n = 0;
    for (const auto &body : bodies)
      n += body.field.dofs.n_dofs();
    return n;
  }



  template <int dim>
  types::particle_index
  BodySystem<dim>::n_initial_points() const
  {
    return n_initial_particles;
  }



  template <int dim>
  void
  BodySystem<dim>::set_n_initial_points(const types::particle_index n)
  {
    n_initial_particles = n;
  }



  template <int dim>
  unsigned long int
  BodySystem<dim>::n_tangent_factorisations() const
  {
    return n_factorisations;
  }



  template <int dim>
  double
  BodySystem<dim>::owner_imbalance() const
  {
    return last_owner_imbalance;
  }



  template <int dim>
  double
  BodySystem<dim>::mean_owner_imbalance() const
  {
    return n_owner_choices > 0 ? sum_owner_imbalance / n_owner_choices : 1.;
  }



  template <int dim>
  double
  BodySystem<dim>::max_owner_imbalance() const
  {
    return largest_owner_imbalance;
  }



  template <int dim>
  void
  BodySystem<dim>::record_owner_balance()
  {
    // The owners and the bodies' dofs are known on every rank: no message.
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    std::vector<double> owned(n_ranks, 0.);
    double              total = 0;
    for (unsigned int b = 0; b < bodies.size(); ++b)
      if (!is_rigid(b))
        {
          owned[bodies[b].owner] += bodies[b].field.dofs.n_dofs();
          total += bodies[b].field.dofs.n_dofs();
        }
    last_owner_imbalance =
      total > 0 ?
        *std::max_element(owned.begin(), owned.end()) * n_ranks / total :
        1.;
    sum_owner_imbalance += last_owner_imbalance;
    largest_owner_imbalance =
      std::max(largest_owner_imbalance, last_owner_imbalance);
    ++n_owner_choices;
  }



  template <int dim>
  void
  BodySystem<dim>::renew_all_tangents()
  {
    renew_tangents = true;
  }



  template class BodySystem<2>;
  template class BodySystem<3>;
} // namespace mpmcd
