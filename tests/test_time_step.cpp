// The time step's stability margin, measured: an undamped bonded specimen
// (bonds that never break, random velocities) is stable at the largest
// step rockdem allows, and blows up above its critical step, which is found
// by bisection and must leave the allowed step a margin (at most 0.65 of it).
#include <gtest/gtest.h>

#include <cstdio>

#include "core/random.hpp"
#include "engine/energy.hpp"
#include "engine/simulation.hpp"
#include "engine/time_step.hpp"
#include "helpers.hpp"

namespace rockdem {
namespace {

Material unbreakable() {
  Material m = test::test_material();
  m.tensile_strength *= 1e6;
  m.cohesion *= 1e6;
  return m;
}

// Whether the specimen stays bounded for 4000 undamped steps at `factor`
// times stability_time_step: its kinetic energy never exceeds 100 times the
// initial one (an unstable step grows it exponentially, by orders of
// magnitude within a few hundred steps).
bool stays_bounded(double gamma, double factor, double* stability = nullptr) {
  const Material m = unbreakable();
  EngineOptions opt;
  opt.damping = 0.0;
  Simulation sim(to_particles(test::small_packing(500), m.density), m, opt);
  sim.bond(gamma);
  sim.time_step();  // neighbours and bonds in place
  const double st = stability_time_step(sim.particles(), sim.interactions(), sim.walls(), m);
  if (stability) *stability = st;
  sim.set_time_step_unchecked(factor * st);
  Random rng(7);
  for (Vec3& v : sim.particles().vel)
    v = {rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)};
  const double k0 = kinetic_energy(sim.particles());
  for (int k = 0; k < 4000; ++k) {
    sim.step();
    if (!(kinetic_energy(sim.particles()) < 100.0 * k0)) return false;
  }
  return true;
}

class TimeStepMargin : public ::testing::TestWithParam<double> {};

TEST_P(TimeStepMargin, TheLargestAllowedStepIsStableAndWellBelowTheCriticalStep) {
  const double gamma = GetParam();
  double st = 0.0;
  ASSERT_TRUE(stays_bounded(gamma, kStableMultiple, &st)) << "unstable at the allowed step";
  // Bisection for the critical factor between the allowed step and 4x.
  double lo = kStableMultiple, hi = 4.0;
  ASSERT_FALSE(stays_bounded(gamma, hi)) << "no blow-up at 4x: the test cannot see one";
  for (int it = 0; it < 6; ++it) {
    const double mid = 0.5 * (lo + hi);
    (stays_bounded(gamma, mid) ? lo : hi) = mid;
  }
  std::printf(
      "  gamma_int %.2f: critical step %.2f-%.2f x stability_time_step (%.3g s); "
      "allowed %.2f x = %.2f of the critical step\n",
      gamma, lo, hi, st, kStableMultiple, kStableMultiple / lo);
  EXPECT_LE(kStableMultiple / lo, 0.65);
}

INSTANTIATE_TEST_SUITE_P(Gamma, TimeStepMargin, ::testing::Values(1.0, 1.5, 1.8));

}  // namespace
}  // namespace rockdem
