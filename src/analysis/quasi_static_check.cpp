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
  const bool tension = test == "tension";
  // What to change depends on what was fast: a base rate given in the
  // config, or the adaptive factor on the default base. The latter happens
  // in tension at the defaults: few bonds break before a brittle tension
  // peak, so the factor is still up to 4 there (docs/loading_rate.md).
  std::string advice;
  if (r.strain_rate > r.quasi_static_rate * (1.0 + 1e-9))
    advice = "leave test.strain_rate and strain_per_transit out";
  else if (tension)
    advice =
        "the adaptive rate was still fast at this peak (few bonds broke before it): set "
        "test.transit_strain_fraction = 0.01, which holds such tension peaks within 1 % of half "
        "the base rate";
  else
    advice = "leave test.fastest_rate_factor at its default, 4";
  return fmt::format(
      "the loading rate at the peak, {:.3g} /s, is {:.3g} x the test's quasi-static rate on "
      "this specimen ({:.3g} /s; a {} test's peak was checked quasi-static up to {:g} x): the "
      "peak is a dynamic strength, higher than the quasi-static one (docs/loading_rate.md); {}",
      over * r.quasi_static_rate, over, r.quasi_static_rate, tension ? "tension" : "compression",
      limit, advice);
}

}  // namespace rockdem
