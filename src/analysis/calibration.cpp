#include "analysis/calibration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/linear_solve.hpp"

namespace rockdem {

Measured Measured::none() {
  const double n = std::numeric_limits<double>::quiet_NaN();
  return {n, n, n, n, n, n};
}

MicroParams initial_guess(const CalibrationTargets& t) {
  MicroParams p;
  const double ratio = t.compressive_strength / t.tensile_strength;
  p.coordination = std::clamp(7.0 + 0.3 * ratio, 6.5, 14.0);  // Table 3: 20 -> 13, 10 -> 10
  p.young_eq = t.young_modulus;                               // E ~ E_eq at N ~ 13
  p.kn_over_ks = 2.5;
  p.tensile_strength = 0.8 * t.tensile_strength;  // t ~ 0.8 sigma_t at high N (Tables 2, 3)
  p.cohesion = ratio * p.tensile_strength;        // c/t = sigma_c/sigma_t (step 1)
  p.friction_angle_deg = 25.0;                    // Table 2; the envelope target adjusts it
  return p;
}

namespace {

// The levers, in log, and the properties, in log: the columns and rows of
// the model's Jacobian. The bond strengths enter as t and c/t: scaling t and
// c together scales every strength by the same factor and leaves E and nu
// alone (the bond law is linear up to its limits), so in these levers the
// strengths' dependence is simple and exact where it matters most.
enum Lever { kN, kEeq, kRatio, kT, kCt, kPhi, kLevers };
enum Property { kE, kNu, kSt, kSc, kEnv, kProperties };

using Levers = std::array<double, kLevers>;
using Properties = std::array<double, kProperties>;

// d log(property) / d log(lever) before any point is run: the signs and
// rough sizes of the paper's Section 3 and a regression on 12 points of
// two searches at 4 000 spheres (E with E_eq exactly, and less with a
// softer shear spring; nu with kn/ks, nu = (1 - beta ks/kn) / (4 + beta
// ks/kn) for the bonds under a uniform strain, docs/elasticity.md; both
// strengths with t exactly; sigma_c/sigma_t with N; sigma_c hardly with c/t
// once the bonds fail in tension, Fig. 11). The points run replace it where
// they say more; it only has to point the first steps the right way.
constexpr double kPrior[kProperties][kLevers] = {
    //  N     E_eq  kn/ks   t    c/t   phi_b
    {1.2, 1.0, -0.7, 0.0, 0.0, 0.0},   // E
    {-0.3, 0.0, 0.5, 0.0, 0.0, 0.0},   // nu
    {1.0, 0.0, -0.25, 1.0, 0.0, 0.0},  // sigma_t
    {2.2, 0.0, -0.8, 1.0, 0.1, 0.1},   // sigma_c
    {1.0, 0.0, 0.0, 0.0, -0.2, 0.5}};  // Hoek-Brown m (or the envelope's angle)

// How much the prior counts against the points: as much as one point
// displaced by 0.05 in the log of every lever.
constexpr double kPriorWeight = 0.05 * 0.05;
// Among the steps that meet the targets, the least costly: N moves least
// willingly (a new N is a new gamma_int and a new bond network, the least
// linear effect), then c/t (its effect on sigma_c saturates).
constexpr double kStepCost[kLevers] = {4.0, 1.0, 1.0, 1.0, 2.0, 1.0};
// The largest step in the log of each lever, at the start and at most.
constexpr double kMaxStep[kLevers] = {0.2, 1.0, 0.7, 1.0, 0.5, 0.7};

// The bounds of the levers (log; E_eq and t have none): N from just above
// what gamma_int = 1 gives on a dense packing to 16 (or the specimen's N
// at the largest gamma_int, CalibrationTargets::max_coordination); kn/ks
// 1-20 (the gauge's nu at N 13 on 4 000 spheres: 0.150 at 2.5, 0.224 at
// 10, 0.233 at 15, while sigma_c falls about as (kn/ks)^-0.8); c/t
// 0.5-500; phi_b 1-60 degrees.
const double kLow[kLevers] = {std::log(6.5), -1e300,        std::log(1.0),
                              -1e300,        std::log(0.5), std::log(1.0)};
const double kHigh[kLevers] = {std::log(16.0), 1e300,           std::log(20.0),
                               1e300,          std::log(500.0), std::log(60.0)};

Levers to_levers(const MicroParams& p) {
  return {std::log(p.coordination),
          std::log(p.young_eq),
          std::log(p.kn_over_ks),
          std::log(p.tensile_strength),
          std::log(p.cohesion / p.tensile_strength),
          std::log(p.friction_angle_deg)};
}

// The levers' upper bounds for these targets: N's no higher than the
// specimen's N at the paper's largest interaction range.
Levers upper_bounds(const CalibrationTargets& t) {
  Levers high;
  std::copy(std::begin(kHigh), std::end(kHigh), high.begin());
  high[kN] = std::min(high[kN], std::log(t.max_coordination));
  return high;
}

MicroParams to_params(const Levers& u, const Levers& high) {
  auto round6 = [](double v) { return std::stod(fmt::format("{:.6g}", v)); };
  auto lever = [&](Lever j) { return std::exp(std::clamp(u[j], kLow[j], high[j])); };
  // Rounded, so that a config written with 6 digits gives these very values.
  MicroParams p;
  p.coordination = round6(lever(kN));
  p.young_eq = round6(lever(kEeq));
  p.kn_over_ks = round6(lever(kRatio));
  p.tensile_strength = round6(lever(kT));
  p.cohesion = round6(lever(kCt) * p.tensile_strength);
  p.friction_angle_deg = round6(lever(kPhi));
  return p;
}

struct Point {
  Levers u;
  Properties y;  // log of each measured property, NaN when not measured
};

// The linear model around the centre point (the best so far): the
// intercept is what the centre measured, and each row of J comes from a
// ridge regression, towards the prior, of the other points' differences to
// it, the nearer ones weighted more (the response is linear only locally:
// sigma_c stops depending on c once the bonds fail in tension).
struct Model {
  Properties a{};
  double J[kProperties][kLevers]{};
};

Model fit_model(const std::vector<Point>& points, std::size_t centre, int levers) {
  Model m;
  const Point& c = points[centre];
  const auto n = static_cast<std::size_t>(levers);
  for (int i = 0; i < kProperties; ++i) {
    m.a[i] = c.y[i];  // NaN: not measured there, not aimed at
    std::vector<double> A(n * n, 0.0), b(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {  // the prior: J_ij = prior_ij, weight kPriorWeight
      A[j * n + j] += kPriorWeight;
      b[j] += kPriorWeight * kPrior[i][j];
    }
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Point& p = points[k];
      if (k == centre || !std::isfinite(p.y[i]) || !std::isfinite(c.y[i])) continue;
      std::vector<double> x(n);
      double d2 = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        x[j] = p.u[j] - c.u[j];
        d2 += x[j] * x[j];
      }
      const double w = 1.0 / (1.0 + d2 / (0.5 * 0.5));
      const double dy = p.y[i] - c.y[i];
      for (std::size_t r = 0; r < n; ++r) {
        b[r] += w * x[r] * dy;
        for (std::size_t q = 0; q < n; ++q) A[r * n + q] += w * x[r] * x[q];
      }
    }
    // Symmetric positive definite (normal equations with a ridge).
    const std::vector<double> s = solve_linear(A, b, "calibration");
    for (std::size_t j = 0; j < n; ++j) m.J[i][j] = s[j];
  }
  return m;
}

// The step from the centre that brings the model to the targets, each
// property's miss counted in its tolerances, with the least (cost-weighted)
// move among the steps that do (there are more levers than targets), inside
// a box: each lever moves by at most radius * kMaxStep and stays inside its
// bounds (a lever the step would push out is held at the edge and the
// others solved for again, one lever at a time).
Levers model_step(const Model& m, const Levers& centre, const Properties& target,
                  const Properties& tol, int properties, int levers, double radius, bool hold_n,
                  const Levers& high) {
  Levers step{};
  std::array<bool, kLevers> fixed{};
  fixed[kN] = hold_n;
  for (int pass = 0; pass <= levers; ++pass) {
    const auto n = static_cast<std::size_t>(levers);
    std::vector<double> A(n * n, 0.0), b(n, 0.0);
    for (int i = 0; i < properties; ++i) {
      if (!std::isfinite(m.a[i])) continue;
      double r = (target[i] - m.a[i]) / tol[i];
      for (int j = 0; j < levers; ++j)
        if (fixed[j]) r -= m.J[i][j] * step[j] / tol[i];
      for (int j = 0; j < levers; ++j) {
        if (fixed[j]) continue;
        b[j] += m.J[i][j] / tol[i] * r;
        for (int k = 0; k < levers; ++k)
          if (!fixed[k]) A[j * n + k] += m.J[i][j] * m.J[i][k] / (tol[i] * tol[i]);
      }
    }
    for (int j = 0; j < levers; ++j) A[j * n + j] += fixed[j] ? 1.0 : 1e-3 * kStepCost[j];
    const std::vector<double> s = solve_linear(A, b, "calibration");  // as in fit_model
    // The lever furthest outside its box (the trust region and the
    // lever's bounds) is held at the box's edge and the others solved for
    // again; none outside: done.
    int worst = -1;
    double worst_excess = 0.0;
    for (int j = 0; j < levers; ++j) {
      if (fixed[j]) continue;
      step[j] = s[j];
      const double reach = radius * kMaxStep[j];
      const double lo = std::max(-reach, kLow[j] - centre[j]);
      const double hi = std::min(reach, high[j] - centre[j]);
      const double excess = std::max(lo - s[j], s[j] - hi) / reach;
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = j;
      }
    }
    if (worst < 0) break;
    const double reach = radius * kMaxStep[worst];
    step[worst] = std::clamp(s[worst], std::max(-reach, kLow[worst] - centre[worst]),
                             std::min(reach, high[worst] - centre[worst]));
    fixed[worst] = true;
  }
  return step;
}

// The predicted value of property i after a step, in the log.
double predicted(const Model& m, const Levers& step, int i, int levers) {
  double y = m.a[i];
  for (int j = 0; j < levers; ++j) y += m.J[i][j] * step[j];
  return y;
}

// An out-of-reach nu is aimed at the model's elastic limit as a secondary
// target, met anywhere inside twice its tolerance: a band to stay in, not a
// value to pull to. Pulled to its centre, it held kn/ks where sigma_c
// needed it lower, and the step spent c/t instead, where sigma_c no longer
// follows it (the limestone and the marble of docs/calibration_benchmark.md,
// 2026-12-25). Inside this part of the band the step leaves nu free.
constexpr double kNuBand = 0.75;

// The largest miss, in tolerances, the model predicts after a step (nu, as
// a band, by how far it leaves the band's inner part).
double predicted_miss(const Model& m, const Levers& step, const Properties& target,
                      const Properties& tol, int properties, int levers, bool nu_band) {
  double worst = 0.0;
  for (int i = 0; i < properties; ++i) {
    if (!std::isfinite(m.a[i])) continue;
    double miss = std::abs(predicted(m, step, i, levers) - target[i]) / tol[i];
    if (nu_band && i == kNu) miss = std::max(0.0, miss - kNuBand);
    worst = std::max(worst, miss);
  }
  return worst;
}

// model_step with nu as a band (nu_band): the step without nu, kept if it
// leaves nu inside the band's inner part, else the step with nu aimed at
// that part's nearer edge.
Levers banded_step(const Model& m, const Levers& centre, const Properties& target,
                   const Properties& tol, int properties, int levers, double radius, bool hold_n,
                   const Levers& high, bool nu_band) {
  if (!nu_band || !std::isfinite(m.a[kNu]))
    return model_step(m, centre, target, tol, properties, levers, radius, hold_n, high);
  Model without_nu = m;
  without_nu.a[kNu] = std::numeric_limits<double>::quiet_NaN();  // model_step skips it
  const Levers nu_free =
      model_step(without_nu, centre, target, tol, properties, levers, radius, hold_n, high);
  const double off = (predicted(m, nu_free, kNu, levers) - target[kNu]) / tol[kNu];
  if (std::abs(off) <= kNuBand) return nu_free;
  Properties edge = target;
  edge[kNu] += std::copysign(kNuBand * tol[kNu], off);
  return model_step(m, centre, edge, tol, properties, levers, radius, hold_n, high);
}

}  // namespace

TargetError target_error(const CalibrationTargets& t, const Measured& m, bool aimed) {
  std::vector<std::tuple<const char*, double, double, double>> rows = {
      {"E", m.young_modulus, t.young_modulus, t.tolerance},
      {"nu", m.poisson_ratio, aimed ? t.aimed_poisson_ratio() : t.poisson_ratio,
       aimed ? t.aimed_poisson_tolerance() : t.poisson_tolerance},
      {"sigma_t", m.tensile_strength, t.tensile_strength, t.tolerance},
      {"sigma_c", m.compressive_strength, t.compressive_strength, t.tolerance}};
  if (t.has_envelope()) {
    if (t.hoek_brown_m)
      rows.emplace_back("m", m.hoek_brown_m, *t.hoek_brown_m, t.envelope_tolerance);
    else
      rows.emplace_back("phi", m.friction_angle_deg, *t.friction_angle_deg, t.envelope_tolerance);
  }
  TargetError e;
  for (const auto& [name, got, want, tol] : rows) {
    // Not measured (no peak, no fit): as far as it gets.
    const double rel = std::isfinite(got) && got > 0 ? std::abs(got / want - 1.0) : 1e300;
    if (e.on.empty() || rel / tol > e.scaled) e = {rel / tol, rel, name};
  }
  return e;
}

CalibrationResult calibrate(const CalibrationTargets& T, const MicroParams& start,
                            const Evaluator& evaluate,
                            const std::function<void(const CalibrationStep&)>& progress) {
  if (!(T.young_modulus > 0 && T.poisson_ratio > 0 && T.tensile_strength > 0 &&
        T.compressive_strength > T.tensile_strength))
    throw Error("calibration targets: E, nu, sigma_t must be positive and sigma_c above sigma_t");
  const bool envelope = T.has_envelope();
  const int per_point = T.tests_per_point();
  if (T.max_simulations < per_point)
    throw Error(fmt::format("calibration: max_simulations = {} is below the {} tests of one point",
                            T.max_simulations, per_point));
  const int properties = envelope ? kProperties : kEnv;
  const int levers = envelope ? kLevers : kPhi;  // phi_b only for an envelope target
  const double envelope_target =
      T.hoek_brown_m ? T.hoek_brown_m.value_or(1.0) : T.friction_angle_deg.value_or(1.0);
  const Properties target = {std::log(T.young_modulus), std::log(T.aimed_poisson_ratio()),
                             std::log(T.tensile_strength), std::log(T.compressive_strength),
                             std::log(envelope_target)};
  const Properties tol = {T.tolerance, T.aimed_poisson_tolerance(), T.tolerance, T.tolerance,
                          T.envelope_tolerance};

  CalibrationResult r;
  std::vector<Point> points;
  if (!(T.max_coordination > std::exp(kLow[kN])))
    throw Error(fmt::format(
        "calibration: the highest N the specimen allows ({:.3g}) is below the search's lowest "
        "({:.3g})",
        T.max_coordination, std::exp(kLow[kN])));
  const Levers high = upper_bounds(T);
  MicroParams p = start;
  std::string why = "the paper's step 1: N from sigma_c/sigma_t, c/t = sigma_c/sigma_t";
  if (p.coordination > T.max_coordination) {
    p.coordination = T.max_coordination;
    why += fmt::format(" (N held at {:.3g}, the specimen's at the largest gamma_int)",
                       T.max_coordination);
  }
  double radius = 1.0;  // the trust region, as a fraction of kMaxStep
  while (r.simulations + per_point <= T.max_simulations) {
    const Measured m = evaluate(p, envelope);
    r.simulations += per_point;
    const TargetError e = target_error(T, m);
    const TargetError aimed = target_error(T, m, true);
    const bool better = r.best_point == 0 || aimed.scaled < r.aimed_error.scaled;
    Point pt{to_levers(p), {}};
    const double env = T.hoek_brown_m ? m.hoek_brown_m : m.friction_angle_deg;
    const double values[kProperties] = {m.young_modulus, m.poisson_ratio, m.tensile_strength,
                                        m.compressive_strength, env};
    for (int i = 0; i < kProperties; ++i)
      pt.y[i] = std::isfinite(values[i]) && values[i] > 0
                    ? std::log(values[i])
                    : std::numeric_limits<double>::quiet_NaN();
    points.push_back(pt);
    if (better) {
      r.best_point = static_cast<int>(points.size());
      r.error = e;
      r.aimed_error = aimed;
      r.params = p;
      r.achieved = m;
    }
    r.history.push_back({static_cast<int>(points.size()), r.simulations, p, m, e, r.best_point,
                         r.error, r.aimed_error, why});
    if (progress) progress(r.history.back());
    if (e.scaled <= 1.0) break;
    // Nothing left to gain but what the model cannot give (nu above its
    // limit): stop rather than spend the budget.
    if (aimed.scaled <= 1.0 && better) {
      r.notes.push_back(fmt::format(
          "every target but nu met at point {}; nu {:.3f} is above what this model's elastic "
          "response gives (about {:.2f} beside such a sigma_c/sigma_t; at most 0.25, "
          "docs/elasticity.md)",
          r.best_point, T.poisson_ratio, T.poisson_limit));
      break;
    }
    // The trust region follows the model's success (the first point has
    // nothing to compare with).
    if (points.size() > 1)
      radius = better ? std::min(1.0, 1.5 * radius) : std::max(0.1, 0.5 * radius);
    const auto best = static_cast<std::size_t>(r.best_point - 1);
    const Levers centre = points[best].u;
    const Model model = fit_model(points, best, levers);
    // N only when the other levers cannot do it (the paper moves N for
    // sigma_c/sigma_t alone, and a new N is a new bond network: its effect
    // is the least smooth, on a small specimen as noisy as it is large):
    // held, if the model says that the others reach every target inside
    // the trust region.
    const bool nu_band = T.poisson_out_of_reach();
    const bool hold_n = predicted_miss(model,
                                       banded_step(model, centre, target, tol, properties, levers,
                                                   radius, true, high, nu_band),
                                       target, tol, properties, levers, nu_band) <= 0.5;
    const Levers step =
        banded_step(model, centre, target, tol, properties, levers, radius, hold_n, high, nu_band);
    Levers next = centre;
    for (int j = 0; j < levers; ++j) next[j] += step[j];
    MicroParams q = to_params(next, high);
    if (!envelope) q.friction_angle_deg = start.friction_angle_deg;
    // A point already run would answer the same again: the model cannot
    // tell more from here.
    if (std::any_of(r.history.begin(), r.history.end(),
                    [&](const CalibrationStep& h) { return h.params == q; })) {
      r.notes.push_back(fmt::format(
          "stopped after {} simulations: the model's next point (from point {}) was one already "
          "run; the noise of a single specimen is larger than what is left to gain",
          r.simulations, r.best_point));
      break;
    }
    why = fmt::format("model step from point {}{} (trust region {:.2f})", r.best_point,
                      hold_n ? ", N held" : "", radius);
    p = q;
  }
  r.converged = r.error.scaled <= 1.0;
  if (!r.converged && r.notes.empty())
    r.notes.push_back(fmt::format(
        "no convergence within {} simulations ({} per point): the parameters and properties are "
        "those of the best point, {} (largest error {:.1f} % on {}, {:.2f} of its tolerance)",
        T.max_simulations, per_point, r.best_point, 100 * r.error.relative, r.error.on,
        r.error.scaled));
  return r;
}

}  // namespace rockdem
