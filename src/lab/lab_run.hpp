// The run loop of every lab test: step, control, record, stop after the
// peak; with checkpoints it can stop and continue bit for bit.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/crack.hpp"
#include "lab/lab_test.hpp"

namespace rockdem {

struct CrackRecord {
  CrackEvent event;
  double axial_strain;  // of the test when the bond broke
};

// What a run reports as it goes. Before the peak the end is not known (the
// run stops a set drop after a peak not yet seen): no fraction, only the
// time to the strain limit, which bounds it. Past the peak, the part of the
// drop to the stop fraction done, and an ETA from the drop's pace.
struct Progress {
  bool past_peak = false;
  double fraction = -1.0;  // of the post-peak drop done, 0..1; < 0 before the peak
  double steps_per_second = 0.0;
  double eta_seconds = -1.0;      // estimate past the peak, < 0 when unknown
  double eta_max_seconds = -1.0;  // to the strain limit: the run ends by then
  double axial_strain = 0.0;
  double stress = 0.0;  // deviator (UCS, triaxial) or tensile stress [Pa]
  double peak = 0.0;    // so far [Pa]
  std::size_t cracks = 0;
  std::uint64_t step = 0;
};

struct LabResult {
  std::vector<Measurement> series;
  std::vector<CrackRecord> cracks;
  std::string stop_reason;   // empty while running
  bool interrupted = false;  // stopped by a signal: the run can be resumed
  std::uint64_t steps = 0;
  double time_step = 0.0;
  double wall_seconds = 0.0;
  double strain_rate = 0.0;  // the base rate [1/s]; each record has its factor on it
  // The test's quasi-static default rate on this specimen [1/s]
  // (LabTest::quasi_static_rate): a configured rate is judged against it.
  double quasi_static_rate = 0.0;
  bool adaptive_rate = false;  // lab/loading_rate.hpp
  StageTimes stage_seconds;    // wall time per stage of step()
  std::uint64_t neighbor_rebuilds = 0;
  // Steps that AdaptiveThreads ran with fewer threads than asked for, in
  // this process (not kept by a checkpoint).
  std::uint64_t steps_with_fewer_threads = 0;
};

// The stop rule: track the peak of the deviator; stop once it has fallen to
// `fraction` of the peak, or at the maximum strain.
class PeakTracker {
 public:
  explicit PeakTracker(double fraction = 0.5) : fraction_(fraction) {}
  // Feeds one record; true when the run should stop.
  bool update(double strain, double stress, double min_peak_strain);
  double peak() const { return peak_; }
  double peak_strain() const { return peak_strain_; }
  bool past_peak() const { return past_; }

 private:
  double fraction_;
  double peak_ = 0.0, peak_strain_ = 0.0;
  bool past_ = false;
};

// Set by a signal handler: the run stops after the current step.
std::atomic<bool>& interrupt_flag();

class LabRun;
// Called after every record with the run so far (VTK frames, checkpoints);
// on the last record, the result's stop_reason is already set.
using RecordHook = std::function<void(const LabRun&)>;

class LabRun {
 public:
  LabRun(LabTest& test, Simulation& sim, const LabOptions& options);

  // Sets the test up (first run) and steps until the stop rule, an
  // interruption or the step limit ends the run. A run that has ended (or
  // was loaded from the checkpoint of one that had) returns its result as is.
  const LabResult& run(const std::function<void(const Progress&)>& progress = {},
                       const RecordHook& on_record = {});

  const LabResult& result() const { return res_; }
  bool finished() const { return !res_.stop_reason.empty() && !res_.interrupted; }
  const Simulation& sim() const { return sim_; }

  // Everything needed to continue: the simulation, the test's own state and
  // the loop's (records so far, peak, running sums). load() expects a
  // LabRun made from the same configuration and packing, not yet run.
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  double since_peak_ = -1.0;  // wall seconds of run() at the first report past the peak
  void record();
  void set_rate(double factor);
  void report(const std::function<void(const Progress&)>& progress, bool last);

  LabTest& test_;
  Simulation& sim_;
  LabOptions o_;
  LabResult res_;
  PeakTracker peak_;
  LoadingRate rate_;
  bool started_ = false;
  // Steps between two records (every_, set by the rate so that records are
  // record_strain apart) and since the last one.
  std::uint64_t every_ = 1, since_record_ = 0, first_step_ = 0, loading_steps_ = 0, summed_ = 0;
  std::size_t cracks_at_record_ = 0;
  double sum_axial_ = 0.0, sum_lateral_ = 0.0;
  double wall_before_ = 0.0;  // wall seconds of the part run before a resume
  StageTimes times_before_{};
  std::uint64_t rebuilds_before_ = 0;
};

// Runs test on sim until the stop rule ends it. `progress` is called about
// twice a second of wall time.
LabResult run_lab_test(LabTest& test, Simulation& sim, const LabOptions& options,
                       const std::function<void(const Progress&)>& progress = {},
                       const RecordHook& on_record = {});

}  // namespace rockdem
