// The curve analysis on synthetic records with known answers: E and nu of a
// linear elastic part, sigma_ci where the volumetric strain leaves its
// elastic trend, sigma_cd at its reversal, the cracks inside the fit window;
// and what it must report as not found or not elastic.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analysis/curve_analysis.hpp"

namespace rockdem {
namespace {

constexpr double kE = 50e9, kNu = 0.2, kPeak = 100e6;

struct Synthetic {
  double ci = 40e6, cd = 75e6;  // onset of dilatancy and volumetric reversal [Pa]
  // Extra lateral strain per Pa of deviator between ci and cd and after cd,
  // as multiples of (1 - 2 nu) / (2 E): below 1 the specimen still
  // compacts, above 1 it dilates.
  double between = 0.5, after = 3.0;
  double first_crack = 30e6;  // cracks from this deviator on, 1 per 0.1 MPa
  bool dilatant = true;
  // The cracks' axial strain per Pa of deviator above the first crack, as a
  // multiple of 1 / E (0: the axial stiffness stays E).
  double softening = 0.0;
};

// Compression positive; eps_v = eps1 + 2 eps3 (a prism); 1000 records to the
// peak, 200 after it.
std::vector<Measurement> record(const Synthetic& c) {
  std::vector<Measurement> s;
  const double unit = (1 - 2 * kNu) / (2 * kE);
  auto extra = [&](double q) {  // the dilatant lateral strain (negative)
    if (!c.dilatant || q <= c.ci) return 0.0;
    if (q <= c.cd) return -c.between * unit * (q - c.ci);
    return -c.between * unit * (c.cd - c.ci) - c.after * unit * (q - c.cd);
  };
  for (int i = 1; i <= 1200; ++i) {
    const double q = i <= 1000 ? kPeak * i / 1000 : kPeak * (1.0 - 0.002 * (i - 1000));
    const double up = i <= 1000 ? q : kPeak;  // after the peak the strains go on growing
    Measurement m;
    m.step = static_cast<std::uint64_t>(i);
    m.axial_strain = up / kE + c.softening * std::max(0.0, up - c.first_crack) / kE +
                     (i > 1000 ? 1e-6 * (i - 1000) : 0.0);
    m.lateral_strain = -kNu * m.axial_strain + extra(up);
    m.volumetric_strain = m.axial_strain + 2 * m.lateral_strain;
    m.axial_stress = q;
    if (up >= c.first_crack)
      m.tensile_cracks = static_cast<std::size_t>((up - c.first_crack) / 1e5);
    s.push_back(m);
  }
  return s;
}

TEST(CurveAnalysis, ReadsKnownModulusThresholdsAndCracksOffASyntheticRecord) {
  const Synthetic c;
  const CurveAnalysis a = analyse_curve(record(c));
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.peak_stress, kPeak, 1e-6 * kPeak);
  EXPECT_NEAR(a.young_modulus, kE, 1e-6 * kE);  // eps1 is linear in q up to the peak
  // Over 10-25 % of the peak the record is elastic: nu exactly.
  EXPECT_NEAR(a.initial_poisson_ratio, kNu, 1e-9);
  // Over 10-50 % the dilatancy from 40 MPa raises it, still within (-1, 0.5).
  EXPECT_GT(a.poisson_ratio, kNu + 0.01);
  EXPECT_TRUE(a.poisson_is_elastic);
  // sigma_ci: the first record whose departure exceeds 3 % of the trend,
  // a few MPa after the onset; sigma_cd: the reversal itself.
  EXPECT_GT(a.ci_stress, c.ci);
  EXPECT_LT(a.ci_stress, 1.1 * c.ci);
  EXPECT_NEAR(a.cd_stress, c.cd, 0.2e6);
  EXPECT_LT(a.ci_strain, a.cd_strain);
  // Cracks from 30 MPa, 10 per MPa: 200 inside the 10-50 MPa window, the
  // first at 0.30 of the peak.
  EXPECT_NEAR(static_cast<double>(a.cracks_in_fit_window), 200.0, 2.0);
  EXPECT_NEAR(a.first_crack_stress / a.peak_stress, 0.30, 0.002);
}

// [analysis] modulus_fit_from/to: another E, nu window moves E and nu only.
TEST(CurveAnalysis, AnotherModulusWindowMovesOnlyENuAndTheirCracks) {
  const Synthetic c;  // dilatant from 40 MPa, cracks from 30 MPa
  const std::vector<Measurement> s = record(c);
  const CurveAnalysis isrm = analyse_curve(s);
  CurveAnalysisOptions below;  // 10-28 %: before the first crack and the dilatancy
  below.fit_from = 0.1;
  below.fit_to = 0.28;
  const CurveAnalysis a = analyse_curve(s, below);
  EXPECT_NEAR(a.poisson_ratio, kNu, 1e-9);  // the elastic nu, where 10-50 % gives more
  EXPECT_GT(isrm.poisson_ratio, kNu + 0.01);
  EXPECT_EQ(a.cracks_in_fit_window, 0u);
  EXPECT_NEAR(a.young_modulus, kE, 1e-6 * kE);
  EXPECT_EQ(a.fit_points, 181u);  // records 100..280 of 1000
  CurveAnalysisOptions high;      // 40-60 %: starts above the 10-25 % trend window
  high.fit_from = 0.4;
  high.fit_to = 0.6;
  const CurveAnalysis h = analyse_curve(s, high);
  EXPECT_GT(h.poisson_ratio, isrm.poisson_ratio);  // all of it dilatant
  EXPECT_NEAR(static_cast<double>(h.cracks_in_fit_window), 200.0, 2.0);
  // Before 40 MPa: the cracks of 30-40 MPa; none before 10 MPa.
  EXPECT_NEAR(static_cast<double>(h.cracks_before_fit_window), 100.0, 1.0);
  EXPECT_EQ(a.cracks_before_fit_window, 0u);
  EXPECT_EQ(isrm.cracks_before_fit_window, 0u);
  for (const CurveAnalysis* x : {&a, &h}) {  // sigma_ci, sigma_cd, initial nu: as before
    EXPECT_EQ(x->ci_stress, isrm.ci_stress);
    EXPECT_EQ(x->cd_stress, isrm.cd_stress);
    EXPECT_EQ(x->initial_poisson_ratio, isrm.initial_poisson_ratio);
  }
}

TEST(CurveAnalysis, AWindowBeforeTheFirstCrackIsFoundWhenOneFallsInside) {
  // The first crack at 30.1 MPa (one per 0.1 MPa from 30): 0.301 of the peak.
  const std::vector<Measurement> s = record(Synthetic{});
  const CurveAnalysisOptions isrm;
  const PeakFractions w = window_before_first_crack(analyse_curve(s, isrm), isrm);
  EXPECT_EQ(w.from, 0.1);
  EXPECT_NEAR(w.to, 0.30, 1e-12);
  CurveAnalysisOptions before = isrm;
  before.fit_to = w.to;
  const CurveAnalysis there = analyse_curve(s, before);
  EXPECT_EQ(there.cracks_in_fit_window, 0u);  // as it says
  EXPECT_EQ(window_before_first_crack(there, before).to, 0.0);
  EXPECT_EQ(there.before_first_crack.points, 0u);
  // The analysis gives E and nu over it beside its own window: those of
  // that window given, the elastic values (the dilatancy comes at 40 MPa).
  const ElasticFit& e = analyse_curve(s, isrm).before_first_crack;
  EXPECT_EQ(e.from, w.from);
  EXPECT_EQ(e.to, w.to);
  EXPECT_EQ(e.points, there.fit_points);
  EXPECT_EQ(e.young_modulus, there.young_modulus);
  EXPECT_EQ(e.poisson_ratio, there.poisson_ratio);
  EXPECT_NEAR(e.poisson_ratio, kNu, 1e-9);
  EXPECT_TRUE(std::isnan(e.gauge_young_modulus));  // this record has no gauge
  // A first crack on a hundredth, at 0.30 itself: the window ends at 0.29.
  Synthetic on;
  on.first_crack = 29.9e6;
  const std::vector<Measurement> s30 = record(on);
  before.fit_to = window_before_first_crack(analyse_curve(s30, isrm), isrm).to;
  EXPECT_NEAR(before.fit_to, 0.29, 1e-12);
  EXPECT_EQ(analyse_curve(s30, before).cracks_in_fit_window, 0u);
  CurveAnalysisOptions late = isrm;  // a start that leaves less than 2 % before the crack
  late.fit_from = 0.29;
  const PeakFractions l = window_before_first_crack(analyse_curve(s, late), late);
  EXPECT_EQ(l.from, 0.02);
  EXPECT_NEAR(l.to, 0.30, 1e-12);
  CurveAnalysisOptions stresses = isrm;  // calibration's windows: none
  stresses.fit_stress_from = 10e6;
  stresses.fit_stress_to = 50e6;
  EXPECT_EQ(window_before_first_crack(analyse_curve(s, stresses), stresses).to, 0.0);
}

TEST(CurveAnalysis, NoReversalBeforeThePeakIsNoCrackDamageStress) {
  Synthetic c;
  c.after = 0.8;  // still compacting at the peak
  const CurveAnalysis a = analyse_curve(record(c));
  EXPECT_TRUE(std::isnan(a.cd_stress)) << a.cd_stress;
  EXPECT_GT(a.ci_stress, c.ci);  // the onset of dilatancy is still there
  EXPECT_LT(a.ci_stress, 1.1 * c.ci);
}

TEST(CurveAnalysis, AnElasticRecordHasNeitherThreshold) {
  Synthetic c;
  c.dilatant = false;
  const CurveAnalysis a = analyse_curve(record(c));
  EXPECT_TRUE(std::isnan(a.ci_stress)) << a.ci_stress;
  EXPECT_TRUE(std::isnan(a.cd_stress)) << a.cd_stress;
  EXPECT_EQ(a.cracks_at_ci, 0u);
  EXPECT_NEAR(a.poisson_ratio, kNu, 1e-9);
}

// A record that never carried a compressive load (a run stopped after a few
// steps: every deviator at or below zero) has no threshold: a run printed
// them as "0.0 MPa (-nan of peak)".
TEST(CurveAnalysis, ARecordWithoutACompressiveLoadHasNeitherThreshold) {
  std::vector<Measurement> s = record(Synthetic{});
  for (Measurement& m : s) m.axial_stress -= kPeak;
  const CurveAnalysis a = analyse_curve(s);
  EXPECT_TRUE(std::isnan(a.ci_stress)) << a.ci_stress;
  EXPECT_TRUE(std::isnan(a.cd_stress)) << a.cd_stress;
  EXPECT_EQ(a.cracks_at_ci, 0u);
  EXPECT_EQ(a.cracks_at_cd, 0u);
}

TEST(CurveAnalysis, ANuAboveOneHalfIsFlaggedAsNotElastic) {
  Synthetic c;
  c.ci = 12e6;  // dilatant from the start of the window, strongly
  c.between = 0.99;
  c.cd = 15e6;
  c.after = 12.0;
  std::vector<Measurement> s = record(c);
  for (Measurement& m : s) m.gauge_axial_strain = 0.9 * m.axial_strain;  // a stiffer gauge
  const CurveAnalysis a = analyse_curve(s);
  EXPECT_GT(a.poisson_ratio, 0.5);
  EXPECT_FALSE(a.poisson_is_elastic);
  // The gauge reads nu / 0.9 from the same lateral strain: not elastic either.
  EXPECT_NEAR(a.gauge_poisson_ratio, a.poisson_ratio / 0.9, 1e-9);
  EXPECT_FALSE(a.gauge_poisson_is_elastic);
}

TEST(CurveAnalysis, TheGaugesNuIsJudgedOnItsOwn) {
  Synthetic c;
  c.dilatant = false;
  std::vector<Measurement> s = record(c);
  const CurveAnalysis none = analyse_curve(s);
  EXPECT_TRUE(std::isnan(none.gauge_poisson_ratio));  // no gauge on the record
  EXPECT_FALSE(none.gauge_poisson_is_elastic);
  // A gauge that reads a third of the axial strain makes nu 0.6 from the
  // same lateral strain: the platens' 0.2 is elastic, the gauge's is not.
  for (Measurement& m : s) m.gauge_axial_strain = m.axial_strain / 3;
  const CurveAnalysis a = analyse_curve(s);
  EXPECT_NEAR(a.poisson_ratio, kNu, 1e-9);
  EXPECT_TRUE(a.poisson_is_elastic);
  EXPECT_NEAR(a.gauge_poisson_ratio, 3 * kNu, 1e-9);
  EXPECT_FALSE(a.gauge_poisson_is_elastic);
  for (Measurement& m : s) m.gauge_axial_strain = m.axial_strain / 2;  // nu 0.4
  EXPECT_TRUE(analyse_curve(s).gauge_poisson_is_elastic);
}

TEST(CurveAnalysis, CalibrationsInitialNuIsReadBeforeTheFirstCrack) {
  // Dilatancy from the first crack on (20.1 MPa), inside calibration's nu
  // window of 10-25 % of a 100 MPa target.
  Synthetic c;
  c.first_crack = c.ci = 20e6;
  CurveAnalysisOptions o;
  o.fit_stress_from = 0.1 * kPeak;
  o.fit_stress_to = 0.5 * kPeak;
  o.initial_stress_to = 0.25 * kPeak;
  o.fit_strength = kPeak;
  const CurveAnalysis whole = analyse_curve(record(c), o);
  EXPECT_GT(whole.initial_poisson_ratio, kNu + 0.01);  // the cracks' dilatancy in it
  EXPECT_EQ(whole.initial_stress_from, 0.1 * kPeak);
  EXPECT_EQ(whole.initial_stress_to, 0.25 * kPeak);
  EXPECT_GT(whole.cracks_in_initial_window, 40u);
  o.initial_before_first_crack = true;
  const CurveAnalysis before = analyse_curve(record(c), o);
  EXPECT_NEAR(before.initial_poisson_ratio, kNu, 1e-9);
  EXPECT_EQ(before.initial_stress_from, 0.1 * kPeak);
  EXPECT_EQ(before.initial_stress_to, before.first_crack_stress);
  EXPECT_NEAR(before.first_crack_stress, 20.1e6, 1e-3);
  EXPECT_EQ(before.cracks_in_initial_window, 0u);
  EXPECT_EQ(before.young_modulus, whole.young_modulus);  // E keeps its window
  // A crack less than 2 % of the strength above the start: from 2 %.
  c.first_crack = c.ci = 11e6;
  const CurveAnalysis early = analyse_curve(record(c), o);
  EXPECT_EQ(early.initial_stress_from, 0.02 * kPeak);
  EXPECT_NEAR(early.initial_stress_to, 11.1e6, 1e-3);
  EXPECT_NEAR(early.initial_poisson_ratio, kNu, 1e-9);
  // Less than 4 % before it: the whole window, its cracks counted.
  c.first_crack = c.ci = 3e6;
  const CurveAnalysis none = analyse_curve(record(c), o);
  EXPECT_EQ(none.initial_stress_from, 0.1 * kPeak);
  EXPECT_EQ(none.initial_stress_to, 0.25 * kPeak);
  EXPECT_GT(none.cracks_in_initial_window, 100u);
  EXPECT_GT(none.initial_poisson_ratio, kNu + 0.01);
  // A crack above the window changes nothing.
  c.first_crack = c.ci = 30e6;
  const CurveAnalysis above = analyse_curve(record(c), o);
  EXPECT_EQ(above.initial_stress_to, 0.25 * kPeak);
  EXPECT_EQ(above.cracks_in_initial_window, 0u);
  // A point weaker than the target: its scaled window, and the 2 % of its
  // own peak (the target's strength scaled as the windows are).
  c.first_crack = c.ci = 6e6;
  CurveAnalysisOptions strong = o;
  strong.fit_stress_from = 0.1 * 2 * kPeak;
  strong.fit_stress_to = 0.5 * 2 * kPeak;
  strong.initial_stress_to = 0.25 * 2 * kPeak;
  strong.fit_strength = 2 * kPeak;
  const CurveAnalysis weak = analyse_curve(record(c), strong);
  EXPECT_NEAR(weak.initial_stress_from, 0.02 * kPeak, 1e-6 * kPeak);
  EXPECT_NEAR(weak.initial_stress_to, 6.1e6, 1e-3);
  EXPECT_NEAR(weak.initial_poisson_ratio, kNu, 1e-9);
}

TEST(CurveAnalysis, CalibrationsInitialEIsTheModulusBeforeTheFirstCrack) {
  // A specimen whose cracks soften it from the first one on (20.1 MPa),
  // inside calibration's nu window of 10-25 % of a 100 MPa target; a gauge
  // 1.25 times stiffer than the platens.
  Synthetic c;
  c.first_crack = c.ci = 20e6;
  c.softening = 0.5;
  std::vector<Measurement> s = record(c);
  for (Measurement& m : s) m.gauge_axial_strain = m.axial_strain / 1.25;
  CurveAnalysisOptions o;
  o.fit_stress_from = 0.1 * kPeak;
  o.fit_stress_to = 0.5 * kPeak;
  o.initial_stress_to = 0.25 * kPeak;
  o.fit_strength = kPeak;
  const CurveAnalysis whole = analyse_curve(s, o);
  // Over the whole 10-25 %, and over 10-50 %, the cracks' softening.
  EXPECT_LT(whole.initial_young_modulus, 0.95 * kE);
  EXPECT_LT(whole.young_modulus, whole.initial_young_modulus);
  o.initial_before_first_crack = true;
  const CurveAnalysis before = analyse_curve(s, o);
  EXPECT_EQ(before.initial_stress_to, before.first_crack_stress);
  EXPECT_NEAR(before.initial_young_modulus, kE, 1e-6 * kE);
  EXPECT_NEAR(before.initial_gauge_young_modulus, 1.25 * kE, 1e-6 * kE);
  EXPECT_NEAR(before.initial_poisson_ratio, kNu, 1e-9);
  EXPECT_EQ(before.young_modulus, whole.young_modulus);  // the 10-50 % E keeps its window
}

// A calibration sets its windows from the target strength: nu over 10-25 %
// of a 200 MPa target is 20-50 MPa, inside the cracking of a point that
// only reaches 100 MPa (dilatant from 40 MPa). Read on the point's own peak
// (fit_strength), the windows are 10-25 and 10-50 MPa: elastic again.
TEST(CurveAnalysis, StressWindowsOfAStrongerTargetAreScaledToAWeakerPeak) {
  const Synthetic c;
  const double target = 2 * kPeak;
  CurveAnalysisOptions o;
  o.fit_stress_from = 0.1 * target;
  o.fit_stress_to = 0.5 * target;
  o.initial_stress_to = 0.25 * target;
  const CurveAnalysis fixed = analyse_curve(record(c), o);
  EXPECT_GT(fixed.initial_poisson_ratio, kNu + 0.01);  // dilatancy inside the window
  o.fit_strength = target;
  const CurveAnalysis scaled = analyse_curve(record(c), o);
  EXPECT_NEAR(scaled.initial_poisson_ratio, kNu, 1e-9);
  EXPECT_NEAR(scaled.fit_stress_from, 0.1 * kPeak, 1e-6 * kPeak);
  EXPECT_NEAR(scaled.fit_stress_to, 0.5 * kPeak, 1e-6 * kPeak);
  EXPECT_NEAR(scaled.initial_stress_to, 0.25 * kPeak, 1e-6 * kPeak);
  // A point at or above the target keeps the target's windows.
  o.fit_strength = 0.8 * kPeak;
  o.fit_stress_from = 0.08 * kPeak;
  o.fit_stress_to = 0.4 * kPeak;
  o.initial_stress_to = 0.2 * kPeak;
  const CurveAnalysis strong = analyse_curve(record(c), o);
  EXPECT_EQ(strong.fit_stress_from, o.fit_stress_from);
  EXPECT_EQ(strong.fit_stress_to, o.fit_stress_to);
  EXPECT_EQ(strong.initial_stress_to, o.initial_stress_to);
}

TEST(CurveAnalysis, TheGaugeStrainGivesItsOwnModulusAndNoGaugeNone) {
  std::vector<Measurement> s = record(Synthetic{});
  const CurveAnalysis none = analyse_curve(s);
  EXPECT_TRUE(std::isnan(none.gauge_young_modulus));
  EXPECT_TRUE(std::isnan(none.gauge_poisson_ratio));
  EXPECT_TRUE(std::isnan(none.initial_gauge_poisson_ratio));
  // A middle band 1.25 times stiffer than the platens' reading (their
  // contacts are compliant): its E and nu over the same window.
  for (Measurement& m : s) m.gauge_axial_strain = m.axial_strain / 1.25;
  const CurveAnalysis a = analyse_curve(s);
  EXPECT_NEAR(a.young_modulus, kE, 1e-6 * kE);
  EXPECT_NEAR(a.gauge_young_modulus, 1.25 * kE, 1e-6 * kE);
  EXPECT_NEAR(a.gauge_poisson_ratio, 1.25 * a.poisson_ratio, 1e-9);
  // The initial nu (below crack initiation) on the gauge too, over either window.
  EXPECT_NEAR(a.initial_gauge_poisson_ratio, 1.25 * a.initial_poisson_ratio, 1e-9);
  CurveAnalysisOptions stresses;
  stresses.fit_stress_from = 0.1 * kPeak;
  stresses.fit_stress_to = 0.5 * kPeak;
  stresses.initial_stress_to = 0.2 * kPeak;
  const CurveAnalysis b = analyse_curve(s, stresses);
  EXPECT_GT(b.initial_poisson_ratio, 0.0);
  EXPECT_NEAR(b.initial_gauge_poisson_ratio, 1.25 * b.initial_poisson_ratio, 1e-9);
  s[150].gauge_axial_strain = std::numeric_limits<double>::quiet_NaN();  // inside 10-50 %
  EXPECT_TRUE(std::isnan(analyse_curve(s).gauge_young_modulus));
}

TEST(CurveAnalysis, NoCrackBeforeThePeakIsSaidSo) {
  Synthetic c;
  c.first_crack = 2 * kPeak;
  const CurveAnalysis a = analyse_curve(record(c));
  EXPECT_EQ(a.cracks_in_fit_window, 0u);
  EXPECT_TRUE(std::isnan(a.first_crack_stress));
}

TEST(CurveAnalysis, AnInitialWindowNotMeasuredIsNaNNotZero) {
  // A tension test has no initial window, and summary.json and the report
  // gave its "initial nu (low stress)" as 0.000.
  CurveAnalysisOptions tension;
  tension.compression = false;
  const CurveAnalysis t = analyse_curve(record(Synthetic{}), tension);
  ASSERT_TRUE(t.valid);
  EXPECT_TRUE(std::isnan(t.initial_poisson_ratio)) << t.initial_poisson_ratio;
  EXPECT_TRUE(std::isnan(t.initial_young_modulus)) << t.initial_young_modulus;
  // Nor is a window of one record a measurement (the peak's 1000 records
  // are 0.1 MPa apart: this one holds 10.1 MPa alone).
  CurveAnalysisOptions narrow;
  narrow.ci_fit_from = 0.1005;
  narrow.ci_fit_to = 0.1015;
  const CurveAnalysis n = analyse_curve(record(Synthetic{}), narrow);
  ASSERT_TRUE(n.valid);
  EXPECT_TRUE(std::isnan(n.initial_poisson_ratio)) << n.initial_poisson_ratio;
  EXPECT_TRUE(std::isnan(n.initial_young_modulus)) << n.initial_young_modulus;
  EXPECT_TRUE(std::isnan(n.initial_gauge_poisson_ratio));
  // And a window of records still reads them.
  EXPECT_NEAR(analyse_curve(record(Synthetic{})).initial_poisson_ratio, kNu, 1e-9);
}

TEST(CurveAnalysis, APeakIsPassedOnlyOnceTheStressHasFallenFromIt) {
  // The synthetic record falls 40 % after its peak: a strength.
  std::vector<Measurement> s = record(Synthetic{});
  EXPECT_TRUE(analyse_curve(s).peak_passed);
  // Stopped at the top of its rise (a test's strain or step limit): the
  // largest stress is the last one, a lower bound of the strength.
  s.resize(1000);
  const CurveAnalysis rising = analyse_curve(s);
  EXPECT_NEAR(rising.peak_stress, kPeak, 1e-6 * kPeak);
  EXPECT_FALSE(rising.peak_passed);
  // A dip of 0.5 % is noise on a plateau; 1.5 % below the peak is a fall.
  std::vector<Measurement> dip = s, fall = s;
  dip.push_back(s.back());
  dip.back().axial_stress = 0.995 * kPeak;
  fall.push_back(s.back());
  fall.back().axial_stress = 0.985 * kPeak;
  EXPECT_FALSE(analyse_curve(dip).peak_passed);
  EXPECT_TRUE(analyse_curve(fall).peak_passed);
}

}  // namespace
}  // namespace rockdem
