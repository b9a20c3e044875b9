#include "lab/lab_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/energy.hpp"

namespace rockdem {

bool PeakTracker::update(double strain, double stress, double min_peak_strain) {
  if (stress > peak_) {
    peak_ = stress;
    peak_strain_ = strain;
    past_ = false;
    return false;
  }
  // A peak counts once the loading went well past the start (noise of the
  // first records) and the stress has clearly left it.
  if (peak_ > 0.0 && peak_strain_ >= min_peak_strain && stress < 0.95 * peak_) past_ = true;
  return past_ && stress <= fraction_ * peak_;
}

LabResult run_lab_test(LabTest& test, Simulation& sim, const LabOptions& o,
                       const std::function<void(const Progress&)>& progress,
                       const RecordHook& on_record) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  test.setup(sim);
  LabResult res;
  res.time_step = sim.time_step();
  res.strain_rate = test.strain_rate();
  const auto every = static_cast<std::uint64_t>(
      std::max(1.0, std::round(o.record_strain / (test.strain_rate() * res.time_step))));

  PeakTracker peak(o.stop_fraction);
  sim.set_stage_timing(true);
  const StageTimes times0 = sim.stage_times();
  const std::uint64_t rebuilds0 = sim.neighbor_rebuilds();
  std::size_t cracks_seen = sim.cracks().size();
  double sum_axial = 0.0, sum_lateral = 0.0;
  std::uint64_t summed = 0, loading_steps = 0;
  auto last_report = start;
  const std::uint64_t first_step = sim.step_count();

  for (;;) {
    sim.step();
    test.control(sim);
    const std::uint64_t done = sim.step_count() - first_step;

    // Cracks of this step, stamped with the current axial strain.
    if (sim.cracks().size() > cracks_seen) {
      const double eps = test.loading() ? test.axial_strain(sim) : 0.0;
      for (; cracks_seen < sim.cracks().size(); ++cracks_seen)
        res.cracks.push_back({sim.cracks()[cracks_seen], eps});
    }
    if (!test.loading()) {
      if (done >= o.max_steps) {
        res.stop_reason = "maximum number of steps reached in the preparation stage";
        break;
      }
      continue;
    }
    ++loading_steps;
    sum_axial += test.axial_stress(sim);
    sum_lateral += test.lateral_stress(sim);
    ++summed;
    if (loading_steps % every != 0) continue;

    Measurement m;
    m.step = sim.step_count();
    m.time = sim.time();
    m.axial_strain = test.axial_strain(sim);
    test.strains(sim, m.lateral_strain, m.volumetric_strain);
    m.axial_stress = sum_axial / static_cast<double>(summed);
    m.lateral_stress = sum_lateral / static_cast<double>(summed);
    sum_axial = sum_lateral = 0.0;
    summed = 0;
    m.tensile_cracks = sim.tensile_cracks();
    m.shear_cracks = sim.shear_cracks();
    m.kinetic_energy = kinetic_energy(sim.particles());
    m.unbalanced = unbalanced_force_ratio(sim.particles(), sim.interactions());
    res.series.push_back(m);

    const double q = m.axial_stress - m.lateral_stress;
    const bool stop_peak = peak.update(m.axial_strain, q, 20.0 * o.record_strain);
    if (stop_peak) res.stop_reason = "stress fell below the set fraction of the peak";
    if (m.axial_strain >= o.max_strain) res.stop_reason = "maximum axial strain reached";
    if (done >= o.max_steps) res.stop_reason = "maximum number of steps reached";
    if (on_record) on_record(sim, res);  // stop_reason is set on the last record

    const auto now = clock::now();
    if (progress && (now - last_report > std::chrono::milliseconds(500) || !res.stop_reason.empty())) {
      last_report = now;
      const double secs = std::chrono::duration<double>(now - start).count();
      Progress p;
      p.step = sim.step_count();
      p.steps_per_second = secs > 0 ? static_cast<double>(done) / secs : 0.0;
      p.axial_strain = m.axial_strain;
      p.stress = q;
      p.peak = peak.peak();
      p.cracks = sim.cracks().size();
      // Before the peak the end is unknown: count against the strain limit.
      // After it, against the drop still to come.
      double f = std::clamp(m.axial_strain / o.max_strain, 0.0, 1.0);
      if (peak.past_peak() && peak.peak() > 0)
        f = std::max(f, std::clamp((1.0 - q / peak.peak()) / (1.0 - o.stop_fraction), 0.0, 1.0));
      p.fraction = res.stop_reason.empty() ? f : 1.0;
      p.eta_seconds = f > 0.02 ? secs * (1.0 - f) / f : -1.0;
      progress(p);
    }
    if (!res.stop_reason.empty()) break;
  }
  res.steps = sim.step_count() - first_step;
  const StageTimes& t = sim.stage_times();
  res.stage_seconds = {t.neighbors - times0.neighbors, t.interactions - times0.interactions,
                       t.walls - times0.walls, t.integrate - times0.integrate,
                       t.events - times0.events};
  res.neighbor_rebuilds = sim.neighbor_rebuilds() - rebuilds0;
  res.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
  return res;
}

}  // namespace rockdem
