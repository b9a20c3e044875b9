// Envelope fits recover known criteria from synthetic strengths.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/envelope.hpp"
#include "analysis/envelope_fits.hpp"
#include "analysis/specimen_scatter.hpp"
#include "core/units.hpp"

namespace rockdem {
namespace {

std::vector<StrengthPoint> hoek_brown_points(double sc, double m, double s) {
  std::vector<StrengthPoint> pts;
  for (double s3 : {0.0, 5e6, 10e6, 20e6, 40e6, 60e6})
    pts.push_back({s3, s3 + sc * std::sqrt(m * s3 / sc + s)});
  return pts;
}

TEST(HoekBrownFit, RecoversLacDuBonnetFromExactPoints) {
  // Martin & Chandler (1994): sigma_c = 224 MPa, m = 28, s = 1.
  const HoekBrown hb = fit_hoek_brown(hoek_brown_points(224e6, 28.0, 1.0));
  EXPECT_NEAR(hb.sigma_c, 224e6, 1e-6 * 224e6);
  EXPECT_NEAR(hb.m, 28.0, 1e-6 * 28.0);
  EXPECT_EQ(hb.s, 1.0);
  EXPECT_LT(hb.rms, 1.0);  // Pa
  EXPECT_EQ(envelope_problem(hb), "");
}

TEST(HoekBrownFit, RecoversMAndSForAKnownSigmaC) {
  const HoekBrown hb = fit_hoek_brown(hoek_brown_points(150e6, 12.0, 0.7), 150e6);
  EXPECT_EQ(hb.sigma_c, 150e6);
  EXPECT_NEAR(hb.m, 12.0, 1e-5 * 12.0);
  EXPECT_NEAR(hb.s, 0.7, 1e-5);
}

TEST(HoekBrownFit, NoisyPointsGiveTheLeastSquaresFit) {
  auto pts = hoek_brown_points(200e6, 20.0, 1.0);
  const double noise[] = {3e6, -2e6, 1e6, -4e6, 2e6, 0.5e6};
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i].sigma1 += noise[i];
  const HoekBrown hb = fit_hoek_brown(pts);
  // Any nearby parameter pair fits worse.
  auto sse = [&](double sc, double m) {
    double s = 0;
    for (const auto& p : pts) {
      const double r = p.sigma1 - HoekBrown{sc, m, 1.0, 0.0}.sigma1(p.sigma3);
      s += r * r;
    }
    return s;
  };
  const double at = sse(hb.sigma_c, hb.m);
  for (double dsc : {-1e5, 1e5})
    for (double dm : {-0.01, 0.01}) EXPECT_GT(sse(hb.sigma_c + dsc, hb.m + dm), at);
}

TEST(MohrCoulombFit, RecoversCohesionAndFrictionAngle) {
  const double phi = deg_to_rad(35.0), c = 20e6;
  const double slope = (1 + std::sin(phi)) / (1 - std::sin(phi));
  const double intercept = 2 * c * std::cos(phi) / (1 - std::sin(phi));
  std::vector<StrengthPoint> pts;
  for (double s3 : {0.0, 10e6, 30e6}) pts.push_back({s3, intercept + slope * s3});
  const MohrCoulomb mc = fit_mohr_coulomb(pts);
  EXPECT_NEAR(mc.friction_angle, phi, 1e-12);
  EXPECT_NEAR(mc.cohesion, c, 1e-6);
  EXPECT_NEAR(mc.slope, slope, 1e-12);
  EXPECT_EQ(envelope_problem(mc), "");
}

TEST(MohrCoulombFit, ASlopeOfOneIsAFrictionlessEnvelope) {
  // sigma1 = sigma3 + 2c: phi = 0, the Tresca limit, still an envelope.
  const MohrCoulomb mc = fit_mohr_coulomb({{0.0, 50e6}, {10e6, 60e6}, {20e6, 70e6}});
  EXPECT_EQ(envelope_problem(mc), "");
  EXPECT_NEAR(mc.friction_angle, 0.0, 1e-12);
  EXPECT_NEAR(mc.cohesion, 25e6, 1e-3);
}

// An envelope of one peak (or none) has no fit: it was said to be peaks
// that "scatter more than the confinement strengthens them" (fit.json) and
// "rise less than sigma3" (the figure).
TEST(EnvelopeFits, FewerThanTwoPeaksAreNoFitSaidAsSuch) {
  EnvelopeResult one;
  one.points.resize(1);
  one.points[0].sigma3 = 5e6;
  one.points[0].analysis.valid = true;
  one.points[0].analysis.peak_stress = 340e6;
  fit_envelope(one, 0.0);
  for (const std::string& problem :
       {envelope_problem(one.hoek_brown), envelope_problem(one.mohr_coulomb)})
    EXPECT_EQ(problem, "no fit: 1 point(s) with a peak, at least 2 needed");
  // Fitted, the count is the fit's own.
  const std::vector<StrengthPoint> two{{0.0, 200e6}, {10e6, 300e6}};
  EXPECT_EQ(fit_hoek_brown(two).points, 2u);
  EXPECT_EQ(fit_mohr_coulomb(two).points, 2u);
  EXPECT_EQ(envelope_problem(fit_mohr_coulomb(two)), "");
}

// Peaks that fall as the confinement rises (the 300-sphere granite at 0 and
// 5 MPa: 332 and 256 MPa) fit no failure envelope. Before, Mohr-Coulomb
// printed phi = 90 deg and c = -3.8e17 MPa, and Hoek-Brown m = -28.5.
TEST(EnvelopeFits, PeaksThatFallWithConfinementAreNoEnvelope) {
  const std::vector<StrengthPoint> falling{{0.0, 331.9e6}, {5e6, 255.5e6}};
  const MohrCoulomb mc = fit_mohr_coulomb(falling);
  EXPECT_NE(envelope_problem(mc).find("no failure envelope"), std::string::npos);
  EXPECT_TRUE(std::isnan(mc.friction_angle));
  EXPECT_TRUE(std::isnan(mc.cohesion));
  EXPECT_NEAR(mc.slope, (255.5e6 - 331.9e6) / 5e6, 1e-9);  // the line is still given
  const HoekBrown hb = fit_hoek_brown(falling);
  EXPECT_LT(hb.m, 0.0);
  EXPECT_NE(envelope_problem(hb).find("falls"), std::string::npos) << envelope_problem(hb);
}

TEST(HoekBrownFit, ANegativeSForAGivenSigmaCIsNoEnvelope) {
  // With sigma_c = 100 MPa given, points of m = 10 and s = -0.5: no strength
  // below sigma3 = 5 MPa.
  std::vector<StrengthPoint> pts;
  for (double s3 : {10e6, 20e6, 40e6})
    pts.push_back({s3, s3 + 100e6 * std::sqrt(10.0 * s3 / 100e6 - 0.5)});
  const HoekBrown hb = fit_hoek_brown(pts, 100e6);
  EXPECT_NEAR(hb.m, 10.0, 1e-4);
  EXPECT_NEAR(hb.s, -0.5, 1e-4);
  EXPECT_NE(envelope_problem(hb).find("no strength without confinement"), std::string::npos)
      << envelope_problem(hb);
}

TEST(MohrCoulombFit, ASlopeBelowOneIsANegativeFrictionAngleAndNoEnvelope) {
  // sigma1 rises with sigma3, but by less than sigma3 itself.
  const MohrCoulomb mc = fit_mohr_coulomb({{0.0, 100e6}, {10e6, 105e6}, {20e6, 110e6}});
  EXPECT_NEAR(mc.slope, 0.5, 1e-12);
  EXPECT_NE(envelope_problem(mc).find("less than 1"), std::string::npos);
  EXPECT_TRUE(std::isnan(mc.friction_angle));
}

// sigma1 on two lines from 200 MPa, with slopes `low` to sigma3 = `at` and
// `high` above, and a fit of them checked against those.
double two_lines(double s3, double at, double low, double high) {
  return s3 <= at ? 200e6 + low * s3 : 200e6 + low * at + high * (s3 - at);
}
void expect_two_lines(const BilinearEnvelope& b, double at, double at_tolerance, double low,
                      double high) {
  ASSERT_TRUE(b.valid);
  EXPECT_NEAR(b.break_sigma3, at, at_tolerance);
  EXPECT_NEAR(b.slope_low, low, 0.05);
  EXPECT_NEAR(b.slope_high, high, 0.05);
}

TEST(BilinearFit, FindsTheChangeOfSlope) {
  // Steep to 190 MPa, shallower beyond (Section 4.2).
  std::vector<StrengthPoint> pts;
  for (double s3 : {0.0, 20e6, 60e6, 100e6, 150e6, 200e6, 250e6, 300e6, 400e6}) {
    pts.push_back({s3, two_lines(s3, 190e6, 6.0, 2.5)});
  }
  expect_two_lines(fit_bilinear(pts), 190e6, 2e6, 6.0, 2.5);
}

// Several specimens (packing seeds) share confinements: the fits need
// peaks at two confinements at least, and the bilinear one four.
TEST(EnvelopeFits, PeaksAtOneConfinementAreNoFitSaidAsSuch) {
  const std::vector<StrengthPoint> ucs{{0.0, 160e6}, {0.0, 175e6}, {0.0, 150e6}};
  const HoekBrown hb = fit_hoek_brown(ucs);
  const MohrCoulomb mc = fit_mohr_coulomb(ucs);
  EXPECT_EQ(hb.points, 3u);
  EXPECT_EQ(hb.confinements, 1u);
  EXPECT_EQ(envelope_problem(hb),
            "no fit: the 3 peaks are all at one confinement, peaks at 2 confinements or more "
            "needed");
  EXPECT_EQ(envelope_problem(mc), envelope_problem(hb));
  // Two specimens at two confinements are an envelope.
  const HoekBrown two = fit_hoek_brown({{0.0, 160e6}, {0.0, 175e6}, {10e6, 260e6}});
  EXPECT_EQ(two.confinements, 2u);
  EXPECT_EQ(envelope_problem(two), "");
}

TEST(BilinearFit, NeedsFourConfinementsWhateverTheSpecimens) {
  std::vector<StrengthPoint> three, four;
  for (double s3 : {0.0, 100e6, 300e6})
    for (double extra : {0.0, 5e6}) three.push_back({s3, 200e6 + 4.0 * s3 + extra});
  EXPECT_FALSE(fit_bilinear(three).valid);  // six peaks, three confinements
  for (double s3 : {0.0, 100e6, 200e6, 300e6})
    for (double extra : {-3e6, 3e6}) four.push_back({s3, two_lines(s3, 100e6, 6.0, 2.0) + extra});
  // The break lies between the second and the second-last confinement,
  // where the two lines through the pairs' means meet.
  expect_two_lines(fit_bilinear(four), 100e6, 1e6, 6.0, 2.0);
}

TEST(SpecimenScatter, TheSpreadIsTheSampleMeanAndStandardDeviation) {
  const Spread s = spread_of({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(5.0 / 3.0));  // n - 1: 1.25 is the population's
  const Spread one = spread_of({7.0});
  EXPECT_EQ(one.mean, 7.0);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_TRUE(std::isnan(spread_of({}).mean));
}

TEST(SpecimenScatter, EachSpecimenIsFittedAloneAndOnlyEnvelopesEnterTheSpread) {
  // Specimens 4 and 9 follow two exact Hoek-Brown envelopes; specimen 2's
  // peaks fall with confinement (no envelope): it is fitted, said so, and
  // left out of the parameters' spreads, not of the peaks'.
  std::vector<SpecimenPeak> peaks;
  for (const StrengthPoint& p : hoek_brown_points(200e6, 20.0, 1.0)) peaks.push_back({4, p});
  for (const StrengthPoint& p : hoek_brown_points(160e6, 28.0, 1.0)) peaks.push_back({9, p});
  peaks.push_back({2, {0.0, 180e6}});
  peaks.push_back({2, {60e6, 170e6}});
  const EnvelopeScatter sc = envelope_scatter(peaks);
  ASSERT_EQ(sc.specimens.size(), 3u);
  EXPECT_EQ(sc.specimens[0].seed, 4u);
  EXPECT_EQ(sc.specimens[2].seed, 2u);
  EXPECT_NEAR(sc.specimens[0].hoek_brown.sigma_c, 200e6, 1e-6 * 200e6);
  EXPECT_NEAR(sc.specimens[1].hoek_brown.m, 28.0, 1e-6 * 28.0);
  EXPECT_NE(envelope_problem(sc.specimens[2].hoek_brown), "");
  EXPECT_EQ(sc.hb_sigma_c.n, 2u);
  EXPECT_NEAR(sc.hb_sigma_c.mean, 180e6, 1e-5 * 180e6);
  EXPECT_NEAR(sc.hb_sigma_c.sd, std::sqrt(2.0) * 20e6, 1e-5 * 20e6);
  EXPECT_NEAR(sc.hb_m.mean, 24.0, 1e-5);
  EXPECT_EQ(sc.mc_cohesion.n, 2u);
  // The peaks at each confinement, in the order they first appear.
  ASSERT_EQ(sc.peaks.size(), 6u);
  EXPECT_EQ(sc.peaks[0].sigma3, 0.0);
  EXPECT_EQ(sc.peaks[0].sigma1.n, 3u);
  EXPECT_NEAR(sc.peaks[0].sigma1.mean, (200e6 + 160e6 + 180e6) / 3.0, 1.0);
  EXPECT_EQ(sc.peaks[1].sigma1.n, 2u);  // 5 MPa: specimen 2 has none there
  EXPECT_EQ(sc.peaks[5].sigma3, 60e6);
  EXPECT_EQ(sc.peaks[5].sigma1.n, 3u);
}

}  // namespace
}  // namespace rockdem
