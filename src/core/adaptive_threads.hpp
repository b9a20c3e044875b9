// The number of OpenMP threads that steps fastest now, chosen as a run goes.
//
// On a machine where other processes compete for the cores, a team of
// threads waits at every barrier for a member the system has descheduled,
// and a step with 2 threads can take many times as long as with 1. The
// governor times a quarter second of steps with the requested count and
// with fewer (the cores there are, their halves, and 1) and keeps the
// fastest (a larger count only when it is 10 % faster than a smaller). A
// count more than 20 % slower than the best so far is dropped after a
// first look (0.02 s from the switch), so that probing a clearly worse
// count costs a step or a few; the run's first window, of the requested
// count, is such a look too (the yardstick of the first round). It times
// them again after 1 s (a moment's load may have decided the first or a
// new choice), and after twice as long each time the choice stands (up to
// 40 s), since the load changes. Results do not depend on the thread count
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
  // Chooses among `requested`, the processors there are when they are
  // fewer (more threads than cores only wait for each other: 3 threads on
  // this 2-core machine chose 1 and ran at 0.6 of 2), their halves, and 1;
  // with requested <= 1 it does nothing.
  explicit AdaptiveThreads(int requested, int processors = processor_count())
      : requested_(requested) {
    if (requested > 1) candidates_.push_back(requested);
    for (int n = std::min(requested, processors); n > 1; n /= 2)
      if (n != requested) candidates_.push_back(n);
    if (requested > 1) candidates_.push_back(1);
    rate_.assign(candidates_.size(), 0.0);
    done_.assign(candidates_.size(), false);
    if (active()) switch_to(0, 0.0);  // no yardstick yet: no first look against one
  }
  // The calling thread's count as it was (the governor changes it).
  ~AdaptiveThreads() {
    if (active()) set_thread_count(requested_);
  }
  AdaptiveThreads(const AdaptiveThreads&) = delete;
  AdaptiveThreads& operator=(const AdaptiveThreads&) = delete;

  bool active() const { return candidates_.size() > 1; }
  int threads() const { return active() ? candidates_[current_] : requested_; }
  int requested() const { return requested_; }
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
    ++steps_;
    // A candidate clearly slower than the best of this round is dropped at
    // a first look, counted from the switch: on a busy machine a collapsed
    // count's first step alone takes 30 ms (0.7 ms on one thread), and a
    // look that waited for its untimed steps cost three of them. On a quiet
    // machine a single thread is 1.4-2.2x slower than two, and a whole
    // window of it cost a run about 1 % of its time per probe.
    const double looked = now - switched_at_;
    if (probing_ && best_rate_ > 0.0 && looked >= kFirstLook &&
        static_cast<double>(steps_) < kClearlySlower * best_rate_ * looked) {
      window_done(static_cast<double>(steps_) / looked, now);
      return;
    }
    if (steps_ <= kUntimedSteps) {  // the step after a switch pays for it: not timed
      since_ = now;
      return;
    }
    const double secs = now - since_;
    if (!probing_) {
      if (secs >= keep_) start_probing(now);
      return;
    }
    // The run's first window is a first look too: there is no yardstick
    // yet, and on a busy machine a whole window of a collapsed requested
    // count cost 0.3 s. The others are then looked at against it, and the
    // round's choice gets its whole window 1 s later.
    const double window = first_round_ && probed_ == 0 ? kFirstLook : kProbeSeconds;
    if (secs >= window) window_done(static_cast<double>(steps_ - kUntimedSteps) / secs, now);
  }

 private:
  using clock = std::chrono::steady_clock;
  static constexpr std::uint64_t kUntimedSteps = 2;
  static constexpr double kFirstLook = 0.02;       // [s] from a switch before a drop
  static constexpr double kClearlySlower = 0.8;    // of the round's best rate, at the first look
  static constexpr double kLargerWins = 1.1;       // a larger count's rate over a smaller's
  static constexpr double kProbeSeconds = 0.25;    // a window per candidate
  static constexpr double kConfirmSeconds = 1.0;   // after the first or a new choice
  static constexpr double kMaxKeepSeconds = 40.0;  // at most between probes

  // The current candidate's window is over, at `rate` steps per second:
  // the next candidate, or the round's choice.
  void window_done(double rate, double now) {
    rate_[current_] = rate;
    best_rate_ = std::max(best_rate_, rate);
    if (++probed_ < candidates_.size()) {
      switch_to(next_unprobed(), now);
      return;
    }
    // Every candidate timed: keep the fastest, a larger count only if it is
    // 10 % faster than the smaller. The timing is noisy and the two errors
    // do not cost the same: on a busy machine a team's rate swings from
    // window to window, and a count kept for one lucky window then steps at
    // a fraction of one thread's rate until it is checked again; a single
    // thread kept where two are less than 10 % faster loses under 10 % and
    // leaves a core to the others. The first choice and a new one are
    // checked again after kConfirmSeconds (another process may have had a
    // core for just that window); a choice that stands is kept twice as
    // long each time, up to kMaxKeepSeconds.
    std::size_t best = rate_.size() - 1;  // one thread
    for (std::size_t k = best; k-- > 0;)  // then ever larger counts
      if (rate_[k] > kLargerWins * rate_[best]) best = k;
    keep_ = best == choice_ ? std::min(2.0 * keep_, kMaxKeepSeconds) : kConfirmSeconds;
    first_round_ = false;
    choice_ = best;
    probing_ = false;
    switch_to(best, now);
  }

  // A round times the current choice first (a fresh yardstick), then the
  // others.
  void start_probing(double now) {
    probing_ = true;
    probed_ = 0;
    best_rate_ = 0.0;
    std::fill(done_.begin(), done_.end(), false);
    switch_to(choice_, now);
  }
  std::size_t next_unprobed() const {
    for (std::size_t k = 0; k < done_.size(); ++k)
      if (!done_[k]) return k;
    return 0;
  }
  void switch_to(std::size_t k, double now) {
    current_ = k;
    switched_at_ = now;
    done_[k] = true;
    set_thread_count(candidates_[k]);
    steps_ = 0;
  }

  int requested_;
  std::vector<int> candidates_;  // the requested count first, then fewer, 1 last
  std::vector<double> rate_;     // steps per second of each, last timed
  std::vector<bool> done_;       // timed in this round
  std::size_t current_ = 0, choice_ = 0, probed_ = 0;
  bool probing_ = true, first_round_ = true;
  double best_rate_ = 0.0, keep_ = kConfirmSeconds / 2;  // doubled by the first round
  std::uint64_t steps_ = 0, fewer_ = 0;
  double since_ = 0.0;        // the start of the timed window
  double switched_at_ = 0.0;  // the time of the last switch
};

}  // namespace rockdem
