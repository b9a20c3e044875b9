// The engine as a whole: closed-form two-sphere runs through step(),
// conservation laws, damping, determinism across thread counts, and the
// contact search against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "core/units.hpp"
#include "engine/energy.hpp"
#include "engine/integrator.hpp"
#include "engine/simulation.hpp"
#include "geometry/cell_grid.hpp"
#include "helpers.hpp"

namespace rockdem {
namespace {

using test::test_material;

TEST(Engine, TwoBondedSpheresPulledApartFollowKnAndBreakAtTheTensileLimit) {
  const double ra = 1e-3, rb = 1.5e-3, gap = 2e-4;
  ParticleStore p;
  p.add({0, 0, 0}, ra, 2640);
  p.add({ra + rb + gap, 0, 0}, rb, 2640);
  p.flags[0] = p.flags[1] = kVelocityDriven;  // a held, b pulled at constant speed
  const double v = 0.01;
  p.vel[1] = {v, 0, 0};
  const Material m = test_material();
  EngineOptions opt;
  opt.damping = 0.0;
  Simulation sim(std::move(p), m, opt);
  ASSERT_EQ(sim.bond(1.1), 1u);
  const double dt = sim.time_step();
  const PairLaw law = LawConstants(m).pair(ra, rb);
  const double d_eq = ra + rb + gap;
  std::uint64_t broke_at = 0;
  for (int k = 0; k < 100000 && sim.cracks().empty(); ++k) {
    const double opening = norm(sim.particles().pos[1] - sim.particles().pos[0]) - d_eq;
    sim.step();
    if (!sim.cracks().empty()) {
      broke_at = sim.step_count() - 1;
      break;
    }
    // The force on the held sphere a pulls it toward b: +kn * opening along x.
    EXPECT_NEAR(sim.particles().force[0].x, law.kn * opening, 1e-6 * law.fn_max);
    EXPECT_NEAR(sim.particles().force[1].x, -law.kn * opening, 1e-6 * law.fn_max);
  }
  ASSERT_EQ(sim.cracks().size(), 1u);
  const CrackEvent& c = sim.cracks()[0];
  EXPECT_EQ(c.type, CrackType::kTensile);
  EXPECT_EQ(c.step, broke_at);
  // It broke at the first step whose opening exceeds Fn,max / kn.
  const double opening_at_break = v * dt * static_cast<double>(broke_at);
  EXPECT_GT(opening_at_break, law.fn_max / law.kn);
  EXPECT_LE(opening_at_break - v * dt, law.fn_max / law.kn * (1 + 1e-9));
  EXPECT_NEAR(c.normal.x, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.radius, ra);
  // Contact point halfway through the gap.
  EXPECT_NEAR(c.position.x, ra + 0.5 * (gap + opening_at_break), 1e-12);
  EXPECT_EQ(sim.tensile_cracks(), 1u);
  // And after the break: nothing.
  sim.step();
  EXPECT_EQ(norm(sim.particles().force[0]), 0.0);
}

TEST(Engine, AnOverlappingPairPulledPastRuptureEndsWithZeroForce) {
  // Two bonded spheres overlapping by 5 um, much more than the rupture
  // opening Fn,max/kn (~0.3 um): after the tensile crack they still overlap,
  // and the new contact they form starts at its current distance, so
  // nothing pushes them apart (YADE's JCFpm; the paper's "no lock-in").
  const double r = 1e-3, overlap = 5e-6;
  ParticleStore p;
  p.add({0, 0, 0}, r, 2640);
  p.add({2 * r - overlap, 0, 0}, r, 2640);
  p.flags[0] = p.flags[1] = kVelocityDriven;
  p.vel[1] = {0.01, 0, 0};
  EngineOptions opt;
  opt.damping = 0.0;
  opt.time_step = 1e-7;
  const Material m = test_material();
  Simulation sim(std::move(p), m, opt);
  ASSERT_EQ(sim.bond(1.0), 1u);
  const PairLaw law = LawConstants(m).pair(r, r);
  double peak = 0.0;
  while (sim.cracks().empty() && sim.step_count() < 1000) {
    sim.step();
    peak = std::max(peak, std::abs(sim.particles().force[1].x));
  }
  ASSERT_EQ(sim.tensile_cracks(), 1u);
  EXPECT_LE(peak, law.fn_max);  // the last force before the break, within one step of Fn,max
  EXPECT_GT(peak, law.fn_max - law.kn * 0.01 * 1e-7);
  // Still overlapping for the next ~4 700 steps: force zero all along.
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    ASSERT_LT(norm(sim.particles().pos[1] - sim.particles().pos[0]), 2 * r);
    ASSERT_EQ(norm(sim.particles().force[1]), 0.0) << "step " << sim.step_count();
  }
}

TEST(Engine, ANewContactStartsWithZeroForceAndPushesBackFromThere) {
  // Two unbonded spheres approaching: the contact made on the first step
  // they overlap carries kn (D_eq - D) with D_eq the distance at that step.
  const double r = 1e-3, v = 0.01, dt = 1e-7;
  ParticleStore p;
  p.add({0, 0, 0}, r, 2640);
  p.add({2 * r + 3.5e-8, 0, 0}, r, 2640);
  p.flags[0] = p.flags[1] = kVelocityDriven;
  p.vel[1] = {-v, 0, 0};
  EngineOptions opt;
  opt.damping = 0.0;
  opt.time_step = dt;
  const Material m = test_material();
  Simulation sim(std::move(p), m, opt);
  ASSERT_EQ(sim.bond(1.0), 0u);
  const PairLaw law = LawConstants(m).pair(r, r);
  double d_first = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double d = norm(sim.particles().pos[1] - sim.particles().pos[0]);
    sim.step();
    if (d > 2 * r) {
      EXPECT_EQ(norm(sim.particles().force[1]), 0.0);
      continue;
    }
    if (d_first == 0.0) {
      d_first = d;
      EXPECT_EQ(sim.particles().force[1].x, 0.0);  // made at this distance: no force yet
    }
    EXPECT_NEAR(sim.particles().force[1].x, law.kn * (d_first - d), 1e-9 * law.kn * 2e-6);
  }
  EXPECT_GT(d_first, 0.0);
  EXPECT_LT(d_first, 2 * r);
  EXPECT_GT(sim.particles().force[1].x, 0.0);  // pushed back
}

TEST(Engine, RigidMotionOfABondedPairThroughStepCreatesNoForce) {
  // Translated and rotated by 120 degrees about an oblique axis in 20 000
  // steps. The positions are set to the exact rigid motion before each step
  // and the velocities to the displacement of the step just done, which is
  // what step() reads them as (leapfrog drift).
  const double ra = 1e-3, rb = 1.2e-3, d = 2.6e-3;  // a distant bond (gamma > 1)
  ParticleStore p;
  const Vec3 centre{0.01, 0.02, -0.01};
  const Vec3 x0[2] = {centre + Vec3{-0.5 * d, 0, 0}, centre + Vec3{0.5 * d, 0, 0}};
  p.add(x0[0], ra, 2640);
  p.add(x0[1], rb, 2640);
  p.flags[0] = p.flags[1] = kVelocityDriven;
  const Material m = test_material();
  Simulation sim(std::move(p), m, EngineOptions{});
  ASSERT_EQ(sim.bond(1.2), 1u);
  const double dt = sim.time_step();
  const Vec3 axis = (1.0 / std::sqrt(3.0)) * Vec3{1, 1, 1};
  const Vec3 drift{0.3, -0.1, 0.2};  // m/s
  const int steps = 20000;
  const double dtheta = 2.0 * kPi / 3.0 / steps;
  auto place = [&](int i, int k) {
    return centre + k * dt * drift + rotate_about(x0[i] - centre, axis, k * dtheta);
  };
  const PairLaw law = LawConstants(m).pair(ra, rb);
  double worst = 0.0;
  for (int k = 1; k <= steps; ++k) {
    ParticleStore& q = sim.particles();
    for (int i = 0; i < 2; ++i) {
      q.pos[i] = place(i, k);
      q.vel[i] = (1.0 / dt) * (place(i, k) - place(i, k - 1));
      q.angvel[i] = (dtheta / dt) * axis;
    }
    sim.step();
    worst = std::max(worst, norm(sim.particles().force[0]));
  }
  EXPECT_LT(worst, 1e-5 * law.fn_max);
  EXPECT_TRUE(sim.cracks().empty());
}

// A small bonded specimen with random initial velocities.
Simulation vibrating_cluster(double damping, std::size_t count, double speed, double gamma,
                             double strength_scale = 1e6, bool direct_sums = false,
                             bool contact_point_arms = false) {
  Material m = test_material();
  m.contact_point_arms = contact_point_arms;
  m.tensile_strength *= strength_scale;  // stays elastic
  m.cohesion *= strength_scale;
  EngineOptions opt;
  opt.damping = damping;
  if (direct_sums) opt.direct_sums_above = 0;  // the out-of-cache path on a small cluster
  Simulation sim(to_particles(test::small_packing(count), m.density), m, opt);
  sim.bond(gamma);
  Random rng(7);
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    sim.particles().vel[i] = {rng.uniform(-speed, speed), rng.uniform(-speed, speed),
                              rng.uniform(-speed, speed)};
    sim.particles().angvel[i] =
        (1.0 / sim.particles().radius[i]) *
        Vec3{rng.uniform(-speed, speed), rng.uniform(-speed, speed), rng.uniform(-speed, speed)};
  }
  return sim;
}

double total_energy_step(Simulation& sim) {
  // Energy at integer time n: elastic at x(n) (computed in this step) and
  // kinetic 1/2 m v(n-1/2).v(n+1/2).
  const ParticleStore before = sim.particles();
  sim.step();
  return kinetic_energy_leapfrog(before, sim.particles()) +
         elastic_energy(before.pos, before.radius, sim.interactions(), sim.material());
}

// The largest relative drift of the total energy over `steps` undamped steps.
double energy_drift(Simulation& sim, int steps) {
  const double e0 = total_energy_step(sim);
  double worst = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double e = total_energy_step(sim);
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  EXPECT_GT(elastic_energy(sim.particles().pos, sim.particles().radius, sim.interactions(),
                           sim.material()),
            0.05 * e0);  // energy really moves between kinetic and elastic
  return worst;
}

TEST(Engine, UndampedVibratingClusterConservesEnergy) {
  // Bonds with gaps (gamma 1.5), with the energy-consistent kinematics
  // (material.shear_kinematics = "contact_point"): the integrator and the
  // law together conserve energy.
  Simulation sim = vibrating_cluster(0.0, 300, 0.05, 1.5, 1e6, false, true);
  EXPECT_LT(energy_drift(sim, 10000), 0.005);
}

TEST(Engine, YadesShearKinematicsDoNotConserveEnergyAcrossGaps) {
  // The same cluster with YADE's kinematics (the default, the paper's
  // code): the shear increment of a gapped bond is measured with spin arms
  // Ra, Rb and a scaled translation while its torques act at the contact
  // point, so the shear forces do work the bonds do not store. The drift is
  // a property of the paper's model, measured in docs/PARITY.md; this test
  // keeps the option's reason to exist visible.
  Simulation sim = vibrating_cluster(0.0, 300, 0.05, 1.5);
  const double drift = energy_drift(sim, 10000);
  EXPECT_GT(drift, 0.02);
  std::printf("  YADE's kinematics, gamma 1.5, 10 000 undamped steps: energy drift %.1f %%\n",
              100 * drift);
}

TEST(Engine, LocalDampingBringsTheClusterToRest) {
  Simulation sim = vibrating_cluster(0.4, 300, 0.05, 1.5);
  const double k0 = kinetic_energy(sim.particles());
  for (int k = 0; k < 20000; ++k) sim.step();
  EXPECT_LT(kinetic_energy(sim.particles()), 1e-8 * k0);
  EXPECT_THROW(sim.unbalanced_force_ratio(), Error);  // the step did not keep the slot forces
  sim.keep_slot_forces();
  sim.step();
  EXPECT_LT(sim.unbalanced_force_ratio(), 1e-4);
}

TEST(Engine, ForcesAndMomentsOnAFreeClusterSumToZero) {
  Simulation sim = vibrating_cluster(0.4, 300, 0.05, 1.3);
  for (int k = 0; k < 50; ++k) sim.step();
  const std::vector<Vec3> x = sim.particles().pos;  // where this step's forces act
  sim.step();
  const ParticleStore& p = sim.particles();
  Vec3 f{}, moment{};
  double scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    f += p.force[i];
    moment += cross(x[i], p.force[i]) + p.torque[i];
    scale += norm(p.force[i]);
  }
  // Pair forces before damping: equal and opposite at a common point.
  EXPECT_LT(norm(f), 1e-13 * scale);
  EXPECT_LT(norm(moment), 1e-13 * scale * 0.05);
}

// A run that breaks bonds, with new contacts and a wall, at a given thread
// count, with the per-slot outputs stored and gathered or added directly.
ParticleStore breaking_run(int threads, bool direct_sums) {
  const int saved = thread_count();
  set_thread_count(threads);
  Simulation sim = vibrating_cluster(0.1, 400, 2.0, 1.3, 1.0, direct_sums);
  Wall w;
  w.axis = 2;
  w.side = +1;
  w.position = -1e-4;
  w.velocity = 0.5;
  w.friction = 0.5;
  sim.walls().push_back(w);
  for (int k = 0; k < 3000; ++k) sim.step();
  EXPECT_GT(sim.cracks().size(), 10u);
  EXPECT_GT(sim.interactions().count(InteractionKind::kContact), 0u);
  set_thread_count(saved);
  return sim.particles();
}

// With more than one thread, the particles at the edges of the threads'
// ranges are summed after the barrier from kept slot outputs; three threads
// (on any machine) make two such edges. Both ways of summing (stored
// outputs in cache, direct sums out of cache) give the same bits.
TEST(Engine, OneTwoAndThreeThreadsGiveBitIdenticalResults) {
  const ParticleStore a = breaking_run(1, false);
  for (const bool direct : {false, true}) {
    for (const int threads : {1, 2, 3}) {
      if (!direct && threads == 1) continue;  // the reference
      const ParticleStore b = breaking_run(threads, direct);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(std::memcmp(a.pos.data(), b.pos.data(), a.size() * sizeof(Vec3)), 0)
          << threads << " threads, direct " << direct;
      EXPECT_EQ(std::memcmp(a.vel.data(), b.vel.data(), a.size() * sizeof(Vec3)), 0)
          << threads << " threads, direct " << direct;
      EXPECT_EQ(std::memcmp(a.angvel.data(), b.angvel.data(), a.size() * sizeof(Vec3)), 0)
          << threads << " threads, direct " << direct;
    }
  }
}

// The integrator reads the Vec3 arrays as flat packs of components; it
// must give every particle, in a full pack or in the tail, driven or free,
// the bits of the one-particle formulas (damp and the leapfrog kick-drift).
TEST(Engine, TheLeapfrogOnPacksGivesTheOneParticleBits) {
  Random rng(3);
  ParticleStore p;
  const std::size_t n = 3 * kPackWidth + 5;  // full packs and a tail
  auto random_vec = [&](double scale) {
    return Vec3{scale * (rng.uniform() - 0.5), scale * (rng.uniform() - 0.5),
                scale * (rng.uniform() - 0.5)};
  };
  for (std::size_t i = 0; i < n; ++i) {
    p.add(random_vec(0.1), 1e-3 * (1.0 + rng.uniform()), 2650.0);
    p.vel[i] = random_vec(1.0);
    p.angvel[i] = random_vec(100.0);
    p.force[i] = random_vec(10.0);
    p.torque[i] = random_vec(0.01);
    if (i % 7 == 3) p.flags[i] = kVelocityDriven;
  }
  p.force[5].y = 0.0;  // a component without force: no damping sign
  const ParticleStore before = p;
  const double dt = 1e-7, lambda = 0.7;
  integrate_leapfrog(p, dt, lambda);
  for (std::size_t i = 0; i < n; ++i) {
    const double free = before.driven(i) ? 0.0 : 1.0;
    const double dt_m = free * (dt / before.mass[i]), dt_i = free * (dt / before.inertia[i]);
    for (int a = 0; a < 3; ++a) {
      const double v =
          before.vel[i][a] + dt_m * damp(before.force[i][a], before.vel[i][a], 0.5 * dt_m, lambda);
      const double w = before.angvel[i][a] +
                       dt_i * damp(before.torque[i][a], before.angvel[i][a], 0.5 * dt_i, lambda);
      ASSERT_EQ(p.vel[i][a], v) << i << " " << a;
      ASSERT_EQ(p.angvel[i][a], w) << i << " " << a;
      ASSERT_EQ(p.pos[i][a], before.pos[i][a] + dt * v) << i << " " << a;
    }
    if (before.driven(i)) {
      EXPECT_EQ(p.vel[i], before.vel[i]);  // driven: velocity held
    }
  }
}

// Also in a slab one or two cells thick along x, where a row of cells
// along x ends next to the start of the next row in the grid's order.
TEST(Engine, GridFindsExactlyThePairsBruteForceFinds) {
  for (double wx : {0.03, 0.004, 0.002}) {
    Random rng(3);
    std::vector<Vec3> pos(3000);
    std::vector<double> r(3000);
    for (std::size_t i = 0; i < pos.size(); ++i) {
      pos[i] = {rng.uniform(0, wx), rng.uniform(0, 0.02), rng.uniform(0, 0.05)};
      r[i] = rng.uniform(5e-4, 1e-3);
    }
    for (double gamma : {1.0, 1.5}) {
      for (double gap : {0.0, 2e-4}) {
        const PairList grid = find_pairs(pos, r, gamma, gap);
        const PairList brute = find_pairs_brute_force(pos, r, gamma, gap);
        EXPECT_GT(brute.size(), 1000u);
        EXPECT_EQ(grid, brute) << "wx " << wx << " gamma " << gamma << " gap " << gap;
      }
    }
  }
}

// The neighbour check reads eight particles at a time (and the rest one by
// one): one particle moved to within round-off of half the skin, in every
// lane and in the tail, must be found exactly when |x - x_ref|^2, summed
// x, y, z as norm2 does, is above (skin/2)^2.
TEST(Engine, TheNeighbourCheckDecidesAsTheOneParticleFormula) {
  constexpr std::size_t n = 21;  // two packs of 8 and a tail of 5
  const double skin = 2e-4;
  const double limit2 = (0.5 * skin) * (0.5 * skin);
  ParticleStore p;
  // Starting places that floats hold exactly, so that the check's single
  // precision reference is the start itself.
  for (std::size_t k = 0; k < n; ++k)
    p.add({0.0078125 * static_cast<double>(k), 0.00390625 * static_cast<double>(k % 3), 0.0}, 1e-3,
          2640.0);
  InteractionStore pairs;
  std::vector<Wall> walls;
  NeighborUpdate nu(skin);
  nu.rebuild(p, pairs, walls);
  const std::vector<Vec3> start = p.pos;
  ASSERT_FALSE(nu.due(p, walls));
  Random rng(5);
  int above = 0, below = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t k = trial % n;
    p.pos = start;
    // A direction and a length within a few ulps of half the skin.
    Vec3 dir{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    dir = (1.0 / norm(dir)) * dir;
    const double len = 0.5 * skin * (1.0 + rng.uniform(-4e-16, 4e-16));
    p.pos[k] = start[k] + len * dir;
    const bool want = norm2(p.pos[k] - start[k]) > limit2;
    ASSERT_EQ(nu.due(p, walls), want) << "particle " << k << ", trial " << trial;
    (want ? above : below) += 1;
  }
  EXPECT_GT(above, 500) << "both sides of the limit are exercised";
  EXPECT_GT(below, 500);
  // A particle gone to NaN, in a pack and in the tail, stops the run.
  for (std::size_t k : {3u, 19u}) {
    p.pos = start;
    p.pos[k].y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(nu.due(p, walls), NonFiniteState) << k;
  }
}

TEST(Engine, TimeStepRespectsPWaveAndStabilityBounds) {
  const Material m = test_material();
  Simulation sim(to_particles(test::small_packing(300), m.density), m, EngineOptions{});
  sim.bond(1.5);
  const double dt = sim.time_step();
  double rmin = 1e9;
  for (double r : sim.particles().radius) rmin = std::min(rmin, r);
  EXPECT_LE(dt, 0.5 * rmin * std::sqrt(m.density / m.young_eq) * (1 + 1e-12));
  // Below the two-body bound 2 sqrt(mu / kn) of every bond.
  const auto& pairs = sim.interactions();
  const auto& p = sim.particles();
  const LawConstants law(m);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const double ma = p.mass[pairs.i[k]], mb = p.mass[pairs.j[k]];
    const double kn = law.pair(p.radius[pairs.i[k]], p.radius[pairs.j[k]]).kn;
    EXPECT_LT(dt, 2.0 * std::sqrt(ma * mb / (ma + mb) / kn));
  }
}

}  // namespace
}  // namespace rockdem
