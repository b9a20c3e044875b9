// Checkpoint files: a header (magic, format version, what the run is), the
// archive of the run's state and a checksum of all of it. Written as a new
// file then renamed, so a checkpoint on disk is always complete; the one it
// replaces is kept as the previous checkpoint, so a damaged file never costs
// the run.
#pragma once

#include <chrono>
#include <cstdint>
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

// When a run's next checkpoint is due: every `steps` steps or `minutes` of
// wall time since the last (0: not on that schedule), as output.checkpoint_*
// say.
class CheckpointSchedule {
 public:
  CheckpointSchedule(double minutes, std::uint64_t steps) : minutes_(minutes), steps_(steps) {}
  bool due(std::uint64_t step) const {
    const double since = std::chrono::duration<double>(Clock::now() - last_).count();
    return (steps_ > 0 && step - last_step_ >= steps_) ||
           (minutes_ > 0.0 && since >= 60 * minutes_);
  }
  // A checkpoint was written, or a run resumed, at `step`.
  void saved(std::uint64_t step) {
    last_ = Clock::now();
    last_step_ = step;
  }
  std::uint64_t last_step() const { return last_step_; }

 private:
  using Clock = std::chrono::steady_clock;
  double minutes_;
  std::uint64_t steps_;
  Clock::time_point last_ = Clock::now();
  std::uint64_t last_step_ = 0;
};

// Whether results directory dir holds a run's checkpoint (either file): an
// interrupted run, or a finished test of run --tests not reported yet.
bool has_checkpoint(const std::string& dir);

}  // namespace rockdem
