// Calibration: the search on a fast analytic stand-in for the simulations,
// then a synthetic round trip through real simulations on a small specimen.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/calibration.hpp"
#include "analysis/curve_analysis.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "helpers.hpp"
#include "lab/lab_job.hpp"

namespace rockdem {
namespace {

// Monotone, coupled responses of the right shape: E ~ E_eq, nu rising with
// kn/ks, sigma_t ~ t, sigma_c growing with c, N and phi.
Measured stand_in(const MicroParams& p, Probe probe) {
  Measured m = Measured::none();
  const double r = p.kn_over_ks;
  m.young_modulus = 1.1 * p.young_eq * (1.2 - 0.04 * r) * (0.7 + 0.025 * p.coordination);
  m.poisson_ratio = 0.04 + 0.045 * r + 1e-10 * p.cohesion / 1e3;
  if (probe == Probe::kTension) m.tensile_strength = 1.15 * p.tensile_strength;
  if (probe == Probe::kCompression || probe == Probe::kEnvelope)
    m.compressive_strength = p.tensile_strength * (1.5 * p.coordination - 6.0) *
                             std::pow(p.cohesion / p.tensile_strength / 10.0, 0.4);
  if (probe == Probe::kEnvelope) m.friction_angle_deg = 20.0 + 0.8 * p.friction_angle_deg;
  return m;
}

// The search, step by step, for a failure message.
std::string describe(const CalibrationResult& r, const CalibrationTargets& t) {
  std::string out =
      fmt::format("{} simulations; targets E {:.4g} nu {:.4g} st {:.4g} sc {:.4g}\n", r.simulations,
                  t.young_modulus, t.poisson_ratio, t.tensile_strength, t.compressive_strength);
  for (const CalibrationStep& h : r.history)
    out += fmt::format(
        "  {:2d} {:<26} N {:5.2f} E_eq {:.3g} kn/ks {:.3f} t {:.3g} c {:.3g} -> E {:.3g} nu {:.3f} "
        "st {:.3g} sc {:.3g}\n",
        h.simulation, h.stage, h.params.coordination, h.params.young_eq, h.params.kn_over_ks,
        h.params.tensile_strength, h.params.cohesion, h.measured.young_modulus,
        h.measured.poisson_ratio, h.measured.tensile_strength, h.measured.compressive_strength);
  return out;
}

TEST(Calibration, ReachesEveryTargetOnAStandIn) {
  CalibrationTargets t;  // Lac du Bonnet: 69 GPa, 0.26, 9.3 MPa, 200 MPa
  const CalibrationResult r = calibrate(t, initial_guess(t), stand_in);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.achieved.young_modulus / t.young_modulus, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.poisson_ratio / t.poisson_ratio, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.tensile_strength / t.tensile_strength, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.compressive_strength / t.compressive_strength, 1.0, t.tolerance);
  EXPECT_EQ(r.simulations, static_cast<int>(r.history.size()));
  EXPECT_LT(r.simulations, 25);
}

TEST(Calibration, EnvelopeTargetSetsTheFrictionAngle) {
  CalibrationTargets t;
  t.friction_angle_deg = 50.0;
  t.confining = {10e6, 30e6};
  const CalibrationResult r = calibrate(t, initial_guess(t), stand_in);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.achieved.friction_angle_deg, 50.0, 50.0 * t.tolerance);
  EXPECT_NEAR(r.params.friction_angle_deg, (50.0 - 20.0) / 0.8, 2.0);
}

TEST(Calibration, MovesTheCoordinationWhenSigmaCNoLongerDependsOnC) {
  // sigma_c saturates in c (all-tensile failure, Fig. 11): below the target
  // at the first guess of N, so only more interlocking can reach it.
  auto saturating = [](const MicroParams& p, Probe probe) {
    Measured m = stand_in(p, probe);
    if (probe == Probe::kCompression)
      m.compressive_strength = p.tensile_strength * (1.5 * p.coordination - 6.0) *
                               std::min(std::pow(p.cohesion / p.tensile_strength / 10.0, 0.4), 1.5);
    return m;
  };
  CalibrationTargets t;
  const MicroParams start = initial_guess(t);
  const CalibrationResult r = calibrate(t, start, saturating);
  EXPECT_TRUE(r.converged) << describe(r, t);
  EXPECT_NEAR(r.achieved.compressive_strength / t.compressive_strength, 1.0, t.tolerance);
  EXPECT_GE(r.params.coordination, start.coordination + 1.0);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.front().find("no longer changes with c"), std::string::npos) << r.notes.front();
}

TEST(Calibration, FirstGuessFollowsThePapersRule) {
  CalibrationTargets granite;  // sigma_c / sigma_t = 21.5
  const MicroParams g = initial_guess(granite);
  EXPECT_NEAR(g.coordination, 13.4, 0.1);                           // Table 3: N = 13
  EXPECT_NEAR(g.cohesion / g.tensile_strength, 200.0 / 9.3, 1e-9);  // c/t = sigma_c/sigma_t
  CalibrationTargets sandstone;
  sandstone.compressive_strength = 45e6;
  sandstone.tensile_strength = 4.5e6;
  EXPECT_NEAR(initial_guess(sandstone).coordination, 10.0, 1e-9);  // Table 3: N = 10
}

TEST(Calibration, GivesUpWithAClearMessageAndKeepsWhatItFound) {
  CalibrationTargets t;
  t.max_simulations = 3;
  const CalibrationResult r = calibrate(t, initial_guess(t), stand_in);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.simulations, 3);
  EXPECT_EQ(r.history.size(), 3u);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("within 3 simulations"), std::string::npos) << r.notes.back();
}

TEST(Calibration, WhenTheBudgetEndsTheClosestSimulationIsReturnedNotTheLast) {
  // A stand-in whose sigma_c overshoots with c, so the search wanders; for
  // every budget the result must be the closest compression test that has
  // a tension test of the same N, E_eq, kn/ks and t, found again here.
  auto wandering = [](const MicroParams& p, Probe probe) {
    Measured m = stand_in(p, probe);
    if (probe == Probe::kCompression)
      m.compressive_strength *= 1.0 + 0.3 * std::sin(p.cohesion / 7e6);
    return m;
  };
  CalibrationTargets t;
  int budgets_where_closest_is_not_last = 0;
  for (int budget = 6; budget <= 30; ++budget) {
    t.max_simulations = budget;
    const CalibrationResult r = calibrate(t, initial_guess(t), wandering);
    if (r.converged) continue;
    int expected = 0, last_compression = 0;
    double best = 1e300;
    for (const CalibrationStep& c : r.history) {
      if (c.probe != Probe::kCompression) continue;
      last_compression = c.simulation;
      double sigma_t = std::nan("");
      for (const CalibrationStep& s : r.history)
        if (s.simulation < c.simulation && s.probe == Probe::kTension &&
            s.params.coordination == c.params.coordination &&
            s.params.young_eq == c.params.young_eq && s.params.kn_over_ks == c.params.kn_over_ks &&
            s.params.tensile_strength == c.params.tensile_strength)
          sigma_t = s.measured.tensile_strength;
      if (!std::isfinite(sigma_t)) continue;
      const double e =
          std::max({std::abs(c.measured.young_modulus / t.young_modulus - 1),
                    std::abs(c.measured.poisson_ratio / t.poisson_ratio - 1),
                    std::abs(sigma_t / t.tensile_strength - 1),
                    std::abs(c.measured.compressive_strength / t.compressive_strength - 1)});
      if (e < best) best = e, expected = c.simulation;
    }
    ASSERT_EQ(r.closest.simulation, expected) << "budget " << budget << "\n" << describe(r, t);
    if (expected == 0) continue;
    const CalibrationStep& c = r.history[static_cast<std::size_t>(expected - 1)];
    EXPECT_DOUBLE_EQ(r.closest.error, best);
    EXPECT_EQ(r.params.cohesion, c.params.cohesion);
    EXPECT_EQ(r.params.coordination, c.params.coordination);
    EXPECT_EQ(r.achieved.compressive_strength, c.measured.compressive_strength);
    EXPECT_NE(r.notes.back().find(fmt::format("simulation {} ", expected)), std::string::npos)
        << r.notes.back();
    if (expected != last_compression) ++budgets_where_closest_is_not_last;
  }
  EXPECT_GT(budgets_where_closest_is_not_last, 0);  // the case that used to go wrong
}

constexpr std::size_t kRoundTripSpheres = 300;

// The real thing on a small specimen: known parameters -> measured
// properties -> calibrate from the paper's first guess -> parameters that
// reproduce the properties.
Measured simulate(const MicroParams& p, Probe probe, double sigma_c_target) {
  LabJob job;
  job.bonding.coordination = p.coordination;
  job.material.young_eq = p.young_eq;
  job.material.kn_over_ks = p.kn_over_ks;
  job.material.tensile_strength = p.tensile_strength;
  job.material.cohesion = p.cohesion;
  job.material.friction_angle = job.material.residual_friction_angle =
      deg_to_rad(p.friction_angle_deg);
  job.test = probe == Probe::kTension ? "tension" : "ucs";
  if (probe == Probe::kElastic) job.lab.max_strain = 0.6 * sigma_c_target / 69e9 * 1.3;
  const LabJobResult r = run_lab_job(test::small_packing(kRoundTripSpheres), job);
  CurveAnalysisOptions o;
  o.compression = probe != Probe::kTension;
  if (probe != Probe::kTension) {  // ISRM range of the target strength
    o.fit_stress_from = 0.1 * sigma_c_target;
    o.fit_stress_to = 0.5 * sigma_c_target;
    o.initial_stress_to = 0.25 * sigma_c_target;  // nu below crack initiation
  }
  const CurveAnalysis a = analyse_curve(r.result.series, o);
  Measured m = Measured::none();
  m.young_modulus = a.young_modulus;
  m.poisson_ratio = probe == Probe::kTension ? a.poisson_ratio : a.initial_poisson_ratio;
  if (probe == Probe::kTension) m.tensile_strength = a.peak_stress;
  if (probe == Probe::kCompression) m.compressive_strength = a.peak_stress;
  return m;
}

TEST(Calibration, SyntheticRoundTripThroughRealSimulations) {
  MicroParams truth;
  truth.coordination = 11.0;
  truth.young_eq = 55e9;
  truth.kn_over_ks = 2.0;
  truth.tensile_strength = 6e6;
  truth.cohesion = 60e6;
  truth.friction_angle_deg = 25.0;
  // What the "rock" measures (sigma_c first: E and nu are read in its range).
  CalibrationTargets t;
  t.compressive_strength = simulate(truth, Probe::kCompression, 1.0e8).compressive_strength;
  const Measured c = simulate(truth, Probe::kCompression, t.compressive_strength);
  t.young_modulus = c.young_modulus;
  t.poisson_ratio = c.poisson_ratio;
  t.tensile_strength = simulate(truth, Probe::kTension, t.compressive_strength).tensile_strength;
  t.max_simulations = 30;
  const CalibrationResult r =
      calibrate(t, initial_guess(t), [&](const MicroParams& p, Probe probe) {
        return simulate(p, probe, t.compressive_strength);
      });
  EXPECT_TRUE(r.converged) << describe(r, t);
  EXPECT_NEAR(r.achieved.young_modulus / t.young_modulus, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.poisson_ratio / t.poisson_ratio, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.tensile_strength / t.tensile_strength, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.compressive_strength / t.compressive_strength, 1.0, t.tolerance);
  std::printf(
      "round trip: %d simulations; N %.2f (true 11), E_eq %.3g (55e9), kn/ks %.2f (2.0), "
      "t %.3g (6e6), c %.3g (60e6)\n",
      r.simulations, r.params.coordination, r.params.young_eq, r.params.kn_over_ks,
      r.params.tensile_strength, r.params.cohesion);
}

}  // namespace
}  // namespace rockdem
