// Bad input is refused with a message that says what and where: never a
// crash, never a silent nonsense run.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.hpp"
#include "helpers.hpp"
#include "io/results.hpp"
#include "lab/lab_job.hpp"

namespace rockdem {
namespace {

namespace fs = std::filesystem;

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BadInput, OverlappingSpheresAreNamed) {
  Packing p;
  p.shape = SpecimenShape::prism(0.01, 0.01, 0.01);
  p.pos = {{0.003, 0.005, 0.005}, {0.0046, 0.005, 0.005}, {0.008, 0.005, 0.005}};
  p.radius = {0.001, 0.001, 0.001};  // first two overlap by 0.4 mm = 40 %
  const std::string e =
      error_of([&] { make_specimen(p, Material{}, EngineOptions{}, BondingChoice{}); });
  EXPECT_NE(e.find("spheres 0 and 1 overlap"), std::string::npos) << e;
  EXPECT_NE(e.find("specimen.max_overlap"), std::string::npos) << e;
}

TEST(BadInput, EmptySpecimenIsRefused) {
  const Packing p;
  const std::string e =
      error_of([&] { make_specimen(p, Material{}, EngineOptions{}, BondingChoice{}); });
  EXPECT_NE(e.find("no particles"), std::string::npos) << e;
}

TEST(BadInput, RadiiOfOtherUnitsAreRefused) {
  // A radius of 1.5 km among millimetre spheres (found by the specimen
  // fuzzer: the run then hung between records).
  Packing p;
  p.shape = SpecimenShape::prism(0.01, 0.01, 0.01);
  p.pos = {{0.003, 0.005, 0.005}, {0.006, 0.005, 0.005}};
  p.radius = {0.001, 1502.0};
  const std::string e =
      error_of([&] { make_specimen(p, Material{}, EngineOptions{}, BondingChoice{}); });
  EXPECT_NE(e.find("Rmax/Rmin = 1.5e+06, at most 50"), std::string::npos) << e;
  p.radius = {0.001, 0.0019};  // a real spread reads
  EXPECT_EQ(make_specimen(p, Material{}, EngineOptions{}, BondingChoice{}).rmax, 0.0019);
}

TEST(BadInput, TheStepLimitHoldsBetweenRecords) {
  LabJob job;
  job.bonding.gamma = 1.3;
  job.test = "ucs";
  job.lab.record_strain = 0.009;  // the largest allowed: a record every many thousand steps
  job.lab.max_steps = 200;
  const LabResult r = run_lab_job(test::small_packing(300), job).result;
  EXPECT_EQ(r.steps, 200u);
  EXPECT_EQ(r.stop_reason, "maximum number of steps reached");
}

TEST(BadInput, GammaBeyondTheRadiusRatioLimitWarns) {
  BondingChoice b;
  b.gamma = 1.6;
  const Specimen s = make_specimen(test::small_packing(300), Material{}, EngineOptions{}, b);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("gamma_int = 1.6000 exceeds"), std::string::npos) << s.warnings[0];
  b.gamma = 1.3;
  EXPECT_TRUE(
      make_specimen(test::small_packing(300), Material{}, EngineOptions{}, b).warnings.empty());
}

TEST(BadInput, ASpecimenInMillimetresWarns) {
  // A packing file written in mm runs as a specimen 1000 times as large
  // and gives the same stresses: only this warning shows the slip.
  BondingChoice b;
  b.gamma = 1.3;
  Packing mm = test::small_packing(300);
  for (Vec3& x : mm.pos) x *= 1000.0;
  for (double& r : mm.radius) r *= 1000.0;
  mm.shape = SpecimenShape::prism(1000 * mm.shape.wx, 1000 * mm.shape.wy, 1000 * mm.shape.height);
  const Specimen s = make_specimen(mm, Material{}, EngineOptions{}, b);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("lengths are in m"), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.warnings[0].find(fmt::format("{:.4g} m", mm.shape.height)), std::string::npos)
      << s.warnings[0];
}

TEST(BadInput, MaterialValuesInAnotherUnitWarn) {
  // In range, but a bond strength in MPa or a density in g/cm3: the run
  // would give a rock a million times too weak, or the same stresses at
  // other times, without a word.
  LabJob job;
  EXPECT_TRUE(job_warnings(job).empty());  // the defaults: the paper's granite
  job.material.tensile_strength = 8.0;
  job.material.density = 2.64;
  const std::vector<std::string> w = job_warnings(job);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("material.tensile_strength = 8 Pa"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("(8 MPa is 8e+06)"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("material.density = 2.64 kg/m3"), std::string::npos) << w[1];
  job.material.tensile_strength = 0.0;  // cohesionless bonds are no slip
  job.material.density = 2640.0;
  job.material.cohesion = 160.0;
  ASSERT_EQ(job_warnings(job).size(), 1u);
  EXPECT_NE(job_warnings(job)[0].find("material.cohesion = 160 Pa"), std::string::npos);
  // A confining stress in MPa: a uniaxial test that calls itself triaxial.
  job.material.cohesion = 160.0e6;
  job.test = "triaxial";
  job.triaxial.confining_stress = 20.0;
  ASSERT_EQ(job_warnings(job).size(), 1u);
  EXPECT_NE(job_warnings(job)[0].find("test.confining_stress = 20 Pa"), std::string::npos)
      << job_warnings(job)[0];
  EXPECT_NE(job_warnings(job)[0].find("(20 MPa is 2e+07)"), std::string::npos);
  job.triaxial.confining_stress = 0.1e6;  // the lowest of a lab's confinements
  EXPECT_TRUE(job_warnings(job).empty());
}

TEST(BadInput, UnstableTimeStepIsRefusedBeforeAnyStep) {
  EngineOptions e;
  e.time_step = 1e-5;  // a hundred times the stable step
  BondingChoice b;
  b.gamma = 1.3;
  Specimen s = make_specimen(test::small_packing(300), Material{}, e, b);
  const std::string msg = error_of([&] { s.sim->step(); });
  EXPECT_NE(msg.find("engine.time_step = 1e-05 s is above the stability limit"), std::string::npos)
      << msg;
  EXPECT_EQ(s.sim->step_count(), 0u);
}

TEST(BadInput, NegativeConfinementIsRefused) {
  TriaxialOptions o;
  o.confining_stress = -1e6;
  const std::string e = error_of([&] { TriaxialTest(SpecimenShape::prism(1, 1, 2), o); });
  EXPECT_NE(e.find("confining_stress = -1000000 must be >= 0"), std::string::npos) << e;
}

TEST(BadInput, NonFinitePositionsStopTheRunNamingStepAndParticle) {
  LabJob job;
  job.bonding.gamma = 1.3;
  job.test = "tension";
  const Packing& p = test::small_packing(300);
  Specimen s = make_specimen(p, job.material, job.engine, job.bonding);
  std::unique_ptr<LabTest> test = make_lab_test(job, p.shape);
  LabRun run(*test, *s.sim, job.lab);
  const std::string e = error_of([&] {
    run.run({}, [&](const LabRun&) {
      // The next record finds particle 42 gone to infinity.
      s.sim->particles().pos[42].x = std::numeric_limits<double>::quiet_NaN();
    });
  });
  // Caught at the very next step, while only particle 42 is gone.
  EXPECT_NE(e.find("blew up: particle 42 (and 0 more)"), std::string::npos) << e;
  EXPECT_NE(e.find("at step " + std::to_string(run.sim().step_count())), std::string::npos) << e;
}

TEST(BadInput, UnwritableResultsDirectoryIsRefused) {
  const fs::path file = fs::temp_directory_path() / "rockdem_a_file";
  std::ofstream(file) << "x";
  const std::string e = error_of([&] { prepare_results_dir((file / "out").string(), false); });
  EXPECT_NE(e.find("cannot create results directory"), std::string::npos) << e;
  EXPECT_NE(e.find("rockdem_a_file"), std::string::npos) << e;
}

}  // namespace
}  // namespace rockdem
