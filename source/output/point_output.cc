#include <mpmcd/output/point_output.h>

#include <deal.II/base/utilities.h>

#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>

namespace mpmcd
{
  template <int dim>
  void
  PointOutput<dim>::reinit(const std::vector<Field> &f)
  {
    fields       = f;
    n_components = 0;
    for (const auto &field : fields)
      n_components += field.second;
    patches.clear();
  }



  template <int dim>
  void
  PointOutput<dim>::add_point(const Point<dim>          &point,
                              const std::vector<double> &data)
  {
    AssertDimension(data.size(), n_components);
    DataOutBase::Patch<0, dim> patch;
    patch.vertices[0] = point;
    patch.patch_index = patches.size();
    patch.data.reinit(n_components, 1);
    for (unsigned int i = 0; i < n_components; ++i)
      patch.data(i, 0) = data[i];
    patches.push_back(std::move(patch));
  }



  template <int dim>
  const std::vector<DataOutBase::Patch<0, dim>> &
  PointOutput<dim>::get_patches() const
  {
    return patches;
  }



  template <int dim>
  std::vector<std::string>
  PointOutput<dim>::get_dataset_names() const
  {
    std::vector<std::string> names;
    for (const auto &field : fields)
      for (unsigned int c = 0; c < field.second; ++c)
        names.push_back(field.first);
    return names;
  }



  template <int dim>
  std::vector<
    std::tuple<unsigned int,
               unsigned int,
               std::string,
               DataComponentInterpretation::DataComponentInterpretation>>
  PointOutput<dim>::get_nonscalar_data_ranges() const
  {
    std::vector<
      std::tuple<unsigned int,
                 unsigned int,
                 std::string,
                 DataComponentInterpretation::DataComponentInterpretation>>
                 ranges;
    unsigned int first = 0;
    for (const auto &field : fields)
      {
        if (field.second == dim)
          ranges.emplace_back(
            first,
            first + dim - 1,
            field.first,
            DataComponentInterpretation::component_is_part_of_vector);
        else if (field.second == dim * dim)
          ranges.emplace_back(
            first,
            first + dim * dim - 1,
            field.first,
            DataComponentInterpretation::component_is_part_of_tensor);
        first += field.second;
      }
    return ranges;
  }



  template <int dim>
  std::string
  PointOutput<dim>::write(const std::string &directory,
                          const std::string &base,
                          const unsigned int index,
                          const MPI_Comm     mpi_communicator) const
  {
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    const std::string stem = base + "-" + Utilities::int_to_string(index, 5);

    // deal.II's writers fail with a bare ExcIO on a stream that fails: the
    // stream's state names the file instead.
    const std::string piece_name =
      directory + "/" + stem + "." + Utilities::int_to_string(rank, 4) + ".vtu";
    std::ofstream piece(piece_name);
    try
      {
        this->write_vtu(piece);
      }
    catch (const ExceptionBase &)
      {
        piece.setstate(std::ios::badbit);
      }
    std::string error = close_output_file(piece, piece_name);

    if (rank == 0 && error.empty())
      {
        std::vector<std::string> pieces;
        for (unsigned int r = 0; r < n_ranks; ++r)
          pieces.push_back(stem + "." + Utilities::int_to_string(r, 4) +
                           ".vtu");
        const std::string record_name = directory + "/" + stem + ".pvtu";
        std::ofstream     record(record_name);
        try
          {
            this->write_pvtu_record(record, pieces);
          }
        catch (const ExceptionBase &)
          {
            record.setstate(std::ios::badbit);
          }
        error = close_output_file(record, record_name);
      }
    assert_written(error, mpi_communicator);
    return stem + ".pvtu";
  }



  template <int dim>
  void
  PointOutput<dim>::write_hdf5(const std::string      &directory,
                               const std::string      &base,
                               const unsigned int      index,
                               const double            time,
                               std::vector<XDMFEntry> &entries,
                               const MPI_Comm          mpi_communicator) const
  {
    // deal.II 9.4's write_hdf5_parallel() fails on a rank without patches
    // (it passes HDF5 no buffer), and its write_xdmf_file() reads the first
    // patch on rank 0. So the ranks that hold points write the file on a
    // communicator of their own, and the lowest of them, which has
    // patches, writes the .xdmf file and hands the new entry to the others.
    for (const auto &field : fields)
      AssertThrow(field.second <= 3,
                  ExcMessage("The HDF5 output cannot write the field '" +
                             field.first + "' of " +
                             std::to_string(field.second) +
                             " components: deal.II's XDMF writer keeps at "
                             "most three. Write its components as scalars."));
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const bool         have_points = !patches.empty();
    const unsigned int writer =
      Utilities::MPI::min(have_points ? rank : numbers::invalid_unsigned_int,
                          mpi_communicator);
    if (writer == numbers::invalid_unsigned_int)
      return;

    const std::string h5_name =
      base + "-" + Utilities::int_to_string(index, 5) + ".h5";
    MPI_Comm  writers;
    const int ierr = MPI_Comm_split(mpi_communicator,
                                    have_points ? 0 : MPI_UNDEFINED,
                                    rank,
                                    &writers);
    AssertThrowMPI(ierr);
    // The entry, and what went wrong on the writers (empty: nothing).
    std::pair<XDMFEntry, std::string> result;
    if (have_points)
      {
        try
          {
            // Every point is written, also where two coincide (the nodes of
            // two bodies at one grid node).
            DataOutBase::DataOutFilter filter(
              DataOutBase::DataOutFilterFlags(false, true));
            this->write_filtered_data(filter);
            this->write_hdf5_parallel(filter,
                                      directory + "/" + h5_name,
                                      writers);
            result.first =
              this->create_xdmf_entry(filter, h5_name, time, writers);
            if (rank == writer)
              {
                std::vector<XDMFEntry> all = entries;
                all.push_back(result.first);
                const std::string xdmf_name = directory + "/" + base + ".xdmf";
                this->write_xdmf_file(all, xdmf_name, MPI_COMM_SELF);
                AssertThrow(std::ifstream(xdmf_name).good(),
                            ExcMessage("Cannot write '" + xdmf_name + "'."));
              }
          }
        catch (const std::exception &)
          {
            result.second = "failed";
          }
        // A failure on any writer is reported by all ranks.
        if (Utilities::MPI::max(result.second.empty() ? 0 : 1, writers) > 0)
          result.second = "Cannot write the HDF5 output '" + directory + "/" +
                          h5_name + "' or '" + directory + "/" + base +
                          ".xdmf': is the output directory writable?";
        Utilities::MPI::free_communicator(writers);
      }
    result = Utilities::MPI::broadcast(mpi_communicator, result, writer);
    AssertThrow(result.second.empty(), ExcMessage(result.second));
    entries.push_back(result.first);
  }



  template <int dim>
  void
  write_outlines(
    const std::string                                           &filename,
    const std::vector<std::vector<Point<dim>>>                  &outlines,
    const std::vector<std::vector<std::array<unsigned int, 3>>> &triangles)
  {
    unsigned int n_points = 0;
    for (const auto &o : outlines)
      n_points += o.size();
    unsigned int n_cells = outlines.size();
    if (!triangles.empty())
      {
        n_cells = 0;
        for (const auto &t : triangles)
          n_cells += t.size();
      }

    std::ofstream out(filename);
    out << std::setprecision(10);
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n"
        << "<UnstructuredGrid>\n"
        << "<Piece NumberOfPoints=\"" << n_points << "\" NumberOfCells=\""
        << n_cells << "\">\n"
        << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
           "format=\"ascii\">\n";
    for (const auto &o : outlines)
      for (const auto &p : o)
        {
          for (unsigned int d = 0; d < 3; ++d)
            out << (d < dim ? p[d] : 0.) << ' ';
          out << '\n';
        }
    out << "</DataArray>\n</Points>\n<Cells>\n"
        << "<DataArray type=\"Int64\" Name=\"connectivity\" "
           "format=\"ascii\">\n";
    unsigned int first = 0;
    if (triangles.empty())
      {
        for (const auto &o : outlines)
          {
            for (unsigned int i = 0; i < o.size(); ++i)
              out << first + i << ' ';
            if (!o.empty())
              out << first;
            out << '\n';
            first += o.size();
          }
        out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
               "format=\"ascii\">\n";
        unsigned int offset = 0;
        for (const auto &o : outlines)
          {
            offset += o.size() + (o.empty() ? 0 : 1);
            out << offset << ' ';
          }
        out << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" "
               "format=\"ascii\">\n";
        for (unsigned int b = 0; b < outlines.size(); ++b)
          out << "4 ";
      }
    else
      {
        // VTK_TRIANGLE (5) cells.
        for (unsigned int b = 0; b < outlines.size(); ++b)
          {
            for (const auto &t : triangles[b])
              out << first + t[0] << ' ' << first + t[1] << ' ' << first + t[2]
                  << '\n';
            first += outlines[b].size();
          }
        out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
               "format=\"ascii\">\n";
        for (unsigned int c = 1; c <= n_cells; ++c)
          out << 3 * c << ' ';
        out << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" "
               "format=\"ascii\">\n";
        for (unsigned int c = 0; c < n_cells; ++c)
          out << "5 ";
      }
    out << "\n</DataArray>\n</Cells>\n<PointData Scalars=\"body_id\">\n"
        << "<DataArray type=\"Int32\" Name=\"body_id\" format=\"ascii\">\n";
    for (unsigned int b = 0; b < outlines.size(); ++b)
      for (unsigned int i = 0; i < outlines[b].size(); ++i)
        out << b << ' ';
    out << "\n</DataArray>\n</PointData>\n</Piece>\n</UnstructuredGrid>\n"
        << "</VTKFile>\n";
    const std::string error = close_output_file(out, filename);
    AssertThrow(error.empty(), ExcMessage(error));
  }



  void
  write_pvd(const std::string                                 &filename,
            const std::vector<std::pair<double, std::string>> &records)
  {
    std::ofstream out(filename);
    try
      {
        DataOutBase::write_pvd_record(out, records);
      }
    catch (const ExceptionBase &)
      {
        out.setstate(std::ios::badbit);
      }
    const std::string error = close_output_file(out, filename);
    AssertThrow(error.empty(), ExcMessage(error));
  }



  std::string
  close_output_file(std::ofstream &out, const std::string &filename)
  {
    errno = 0;
    if (out.is_open())
      out.close();
    if (!out.fail())
      return "";
    const int reason = errno;
    return "Cannot write the output file '" + filename + "'" +
           (reason != 0 ? " (" + std::string(std::strerror(reason)) + ")" :
                          std::string()) +
           ": free space on its disk or choose another 'Output/Directory'.";
  }



  void
  assert_written(const std::string &error, const MPI_Comm mpi_communicator)
  {
    const bool failed_here = !error.empty();
    const bool failed =
      Utilities::MPI::max(failed_here ? 1 : 0, mpi_communicator) == 1;
    AssertThrow(!failed,
                ExcMessage(failed_here ? error :
                                         "Cannot write an output file on "
                                         "another rank: free space on its "
                                         "disk or choose another "
                                         "'Output/Directory'."));
  }



  template class PointOutput<2>;
  template class PointOutput<3>;
  template void
  write_outlines(const std::string &,
                 const std::vector<std::vector<Point<2>>> &,
                 const std::vector<std::vector<std::array<unsigned int, 3>>> &);
  template void
  write_outlines(const std::string &,
                 const std::vector<std::vector<Point<3>>> &,
                 const std::vector<std::vector<std::array<unsigned int, 3>>> &);
} // namespace mpmcd
