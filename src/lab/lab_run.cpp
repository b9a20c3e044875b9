#include "lab/lab_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/adaptive_threads.hpp"
#include "core/serialize.hpp"
#include "engine/energy.hpp"

namespace rockdem {

std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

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

LabRun::LabRun(LabTest& test, Simulation& sim, const LabOptions& options)
    : test_(test),
      sim_(sim),
      o_(options),
      peak_(options.stop_fraction),
      rate_(options.loading_rate, 0) {}

const LabResult& LabRun::run(const std::function<void(const Progress&)>& progress,
                             const RecordHook& on_record) {
  if (finished()) return res_;
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  if (!started_) {
    rate_ = LoadingRate(o_.loading_rate, sim_.interactions().count(InteractionKind::kBond));
    test_.set_rate_factor(sim_, rate_.factor());  // before setup: the start velocities use it
    test_.setup(sim_);
    res_.time_step = sim_.time_step();
    res_.strain_rate = test_.strain_rate();
    set_rate(rate_.factor());
    cracks_at_record_ = sim_.crack_count();
    first_step_ = sim_.step_count();
    started_ = true;
  }
  res_.adaptive_rate = o_.loading_rate.adaptive;
  res_.quasi_static_rate = test_.quasi_static_rate(sim_.material());  // (not checkpointed)
  res_.stop_reason.clear();
  res_.interrupted = false;
  since_peak_ = -1.0;
  sim_.set_stage_timing(true);
  const StageTimes times0 = sim_.stage_times();
  const std::uint64_t rebuilds0 = sim_.neighbor_rebuilds();
  auto last_report = start;
  const std::uint64_t steps_here0 = sim_.step_count();

  AdaptiveThreads threads(o_.adapt_threads ? thread_count() : 1);
  const std::uint64_t fewer0 = res_.steps_with_fewer_threads;
  for (;;) {
    if (interrupt_flag().load(std::memory_order_relaxed)) {
      res_.stop_reason = "interrupted";
      res_.interrupted = true;
      break;
    }
    // The unbalanced-force ratio of a record needs the slot forces of its step.
    if (since_record_ + 1 >= every_ || sim_.step_count() + 1 - first_step_ >= o_.max_steps)
      sim_.keep_slot_forces();
    sim_.step();
    threads.step_done();
    res_.steps_with_fewer_threads = fewer0 + threads.steps_with_fewer();
    test_.control(sim_);
    const std::uint64_t done = sim_.step_count() - first_step_;

    // Cracks of this step, stamped with the current axial strain; the
    // result holds them from here on.
    if (!sim_.cracks().empty()) {
      const double eps = test_.loading() ? test_.axial_strain(sim_) : 0.0;
      for (const CrackEvent& c : sim_.cracks()) res_.cracks.push_back({c, eps});
      sim_.forget_cracks();
    }
    if (!test_.loading()) {
      if (done >= o_.max_steps) {
        res_.stop_reason = "maximum number of steps reached in the preparation stage";
        break;
      }
      continue;
    }
    ++loading_steps_;
    ++since_record_;
    sum_axial_ += test_.axial_stress(sim_);
    sum_lateral_ += test_.lateral_stress(sim_);
    ++summed_;
    // The step limit holds between records too (a record interval can be
    // long when the time step is tiny).
    if (since_record_ < every_ && done < o_.max_steps) continue;

    const double strain_before = res_.series.empty() ? 0.0 : res_.series.back().axial_strain;
    record();
    const Measurement& m = res_.series.back();
    // The loading rate for the next interval, from the bonds that broke in
    // this one.
    set_rate(rate_.update(sim_.crack_count() - cracks_at_record_, m.axial_strain - strain_before,
                          m.axial_strain, res_.strain_rate * test_.transit_time(sim_.material())));
    cracks_at_record_ = sim_.crack_count();
    const double q = m.axial_stress - m.lateral_stress;
    if (peak_.update(m.axial_strain, q, 20.0 * o_.record_strain))
      res_.stop_reason = "stress fell below the set fraction of the peak";
    if (m.axial_strain >= o_.max_strain) res_.stop_reason = "maximum axial strain reached";
    if (done >= o_.max_steps) res_.stop_reason = "maximum number of steps reached";

    const double secs = std::chrono::duration<double>(clock::now() - start).count();
    res_.steps = done;
    res_.wall_seconds = wall_before_ + secs;
    if (on_record) on_record(*this);  // stop_reason is set on the last record
    const auto now = clock::now();
    if (progress &&
        (now - last_report > std::chrono::milliseconds(500) || !res_.stop_reason.empty())) {
      last_report = now;
      Progress p;
      p.step = sim_.step_count();
      p.steps_per_second =
          secs > 0 ? static_cast<double>(sim_.step_count() - steps_here0) / secs : 0.0;
      p.axial_strain = m.axial_strain;
      p.stress = q;
      p.peak = peak_.peak();
      p.cracks = sim_.crack_count();
      // The strain limit bounds the end: the rest of it at the slowest rate
      // the loading can take.
      const double slowest = o_.loading_rate.adaptive ? o_.loading_rate.slowest : 1.0;
      const double left_steps =
          (o_.max_strain - m.axial_strain) / (slowest * res_.strain_rate * res_.time_step);
      p.eta_max_seconds =
          p.steps_per_second > 0 ? std::max(0.0, left_steps / p.steps_per_second) : -1.0;
      p.past_peak = peak_.past_peak() && peak_.peak() > 0;
      if (!p.past_peak) {
        since_peak_ = -1.0;
      } else {
        if (since_peak_ < 0.0) since_peak_ = secs;  // first report past this peak
        const double f = std::clamp((1.0 - q / peak_.peak()) / (1.0 - o_.stop_fraction), 0.0, 1.0);
        p.fraction = f;
        if (f > 0.05)
          p.eta_seconds = std::min((secs - since_peak_) * (1.0 - f) / f, p.eta_max_seconds);
      }
      if (!res_.stop_reason.empty()) {
        p.fraction = 1.0;
        p.eta_seconds = p.eta_max_seconds = 0.0;
      }
      progress(p);
    }
    if (!res_.stop_reason.empty()) break;
  }
  res_.steps = sim_.step_count() - first_step_;
  const double secs = std::chrono::duration<double>(clock::now() - start).count();
  res_.wall_seconds = wall_before_ + secs;
  const StageTimes& t = sim_.stage_times();
  res_.stage_seconds = {times_before_.neighbors + t.neighbors - times0.neighbors,
                        times_before_.interactions + t.interactions - times0.interactions,
                        times_before_.walls + t.walls - times0.walls,
                        times_before_.integrate + t.integrate - times0.integrate,
                        times_before_.events + t.events - times0.events};
  res_.neighbor_rebuilds = rebuilds_before_ + sim_.neighbor_rebuilds() - rebuilds0;
  // What a later resume adds to.
  wall_before_ = res_.wall_seconds;
  times_before_ = res_.stage_seconds;
  rebuilds_before_ = res_.neighbor_rebuilds;
  return res_;
}

void LabRun::set_rate(double factor) {
  test_.set_rate_factor(sim_, factor);
  every_ = static_cast<std::uint64_t>(std::clamp(
      std::round(o_.record_strain / (factor * res_.strain_rate * res_.time_step)), 1.0, 1e15));
}

void LabRun::record() {
  since_record_ = 0;
  Measurement m;
  m.step = sim_.step_count();
  m.time = sim_.time();
  m.axial_strain = test_.axial_strain(sim_);
  test_.strains(sim_, m.lateral_strain, m.volumetric_strain, m.gauge_axial_strain);
  m.axial_stress = sum_axial_ / static_cast<double>(summed_);
  m.lateral_stress = sum_lateral_ / static_cast<double>(summed_);
  sum_axial_ = sum_lateral_ = 0.0;
  summed_ = 0;
  m.tensile_cracks = sim_.tensile_cracks();
  m.shear_cracks = sim_.shear_cracks();
  m.kinetic_energy = kinetic_energy(sim_.particles());
  m.unbalanced = sim_.unbalanced_force_ratio();
  m.rate_factor = rate_.factor();  // the rate of the interval this record closes
  res_.series.push_back(m);
}

void LabRun::save(ArchiveWriter& a) const {
  sim_.save(a);
  test_.save(a);
  a.put(res_.series);
  a.put(res_.cracks);
  a.put(res_.time_step);
  a.put(res_.strain_rate);
  a.put(peak_);
  a.put(started_);
  a.put(every_);
  a.put(since_record_);
  a.put(cracks_at_record_);
  rate_.save(a);
  a.put(first_step_);
  a.put(loading_steps_);
  a.put(summed_);
  a.put(sum_axial_);
  a.put(sum_lateral_);
  a.put(res_.wall_seconds);
  a.put(res_.stage_seconds);
  a.put(res_.neighbor_rebuilds);
  a.put(res_.stop_reason);
  a.put(res_.interrupted);
  a.put(res_.steps);
}

void LabRun::load(ArchiveReader& a) {
  sim_.load(a);
  test_.load(a);
  a.get(res_.series);
  a.get(res_.cracks);
  a.get(res_.time_step);
  a.get(res_.strain_rate);
  a.get(peak_);
  a.get(started_);
  a.get(every_);
  a.get(since_record_);
  a.get(cracks_at_record_);
  rate_.load(a);
  a.get(first_step_);
  a.get(loading_steps_);
  a.get(summed_);
  a.get(sum_axial_);
  a.get(sum_lateral_);
  a.get(wall_before_);
  a.get(times_before_);
  a.get(rebuilds_before_);
  // A finished run's checkpoint (written before its results) holds its end.
  a.get(res_.stop_reason);
  a.get(res_.interrupted);
  a.get(res_.steps);
  res_.wall_seconds = wall_before_;
  res_.stage_seconds = times_before_;
  res_.neighbor_rebuilds = rebuilds_before_;
}

LabResult run_lab_test(LabTest& test, Simulation& sim, const LabOptions& options,
                       const std::function<void(const Progress&)>& progress,
                       const RecordHook& on_record) {
  LabRun run(test, sim, options);
  return run.run(progress, on_record);
}

}  // namespace rockdem
