#include "io/checkpoint_file.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/serialize.hpp"
#include "io/results.hpp"

namespace rockdem {

namespace {
constexpr const char* kMagic = "ROCKDEM-CHECKPOINT";
constexpr std::uint32_t kVersion = 2;  // 2: slot forces no longer stored
}  // namespace

void write_checkpoint(const std::string& path, const std::string& test, const std::string& state) {
  ArchiveWriter a;
  a.put(std::string(kMagic));
  a.put(kVersion);
  a.put(std::string(ROCKDEM_VERSION));
  a.put(test);
  a.put(state);
  write_file_atomically(path, a.bytes());
}

std::string read_checkpoint(const std::string& path, std::string& test) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot open checkpoint '{}'", path));
  std::stringstream s;
  s << in.rdbuf();
  try {
    ArchiveReader a(s.str());
    if (a.get<std::string>() != kMagic) throw Error("");
    const auto version = a.get<std::uint32_t>();
    if (version != kVersion)
      throw Error(fmt::format("'{}' is a checkpoint of format {}, this rockdem reads format {}",
                              path, version, kVersion));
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

}  // namespace rockdem
