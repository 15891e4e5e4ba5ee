#include <mpmcd/output/checkpoint.h>

#include <deal.II/base/exceptions.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace mpmcd
{
  namespace
  {
    const char magic[] = "mpmcd checkpoint 1\n";

    /**
     * 64-bit FNV-1a hash of @p data.
     */
    std::uint64_t
    checksum(const std::string &data)
    {
      std::uint64_t hash = 14695981039346656037ull;
      for (const unsigned char c : data)
        {
          hash ^= c;
          hash *= 1099511628211ull;
        }
      return hash;
    }
  } // namespace



  std::string
  checkpoint_filename(const std::string &directory)
  {
    return directory + "/checkpoint.bin";
  }



  void
  write_checkpoint_file(const std::string           &filename,
                        const std::string           &payload,
                        const std::function<void()> &interruption)
  {
    const std::string partial = filename + ".new";
    std::FILE        *file    = std::fopen(partial.c_str(), "wb");
    AssertThrow(file != nullptr,
                ExcMessage("Cannot write the checkpoint '" + partial +
                           "': " + std::strerror(errno) + "."));
    const std::uint64_t header[2] = {payload.size(), checksum(payload)};
    const std::size_t   half      = payload.size() / 2;
    bool                ok =
      std::fwrite(magic, 1, sizeof(magic) - 1, file) == sizeof(magic) - 1 &&
      std::fwrite(header, sizeof(header), 1, file) == 1 &&
      std::fwrite(payload.data(), 1, half, file) == half;
    if (ok && interruption)
      {
        std::fflush(file);
        interruption();
      }
    ok = ok &&
         std::fwrite(payload.data() + half, 1, payload.size() - half, file) ==
           payload.size() - half &&
         std::fflush(file) == 0 && ::fsync(fileno(file)) == 0;
    const int error = errno;
    ok              = std::fclose(file) == 0 && ok;
    AssertThrow(ok,
                ExcMessage("Cannot write the checkpoint '" + partial + "': " +
                           std::strerror(error) + ". The last checkpoint '" +
                           filename + "' is unchanged."));
    AssertThrow(std::rename(partial.c_str(), filename.c_str()) == 0,
                ExcMessage("Cannot rename the checkpoint '" + partial +
                           "' to '" + filename + "': " + std::strerror(errno) +
                           ". The last checkpoint is unchanged."));
  }



  std::string
  read_checkpoint_file(const std::string &filename)
  {
    std::ifstream in(filename, std::ios::binary);
    AssertThrow(in.good(),
                ExcMessage("Cannot resume: there is no checkpoint '" +
                           filename +
                           "' (--resume DIR names the output directory of a "
                           "run with 'Checkpoint/Interval' or 'Checkpoint/"
                           "Wall time interval' set)."));
    std::string start(sizeof(magic) - 1, '\0');
    in.read(start.data(), start.size());
    std::uint64_t header[2] = {0, 0};
    in.read(reinterpret_cast<char *>(header), sizeof(header));
    AssertThrow(in.good() && start == magic,
                ExcMessage("Cannot resume: '" + filename +
                           "' is not an mpmcd checkpoint."));
    std::string payload(header[0], '\0');
    in.read(payload.data(), payload.size());
    AssertThrow(in.gcount() == static_cast<std::streamsize>(header[0]) &&
                  checksum(payload) == header[1],
                ExcMessage("Cannot resume: the checkpoint '" + filename +
                           "' is incomplete or damaged (its length or "
                           "checksum does not match)."));
    return payload;
  }



  std::map<std::string, std::string>
  parameter_values(const ParameterHandler &prm)
  {
    std::ostringstream text;
    prm.print_parameters(text, ParameterHandler::ShortPRM);
    std::map<std::string, std::string> values;
    std::vector<std::string>           sections;
    std::istringstream                 in(text.str());
    std::string                        line;
    while (std::getline(in, line))
      {
        const auto first = line.find_first_not_of(' ');
        if (first == std::string::npos)
          continue;
        line = line.substr(first);
        if (line.rfind("subsection ", 0) == 0)
          sections.push_back(line.substr(11));
        else if (line == "end")
          {
            if (!sections.empty())
              sections.pop_back();
          }
        else if (line.rfind("set ", 0) == 0)
          {
            const auto  eq   = line.find(" =");
            std::string name = line.substr(4, eq - 4);
            name.erase(name.find_last_not_of(' ') + 1);
            std::string value =
              eq == std::string::npos ? std::string() : line.substr(eq + 2);
            value.erase(0, value.find_first_not_of(' '));
            std::string path;
            for (const auto &s : sections)
              path += s + "/";
            values[path + name] = value;
          }
      }
    return values;
  }



  bool
  may_change_on_restart(const std::string &path)
  {
    return path == "Time/End time" || path.rfind("Output/", 0) == 0 ||
           path.rfind("Checkpoint/", 0) == 0;
  }
} // namespace mpmcd
