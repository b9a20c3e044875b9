// Checkpoint files: a header (magic, format version, what the run is), the
// archive of the run's state and a checksum of all of it. Written as a new
// file then renamed, so a checkpoint on disk is always complete; the one it
// replaces is kept as the previous checkpoint, so a damaged file never costs
// the run.
#pragma once

#include <functional>
#include <string>

#include "core/serialize.hpp"

namespace rockdem {

inline constexpr const char* kCheckpointName = "checkpoint.bin";
inline constexpr const char* kPreviousCheckpointName = "checkpoint.prev.bin";

// Writes path; an existing file at path is first moved to previous. The
// state is what `state` puts in the archive it is given, called twice (to
// measure it, then to write it straight to the file): a run's state is its
// whole model, and held in memory on top of it, it would set the run's
// peak of memory. read_checkpoint() returns those bytes.
void write_checkpoint(const std::string& path, const std::string& test,
                      const std::function<void(ArchiveWriter&)>& state,
                      const std::string& previous = "");
// The same with the state's bytes made before.
void write_checkpoint(const std::string& path, const std::string& test, const std::string& state,
                      const std::string& previous = "");

// Returns the state; throws Error (naming the file) when it is not a
// rockdem checkpoint of this version, is truncated, or fails its checksum.
// test receives the test the run is.
std::string read_checkpoint(const std::string& path, std::string& test);

// True when path is a complete checkpoint of this version whose checksum holds.
bool checkpoint_verifies(const std::string& path);

// Whether results directory dir holds a run's checkpoint (either file): an
// interrupted run, or a finished test of run --tests not reported yet.
bool has_checkpoint(const std::string& dir);

}  // namespace rockdem
