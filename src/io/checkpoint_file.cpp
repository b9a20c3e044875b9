#include "io/checkpoint_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string_view>

#include <fmt/format.h>

#include "core/checksum.hpp"
#include "core/error.hpp"
#include "core/serialize.hpp"
#include "io/build_identity.hpp"
#include "io/results.hpp"

namespace rockdem {

namespace {
constexpr const char* kMagic = "ROCKDEM-CHECKPOINT";
// 2: slot forces no longer stored; 3: the YADE-parity law (a state of the
// law before it would not continue the same run) and a checksum; 4: the end
// of a finished run (its checkpoint is written before its results); 5: the
// adaptive loading rate's state; 6: the gauge's axial strain in each record;
// 7: the triaxial test's gauge; 8: a lab run's cracks held once (by its
// result, not also by the simulation); 9: whether a bond broke, for the
// adaptive loading rate's bound by the strain reached.
constexpr std::uint32_t kVersion = 9;

}  // namespace

void write_checkpoint(const std::string& path, const std::string& test,
                      const std::function<void(ArchiveWriter&)>& state,
                      const std::string& previous) {
  ArchiveWriter size = ArchiveWriter::counting();
  state(size);
  // The layout of an archive of magic, version, maker, test and the state
  // as a string, then the checksum of all of it.
  ArchiveWriter head;
  head.put(std::string(kMagic));
  head.put(kVersion);
  head.put(build_identity());
  head.put(test);
  head.put(static_cast<std::uint64_t>(size.size()));  // ArchiveWriter::put(string)'s length
  if (!previous.empty() && std::filesystem::exists(path))
    std::filesystem::rename(path, previous);  // the last good one stays until this one is on disk
  write_file_atomically(path, [&](std::ostream& file) {
    std::uint64_t sum = fnv1a({});  // of nothing yet
    const auto out = [&](std::string_view piece) {
      sum = fnv1a(piece, sum);
      file.write(piece.data(), static_cast<std::streamsize>(piece.size()));
    };
    out(head.bytes());
    ArchiveWriter body(out);
    state(body);
    body.flush();
    if (body.size() != size.size())  // the length in the head would not be the state's
      throw Error(fmt::format("the state of '{}' changed while it was written", path));
    file.write(reinterpret_cast<const char*>(&sum), sizeof sum);
  });
}

void write_checkpoint(const std::string& path, const std::string& test, const std::string& state,
                      const std::string& previous) {
  write_checkpoint(
      path, test, [&](ArchiveWriter& w) { w.put_bytes(state); }, previous);
}

std::string read_checkpoint(const std::string& path, std::string& test) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(fmt::format("cannot open checkpoint '{}': {}", path, std::strerror(errno)));
  // Read in one piece of the file's size (through a stringstream the bytes
  // were held twice more while the state was taken out of them).
  std::string bytes(static_cast<std::size_t>(std::max<std::streamoff>(in.tellg(), 0)), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in) throw Error(fmt::format("cannot read checkpoint '{}': {}", path, std::strerror(errno)));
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
    if (made_by != build_identity())
      throw Error(
          fmt::format("'{}' was written by rockdem {}, this is rockdem {}: results would not "
                      "continue bit for bit (continue it with the build that started it, or "
                      "start the run again)",
                      path, made_by, build_identity()));
    test = a.get<std::string>();
    // The state, moved to the front of the bytes read rather than copied
    // out of them (the reader reads them in place; it is not used after).
    const auto size = a.get<std::uint64_t>();
    const std::size_t at = a.position();
    if (at > bytes.size() - sizeof sum || size != bytes.size() - sizeof sum - at)
      throw Error("");  // the state is all there is before the checksum
    bytes.erase(0, at);
    bytes.resize(size);
    return bytes;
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
