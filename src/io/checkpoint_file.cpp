#include "io/checkpoint_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "core/checksum.hpp"
#include "core/error.hpp"
#include "core/serialize.hpp"
#include "io/results.hpp"

namespace rockdem {

namespace {
constexpr const char* kMagic = "ROCKDEM-CHECKPOINT";
// 2: slot forces no longer stored; 3: the YADE-parity law (a state of the
// law before it would not continue the same run) and a checksum; 4: the end
// of a finished run (its checkpoint is written before its results); 5: the
// adaptive loading rate's state; 6: the gauge's axial strain in each record;
// 7: the triaxial test's gauge.
constexpr std::uint32_t kVersion = 7;

}  // namespace

void write_checkpoint(const std::string& path, const std::string& test, const std::string& state,
                      const std::string& previous) {
  ArchiveWriter a;
  a.put(std::string(kMagic));
  a.put(kVersion);
  a.put(std::string(ROCKDEM_VERSION));
  a.put(test);
  a.put(state);
  std::string bytes = a.bytes();
  const std::uint64_t sum = fnv1a(bytes);
  bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  if (!previous.empty() && std::filesystem::exists(path))
    std::filesystem::rename(path, previous);  // the last good one stays until this one is on disk
  write_file_atomically(path, bytes);
}

std::string read_checkpoint(const std::string& path, std::string& test) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot open checkpoint '{}': {}", path, std::strerror(errno)));
  std::stringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  try {
    ArchiveReader a(bytes);
    if (a.get<std::string>() != kMagic) throw Error("");
    const auto version = a.get<std::uint32_t>();
    if (version != kVersion)
      throw Error(
          fmt::format("'{}' is a checkpoint of format {}, this rockdem reads format {} (format {} "
                      "checkpoints were written before {}): start the run again",
                      path, version, kVersion, version,
                      version < 3 ? "the law followed YADE's JCFpm" : "this rockdem"));
    std::uint64_t sum = 0;
    if (bytes.size() < sizeof sum) throw Error("");
    std::memcpy(&sum, bytes.data() + bytes.size() - sizeof sum, sizeof sum);
    if (fnv1a(std::string_view(bytes).substr(0, bytes.size() - sizeof sum)) != sum)
      throw Error(fmt::format("'{}' is damaged: its checksum does not match its content", path));
    const std::string made_by = a.get<std::string>();
    if (made_by != ROCKDEM_VERSION)
      throw Error(
          fmt::format("'{}' was written by rockdem {}, this is {}: results would not "
                      "continue bit for bit",
                      path, made_by, ROCKDEM_VERSION));
    test = a.get<std::string>();
    return a.get<std::string>();
  } catch (const Error& e) {
    if (std::string(e.what()).empty() ||
        std::string(e.what()).find("truncated") != std::string::npos)
      throw Error(fmt::format("'{}' is not a complete rockdem checkpoint", path));
    throw;
  }
}

bool checkpoint_verifies(const std::string& path) {
  try {
    std::string test;
    read_checkpoint(path, test);
    return true;
  } catch (const Error&) {
    return false;
  }
}

bool has_checkpoint(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  return fs::exists(fs::path(dir) / kCheckpointName, ec) ||
         fs::exists(fs::path(dir) / kPreviousCheckpointName, ec);
}

}  // namespace rockdem
