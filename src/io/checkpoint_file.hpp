// Checkpoint files: a header (magic, format version, what the run is) and
// the archive of the run's state. Written as a new file then renamed, so a
// checkpoint on disk is always complete.
#pragma once

#include <string>

namespace rockdem {

inline constexpr const char* kCheckpointName = "checkpoint.bin";

void write_checkpoint(const std::string& path, const std::string& test, const std::string& state);

// Returns the state; throws Error (naming the file) when it is not a
// rockdem checkpoint of this version or is truncated. test receives the
// test the run is.
std::string read_checkpoint(const std::string& path, std::string& test);

}  // namespace rockdem
