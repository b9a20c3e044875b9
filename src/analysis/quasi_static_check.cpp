#include "analysis/quasi_static_check.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

namespace rockdem {

double quasi_static_rate_limit(const std::string& test) {
  return test == "tension" ? 2.0 : 4.0;
}

double rate_at_peak_over_quasi_static(const LabResult& r, const CurveAnalysis& a) {
  if (r.series.empty() || !(r.quasi_static_rate > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  const Measurement& peak = r.series[std::min(a.peak_index, r.series.size() - 1)];
  return r.strain_rate * peak.rate_factor / r.quasi_static_rate;
}

std::string loading_rate_warning(const LabResult& r, const CurveAnalysis& a,
                                 const std::string& test) {
  const double over = rate_at_peak_over_quasi_static(r, a);
  const double limit = quasi_static_rate_limit(test);
  // (A hair above the limit is the limit: the adaptive rate reaches 4 by
  // products of doubles.)
  if (!(over > limit * (1.0 + 1e-9))) return {};
  return fmt::format(
      "the loading rate at the peak, {:.3g} /s, is {:.3g} x the test's quasi-static rate on "
      "this specimen ({:.3g} /s; a {} test's peak was checked quasi-static up to {:g} x): the "
      "peak is a dynamic strength, higher than the quasi-static one (docs/loading_rate.md); "
      "leave test.strain_rate and strain_per_transit out, and the rate factors at their "
      "defaults",
      over * r.quasi_static_rate, over, r.quasi_static_rate,
      test == "tension" ? "tension" : "compression", limit);
}

}  // namespace rockdem
