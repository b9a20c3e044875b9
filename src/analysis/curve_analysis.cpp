#include "analysis/curve_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockdem {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  f.n = x.size();
  if (f.n < 2) return f;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= f.n;
  my /= f.n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  f.r2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1.0;
  return f;
}

// False for NaN (a test without a gauge).
bool is_elastic_poisson_ratio(double nu) {
  return nu > -1.0 && nu < 0.5;
}

namespace {

// E and nu (the platens' and the gauge's) over the records up to the peak
// that in_window(i) takes, with the first and last of them.
struct WindowFit {
  ElasticFit elastic;
  std::size_t first = 0, last = 0;  // first > last: none
};

template <class InWindow>
WindowFit fit_window(const std::vector<Measurement>& s, std::size_t peak_index,
                     InWindow in_window) {
  std::vector<double> e1, sq, e3, e1_gauge;
  WindowFit f;
  f.first = s.size();
  for (std::size_t i = 0; i <= peak_index; ++i) {
    if (!in_window(i)) continue;
    e1.push_back(s[i].axial_strain);
    sq.push_back(s[i].axial_stress - s[i].lateral_stress);
    e3.push_back(s[i].lateral_strain);
    e1_gauge.push_back(s[i].gauge_axial_strain);
    f.first = std::min(f.first, i);
    f.last = i;
  }
  ElasticFit& e = f.elastic;
  const LineFit stiffness = fit_line(e1, sq);
  e.young_modulus = stiffness.slope;
  e.poisson_ratio = -fit_line(e1, e3).slope;
  e.points = stiffness.n;
  const bool gauged = !e1_gauge.empty() && std::none_of(e1_gauge.begin(), e1_gauge.end(),
                                                        [](double x) { return std::isnan(x); });
  const LineFit gauge_stiffness = gauged ? fit_line(e1_gauge, sq) : LineFit{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  e.gauge_young_modulus = gauge_stiffness.n >= 2 ? gauge_stiffness.slope : nan;
  e.gauge_poisson_ratio = gauge_stiffness.n >= 2 ? -fit_line(e1_gauge, e3).slope : nan;
  return f;
}

// A window that starts at `from` and ends at `to`, before the first crack:
// from the same start while that leaves 2 % of the strength before the
// crack, else from 2 % of it while 4 % is left, else none ({0, 0}). In the
// window's units: fractions of the peak (strength 1) or stresses.
PeakFractions start_before_crack(double from, double to, double strength) {
  if (to >= from + 0.02 * strength) return {from, to};
  if (to >= 0.04 * strength) return {0.02 * strength, to};
  return {};
}

}  // namespace

PeakFractions window_before_first_crack(const CurveAnalysis& a, const CurveAnalysisOptions& o) {
  if (!a.valid || o.fit_stress_to > 0.0 || a.cracks_in_fit_window == 0 ||
      !std::isfinite(a.first_crack_stress))
    return {};
  double to = std::floor(100 * a.first_crack_stress / a.peak_stress) / 100;
  if (to * a.peak_stress >= a.first_crack_stress) to -= 0.01;  // the crack's record outside
  if (to >= o.fit_to) return {};
  return start_before_crack(o.fit_from, to, 1.0);
}

CurveAnalysis analyse_curve(const std::vector<Measurement>& s, const CurveAnalysisOptions& o) {
  CurveAnalysis a;
  if (s.size() < 3) return a;
  auto q = [&](std::size_t i) { return s[i].axial_stress - s[i].lateral_stress; };
  for (std::size_t i = 0; i < s.size(); ++i)
    if (q(i) > a.peak_stress) {
      a.peak_stress = q(i);
      a.peak_index = i;
    }
  if (a.peak_stress <= 0) return a;
  const Measurement& pk = s[a.peak_index];
  a.peak_strain = pk.axial_strain;
  a.peak_axial_stress = pk.axial_stress;
  a.residual_stress = q(s.size() - 1);
  for (std::size_t i = a.peak_index + 1; i < s.size() && !a.peak_passed; ++i)
    a.peak_passed = q(i) < (1.0 - kPeakPassedDrop) * a.peak_stress;
  a.cracks_at_peak = pk.tensile_cracks + pk.shear_cracks;
  a.tensile_at_peak = pk.tensile_cracks;
  a.shear_at_peak = pk.shear_cracks;

  // The stress windows, on a weak test scaled to its own peak.
  const double window_scale =
      o.fit_strength > 0.0 && a.peak_stress < o.fit_strength ? a.peak_stress / o.fit_strength : 1.0;
  a.fit_stress_from = window_scale * o.fit_stress_from;
  a.fit_stress_to = window_scale * o.fit_stress_to;
  a.initial_stress_to = window_scale * o.initial_stress_to;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto cracks = [&](std::size_t i) { return s[i].tensile_cracks + s[i].shear_cracks; };
  a.first_crack_stress = a.first_crack_strain = nan;
  std::size_t first_crack = a.peak_index + 1;  // its record; past the peak: none before it
  for (std::size_t i = 0; i <= a.peak_index; ++i)
    if (cracks(i) > 0) {
      a.first_crack_stress = q(i);
      a.first_crack_strain = s[i].axial_strain;
      first_crack = i;
      break;
    }
  for (std::size_t i = 0; i <= a.peak_index; ++i)
    a.max_unbalanced_before_peak = std::max(a.max_unbalanced_before_peak, s[i].unbalanced);

  // E and nu over the fit range of the rising part.
  auto of_peak = [&](double from, double to) {
    return [&, from, to](std::size_t i) {
      const double r = q(i) / a.peak_stress;
      return r >= from && r <= to;
    };
  };
  const WindowFit fit =
      o.fit_stress_to > 0.0
          ? fit_window(
                s, a.peak_index,
                [&](std::size_t i) { return q(i) >= a.fit_stress_from && q(i) <= a.fit_stress_to; })
          : fit_window(s, a.peak_index, of_peak(o.fit_from, o.fit_to));
  auto cracks_inside = [&](const WindowFit& w) {
    return w.first <= w.last ? cracks(w.last) - cracks(w.first) : 0;
  };
  a.cracks_in_fit_window = cracks_inside(fit);
  a.cracks_before_fit_window = fit.first <= fit.last ? cracks(fit.first) : 0;
  a.young_modulus = fit.elastic.young_modulus;
  a.poisson_ratio = fit.elastic.poisson_ratio;
  a.poisson_is_elastic = is_elastic_poisson_ratio(a.poisson_ratio);
  a.gauge_young_modulus = fit.elastic.gauge_young_modulus;
  a.gauge_poisson_ratio = fit.elastic.gauge_poisson_ratio;
  a.gauge_poisson_is_elastic = is_elastic_poisson_ratio(a.gauge_poisson_ratio);
  a.fit_points = fit.elastic.points;
  a.valid = fit.elastic.points >= 2 && a.young_modulus > 0;
  // The same again before the first crack, when it fell inside the window.
  if (const PeakFractions before = window_before_first_crack(a, o); before.to > 0.0) {
    a.before_first_crack = fit_window(s, a.peak_index, of_peak(before.from, before.to)).elastic;
    a.before_first_crack.from = before.from;
    a.before_first_crack.to = before.to;
  }
  if (!o.compression || !a.valid) return a;

  // Crack damage: the largest volumetric strain before the peak.
  std::size_t cd = 0;
  for (std::size_t i = 0; i <= a.peak_index; ++i)
    if (s[i].volumetric_strain > s[cd].volumetric_strain) cd = i;

  // Crack initiation: the volumetric strain leaves its linear elastic trend
  // (eps_v against q over the start of the loading) by more than the
  // threshold and does not come back before the peak.
  std::vector<double> qs, ev;
  for (std::size_t i = 0; i <= a.peak_index; ++i) {
    const double r = q(i) / a.peak_stress;
    if (r < o.ci_fit_from || r > o.ci_fit_to) continue;
    qs.push_back(q(i));
    ev.push_back(s[i].volumetric_strain);
  }
  // The initial E and nu over the same range, or calibration's stress window.
  WindowFit initial;
  if (o.initial_stress_to <= 0.0) {
    initial = fit_window(s, a.peak_index, of_peak(o.ci_fit_from, o.ci_fit_to));
  } else {
    // Before the first crack when it falls inside the window, by the rule
    // of window_before_first_crack in stresses (the strength: the one the
    // window was set from); the whole window, cracks and all, when none.
    a.initial_stress_from = a.fit_stress_from;
    std::size_t end = a.peak_index + 1;  // the records [0, end) it may use
    const double strength = o.fit_strength > 0.0 ? window_scale * o.fit_strength : a.peak_stress;
    if (o.initial_before_first_crack && first_crack < end &&
        a.first_crack_stress <= a.initial_stress_to)
      if (const PeakFractions w =
              start_before_crack(a.fit_stress_from, a.first_crack_stress, strength);
          w.to > 0.0) {
        end = first_crack;
        a.initial_stress_from = w.from;
        a.initial_stress_to = w.to;
      }
    initial = fit_window(s, a.peak_index, [&](std::size_t i) {
      return i < end && q(i) >= a.initial_stress_from && q(i) <= a.initial_stress_to;
    });
    a.cracks_in_initial_window = cracks_inside(initial);
  }
  if (initial.elastic.points >= 2) {  // else not measured (NaN), not the 0 of an empty fit
    a.initial_poisson_ratio = initial.elastic.poisson_ratio;
    a.initial_young_modulus = initial.elastic.young_modulus;
    a.initial_gauge_young_modulus = initial.elastic.gauge_young_modulus;
    a.initial_gauge_poisson_ratio = initial.elastic.gauge_poisson_ratio;
  }
  const LineFit trend = fit_line(qs, ev);
  std::size_t ci = a.peak_index;
  if (trend.n >= 2) {
    for (std::size_t i = a.peak_index + 1; i-- > 0;) {
      const double expected = trend.intercept + trend.slope * q(i);
      const double departure = expected - s[i].volumetric_strain;  // > 0: dilatant
      if (departure <= o.ci_threshold * std::abs(expected)) break;
      ci = i;
    }
  }
  // Found only in the order of the definitions, sigma_ci < sigma_cd <
  // peak: no reversal before the peak is no sigma_cd; no lasting departure
  // from the trend before the reversal is no sigma_ci.
  const bool cd_found = cd < a.peak_index && q(cd) < a.peak_stress;
  const bool ci_found = trend.n >= 2 && ci < a.peak_index && (!cd_found || q(ci) < q(cd));
  a.cd_stress = cd_found ? q(cd) : nan;
  a.cd_strain = cd_found ? s[cd].axial_strain : nan;
  a.cracks_at_cd = cd_found ? s[cd].tensile_cracks + s[cd].shear_cracks : 0;
  a.ci_stress = ci_found ? q(ci) : nan;
  a.ci_strain = ci_found ? s[ci].axial_strain : nan;
  a.cracks_at_ci = ci_found ? s[ci].tensile_cracks + s[ci].shear_cracks : 0;
  return a;
}

}  // namespace rockdem
