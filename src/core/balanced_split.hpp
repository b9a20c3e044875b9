// Fractions of a parallel loop's work, one per share, that follow the
// shares' measured speeds: equal amounts of work can take unequal times in
// different places (one share's slots go through the scalar law more often,
// another's sums read more lines the other core wrote), and a team waits
// for its slowest member. Only for loops whose results do not depend on the
// split (rockdem's sums have a fixed order whoever computes them).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace rockdem {

class BalancedSplit {
 public:
  // Even shares again when their number changes.
  void resize(std::size_t shares) {
    if (fraction_.size() == shares) return;
    fraction_.assign(shares, 1.0 / static_cast<double>(shares));
    seconds_.assign(shares, 0.0);
  }
  std::size_t shares() const { return fraction_.size(); }
  double fraction(std::size_t t) const { return fraction_[t]; }

  // Where share t of `items` starts (t = shares() gives items).
  std::size_t boundary(std::size_t t, std::size_t items) const {
    if (t >= fraction_.size()) return items;
    double before = 0.0;
    for (std::size_t u = 0; u < t; ++u) before += fraction_[u];
    return std::min(items,
                    static_cast<std::size_t>(std::llround(before * static_cast<double>(items))));
  }

  // The time share t took for its part this round.
  void record(std::size_t t, double seconds) { seconds_[t] = seconds; }

  // Moves every fraction a tenth of the way toward the one that would have
  // given equal times this round (a step's timing is noisy: a descheduled
  // thread looks slow for one round), each held within [1/2, 2] of an even
  // share before the fractions are scaled back to a sum of 1 (so none falls
  // far below half an even share).
  void update() {
    const std::size_t n = fraction_.size();
    if (n < 2) return;
    double speed_sum = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
      if (!(seconds_[t] > 0.0)) return;  // a share not timed this round
      speed_sum += fraction_[t] / seconds_[t];
    }
    const double even = 1.0 / static_cast<double>(n);
    double sum = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
      const double target = fraction_[t] / seconds_[t] / speed_sum;
      fraction_[t] =
          std::clamp(fraction_[t] + 0.1 * (target - fraction_[t]), 0.5 * even, 2.0 * even);
      sum += fraction_[t];
    }
    for (double& f : fraction_) f /= sum;
    std::fill(seconds_.begin(), seconds_.end(), 0.0);
  }

 private:
  std::vector<double> fraction_, seconds_;
};

}  // namespace rockdem
