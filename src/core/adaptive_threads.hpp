// The number of OpenMP threads that steps fastest now, chosen as a run goes.
//
// On a machine where other processes compete for the cores, a team of
// threads waits at every barrier for a member the system has descheduled,
// and a step with 2 threads can take many times as long as with 1. The
// governor times a quarter second of steps with the requested count and
// with fewer (its halves, and 1) and keeps the fastest; a count that is
// clearly slower is dropped after a first look. It times them again after
// 10 s (after 1 s when it has just changed its choice, which a moment's load
// may have caused), and after twice as long each time the choice stands (up
// to 40 s), since the load changes. Results do not depend on the thread count
// (core/parallel.hpp), so switching changes the speed only.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include "core/parallel.hpp"

namespace rockdem {

class AdaptiveThreads {
 public:
  // Chooses among `requested`, its halves and 1; with requested <= 1 it
  // does nothing.
  explicit AdaptiveThreads(int requested) : requested_(requested) {
    for (int n = requested; n > 1; n /= 2) candidates_.push_back(n);
    if (requested > 1) candidates_.push_back(1);
    rate_.assign(candidates_.size(), 0.0);
    done_.assign(candidates_.size(), false);
    if (active()) switch_to(0);
  }
  // The calling thread's count as it was (the governor changes it).
  ~AdaptiveThreads() {
    if (active()) set_thread_count(requested_);
  }
  AdaptiveThreads(const AdaptiveThreads&) = delete;
  AdaptiveThreads& operator=(const AdaptiveThreads&) = delete;

  bool active() const { return candidates_.size() > 1; }
  int threads() const { return active() ? candidates_[current_] : requested_; }
  // Steps taken with fewer threads than requested because they were faster.
  std::uint64_t steps_with_fewer() const { return fewer_; }

  // Called after every step.
  void step_done() {
    if (active()) step_done(std::chrono::duration<double>(clock::now().time_since_epoch()).count());
  }
  // The same at a given time [s] (tests give their own clock).
  void step_done(double now) {
    if (!active()) return;
    if (current_ != 0) ++fewer_;
    if (++steps_ <= kUntimedSteps) {  // the step after a switch pays for it: not timed
      since_ = now;
      return;
    }
    const double secs = now - since_;
    const double rate = static_cast<double>(steps_ - kUntimedSteps) / secs;
    if (!probing_) {
      if (secs >= keep_) start_probing();
      return;
    }
    // A candidate clearly slower than the best of this round is dropped at
    // a first look: on a busy machine its steps are the expensive ones.
    const bool clearly_slower = secs >= kFirstLook && rate < 0.5 * best_rate_;
    if (secs < kProbeSeconds && !clearly_slower) return;
    rate_[current_] = rate;
    best_rate_ = std::max(best_rate_, rate);
    if (++probed_ < candidates_.size()) {
      switch_to(next_unprobed());
      return;
    }
    // Every candidate timed: keep the fastest (the larger count unless a
    // smaller is 5 % faster: the timing is noisy). A new choice is checked
    // again after kConfirmSeconds (another process may have had a core for
    // just that window); a choice that stands is kept twice as long each
    // time, up to kMaxKeepSeconds.
    std::size_t best = 0;
    for (std::size_t k = 1; k < rate_.size(); ++k)
      if (rate_[k] > 1.05 * rate_[best]) best = k;
    keep_ = best == choice_ ? std::min(2.0 * keep_, kMaxKeepSeconds) : kConfirmSeconds;
    choice_ = best;
    probing_ = false;
    switch_to(best);
  }

 private:
  using clock = std::chrono::steady_clock;
  static constexpr std::uint64_t kUntimedSteps = 2;
  static constexpr double kFirstLook = 0.02;       // [s] of a candidate before dropping it
  static constexpr double kProbeSeconds = 0.25;    // a window per candidate
  static constexpr double kConfirmSeconds = 1.0;   // after a new choice
  static constexpr double kMaxKeepSeconds = 40.0;  // at most between probes

  // A round times the current choice first (a fresh yardstick), then the
  // others.
  void start_probing() {
    probing_ = true;
    probed_ = 0;
    best_rate_ = 0.0;
    std::fill(done_.begin(), done_.end(), false);
    switch_to(choice_);
  }
  std::size_t next_unprobed() const {
    for (std::size_t k = 0; k < done_.size(); ++k)
      if (!done_[k]) return k;
    return 0;
  }
  void switch_to(std::size_t k) {
    current_ = k;
    done_[k] = true;
    set_thread_count(candidates_[k]);
    steps_ = 0;
  }

  int requested_;
  std::vector<int> candidates_;  // the requested count first, 1 last
  std::vector<double> rate_;     // steps per second of each, last timed
  std::vector<bool> done_;       // timed in this round
  std::size_t current_ = 0, choice_ = 0, probed_ = 0;
  bool probing_ = true;
  double best_rate_ = 0.0, keep_ = 5.0;  // the requested count, confirmed: 10 s
  std::uint64_t steps_ = 0, fewer_ = 0;
  double since_ = 0.0;
};

}  // namespace rockdem
