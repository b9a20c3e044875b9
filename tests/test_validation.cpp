// The most telling of the paper's checks (docs/VALIDATION.md) on a small
// specimen: with a high bond cohesion (c/t = 50), sigma_c/sigma_t is set by
// interlocking. At gamma_int = 1 (N ~ 6) it stays low, as in classical
// bonded-sphere models (Figs. 10-11 saturate near 5); at a large interaction
// range (N ~ 13) it is several times higher (the paper passes 20).
#include <gtest/gtest.h>

#include "analysis/curve_analysis.hpp"
#include "core/units.hpp"
#include "helpers.hpp"
#include "lab/lab_job.hpp"

namespace rockdem {
namespace {

double peak(const LabJob& job) {
  const LabJobResult r = run_lab_job(test::small_packing(800), job);
  CurveAnalysisOptions o;
  o.compression = job.test != "tension";
  return analyse_curve(r.result.series, o).peak_stress;
}

double strength_ratio(double gamma) {
  LabJob job;
  job.material.young_eq = 68e9;
  job.material.tensile_strength = 8e6;
  job.material.cohesion = 50 * 8e6;
  job.material.friction_angle = job.material.residual_friction_angle = deg_to_rad(25);
  job.bonding.gamma = gamma;
  job.lab.stop_fraction = 0.7;
  job.test = "tension";
  const double sigma_t = peak(job);
  job.test = "ucs";
  const double sigma_c = peak(job);
  std::printf("gamma %.2f: sigma_t %.2f MPa, sigma_c %.1f MPa, ratio %.1f\n", gamma, sigma_t / kMPa,
              sigma_c / kMPa, sigma_c / sigma_t);
  return sigma_c / sigma_t;
}

TEST(Validation, CompressiveToTensileRatioRisesWithInterlocking) {
  const double low = strength_ratio(1.0), high = strength_ratio(1.45);
  EXPECT_LT(low, 8.0);    // paper, N = 6.1: about 5 at most
  EXPECT_GT(high, 12.0);  // paper, N = 13.8: above 20 on 10 000 spheres
  EXPECT_GT(high, 2.0 * low);
}

}  // namespace
}  // namespace rockdem
