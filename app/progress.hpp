// The progress line on stderr: rewritten in place on a terminal, a plain
// line every 10 s otherwise (logs, CI).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/format.h>

#include "lab/lab_run.hpp"

namespace rockdem::app {

class ProgressLine {
 public:
  explicit ProgressLine(std::string label, bool quiet = false)
      : label_(std::move(label)), quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}

  void show(const std::string& text) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!tty_ && now - last_ < std::chrono::seconds(10)) return;
    last_ = now;
    if (tty_)
      fmt::print(stderr, "\r\033[K{} {}", label_, text);
    else
      fmt::print(stderr, "{} {}\n", label_, text);
    dirty_ = tty_;
  }
  void lab(const Progress& p) {
    // No percent before the peak: the run ends a set drop after it.
    const std::string phase =
        p.past_peak ? fmt::format("{:3.0f}% of the post-peak drop, ETA {}", 100 * p.fraction,
                                  p.eta_seconds < 0 ? "?" : duration(p.eta_seconds))
                    : fmt::format("before the peak, at most {} more",
                                  p.eta_max_seconds < 0 ? "?" : duration(p.eta_max_seconds));
    show(fmt::format(
        "{}  {:6.0f} steps/s  eps1 {:.4f}%  stress {:.2f} MPa (peak {:.2f})  cracks {}", phase,
        p.steps_per_second, 100 * p.axial_strain, p.stress / 1e6, p.peak / 1e6, p.cracks));
  }
  void done() {
    if (dirty_) fmt::print(stderr, "\n");
    dirty_ = false;
  }
  ~ProgressLine() { done(); }

  // Whole seconds under an hour, whole minutes above: rounded first, then
  // split, so 59.6 s is "1m00s" and never "60s" or "2m60s".
  static std::string duration(double s) {
    const long long t = std::llround(std::max(0.0, s));
    if (t < 60) return fmt::format("{}s", t);
    if (t < 3600) return fmt::format("{}m{:02}s", t / 60, t % 60);
    const long long minutes = std::llround(std::max(0.0, s) / 60.0);
    return fmt::format("{}h{:02}m", minutes / 60, minutes % 60);
  }

 private:
  std::string label_;
  bool quiet_, tty_;
  bool dirty_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace rockdem::app
