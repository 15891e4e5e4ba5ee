#ifndef mpmcd_output_checkpoint_h
#define mpmcd_output_checkpoint_h

#include <deal.II/base/parameter_handler.h>

#include <functional>
#include <map>
#include <string>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The checkpoint file of the output directory @p directory:
   * directory/checkpoint.bin.
   */
  std::string
  checkpoint_filename(const std::string &directory);

  /**
   * Write @p payload as a checkpoint to @p filename without ever leaving a
   * damaged file there: the bytes (a header with the length and a checksum,
   * then the payload) go to filename.new, are flushed to the disk, and only
   * then is filename.new renamed over @p filename. If @p interruption is set
   * it is called when half of the payload has been written (for tests of a
   * crash while writing). Throws with a message naming the file on failure.
   */
  void
  write_checkpoint_file(const std::string           &filename,
                        const std::string           &payload,
                        const std::function<void()> &interruption = {});

  /**
   * The payload of the checkpoint @p filename, after checking its header,
   * length and checksum. Throws with a message naming the file if it is
   * missing, incomplete or damaged.
   */
  std::string
  read_checkpoint_file(const std::string &filename);

  /**
   * Every entry of @p prm as path ("Section/Subsection/Name") and value.
   */
  std::map<std::string, std::string>
  parameter_values(const ParameterHandler &prm);

  /**
   * Whether a restart may change the parameter at @p path: 'Time/End time'
   * and everything under 'Output' and 'Checkpoint'. Everything else defines
   * the run that a checkpoint continues.
   */
  bool
  may_change_on_restart(const std::string &path);
} // namespace mpmcd

#endif
