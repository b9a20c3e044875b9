#include "analysis/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

Measured Measured::none() {
  const double n = std::numeric_limits<double>::quiet_NaN();
  return {n, n, n, n, n, n};
}

const char* probe_name(Probe p) {
  switch (p) {
    case Probe::kElastic:
      return "elastic";
    case Probe::kTension:
      return "tension";
    case Probe::kCompression:
      return "compression";
    case Probe::kEnvelope:
      return "envelope";
  }
  return "?";
}

MicroParams initial_guess(const CalibrationTargets& t) {
  MicroParams p;
  const double ratio = t.compressive_strength / t.tensile_strength;
  p.coordination = std::clamp(7.0 + 0.3 * ratio, 6.0, 14.0);  // Table 3: 20 -> 13, 10 -> 10
  p.young_eq = t.young_modulus;                               // E ~ E_eq at N ~ 13
  p.kn_over_ks = 2.5;
  p.tensile_strength = 0.8 * t.tensile_strength;  // t ~ 0.8 sigma_t at high N (Tables 2, 3)
  p.cohesion = ratio * p.tensile_strength;        // c/t = sigma_c/sigma_t (step 1)
  p.friction_angle_deg = 25.0;                    // Table 2; the envelope step adjusts it
  return p;
}

namespace {

// Secant steps on log(parameter) -> log(measured): the first step uses a
// guessed sensitivity, later ones the slope of the last two points. Steps
// are bounded (a factor of 3 at most) and so is the parameter.
class LogSecant {
 public:
  LogSecant(double sensitivity, double lo, double hi) : slope0_(sensitivity), lo_(lo), hi_(hi) {}

  double next(double x, double measured, double target) {
    const double lx = std::log(x), ly = std::log(measured);
    double slope = slope0_;
    if (has_ && std::abs(lx - lx0_) > 1e-9) {
      const double s = (ly - ly0_) / (lx - lx0_);
      if (s * slope0_ > 0 && std::abs(s) > 0.05 * std::abs(slope0_))
        slope = s;  // same sign, not flat
    }
    lx0_ = lx;
    ly0_ = ly;
    has_ = true;
    const double step = std::clamp((std::log(target) - ly) / slope, -std::log(3.0), std::log(3.0));
    return std::clamp(std::exp(lx + step), lo_, hi_);
  }

 private:
  double slope0_, lo_, hi_;
  bool has_ = false;
  double lx0_ = 0, ly0_ = 0;
};

struct Exhausted {};  // the simulation budget is spent

bool same(const MicroParams& a, const MicroParams& b) {
  return a.coordination == b.coordination && a.young_eq == b.young_eq &&
         a.kn_over_ks == b.kn_over_ks && a.tensile_strength == b.tensile_strength &&
         a.cohesion == b.cohesion && a.friction_angle_deg == b.friction_angle_deg;
}

bool within(double got, double want, double tol) {
  return std::isfinite(got) && std::abs(got / want - 1.0) <= tol;
}

}  // namespace

CalibrationResult calibrate(const CalibrationTargets& T, const MicroParams& start,
                            const Evaluator& evaluate,
                            const std::function<void(const CalibrationStep&)>& progress) {
  if (!(T.young_modulus > 0 && T.poisson_ratio > 0 && T.tensile_strength > 0 &&
        T.compressive_strength > T.tensile_strength))
    throw Error("calibration targets: E, nu, sigma_t must be positive and sigma_c above sigma_t");
  CalibrationResult r;
  MicroParams p = start;
  // Each step aims at half the tolerance, so the final runs land inside it.
  const double aim = 0.5 * T.tolerance;
  // Tension tests by the parameters that set them, for the closest pair.
  std::vector<std::pair<MicroParams, double>> tensions;
  auto same_tension = [](const MicroParams& a, const MicroParams& b) {
    return a.coordination == b.coordination && a.young_eq == b.young_eq &&
           a.kn_over_ks == b.kn_over_ks && a.tensile_strength == b.tensile_strength;
  };
  auto consider = [&](const MicroParams& params, Measured m, double sigma_t, int simulation) {
    m.tensile_strength = sigma_t;
    const std::pair<const char*, double> errors[] = {
        {"E", m.young_modulus / T.young_modulus - 1},
        {"nu", m.poisson_ratio / T.poisson_ratio - 1},
        {"sigma_t", m.tensile_strength / T.tensile_strength - 1},
        {"sigma_c", m.compressive_strength / T.compressive_strength - 1}};
    ClosestSimulation c{simulation, 0.0, "", params, m};
    for (const auto& [name, e] : errors) {
      const double a = std::isfinite(e) ? std::abs(e) : 1e300;
      if (a > c.error || c.on.empty()) {
        c.error = a;
        c.on = name;
      }
    }
    if (r.closest.simulation == 0 || c.error < r.closest.error) r.closest = c;
  };
  auto run = [&](const char* stage, Probe probe) {
    if (r.simulations >= T.max_simulations) throw Exhausted{};
    const Measured m = evaluate(p, probe);
    ++r.simulations;
    if (probe == Probe::kTension) tensions.emplace_back(p, m.tensile_strength);
    if (probe == Probe::kCompression)
      for (auto it = tensions.rbegin(); it != tensions.rend(); ++it)
        if (same_tension(it->first, p)) {
          consider(p, m, it->second, r.simulations);
          break;
        }
    r.history.push_back({r.simulations, stage, probe, p, m, r.closest});
    if (progress) progress(r.history.back());
    return m;
  };
  const bool envelope = (T.friction_angle_deg || T.hoek_brown_m) && !T.confining.empty();
  // The envelope target is a Hoek-Brown m or a Mohr-Coulomb angle.
  const double envelope_target =
      T.hoek_brown_m ? *T.hoek_brown_m : T.friction_angle_deg.value_or(0.0);
  auto envelope_value = [&](const Measured& m) {
    return T.hoek_brown_m ? m.hoek_brown_m : m.friction_angle_deg;
  };
  // E, nu, sigma_c of a compression test and sigma_t of a tension test.
  auto meets_lab_targets = [&](const Measured& compression, const Measured& tension) {
    return within(compression.young_modulus, T.young_modulus, T.tolerance) &&
           within(compression.poisson_ratio, T.poisson_ratio, T.tolerance) &&
           within(compression.compressive_strength, T.compressive_strength, T.tolerance) &&
           within(tension.tensile_strength, T.tensile_strength, T.tolerance);
  };

  Measured last_compression = Measured::none(), last_tension = Measured::none(),
           last_envelope = Measured::none();
  MicroParams compression_params = p;
  // Rounds repeat steps 2-4 until every property holds at once (each step
  // shifts the others a little); max_simulations bounds the whole search.
  bool exhausted = false;
  try {
    for (int round = 0; round < 6; ++round) {
      // Step 2: E_eq and kn/ks for E and nu. E scales with E_eq exactly at a
      // fixed kn/ks; nu rises with kn/ks.
      LogSecant nu_step(0.7, 1.0, 20.0);
      for (int it = 0; it < 6; ++it) {
        // The last full compression test may have measured E and nu with
        // these very parameters already.
        const Measured m = round > 0 && it == 0 && same(compression_params, p)
                               ? last_compression
                               : run("2: elastic (E_eq, kn/ks)", Probe::kElastic);
        const bool ok_e = within(m.young_modulus, T.young_modulus, aim);
        const bool ok_nu = within(m.poisson_ratio, T.poisson_ratio, aim);
        if (ok_e && ok_nu) break;
        if (!ok_nu) p.kn_over_ks = nu_step.next(p.kn_over_ks, m.poisson_ratio, T.poisson_ratio);
        p.young_eq *= T.young_modulus / m.young_modulus;
      }
      // Step 3: t for sigma_t (brittle: sigma_t scales with t); c keeps c/t.
      for (int it = 0; it < 3; ++it) {
        last_tension = run("3: tension (t)", Probe::kTension);
        if (within(last_tension.tensile_strength, T.tensile_strength, aim)) break;
        const double f = T.tensile_strength / last_tension.tensile_strength;
        p.tensile_strength *= f;
        p.cohesion *= f;
      }
      // Step 4: c for sigma_c; the coordination number when c alone cannot.
      // Once the bonds no longer fail in shear, sigma_c no longer depends on
      // c (Fig. 11 saturates): then only more interlocking raises it.
      LogSecant c_step(0.5, p.tensile_strength, 400.0 * p.tensile_strength);
      double previous_sigma_c = 0.0;
      bool moved_n = false;
      for (int it = 0; it < 6; ++it) {
        last_compression = run("4: compression (c, N)", Probe::kCompression);
        compression_params = p;
        const double sc = last_compression.compressive_strength;
        if (within(sc, T.compressive_strength, aim)) break;
        const bool saturated = it > 0 && std::abs(sc / previous_sigma_c - 1.0) < 0.005;
        previous_sigma_c = sc;
        const double before = p.cohesion;
        if (!saturated) p.cohesion = c_step.next(p.cohesion, sc, T.compressive_strength);
        if (saturated || std::abs(p.cohesion / before - 1.0) < 1e-6) {
          const double dn = sc < T.compressive_strength ? 1.0 : -1.0;
          p.coordination = std::clamp(p.coordination + dn, 4.0, 16.0);
          r.notes.push_back(fmt::format(
              "sigma_c {:.4g} MPa {}: N moved to {:.1f}", sc / 1e6,
              saturated ? "no longer changes with c" : "with c at its bound", p.coordination));
          moved_n = true;
          break;  // a new N: E, nu and sigma_t first (next round)
        }
      }
      if (moved_n) continue;
      // Step 4 (envelope): phi for the slope of the envelope.
      if (envelope) {
        LogSecant phi_step(0.5, 1.0, 60.0);
        for (int it = 0; it < 5; ++it) {
          last_envelope = run("4: envelope (phi)", Probe::kEnvelope);
          if (within(envelope_value(last_envelope), envelope_target, aim)) break;
          p.friction_angle_deg =
              phi_step.next(p.friction_angle_deg, envelope_value(last_envelope), envelope_target);
        }
      }
      // The full compression test measured E and nu too: once they still hold
      // (changing c changes the pre-peak cracking), it is done.
      if (meets_lab_targets(last_compression, last_tension)) break;
    }
  } catch (const Exhausted&) {
    exhausted = true;
    if (r.closest.simulation > 0)
      r.notes.push_back(fmt::format(
          "no convergence within {} simulations: the parameters and properties are those of the "
          "closest, simulation {} (largest error {:.1f} %, on {})",
          T.max_simulations, r.closest.simulation, 100 * r.closest.error, r.closest.on));
    else
      r.notes.push_back(
          fmt::format("no convergence within {} simulations, and no compression test yet with a "
                      "tension test of its parameters: the parameters are those of the last "
                      "compression test (or the start)",
                      T.max_simulations));
  }
  r.params = exhausted ? compression_params : p;
  r.achieved = last_compression;
  r.achieved.tensile_strength = last_tension.tensile_strength;
  r.achieved.friction_angle_deg = last_envelope.friction_angle_deg;
  r.achieved.hoek_brown_m = last_envelope.hoek_brown_m;
  if (exhausted && r.closest.simulation > 0) {
    r.params = r.closest.params;
    r.achieved = r.closest.measured;
    // The envelope, if measured with these very parameters.
    for (const CalibrationStep& h : r.history)
      if (h.probe == Probe::kEnvelope && same(h.params, r.params)) {
        r.achieved.friction_angle_deg = h.measured.friction_angle_deg;
        r.achieved.hoek_brown_m = h.measured.hoek_brown_m;
      }
  }
  r.converged = meets_lab_targets(r.achieved, r.achieved) &&
                (!envelope || within(envelope_value(r.achieved), envelope_target, T.tolerance));
  return r;
}

}  // namespace rockdem
