// The run loop of every lab test: step, control, record, stop after the peak.
#pragma once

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

struct Progress {
  double fraction;       // estimate of the part done, 0..1
  double steps_per_second;
  double eta_seconds;    // estimate, < 0 when unknown
  double axial_strain;
  double stress;         // deviator (UCS, triaxial) or tensile stress [Pa]
  double peak;           // so far [Pa]
  std::size_t cracks;
  std::uint64_t step;
};

struct LabResult {
  std::vector<Measurement> series;
  std::vector<CrackRecord> cracks;
  std::string stop_reason;
  std::uint64_t steps = 0;
  double time_step = 0.0;
  double wall_seconds = 0.0;
  double strain_rate = 0.0;
  StageTimes stage_seconds;          // wall time per stage of step()
  std::uint64_t neighbor_rebuilds = 0;
};

// Called after every record with the run so far (VTK frames, checkpoints);
// on the last record, the result's stop_reason is already set.
using RecordHook = std::function<void(const Simulation&, const LabResult&)>;

// Runs test on sim until the stop rule ends it. `progress` is called about
// twice a second of wall time.
LabResult run_lab_test(LabTest& test, Simulation& sim, const LabOptions& options,
                       const std::function<void(const Progress&)>& progress = {},
                       const RecordHook& on_record = {});

// The stop rule: track the peak of the deviator; stop once it has fallen to
// `fraction` of the peak, or at the maximum strain.
class PeakTracker {
 public:
  explicit PeakTracker(double fraction) : fraction_(fraction) {}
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

}  // namespace rockdem
