#ifndef mpmcd_output_point_output_h
#define mpmcd_output_point_output_h

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>

#include <array>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * A cloud of points with data (material points, or the nodes of the
   * bodies' meshes), written by each rank as one piece of a parallel VTU
   * file, or by all ranks into one HDF5 file with an XDMF time series,
   * through deal.II's DataOutInterface.
   */
  template <int dim>
  class PointOutput : public DataOutInterface<0, dim>
  {
  public:
    /**
     * A field: its name and number of components (1 scalar, dim vector,
     * dim*dim tensor).
     */
    using Field = std::pair<std::string, unsigned int>;

    /**
     * Start a new cloud with the given fields.
     */
    void
    reinit(const std::vector<Field> &fields);

    /**
     * Add a point with its data (the fields' components in order).
     */
    void
    add_point(const Point<dim> &point, const std::vector<double> &data);

    /**
     * Write `<directory>/<base>-NNNNN.<rank>.vtu` on every rank and the
     * `<base>-NNNNN.pvtu` record on rank 0; returns the record's name
     * (relative to the directory).
     */
    std::string
    write(const std::string &directory,
          const std::string &base,
          const unsigned int index,
          const MPI_Comm     mpi_communicator) const;

    /**
     * Write the points of all ranks into the one file
     * `<directory>/<base>-NNNNN.h5` (parallel HDF5; the ranks that hold
     * points write together), append its entry for @p time to the time
     * series @p entries and rewrite `<directory>/<base>.xdmf` with all of
     * them. Collective over @p mpi_communicator; @p entries must be the same
     * on every rank and stay so. A cloud without points on any rank (no
     * contacts) writes no file and adds no entry. Every field must have at
     * most three components (a vector of dim < 3 is padded with zeros).
     */
    void
    write_hdf5(const std::string      &directory,
               const std::string      &base,
               const unsigned int      index,
               const double            time,
               std::vector<XDMFEntry> &entries,
               const MPI_Comm          mpi_communicator) const;

  protected:
    const std::vector<DataOutBase::Patch<0, dim>> &
    get_patches() const override;

    std::vector<std::string>
    get_dataset_names() const override;

    std::vector<
      std::tuple<unsigned int,
                 unsigned int,
                 std::string,
                 DataComponentInterpretation::DataComponentInterpretation>>
    get_nonscalar_data_ranges() const override;

  private:
    std::vector<Field>                      fields;
    unsigned int                            n_components = 0;
    std::vector<DataOutBase::Patch<0, dim>> patches;
  };



  /**
   * Write the closed polylines @p outlines (one per body) as a serial VTU
   * file with a `body_id` point array; in 3D, with @p triangles (per body,
   * three marker indices each), the closed triangulated surfaces instead.
   */
  template <int dim>
  void
  write_outlines(const std::string                          &filename,
                 const std::vector<std::vector<Point<dim>>> &outlines,
                 const std::vector<std::vector<std::array<unsigned int, 3>>>
                   &triangles = {});

  /**
   * Write a `.pvd` record of (time, file) pairs.
   */
  void
  write_pvd(const std::string                                 &filename,
            const std::vector<std::pair<double, std::string>> &records);

  /**
   * Close @p out, the output file @p filename (flushing what it holds), and
   * return "" if all of it was written, else the message naming the file
   * and the reason (a full disk, say).
   */
  std::string
  close_output_file(std::ofstream &out, const std::string &filename);

  /**
   * Throw on every rank if @p error (this rank's message of a failed
   * write, "" if none) is not empty on any rank: so that a file that one
   * rank failed to write stops the run on all of them, without a hang.
   * Collective.
   */
  void
  assert_written(const std::string &error, const MPI_Comm mpi_communicator);
} // namespace mpmcd

#endif
