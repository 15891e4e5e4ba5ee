#ifndef mpmcd_output_postprocessor_h
#define mpmcd_output_postprocessor_h

#include <mpmcd/output/statistics.h>
#include <mpmcd/scene/parameters.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  template <int dim>
  class BackgroundGrid;
  template <int dim>
  class BodySystem;
  template <int dim>
  class ContactSet;
  template <int dim>
  class Walls;
  class TimeStepper;

  /**
   * What Newton's method of the last step counted, for the statistics and
   * the progress line: the simulator fills it after each step and passes
   * it to Postprocessor::record_statistics() and
   * Postprocessor::report_progress().
   */
  struct StepCounters
  {
    /** Newton iterations of the last step's solve (its last substep). */
    unsigned int newton_iterations = 0;
    /** Halvings of Newton increments that inverted a point, in that solve. */
    unsigned int newton_halvings = 0;
    /**
     * The largest displacement of a material point of a deformable body in
     * the last step (at its last Newton iterate).
     */
    double max_point_displacement = 0;
  };



  /**
   * The measurements and output of a run: the per-step statistics
   * (statistics.csv) with the energy balance that watches them, the
   * ParaView files of the fields, the body tables, the final packing and
   * the progress line. It holds the output's own state (the statistics,
   * the energy balance, the output index, the records of the files written
   * and the start of the wall clock) and reads the state of the scene only
   * through const views of the components, passed to each call.
   *
   * The statistics, energy balance and progress are implemented in
   * source/output/postprocessor.cc, the field files, body tables and final
   * packing in source/output/field_output.cc.
   */
  template <int dim>
  class Postprocessor
  {
  public:
    /**
     * The output of the scene @p parameters ('Output/...'), written by the
     * ranks of @p mpi_communicator. Writes nothing yet.
     */
    Postprocessor(const Parameters<dim> &parameters,
                  const MPI_Comm         mpi_communicator);

    /**
     * Append the step's row to the statistics and to statistics.csv in the
     * output directory (created at the first row, appended after), update
     * the energy balance with the step, and stop the run (throw) if the
     * state holds a NaN or infinity or the energy grew beyond 'Time/Energy
     * growth limit'. Call after every completed step (@p clock after its
     * end) and once before the first (step 0). Collective.
     * The output directory must exist (Simulator::prepare_output()).
     */
    void
    record_statistics(const TimeStepper     &clock,
                      const BodySystem<dim> &bodies,
                      const ContactSet<dim> &contacts,
                      const Walls<dim>      &walls,
                      const StepCounters    &counters);

    /**
     * Write the ParaView files of the current state ('Output/Fields',
     * 'Output/Format'): the material points, the bodies' nodes on the grid
     * @p grid, the contact points, the outlines and (more than one body)
     * the body table, and the .pvd/.xdmf records of all of them; then the
     * next output gets the next index. Collective.
     */
    void
    write_fields(const TimeStepper         &clock,
                 const BackgroundGrid<dim> &grid,
                 const BodySystem<dim>     &bodies,
                 const ContactSet<dim>     &contacts);

    /**
     * Write the packing at the end of the run ('Packing/Write file'): the
     * outlines as disks, shrunk so that they at most touch each other and
     * the walls. Rank 0 writes; collective.
     */
    void
    write_final_packing(const TimeStepper     &clock,
                        const BodySystem<dim> &bodies,
                        const Walls<dim>      &walls) const;

    /**
     * The file of 'Packing/Write file': an absolute path as it is, a
     * relative one relative to the output directory.
     */
    std::string
    packing_file() const;

    /**
     * Prepare the existing output directory before anything is written
     * into it: check that the file of 'Packing/Write file' can be written
     * (so that the packing is not lost at the end of the run), then, if
     * @p remove_earlier_run (a new run, not a resumed one), remove the
     * files that an earlier run
     * wrote there (frames, .pvd/.xdmf records, body tables, statistics,
     * checkpoint; see is_output_file()), so that the directory never mixes
     * two runs. Other files stay, a packing file too (it may be another
     * scene's input; the run replaces it at its end). Collective.
     */
    void
    prepare_directory(const bool remove_earlier_run) const;

    /**
     * Whether @p name, a file name in the output directory, is one that
     * mpmcd writes there (besides 'Packing/Write file').
     */
    static bool
    is_output_file(const std::string &name);

    /**
     * The one-line progress report ('Output/Progress'), at most once a
     * second unless @p final; @p contacts for the last step's sweeps,
     * @p counters for its Newton iterations.
     */
    void
    report_progress(const bool             final,
                    const TimeStepper     &clock,
                    const ContactSet<dim> &contacts,
                    const StepCounters    &counters);

    /**
     * The wall clock of the progress report starts at @p now (run_steps()
     * calls this before the first step it takes).
     */
    void
    start_clock(const std::chrono::steady_clock::time_point &now =
                  std::chrono::steady_clock::now());

    /**
     * Rewrite statistics.csv in the output directory with every row of the
     * statistics (after a restart has read them from a checkpoint). Rank 0
     * writes.
     */
    void
    rewrite_statistics_file() const;

    /**
     * The statistics collected so far.
     */
    const Statistics &
    get_statistics() const;

    /**
     * The statistics collected so far, to change (restart).
     */
    Statistics &
    get_statistics();

    /**
     * Write or read everything of the output a checkpoint must keep: the
     * output index, the energy balance, the statistics, the records of the
     * .pvd files and the XDMF time series.
     */
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int version);

  private:
    /**
     * The part of write_final_packing() on rank 0.
     */
    void
    write_packing_file(const TimeStepper     &clock,
                       const BodySystem<dim> &bodies,
                       const Walls<dim>      &walls) const;

    /**
     * Update the energy balance with the step just taken (@p clock after
     * it): @p energy the bodies' kinetic plus strain energy, @p mass_moment
     * the sum of m x over the points.
     */
    void
    update_energy_balance(const TimeStepper     &clock,
                          const ContactSet<dim> &contacts,
                          const Walls<dim>      &walls,
                          const double           energy,
                          const Tensor<1, dim>  &mass_moment);

    /**
     * Stop the run if the energy (@p energy, for the message) exceeds the
     * initial energy plus the work done by more than 'Time/Energy growth
     * limit' of the energy exchanged.
     */
    void
    check_energy_balance(const TimeStepper &clock, const double energy) const;

    /**
     * Per body: the bodies it touches in the current step (a contact with a
     * positive normal force or impulse), sorted.
     */
    std::vector<std::vector<unsigned int>>
    touching_bodies(const BodySystem<dim> &bodies,
                    const ContactSet<dim> &contacts) const;

    /**
     * The area covered by two bodies' outlines at once, summed over the
     * pairs of bodies with contact candidates: the pairs split over the
     * ranks and measured on threads, summed in their order.
     */
    double
    total_overlap_area(const BodySystem<dim> &bodies,
                       const ContactSet<dim> &contacts) const;

    /**
     * Write bodies-NNNNN.csv: per body its centroid, area, the number of
     * bodies it touches and its elongation. Collective (the sums); rank 0
     * writes.
     */
    void
    write_body_table(const TimeStepper     &clock,
                     const BodySystem<dim> &bodies,
                     const ContactSet<dim> &contacts);

    /** The scene. */
    const Parameters<dim> &parameters;
    /** The communicator. */
    MPI_Comm mpi_communicator;
    /** Standard output on rank 0 (the progress line). */
    ConditionalOStream pcout;

    /** The per-step measurements. */
    Statistics statistics;

    /**
     * Energy balance, updated by record_statistics(): the kinetic plus
     * strain energy at the start, the work done on the bodies since (by
     * walls and gravity), the sum of its magnitude per step, and what the
     * last step started from (its time, the sum of m x over the points, the
     * walls' points).
     */
    struct EnergyBalance
    {
      /** The kinetic plus strain energy at step 0. */
      double initial_energy = 0;
      /** The work done on the bodies since. */
      double work = 0;
      /** The sum of the work's magnitude per step. */
      double exchanged = 0;
      /** (energy - initial - work) / (initial + exchanged). */
      double relative_excess = 0;
      /** Time of the last update. */
      double time = 0;
      /** The sum of m x over the points at the last update. */
      Tensor<1, dim> mass_moment;
      /** The walls' points at the last update. */
      std::vector<Point<dim>> wall_points;
    } energy_balance;

    /** The index of the next output of the fields. */
    unsigned int output_index;
    /** The .pvd record of the particle files: (time, file). */
    std::vector<std::pair<double, std::string>> particle_records;
    /** The .pvd record of the grid files. */
    std::vector<std::pair<double, std::string>> grid_records;
    /** The .pvd record of the outline files. */
    std::vector<std::pair<double, std::string>> outline_records;
    /** The .pvd record of the contact files. */
    std::vector<std::pair<double, std::string>> contact_records;
    /**
     * The XDMF time series of the particle, grid and contact clouds written
     * with 'Output/Format = hdf5' (one entry per output, on every rank);
     * saved in checkpoints, so that a restarted run's .xdmf files still list
     * the outputs before the restart.
     */
    std::vector<XDMFEntry> particle_xdmf_entries;
    /** See particle_xdmf_entries. */
    std::vector<XDMFEntry> grid_xdmf_entries;
    /** See particle_xdmf_entries. */
    std::vector<XDMFEntry> contact_xdmf_entries;
    /** When the run (or its continuation) started, for the progress line. */
    std::chrono::steady_clock::time_point start_wall_time;
    /** When the last progress line was printed. */
    std::chrono::steady_clock::time_point last_progress;
  };



  template <int dim>
  template <class Archive>
  void
  Postprocessor<dim>::serialize(Archive &ar, const unsigned int)
  {
    ar &output_index;
    ar &energy_balance.initial_energy &energy_balance.work &energy_balance
      .exchanged &energy_balance.relative_excess &energy_balance
      .time &energy_balance.mass_moment &energy_balance.wall_points;
    ar                                  &statistics;
    ar &particle_records &grid_records &outline_records &contact_records;
    ar &particle_xdmf_entries &grid_xdmf_entries        &contact_xdmf_entries;
  }
} // namespace mpmcd

#endif
