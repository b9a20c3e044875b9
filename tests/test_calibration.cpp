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

// Monotone, coupled responses of the shape the 4 000-sphere searches
// measured (not the search's prior): E ~ E_eq, stiffer with N and softer
// with kn/ks; nu rising with kn/ks; sigma_t ~ t; sigma_c ~ t, growing with N
// and c/t and falling with kn/ks; the envelope with phi and N.
Measured stand_in(const MicroParams& p, bool envelope) {
  Measured m = Measured::none();
  const double r = p.kn_over_ks;
  m.young_modulus =
      1.1 * p.young_eq * std::pow(p.coordination / 13.0, 1.0) * std::pow(r / 2.5, -0.6);
  m.poisson_ratio = 0.04 + 0.045 * r + 1e-10 * p.cohesion / 1e3;
  m.tensile_strength =
      1.15 * p.tensile_strength * std::pow(p.coordination / 13.0, 0.8) * std::pow(r / 2.5, -0.2);
  m.compressive_strength = p.tensile_strength * (1.5 * p.coordination - 6.0) *
                           std::pow(p.cohesion / p.tensile_strength / 10.0, 0.4) *
                           std::pow(r / 2.5, -0.7);
  if (envelope) {
    m.friction_angle_deg = 20.0 + 0.8 * p.friction_angle_deg;
    m.hoek_brown_m = 0.8 * p.coordination * std::pow(p.friction_angle_deg / 10.0, 0.6);
  }
  return m;
}

// The search, point by point, for a failure message.
std::string describe(const CalibrationResult& r, const CalibrationTargets& t) {
  std::string out =
      fmt::format("{} simulations; targets E {:.4g} nu {:.4g} st {:.4g} sc {:.4g}\n", r.simulations,
                  t.young_modulus, t.poisson_ratio, t.tensile_strength, t.compressive_strength);
  for (const CalibrationStep& h : r.history)
    out += fmt::format(
        "  {:2d} N {:5.2f} E_eq {:.3g} kn/ks {:.3f} t {:.3g} c {:.3g} phi {:.3g} -> E {:.3g} nu "
        "{:.3f} st {:.3g} sc {:.3g} m {:.3g} phi {:.3g}: {:.1f} % on {} ({})\n",
        h.point, h.params.coordination, h.params.young_eq, h.params.kn_over_ks,
        h.params.tensile_strength, h.params.cohesion, h.params.friction_angle_deg,
        h.measured.young_modulus, h.measured.poisson_ratio, h.measured.tensile_strength,
        h.measured.compressive_strength, h.measured.hoek_brown_m, h.measured.friction_angle_deg,
        100 * h.error.relative, h.error.on, h.why);
  return out;
}

void expect_within_targets(const CalibrationResult& r, const CalibrationTargets& t) {
  EXPECT_NEAR(r.achieved.young_modulus / t.young_modulus, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.poisson_ratio / t.poisson_ratio, 1.0, t.poisson_tolerance);
  EXPECT_NEAR(r.achieved.tensile_strength / t.tensile_strength, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.compressive_strength / t.compressive_strength, 1.0, t.tolerance);
}

TEST(Calibration, ReachesEveryTargetOnAStandIn) {
  CalibrationTargets t;  // Lac du Bonnet: 69 GPa, 0.26, 9.3 MPa, 200 MPa
  const CalibrationResult r = calibrate(t, initial_guess(t), stand_in);
  EXPECT_TRUE(r.converged) << describe(r, t);
  expect_within_targets(r, t);
  EXPECT_EQ(r.simulations, 2 * static_cast<int>(r.history.size()));  // tension + UCS a point
  EXPECT_LE(r.simulations, 12) << describe(r, t);
}

// Rocks soft to hard on the stand-in, every one from the paper's first guess.
TEST(Calibration, ConvergesForSoftAndHardRocks) {
  struct Rock {
    double E, nu, st, sc;
  };
  for (const Rock& k : {Rock{15e9, 0.30, 3e6, 40e6}, Rock{30e9, 0.2, 5e6, 60e6},
                        Rock{52e9, 0.27, 7e6, 100e6}, Rock{73e9, 0.25, 14e6, 262e6}}) {
    CalibrationTargets t;
    t.young_modulus = k.E;
    t.poisson_ratio = k.nu;
    t.tensile_strength = k.st;
    t.compressive_strength = k.sc;
    const CalibrationResult r = calibrate(t, initial_guess(t), stand_in);
    EXPECT_TRUE(r.converged) << describe(r, t);
    expect_within_targets(r, t);
  }
}

// What a single specimen does: every measurement a few per cent off a
// smooth response, differently at every parameter set (the chaotic peak of
// one packing). The search must still land inside the tolerance.
TEST(Calibration, ConvergesThroughTheNoiseOfOneSpecimen) {
  auto noisy = [](const MicroParams& p, bool envelope) {
    Measured m = stand_in(p, envelope);
    const double h = std::sin(1e-6 * p.cohesion + 3.1 * p.coordination + 1e-9 * p.young_eq +
                              7.0 * p.kn_over_ks + 1e-5 * p.tensile_strength);
    m.compressive_strength *= 1.0 + 0.03 * h;
    m.poisson_ratio *= 1.0 - 0.05 * h;
    m.tensile_strength *= 1.0 + 0.02 * std::cos(5.0 * h);
    return m;
  };
  CalibrationTargets t;
  const CalibrationResult r = calibrate(t, initial_guess(t), noisy);
  EXPECT_TRUE(r.converged) << describe(r, t);
  expect_within_targets(r, t);
  EXPECT_LE(r.simulations, t.max_simulations);
}

TEST(Calibration, EnvelopeTargetSetsTheFrictionAngle) {
  CalibrationTargets t;
  t.friction_angle_deg = 50.0;
  t.confining = {10e6, 30e6};
  const CalibrationResult r = calibrate(t, initial_guess(t), stand_in);
  EXPECT_TRUE(r.converged) << describe(r, t);
  EXPECT_EQ(t.tests_per_point(), 4);  // tension, UCS, two triaxial tests
  EXPECT_EQ(r.simulations, 4 * static_cast<int>(r.history.size()));
  EXPECT_NEAR(r.achieved.friction_angle_deg, 50.0, 50.0 * t.envelope_tolerance);
  EXPECT_NEAR(r.params.friction_angle_deg, (50.0 - 20.0) / 0.8, 4.0);
}

TEST(Calibration, SeveralCompressionSpecimensCountAgainstTheBudget) {
  CalibrationTargets t;
  t.compression_specimens = 3;
  t.max_simulations = 12;
  EXPECT_EQ(t.tests_per_point(), 4);  // tension and three UCS specimens
  const CalibrationResult r = calibrate(t, initial_guess(t), stand_in);
  EXPECT_EQ(r.simulations, 4 * static_cast<int>(r.history.size()));
  EXPECT_LE(r.simulations, t.max_simulations);
}

// The marble of issue 17's report (examples/rocks/marble.toml).
CalibrationTargets marble_targets() {
  CalibrationTargets t;
  t.young_modulus = 52e9;
  t.poisson_ratio = 0.27;
  t.tensile_strength = 7e6;
  t.compressive_strength = 100e6;
  return t;
}

TEST(Calibration, HoekBrownTargetIsReachedByPhiAndN) {
  CalibrationTargets t = marble_targets();
  t.hoek_brown_m = 9.0;  // a marble's: below what phi_b = 25 deg gives at the first guess of N
  t.confining = {10e6};
  const MicroParams start = initial_guess(t);
  ASSERT_GT(stand_in(start, true).hoek_brown_m, 1.2 * 9.0);
  const CalibrationResult r = calibrate(t, start, stand_in);
  EXPECT_TRUE(r.converged) << describe(r, t);
  expect_within_targets(r, t);
  EXPECT_NEAR(r.achieved.hoek_brown_m / 9.0, 1.0, t.envelope_tolerance);
  EXPECT_LT(r.params.friction_angle_deg, start.friction_angle_deg);
}

// sigma_c saturates in c (all-tensile failure, Fig. 11), from c/t = 15.8
// on, below the first guess's c/t of 21.5.
Measured saturating(const MicroParams& p, bool envelope) {
  Measured m = stand_in(p, envelope);
  m.compressive_strength = p.tensile_strength * (1.5 * p.coordination - 6.0) * 1.6 *
                           std::min(std::pow(p.cohesion / p.tensile_strength / 10.0, 0.4), 1.2) /
                           1.2;
  return m;
}

TEST(Calibration, MovesTheCoordinationWhenSigmaCNoLongerDependsOnC) {
  // sigma_c below the target at the first guess of N and saturated in c:
  // only more interlocking can reach it.
  CalibrationTargets t;
  const MicroParams start = initial_guess(t);
  ASSERT_LT(saturating(start, false).compressive_strength, 0.9 * t.compressive_strength);
  const CalibrationResult r = calibrate(t, start, saturating);
  EXPECT_TRUE(r.converged) << describe(r, t);
  expect_within_targets(r, t);
  EXPECT_GT(r.params.coordination, start.coordination + 0.5);  // c/t could not do it
}

// The same rock on a specimen whose largest interaction range (gamma_int
// 1.5) gives N 13.2 only (unbounded, the search above takes N past 13.95):
// it stays at or below 13.2 from the first point on (the first guess,
// 13.45, is brought down) and reaches the targets by the other levers.
TEST(Calibration, NeverSetsNAboveTheSpecimensLargestInteractionRange) {
  CalibrationTargets t;
  t.max_coordination = 13.2;
  const MicroParams start = initial_guess(t);
  ASSERT_GT(start.coordination, t.max_coordination);
  const CalibrationResult r = calibrate(t, start, saturating);
  ASSERT_FALSE(r.history.empty());
  EXPECT_NEAR(r.history.front().params.coordination, t.max_coordination, 1e-9);
  EXPECT_NE(r.history.front().why.find("N held at 13.2"), std::string::npos);
  for (const CalibrationStep& h : r.history)
    EXPECT_LE(h.params.coordination, t.max_coordination * (1 + 1e-5)) << describe(r, t);
  EXPECT_TRUE(r.converged) << describe(r, t);
  expect_within_targets(r, t);
  // Below the search's own lowest N: said so.
  t.max_coordination = 6.0;
  EXPECT_THROW(calibrate(t, start, saturating), Error);
}

// The stand-in with nu as bonded spheres give it, below 0.9 (1 - ks/kn) /
// (4 + ks/kn) < 0.25 whatever kn/ks.
Measured bounded_nu(const MicroParams& p, bool envelope) {
  Measured m = stand_in(p, envelope);
  const double x = 1.0 / p.kn_over_ks;
  m.poisson_ratio = 0.9 * (1.0 - x) / (4.0 + x);
  return m;
}

TEST(Calibration, ANuAboveTheModelsElasticLimitIsAimedAtTheLimitAndSaidSo) {
  CalibrationTargets t;  // nu 0.26
  t.poisson_limit = 0.19;
  const CalibrationResult r = calibrate(t, initial_guess(t), bounded_nu);
  EXPECT_FALSE(r.converged) << describe(r, t);
  EXPECT_EQ(r.error.on, "nu");
  EXPECT_NEAR(r.achieved.poisson_ratio / 0.19, 1.0, 2 * t.poisson_tolerance) << describe(r, t);
  EXPECT_NEAR(r.achieved.young_modulus / t.young_modulus, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.tensile_strength / t.tensile_strength, 1.0, t.tolerance);
  EXPECT_NEAR(r.achieved.compressive_strength / t.compressive_strength, 1.0, t.tolerance);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("every target but nu"), std::string::npos) << r.notes.back();
  EXPECT_LT(r.simulations, t.max_simulations) << "stops once nothing else is left to gain";
}

TEST(Calibration, WithNuOutOfReachTheBestPointCarriesTheErrorItWasChosenBy) {
  // nu aimed at 0.19: the best point is the one nearest the aimed targets,
  // which need not be nearest the targets themselves (its error on nu
  // against 0.26 is large). The result and every step carry that aimed
  // error, so that the progress line and the report can name the norm.
  CalibrationTargets t;  // nu 0.26
  t.poisson_limit = 0.19;
  ASSERT_TRUE(t.poisson_out_of_reach());
  const CalibrationResult r = calibrate(t, initial_guess(t), bounded_nu);
  ASSERT_GE(r.history.size(), 2u) << describe(r, t);
  double best = 1e300;
  int expected = 0;
  for (const CalibrationStep& c : r.history) {
    const TargetError aimed = target_error(t, c.measured, true);
    if (aimed.scaled < best) best = aimed.scaled, expected = c.point;
    EXPECT_EQ(c.best_point, expected) << describe(r, t);
    EXPECT_DOUBLE_EQ(c.best_aimed_error.scaled, best);
    EXPECT_DOUBLE_EQ(
        c.best_error.scaled,
        target_error(t, r.history[static_cast<std::size_t>(expected - 1)].measured).scaled);
  }
  EXPECT_EQ(r.best_point, expected);
  EXPECT_DOUBLE_EQ(r.aimed_error.scaled, best);
  EXPECT_LE(r.aimed_error.scaled, 1.0) << "every target but nu met";
  EXPECT_GT(r.error.scaled, r.aimed_error.scaled) << "nu against 0.26 is further off";
  EXPECT_EQ(r.error.on, "nu");
  // With nu in reach both norms are one.
  CalibrationTargets reachable;
  ASSERT_FALSE(reachable.poisson_out_of_reach());
  const CalibrationResult plain = calibrate(reachable, initial_guess(reachable), stand_in);
  EXPECT_DOUBLE_EQ(plain.aimed_error.scaled, plain.error.scaled);
  EXPECT_EQ(plain.aimed_error.on, plain.error.on);
}

TEST(Calibration, ANuWhoseToleranceReachesTheLimitIsATargetLikeTheOthers) {
  // The same model; nu 0.20 +- 10 % reaches down to 0.18, under the limit
  // 0.19: pursued as it is, and met (0.9 (1 - x)/(4 + x) passes 0.18 at
  // kn/ks 6.1, inside the search's bound of 20).
  CalibrationTargets t;
  t.poisson_ratio = 0.20;
  t.poisson_limit = 0.19;
  EXPECT_FALSE(t.poisson_out_of_reach());
  EXPECT_EQ(t.aimed_poisson_ratio(), 0.20);
  t.poisson_ratio = 0.212;  // 0.1908 at its lower edge: out of reach
  EXPECT_TRUE(t.poisson_out_of_reach());
  // A band whose edge is the limit reaches it, whatever the rounding of
  // the edge (the sandstone of the calibration benchmark: 0.20 and 0.18).
  t.poisson_limit = 0.18;
  t.poisson_ratio = 0.20;
  EXPECT_GT(t.poisson_ratio * (1.0 - t.poisson_tolerance), 0.18);  // in doubles
  EXPECT_FALSE(t.poisson_out_of_reach());
  t.poisson_ratio = 0.2001;
  EXPECT_TRUE(t.poisson_out_of_reach());
  t.poisson_limit = 0.19;
  t.poisson_ratio = 0.20;
  const CalibrationResult r = calibrate(t, initial_guess(t), bounded_nu);
  EXPECT_TRUE(r.converged) << describe(r, t);
  EXPECT_NEAR(r.achieved.poisson_ratio / 0.20, 1.0, t.poisson_tolerance) << describe(r, t);
  EXPECT_GT(r.params.kn_over_ks, 5.0);
}

// A marble of the calibration benchmark (2026-12-25): nu 0.27 out of reach
// (aimed at 0.18, met within 0.144-0.216), nu rising with kn/ks, sigma_c
// falling with kn/ks and no longer following c (every bond fails in
// tension, Fig. 11). Pulled to 0.18, nu held kn/ks where sigma_c needed it
// lower, and the search raised c for nothing until its budget ended; as a
// band nu leaves kn/ks free to meet sigma_c.
Measured marble_like(const MicroParams& p, bool /*envelope*/) {
  // The power laws through the benchmark's marble points 1 to 3 (N 11.3 and
  // 13.8, kn/ks 2.5 and 3.5): E/E_eq, sigma_t/t and sigma_c/t against N and
  // kn/ks; nu against kn/ks; sigma_c independent of c.
  Measured m = Measured::none();
  const double n = p.coordination / 13.78, r = p.kn_over_ks / 2.5;
  m.young_modulus = 1.136 * p.young_eq * std::pow(n, 1.55) * std::pow(r, -0.25);
  m.poisson_ratio = 0.151 * std::pow(r, 0.49);
  m.tensile_strength = 1.153 * p.tensile_strength * std::pow(n, 1.5) * std::pow(r, -0.24);
  m.compressive_strength = 19.6 * p.tensile_strength * std::pow(n, 3.95) * std::pow(r, -1.5);
  return m;
}

TEST(Calibration, AnOutOfReachNuIsABandThatLeavesKnKsToTheStrength) {
  CalibrationTargets t = marble_targets();
  t.poisson_limit = 0.18;
  ASSERT_TRUE(t.poisson_out_of_reach());
  const MicroParams start = initial_guess(t);
  const CalibrationResult r = calibrate(t, start, marble_like);
  EXPECT_LE(r.aimed_error.scaled, 1.0) << "E, sigma_t, sigma_c met, nu in its band\n"
                                       << describe(r, t);
  // Pulled to 0.18, nu took six points and c/t to 105 (the benchmark's
  // marble: 98); as a band, four and c/t near its start.
  EXPECT_LE(r.history.size(), 5u) << describe(r, t);
  for (const CalibrationStep& h : r.history)
    EXPECT_LT(h.params.cohesion / h.params.tensile_strength,
              2.0 * start.cohesion / start.tensile_strength)
        << "c raised for a sigma_c that does not follow it\n"
        << describe(r, t);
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
  t.max_simulations = 5;  // two points of two tests
  const CalibrationResult r = calibrate(t, initial_guess(t), stand_in);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.simulations, 4);
  EXPECT_EQ(r.history.size(), 2u);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("within 5 simulations"), std::string::npos) << r.notes.back();
  t.max_simulations = 1;
  EXPECT_THROW(calibrate(t, initial_guess(t), stand_in), Error);
}

TEST(Calibration, WhenTheBudgetEndsTheBestPointIsReturnedNotTheLast) {
  // A stand-in whose sigma_c wanders with c, so the search does too; for
  // every budget the result must be the best point of the history by the
  // stated norm (the largest error over its tolerance), found again here.
  auto wandering = [](const MicroParams& p, bool envelope) {
    Measured m = stand_in(p, envelope);
    m.compressive_strength *= 1.0 + 0.3 * std::sin(p.cohesion / 7e6 + p.young_eq / 2e9);
    return m;
  };
  CalibrationTargets t;
  int budgets_where_best_is_not_last = 0;
  for (int budget = 4; budget <= 30; budget += 2) {
    t.max_simulations = budget;
    const CalibrationResult r = calibrate(t, initial_guess(t), wandering);
    ASSERT_FALSE(r.history.empty());
    int expected = 0;
    double best = 1e300;
    for (const CalibrationStep& c : r.history) {
      const double e = std::max(
          {std::abs(c.measured.young_modulus / t.young_modulus - 1) / t.tolerance,
           std::abs(c.measured.poisson_ratio / t.poisson_ratio - 1) / t.poisson_tolerance,
           std::abs(c.measured.tensile_strength / t.tensile_strength - 1) / t.tolerance,
           std::abs(c.measured.compressive_strength / t.compressive_strength - 1) / t.tolerance});
      if (e < best) best = e, expected = c.point;
    }
    ASSERT_EQ(r.best_point, expected) << "budget " << budget << "\n" << describe(r, t);
    const CalibrationStep& c = r.history[static_cast<std::size_t>(expected - 1)];
    EXPECT_NEAR(r.error.scaled, best, 1e-12);
    EXPECT_EQ(r.params.cohesion, c.params.cohesion);
    EXPECT_EQ(r.params.coordination, c.params.coordination);
    EXPECT_EQ(r.achieved.compressive_strength, c.measured.compressive_strength);
    EXPECT_EQ(r.converged, best <= 1.0);
    if (!r.converged) {
      EXPECT_NE(r.notes.back().find(fmt::format("best point, {} ", expected)), std::string::npos)
          << r.notes.back();
    }
    if (expected != static_cast<int>(r.history.size())) ++budgets_where_best_is_not_last;
  }
  EXPECT_GT(budgets_where_best_is_not_last, 0);  // the case that used to go wrong
}

constexpr std::size_t kRoundTripSpheres = 300;

// The real thing on a small specimen: known parameters -> measured
// properties -> calibrate from the paper's first guess -> parameters that
// reproduce the properties.
CurveAnalysis simulate_test(const MicroParams& p, const std::string& test, double sigma_c_target) {
  LabJob job;
  job.bonding.coordination = p.coordination;
  job.material.young_eq = p.young_eq;
  job.material.kn_over_ks = p.kn_over_ks;
  job.material.tensile_strength = p.tensile_strength;
  job.material.cohesion = p.cohesion;
  job.material.friction_angle = job.material.residual_friction_angle =
      deg_to_rad(p.friction_angle_deg);
  job.test = test;
  const LabJobResult r = run_lab_job(test::small_packing(kRoundTripSpheres), job);
  CurveAnalysisOptions o;
  o.compression = test != "tension";
  if (o.compression) {  // ISRM range of the target strength
    o.fit_stress_from = 0.1 * sigma_c_target;
    o.fit_stress_to = 0.5 * sigma_c_target;
    o.initial_stress_to = 0.25 * sigma_c_target;  // nu below crack initiation ...
    o.initial_before_first_crack = true;          // ... and the first crack, as calibrate reads it
  }
  return analyse_curve(r.result.series, o);
}

Measured simulate(const MicroParams& p, double sigma_c_target) {
  const CurveAnalysis ucs = simulate_test(p, "ucs", sigma_c_target);
  Measured m = Measured::none();
  m.young_modulus = ucs.initial_young_modulus;  // both over the window before the first crack
  m.poisson_ratio = ucs.initial_poisson_ratio;
  m.compressive_strength = ucs.peak_stress;
  m.tensile_strength = simulate_test(p, "tension", sigma_c_target).peak_stress;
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
  t.compressive_strength = simulate_test(truth, "ucs", 1.0e8).peak_stress;
  const Measured c = simulate(truth, t.compressive_strength);
  t.young_modulus = c.young_modulus;
  t.poisson_ratio = c.poisson_ratio;
  t.tensile_strength = c.tensile_strength;
  const CalibrationResult r = calibrate(t, initial_guess(t), [&](const MicroParams& p, bool) {
    return simulate(p, t.compressive_strength);
  });
  EXPECT_TRUE(r.converged) << describe(r, t);
  expect_within_targets(r, t);
  std::printf(
      "round trip: %d simulations; N %.2f (true 11), E_eq %.3g (55e9), kn/ks %.2f (2.0), "
      "t %.3g (6e6), c %.3g (60e6)\n",
      r.simulations, r.params.coordination, r.params.young_eq, r.params.kn_over_ks,
      r.params.tensile_strength, r.params.cohesion);
}

}  // namespace
}  // namespace rockdem
