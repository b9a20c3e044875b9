// The virtual laboratory on a small specimen (1 000 spheres, gamma 1.5).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "analysis/curve_analysis.hpp"
#include "core/units.hpp"
#include "helpers.hpp"
#include "lab/lab_job.hpp"
#include "lab/servo.hpp"
#include "lab/specimen.hpp"
#include "lab/strain_gauge.hpp"

namespace rockdem {
namespace {

LabJob small_job(const std::string& test) {
  LabJob job;
  job.material.young_eq = 68e9;
  job.material.tensile_strength = 8e6;
  job.material.cohesion = 80e6;
  job.material.friction_angle = job.material.residual_friction_angle = deg_to_rad(25);
  job.bonding.gamma = 1.5;
  job.test = test;
  job.lab.stop_fraction = 0.5;
  return job;
}

const Packing& specimen() {
  return test::small_packing(1000);
}

struct LabRun {
  LabJobResult r;
  CurveAnalysis a;
};

LabRun run(const LabJob& job) {
  LabRun out;
  out.r = run_lab_job(specimen(), job);
  CurveAnalysisOptions o;
  o.compression = job.test != "tension";
  out.a = analyse_curve(out.r.result.series, o);
  return out;
}

TEST(Tension, ElasticSlopeIsTheReportedModulus) {
  const LabRun t = run(small_job("tension"));
  ASSERT_TRUE(t.a.valid);
  EXPECT_EQ(t.r.result.stop_reason, "stress fell below the set fraction of the peak");
  // Linear elastic before cracking: the chord slope over each third of the
  // 10-50 % range equals the fitted E within 2 %.
  std::vector<const Measurement*> pts;
  for (const Measurement& m : t.r.result.series) {
    if (m.axial_strain > t.a.peak_strain) break;
    const double r = m.axial_stress / t.a.peak_stress;
    if (r >= 0.1 && r <= 0.5) pts.push_back(&m);
  }
  ASSERT_GE(pts.size(), 7u);
  for (int part = 0; part < 3; ++part) {
    const Measurement* a = pts[part * (pts.size() - 1) / 3];
    const Measurement* b = pts[(part + 1) * (pts.size() - 1) / 3];
    const double slope = (b->axial_stress - a->axial_stress) / (b->axial_strain - a->axial_strain);
    EXPECT_NEAR(slope, t.a.young_modulus, 0.02 * t.a.young_modulus) << "part " << part;
  }
  // Physically sensible for E_eq = 68 GPa and N ~ 13.
  EXPECT_GT(t.a.young_modulus, 40e9);
  EXPECT_LT(t.a.young_modulus, 150e9);
  EXPECT_GT(t.a.peak_stress, 3e6);
}

TEST(Tension, PeakScalesWithTheBondTensileStrength) {
  LabJob job = small_job("tension");
  const LabRun strong = run(job);
  job.material.tensile_strength *= 0.5;
  job.material.cohesion *= 0.5;
  const LabRun weak = run(job);
  // The brittle law scales exactly: the same failure at half the strain.
  EXPECT_NEAR(weak.a.peak_stress / strong.a.peak_stress, 0.5, 0.5 * 0.03);
  EXPECT_NEAR(weak.a.young_modulus / strong.a.young_modulus, 1.0, 0.02);
}

TEST(Tension, HalvingTheLoadingRateChangesThePeakByLessThanTwoPercent) {
  LabJob job = small_job("tension");
  const LabRun fast = run(job);
  job.tension.strain_per_transit = 0.5 * kTensionStrainPerTransit;  // test.strain_per_transit
  const LabRun slow = run(job);
  EXPECT_NEAR(slow.r.result.strain_rate / fast.r.result.strain_rate, 0.5, 1e-12);
  EXPECT_LT(std::abs(slow.a.peak_stress / fast.a.peak_stress - 1.0), 0.02);
}

TEST(Tension, ASpecimenAwayFromTheOriginGivesTheSameTest) {
  // A packing read from a file need not start at z = 0: the zones come from
  // the specimen's own extent, so moving it changes nothing but round-off.
  LabJob job = small_job("tension");
  Packing moved = specimen();
  for (Vec3& x : moved.pos) x += Vec3{0.3, -0.2, 1.0};
  const LabJobResult here = run_lab_job(specimen(), job);
  const LabJobResult there = run_lab_job(moved, job);
  CurveAnalysisOptions o;
  o.compression = false;
  const CurveAnalysis a = analyse_curve(here.result.series, o);
  const CurveAnalysis b = analyse_curve(there.result.series, o);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_NEAR(b.peak_stress / a.peak_stress, 1.0, 0.01);
  EXPECT_NEAR(b.young_modulus / a.young_modulus, 1.0, 0.01);
  EXPECT_GT(b.peak_stress, 3e6);  // a real test, not zones that hold every particle
}

TEST(Lab, EveryCrackIsCountedOnceInTheSeries) {
  const LabRun t = run(small_job("tension"));
  const auto& cracks = t.r.result.cracks;
  ASSERT_GT(cracks.size(), 20u);
  std::size_t c = 0, tensile = 0, shear = 0;
  for (const Measurement& m : t.r.result.series) {
    while (c < cracks.size() && cracks[c].event.step < m.step) {
      (cracks[c].event.type == CrackType::kTensile ? tensile : shear)++;
      ++c;
    }
    ASSERT_EQ(m.tensile_cracks, tensile) << "at step " << m.step;
    ASSERT_EQ(m.shear_cracks, shear) << "at step " << m.step;
  }
  // Crack records are unique bonds.
  std::set<std::pair<std::uint32_t, std::uint32_t>> bonds;
  for (const CrackRecord& r : cracks) bonds.insert({r.event.a, r.event.b});
  EXPECT_EQ(bonds.size(), cracks.size());
}

TEST(Lab, TheBandGaugeReadsAHomogeneousStrainExactly) {
  const LabJob job = small_job("ucs");
  Specimen s = make_specimen(specimen(), job.material, job.engine, job.bonding);
  ParticleStore& p = s.sim->particles();
  const BandGauge gauge(p, 0.025, 0.075);  // the middle half of the 0.1 m prism
  ASSERT_GT(gauge.size(), 300u);
  ASSERT_LT(gauge.size(), 700u);
  const Vec3 e{2e-4, -1e-4, -7e-4};  // x, y, z, extension positive
  for (Vec3& x : p.pos) x = {x.x * (1 + e.x) + 1e-3, x.y * (1 + e.y), x.z * (1 + e.z) - 2e-3};
  double exx, eyy, ezz;
  gauge.strains(*s.sim, exx, eyy, ezz);
  EXPECT_NEAR(exx, e.x, 1e-12);
  EXPECT_NEAR(eyy, e.y, 1e-12);
  EXPECT_NEAR(ezz, e.z, 1e-12);  // a rigid shift drops out
}

TEST(Ucs, TheGaugeModulusLeavesOutThePlatenContactsAndIsTheTensionOne) {
  // The bond network is linear before it cracks: the middle half of a UCS
  // specimen has the modulus the direct tension test reads, and the
  // platens' approach, which includes their contacts, reads a lower one.
  const LabRun ucs_run = run(small_job("ucs"));
  const LabRun tension_run = run(small_job("tension"));
  ASSERT_TRUE(ucs_run.a.valid && tension_run.a.valid);
  // On these 1 000 spheres the UCS cracks from 15 % of its peak: both
  // moduli read below 12 % of the peaks, where nothing has broken.
  CurveAnalysisOptions elastic;
  elastic.fit_from = 0.02;
  elastic.fit_to = 0.12;
  const CurveAnalysis ucs = analyse_curve(ucs_run.r.result.series, elastic);
  elastic.compression = false;
  const CurveAnalysis tension = analyse_curve(tension_run.r.result.series, elastic);
  ASSERT_EQ(ucs.cracks_in_fit_window + tension.cracks_in_fit_window, 0u);
  EXPECT_NEAR(ucs.gauge_young_modulus, tension.gauge_young_modulus,
              0.03 * tension.gauge_young_modulus);              // 78.8 and 79.6 GPa measured
  EXPECT_LT(ucs.young_modulus, 0.8 * ucs.gauge_young_modulus);  // 47 GPa measured
  // Every record has its gauge strain, and before the peak it is smaller
  // than the platens' (compression positive in both).
  for (const Measurement& m : ucs_run.r.result.series) {
    ASSERT_TRUE(std::isfinite(m.gauge_axial_strain));
    if (m.axial_strain > 0.0 && m.axial_strain < ucs_run.a.peak_strain) {
      EXPECT_LT(m.gauge_axial_strain, m.axial_strain);
    }
  }
  // The gauge's nu is the same band's lateral strain over its own axial
  // strain: larger than the platens' nu by the ratio of the two moduli.
  EXPECT_NEAR(ucs.gauge_poisson_ratio / ucs.poisson_ratio,
              ucs.gauge_young_modulus / ucs.young_modulus, 0.05);
}

TEST(Ucs, FrictionalPlatensGiveAHigherStrengthThanFrictionless) {
  LabJob job = small_job("ucs");
  job.ucs.platen_friction = 0.0;
  const LabRun smooth = run(job);
  job.ucs.platen_friction = 0.5;
  const LabRun rough = run(job);
  ASSERT_TRUE(smooth.a.valid && rough.a.valid);
  EXPECT_GT(rough.a.peak_stress, 1.05 * smooth.a.peak_stress);  // Fig. 7
  EXPECT_GT(smooth.a.peak_stress, 5.0 * 3e6);
}

TEST(Triaxial, HoldsTheConfiningStressWithinOnePercentThroughThePeak) {
  LabJob job = small_job("triaxial");
  job.triaxial.confining_stress = 10e6;
  const LabRun t = run(job);
  ASSERT_TRUE(t.a.valid);
  ASSERT_GT(t.a.peak_index, 10u);
  for (std::size_t i = 0; i <= t.a.peak_index; ++i) {
    const Measurement& m = t.r.result.series[i];
    EXPECT_NEAR(m.lateral_stress, 10e6, 0.01 * 10e6) << "record " << i;
  }
  // The gauge on the middle half, set at the start of the axial stage, reads
  // every record and less strain than the axial walls' approach, which
  // includes their contacts: a stiffer E over the uncracked start.
  for (const Measurement& m : t.r.result.series) {
    ASSERT_TRUE(std::isfinite(m.gauge_axial_strain));
    if (m.axial_strain > 0.0 && m.axial_strain < t.a.peak_strain) {
      EXPECT_LT(m.gauge_axial_strain, m.axial_strain);
    }
  }
  CurveAnalysisOptions elastic;
  elastic.fit_from = 0.02;
  elastic.fit_to = 0.12;
  const CurveAnalysis a = analyse_curve(t.r.result.series, elastic);
  EXPECT_GT(a.gauge_young_modulus, 1.1 * a.young_modulus);
  // Confinement makes it stronger than the frictionless UCS of the same specimen ...
  job = small_job("ucs");
  job.ucs.platen_friction = 0.0;
  const LabRun ucs = run(job);
  EXPECT_GT(t.a.peak_axial_stress, ucs.a.peak_stress);
  // ... whose middle half has the same linear bond network: the same gauge
  // E (78.5 and 78.8 GPa measured), where the walls' E is not the platens'.
  const double ucs_gauge = analyse_curve(ucs.r.result.series, elastic).gauge_young_modulus;
  EXPECT_NEAR(a.gauge_young_modulus, ucs_gauge, 0.03 * ucs_gauge);
}

TEST(Servo, AWallThatLostContactIsNotDrivenByThePushesItFelt) {
  // At sigma3 = 0 every error is a push outward: its integral grew while the
  // wall touched and, kept after contact was lost, drove the wall on and on
  // (the lateral walls of a triaxial test at sigma3 = 0 ran away).
  ServoSettings s;
  s.max_speed = 1.0;
  s.fallback_stiffness = 1e7;
  WallServo servo(s);
  Wall w;
  w.axis = 0;
  w.side = +1;
  w.stiffness = 1e7;
  w.touching = 3;
  w.normal_force = 100.0;
  for (int k = 0; k < 50; ++k) servo.control(w, 1e-3, 0.0, 1e-6);
  EXPECT_LT(w.velocity, 0.0);  // pushed: it backs off
  w.touching = 0;
  w.normal_force = 0.0;
  servo.control(w, 1e-3, 0.0, 1e-6);
  EXPECT_EQ(w.velocity, 0.0);  // nothing to hold: it stays
  // With a confining target it moves back in by the force error alone.
  servo.control(w, 1e-3, 1e4, 1e-6);
  EXPECT_NEAR(w.velocity, s.gain * 1e4 * 1e-3 / (1e7 * 1e-6), 1e-12);
}

TEST(Triaxial, WithoutConfinementTheLateralWallsStayWithTheSpecimen) {
  // sigma3 = 0: the lateral walls follow the specimen at zero stress. Before
  // the servo's fix they ran away: here lateral strain -19 % at the peak and
  // sigma1 61.5 MPa (on 10 000 spheres -19 % and 84.6 against the
  // frictionless platens' 121.8 MPa, mean of three seeds). Now -2.1 % and
  // 79.5 MPa against 101.2: what is left is that the walls follow the
  // outermost grains (the run warns and points to the uniaxial test).
  LabJob job = small_job("triaxial");
  job.triaxial.confining_stress = 0.0;
  const LabRun t = run(job);
  job = small_job("ucs");
  job.ucs.platen_friction = 0.0;
  const LabRun ucs = run(job);
  ASSERT_TRUE(t.a.valid && ucs.a.valid);
  const Measurement& at_peak = t.r.result.series[t.a.peak_index];
  EXPECT_GT(at_peak.lateral_strain, -0.05) << "the walls left the specimen";
  EXPECT_GT(t.a.peak_stress, 0.7 * ucs.a.peak_stress);
  EXPECT_LT(t.a.peak_stress, ucs.a.peak_stress);
  // And it says so (summary.json, report.html and the run's output carry it).
  ASSERT_EQ(t.r.warnings.size(), 1u);
  EXPECT_NE(t.r.warnings[0].find("the uniaxial test is test.type = \"ucs\""), std::string::npos);
  EXPECT_TRUE(ucs.r.warnings.empty());
}

}  // namespace
}  // namespace rockdem
