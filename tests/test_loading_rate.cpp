// The adaptive loading rate (lab/loading_rate.hpp): the controller on its
// own, then in a lab test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "analysis/curve_analysis.hpp"
#include "analysis/quasi_static_check.hpp"
#include "helpers.hpp"
#include "lab/lab_job.hpp"
#include "lab/loading_rate.hpp"

namespace rockdem {
namespace {

constexpr std::size_t kBonds = 10000;
constexpr double kRecord = 2e-6;  // strain of a record interval
// The base rate's strain per P-wave transit, and an axial strain so far along
// that the bound by the strain reached (transit_strain_fraction) never holds.
constexpr double kTransit = 4e-6;
constexpr double kFar = 1.0;

// The cracks that give `damage` broken bonds per bond per unit strain over
// one record interval.
std::size_t cracks_for(double damage) {
  return static_cast<std::size_t>(std::lround(damage * kBonds * kRecord));
}

TEST(LoadingRate, WhileNoBondBreaksTheLoadingRunsAtTheFastestRate) {
  LoadingRateOptions o;
  LoadingRate rate(o, kBonds);
  EXPECT_EQ(rate.factor(), o.fastest);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(rate.update(0, kRecord, kFar, kTransit), o.fastest);
}

TEST(LoadingRate, SteadyDamageSetsTheRateThatGivesTheTargetDamagePerStrain) {
  LoadingRateOptions o;
  o.damage_per_strain = 150.0;
  for (double damage : {100.0, 150.0, 300.0}) {
    LoadingRate rate(o, kBonds);
    double f = 0.0;
    for (int k = 0; k < 100; ++k) f = rate.update(cracks_for(damage), kRecord, kFar, kTransit);
    // 100 per strain -> 1.5 (within the clamp), 150 -> 1, 300 -> 0.5.
    EXPECT_NEAR(f, o.damage_per_strain / damage, 1e-12) << damage;
  }
}

TEST(LoadingRate, ABurstSlowsTheLoadingAtOnceAndItRecoversGradually) {
  LoadingRateOptions o;
  LoadingRate rate(o, kBonds);
  ASSERT_EQ(rate.update(0, kRecord, kFar, kTransit), o.fastest);
  // One record with a burst of cracks: the slowest rate from the next record.
  EXPECT_EQ(rate.update(cracks_for(100.0 * o.damage_per_strain), kRecord, kFar, kTransit),
            o.slowest);
  // Quiet again: the window still holds the burst for `window` records, then
  // the rate rises by at most `rise` a record.
  double f = o.slowest;
  for (std::size_t k = 1; k < o.window; ++k)
    EXPECT_EQ(rate.update(0, kRecord, kFar, kTransit), o.slowest);
  for (int k = 0; k < 5; ++k) {
    const double next = rate.update(0, kRecord, kFar, kTransit);
    EXPECT_NEAR(next, std::min(o.fastest, o.rise * f), 1e-12);
    f = next;
  }
}

// Once a bond broke, the strain loaded per transit is at most
// transit_strain_fraction of the axial strain reached; before, the elastic
// specimen loads fast.
TEST(LoadingRate, OnceABondBrokeTheStrainPerTransitIsBoundByTheStrainReached) {
  LoadingRateOptions o;
  o.transit_strain_fraction = 0.005;
  LoadingRate rate(o, kBonds);
  // No bond broken: the fastest rate at any strain.
  for (double eps : {1e-5, 1e-4, 2e-4})
    EXPECT_EQ(rate.update(0, kRecord, eps, kTransit), o.fastest);
  // One broken bond at 4e-4: its damage alone would allow the fastest rate
  // (50 per strain against 600), the bound gives 0.005 x 4e-4 / 4e-6 = 0.5.
  ASSERT_GT(o.damage_per_strain / (1.0 / kBonds / kRecord), o.fastest);
  EXPECT_NEAR(rate.update(1, kRecord, 4e-4, kTransit), 0.5, 1e-12);
  // Quiet records: the bound rises with the strain, and holds the rate below
  // the fastest until 0.005 x strain / 4e-6 passes it, at a strain of 3.2e-3.
  double f = 0.5;
  for (double eps = 4.2e-4; eps < 3.2e-3; eps += kRecord) {
    const double next = rate.update(0, kRecord, eps, kTransit);
    ASSERT_NEAR(next, std::min({o.rise * f, o.transit_strain_fraction * eps / kTransit, o.fastest}),
                1e-12)
        << eps;
    f = next;
  }
  EXPECT_LT(f, o.fastest);
  EXPECT_EQ(rate.update(0, kRecord, 3.3e-3, kTransit), o.fastest);
  // Without the bound the same broken bond leaves the fastest rate.
  o.transit_strain_fraction = 0.0;
  LoadingRate unbound(o, kBonds);
  EXPECT_EQ(unbound.update(1, kRecord, 4e-4, kTransit), o.fastest);
}

TEST(LoadingRate, ConstantLoadingNeverChangesTheRate) {
  LoadingRateOptions o;
  o.adaptive = false;
  LoadingRate rate(o, kBonds);
  EXPECT_EQ(rate.factor(), 1.0);
  EXPECT_EQ(rate.update(0, kRecord, kFar, kTransit), 1.0);
  EXPECT_EQ(rate.update(cracks_for(1e4), kRecord, kFar, kTransit), 1.0);
}

TEST(LoadingRate, TheStateSurvivesACheckpoint) {
  LoadingRateOptions o;
  o.transit_strain_fraction = 0.005;
  LoadingRate a(o, kBonds);
  // At a strain where the bound by the strain reached holds (1.25): the
  // copy must know that bonds have broken.
  constexpr double kNear = 1e-3;
  a.update(cracks_for(200.0), kRecord, kNear, kTransit);
  a.update(cracks_for(50.0), kRecord, kNear, kTransit);
  ArchiveWriter w;
  a.save(w);
  LoadingRate b(o, 0);
  ArchiveReader r(w.bytes());
  b.load(r);
  EXPECT_EQ(b.factor(), a.factor());
  for (std::size_t c : {0, 0, 7, 2, 30, 0}) {
    EXPECT_EQ(b.update(c, kRecord, kNear, kTransit), a.update(c, kRecord, kNear, kTransit)) << c;
  }
}

// The lab tests below: the suite's granite-like material at gamma 1.5 on
// 1 000 spheres.
LabJob quasi_static_job(const std::string& test) {
  LabJob job;
  job.material = test::test_material();
  job.bonding.gamma = 1.5;
  job.test = test;
  job.lab.stop_fraction = 0.5;
  return job;
}

// In a lab test: the recorded strain is the strain the loading applied,
// whatever the rate did, and the records stay record_strain apart.
TEST(LoadingRate, TheRecordedStrainIsTheZonesSeparationWhateverTheRate) {
  const LabJob job = quasi_static_job("tension");
  const Packing& packing = test::small_packing(1000);
  // A particle of each end zone (they move rigidly), picked at the first record.
  std::uint32_t top = 0, bottom = 0;
  double gap0 = 0.0, strain0 = 0.0, free_length = 0.0;
  std::vector<double> applied, recorded;
  const LabJobResult out = run_lab_job(packing, job, {}, [&](const LabRun& r) {
    const ParticleStore& p = r.sim().particles();
    const double strain = r.result().series.back().axial_strain;
    if (r.result().series.size() == 1) {
      for (std::uint32_t i = 0; i < p.size(); ++i) {
        if (!(p.flags[i] & kVelocityDriven)) continue;
        if (p.pos[i].z > p.pos[top].z) top = i;
        if (p.pos[i].z < p.pos[bottom].z) bottom = i;
      }
      gap0 = p.pos[top].z - p.pos[bottom].z;
      strain0 = strain;
      free_length = packing.shape.height * (1.0 - 2.0 * job.tension.zone_fraction);
    }
    applied.push_back((p.pos[top].z - p.pos[bottom].z - gap0) / free_length);
    recorded.push_back(strain - strain0);
  });
  const auto& series = out.result.series;
  ASSERT_GT(series.size(), 20u);
  const RateFactorRange factors = rate_factor_range(series);
  EXPECT_EQ(factors.fastest, job.lab.loading_rate.fastest);  // the elastic start
  EXPECT_LT(factors.slowest, 1.0);                           // cracking slowed it
  for (std::size_t k = 1; k < series.size(); ++k) {
    // To the round-off of the positions (~1e-17 m a step over ~1e4 steps),
    // far below a record interval: a wrong factor would be off by a part of one.
    EXPECT_NEAR(recorded[k], applied[k], 1e-5 * job.lab.record_strain) << k;
    if (k + 1 < series.size()) {  // the last record may close a partial interval
      EXPECT_NEAR(series[k].axial_strain - series[k - 1].axial_strain, job.lab.record_strain,
                  0.05 * job.lab.record_strain)
          << k;
    }
  }
}

// Quasi-static: the adaptive default against a constant loading at half the
// base rate, on the same specimen. Direct tension is brittle and repeatable:
// its peak and modulus hold to 1 %, in fewer steps. A compression test's peak
// is not repeatable on one specimen (a 2 % change of the time step moves a
// 10 000-sphere UCS peak at half the base rate from 191 to 165 MPa:
// docs/loading_rate.md), so here its rising curve is compared, where the
// adaptive rate changes most.
LabJob at_half_the_base_rate(LabJob job) {
  job.lab.loading_rate.adaptive = false;
  job.tension.strain_per_transit *= 0.5;
  job.ucs.strain_per_transit *= 0.5;
  return job;
}

double peak(const LabResult& r) {
  double p = 0.0;
  for (const Measurement& m : r.series) p = std::max(p, m.axial_stress - m.lateral_stress);
  return p;
}

TEST(LoadingRate, TensionPeakAndModulusHoldAtHalfTheRateInFewerSteps) {
  const LabJob job = quasi_static_job("tension");
  const LabJobResult fast = run_lab_job(test::small_packing(1000), job);
  const LabJobResult slow = run_lab_job(test::small_packing(1000), at_half_the_base_rate(job));
  EXPECT_NEAR(peak(fast.result) / peak(slow.result), 1.0, 0.01);
  CurveAnalysisOptions o;
  o.compression = false;
  const CurveAnalysis a = analyse_curve(fast.result.series, o);
  const CurveAnalysis b = analyse_curve(slow.result.series, o);
  EXPECT_NEAR(a.young_modulus / b.young_modulus, 1.0, 0.01);
  // The constant base rate would take half the slow run's steps: the
  // adaptive one takes fewer (measured: 0.45 of the slow run's).
  EXPECT_LT(static_cast<double>(fast.result.steps), 0.5 * static_cast<double>(slow.result.steps));
}

// The bound by the strain reached, in a lab test: from the record of the
// first broken bond on, every interval loads at most
// transit_strain_fraction of the axial strain reached per P-wave transit of
// the specimen, and the bound is what sets the rate at some records (the
// transit time and the strain are the test's own); before it, the elastic
// specimen loads at the fastest rate.
TEST(LoadingRate, TheBoundHoldsTheStrainPerTransitToItsFractionOfTheStrainReached) {
  LabJob job = quasi_static_job("tension");
  job.lab.loading_rate.transit_strain_fraction = 0.01;
  const Packing& packing = test::small_packing(1000);
  const LabResult r = run_lab_job(packing, job).result;
  const auto& s = r.series;
  const double transit = p_wave_transit_time(job.material, packing.shape.height);
  std::size_t first = 0;
  while (first < s.size() && s[first].tensile_cracks + s[first].shear_cracks == 0) ++first;
  ASSERT_GT(first, 10u);
  ASSERT_LT(first + 20, s.size());
  for (std::size_t k = 1; k <= first; ++k)
    EXPECT_EQ(s[k].rate_factor, job.lab.loading_rate.fastest);
  int bound_sets_it = 0;
  for (std::size_t k = first; k + 1 < s.size(); ++k) {
    // Record k + 1 closes the interval loaded at the factor set at record k.
    const double bound = 0.01 * std::abs(s[k].axial_strain) / (r.strain_rate * transit);
    EXPECT_LE(s[k + 1].rate_factor, bound * (1.0 + 1e-12)) << k;
    if (std::abs(s[k + 1].rate_factor - bound) < 1e-9 * bound) ++bound_sets_it;
  }
  EXPECT_GT(bound_sets_it, 5);
}

// A rate given in the config is judged at the peak against the test's
// quasi-static default (analysis/quasi_static_check.hpp): the default runs
// within the rates checked, ten times the base rate is named as dynamic.
TEST(LoadingRate, APeakLoadedFasterThanTheRatesCheckedQuasiStaticIsNamedDynamic) {
  const LabJob job = quasi_static_job("tension");
  const LabJobResult usual = run_lab_job(test::small_packing(1000), job);
  const LabResult& u = usual.result;
  EXPECT_DOUBLE_EQ(u.quasi_static_rate, u.strain_rate);  // the base is the default
  CurveAnalysisOptions o;
  o.compression = false;
  const CurveAnalysis ua = analyse_curve(u.series, o);
  EXPECT_EQ(rate_at_peak_over_quasi_static(u, ua), u.series[ua.peak_index].rate_factor);
  EXPECT_LE(rate_at_peak_over_quasi_static(u, ua), quasi_static_rate_limit("tension"));
  EXPECT_EQ(loading_rate_warning(u, ua, "tension"), "");

  LabJob fast = job;
  fast.lab.loading_rate.adaptive = false;
  fast.tension.strain_per_transit *= 10.0;
  const LabJobResult hurried = run_lab_job(test::small_packing(1000), fast);
  const LabResult& h = hurried.result;
  const CurveAnalysis ha = analyse_curve(h.series, o);
  EXPECT_NEAR(h.quasi_static_rate, u.quasi_static_rate, 1e-12 * u.quasi_static_rate);
  EXPECT_NEAR(rate_at_peak_over_quasi_static(h, ha), 10.0, 1e-9);
  const std::string w = loading_rate_warning(h, ha, "tension");
  EXPECT_NE(w.find("is 10 x the test's quasi-static rate"), std::string::npos) << w;
  EXPECT_NE(w.find("dynamic strength"), std::string::npos) << w;
}

TEST(LoadingRate, TheRateAtThePeakIsTheBaseRateTimesThePeakRecordsFactor) {
  LabResult r;
  r.strain_rate = 2.0;
  r.quasi_static_rate = 1.0;
  r.series.resize(3);
  r.series[0].rate_factor = 4.0;
  r.series[1].rate_factor = 2.0;  // the peak's
  r.series[2].rate_factor = 0.25;
  CurveAnalysis a;
  a.peak_index = 1;
  EXPECT_EQ(rate_at_peak_over_quasi_static(r, a), 4.0);
  EXPECT_EQ(loading_rate_warning(r, a, "ucs"), "");      // the limit itself is within
  EXPECT_NE(loading_rate_warning(r, a, "tension"), "");  // tension's is 2
  r.series[1].rate_factor = 2.01;
  EXPECT_NE(loading_rate_warning(r, a, "triaxial"), "");
  r.quasi_static_rate = 0.0;  // not known: not judged
  EXPECT_TRUE(std::isnan(rate_at_peak_over_quasi_static(r, a)));
  EXPECT_EQ(loading_rate_warning(r, a, "ucs"), "");
}

// The warning says what to change: a base rate given in the config, or,
// on the default base, the adaptive factor (in tension the default itself
// can pass 2 x at a brittle peak: docs/loading_rate.md).
TEST(LoadingRate, TheRateWarningNamesWhatWasFast) {
  LabResult r;
  r.strain_rate = 2.0;  // a rate given: twice the default
  r.quasi_static_rate = 1.0;
  r.series.resize(1);
  r.series[0].rate_factor = 1.5;
  CurveAnalysis a;
  a.peak_index = 0;
  const auto says = [&](const std::string& test, const std::string& what) {
    const std::string w = loading_rate_warning(r, a, test);
    return w.find(what) != std::string::npos;
  };
  EXPECT_TRUE(says("tension", "leave test.strain_rate and strain_per_transit out"));
  EXPECT_FALSE(says("tension", "transit_strain_fraction"));
  r.strain_rate = 1.0;  // the default base, the adaptive factor at 2.5
  r.series[0].rate_factor = 2.5;
  EXPECT_TRUE(says("tension", "set test.transit_strain_fraction = 0.01"));
  EXPECT_FALSE(says("tension", "test.strain_rate"));
  EXPECT_EQ(loading_rate_warning(r, a, "ucs"), "");
  r.series[0].rate_factor = 5.0;  // only with fastest_rate_factor raised above 4
  EXPECT_TRUE(says("ucs", "leave test.fastest_rate_factor at its default, 4"));
  EXPECT_FALSE(says("ucs", "transit_strain_fraction"));
}

TEST(LoadingRate, UcsRisingCurveHoldsAtHalfTheRate) {
  LabJob job = quasi_static_job("ucs");
  job.lab.max_strain = 0.002;  // the rising part: peak ~0.45 %
  const LabJobResult fast = run_lab_job(test::small_packing(1000), job);
  const LabJobResult slow = run_lab_job(test::small_packing(1000), at_half_the_base_rate(job));
  const auto& a = fast.result.series;
  const auto& b = slow.result.series;
  ASSERT_GT(a.size(), 500u);
  // The adaptive run went fast and slowed down: the comparison covers both.
  const RateFactorRange factors = rate_factor_range(a);
  EXPECT_EQ(factors.fastest, job.lab.loading_rate.fastest);
  EXPECT_LT(factors.slowest, 1.5);
  // The same strains are recorded (record_strain apart): compare record by
  // record, as a fraction of the stress reached.
  const double top = peak(slow.result);
  ASSERT_GT(top, 50e6);
  double worst = 0.0;
  std::size_t j = 0;
  for (const Measurement& m : a) {
    while (j + 1 < b.size() && b[j + 1].axial_strain <= m.axial_strain) ++j;
    if (j + 1 >= b.size()) break;
    const double t =
        (m.axial_strain - b[j].axial_strain) / (b[j + 1].axial_strain - b[j].axial_strain);
    const double other = b[j].axial_stress + t * (b[j + 1].axial_stress - b[j].axial_stress);
    worst = std::max(worst, std::abs(m.axial_stress - other) / top);
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(static_cast<double>(fast.result.steps), 0.5 * static_cast<double>(slow.result.steps));
  std::printf(
      "  UCS to 0.2 %% strain: within %.2f %% of the stress reached; %llu steps against "
      "%llu at half the base rate\n",
      100.0 * worst, static_cast<unsigned long long>(fast.result.steps),
      static_cast<unsigned long long>(slow.result.steps));
}

}  // namespace
}  // namespace rockdem
