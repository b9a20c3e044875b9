// Closed-form checks of the interaction law (paper Eqs. 1-7) on two spheres,
// driven through pair_kinematics + apply_pair_law exactly as the engine does.
#include <gtest/gtest.h>

#include <cmath>

#include "core/units.hpp"
#include "helpers.hpp"
#include "physics/bond_law.hpp"

namespace rockdem {
namespace {

constexpr double kRa = 1.0e-3, kRb = 1.5e-3;

// The suite's material with a residual friction below the bonded one, so
// that sliding after a shear crack is told apart from the intact limit.
Material granite() {
  Material m = test::test_material();
  m.residual_friction_angle = deg_to_rad(20.0);
  return m;
}

// Two spheres on the x axis; b moves, a sits at the origin.
struct Pair {
  PairLaw law;
  PairState state;
  Vec3 xb;
  double dt = 1e-7;

  Pair(const Material& m, double gap, InteractionKind kind = InteractionKind::kBond)
      : law(LawConstants(m).pair(kRa, kRb)), xb{kRa + kRb + gap, 0, 0} {
    state.kind = kind;
    state.d_eq = xb.x;
  }
  // Shears b relative to a by du along y without moving any centre: sphere a
  // spins about z so that its surface point on the line of centres, at Ra
  // (the spin arm of YADE's kinematics), moves by -du (pure shear, the
  // normal does not turn).
  PairEvent shear(double du, double& fn) {
    const Vec3 wa{0, 0, -du / (kRa * dt)};
    const PairKinematics k = pair_kinematics({}, xb, kRa, kRb, {}, {}, wa, {}, dt);
    return apply_pair_law(law, state, k, fn);
  }
  // Positions first, then the law: the kinematics of the step that ends at xb+dx.
  PairEvent step_to(const Vec3& dx, double& fn) {
    const Vec3 v = (1.0 / dt) * dx;
    xb += dx;
    const PairKinematics k = pair_kinematics({}, xb, kRa, kRb, {}, v, {}, {}, dt);
    return apply_pair_law(law, state, k, fn);
  }
};

TEST(BondLaw, StiffnessesAndAreaFollowTheModelDefinitions) {
  const Material m = granite();
  const PairLaw law = LawConstants(m).pair(kRa, kRb);
  EXPECT_DOUBLE_EQ(law.kn, 2.0 * 68e9 * kRa * kRb / (kRa + kRb));  // Eq. 2 with the factor 2
  EXPECT_DOUBLE_EQ(law.ks, law.kn / 2.5);
  EXPECT_DOUBLE_EQ(law.fn_max, 8e6 * kPi * kRa * kRa);  // A_int = pi min(R)^2
  EXPECT_DOUBLE_EQ(law.cohesion, 80e6 * kPi * kRa * kRa);
}

TEST(BondLaw, NormalForceIsKnTimesDisplacementInCompressionAndTension) {
  const Material m = granite();
  for (double gap : {0.0, 2e-4}) {  // touching and distant (gamma_int > 1) bonds
    for (double du : {-3e-8, -1e-8, 1e-8, 3e-8}) {
      Pair pair(m, gap);
      double fn = 0;
      EXPECT_EQ(pair.step_to({du, 0, 0}, fn), PairEvent::kNone);
      // du > 0 opens the pair: tension, Fn < 0.
      EXPECT_NEAR(fn, -pair.law.kn * du, 1e-9 * pair.law.kn * std::abs(du));
      EXPECT_LT(norm(pair.state.shear_force), 1e-12 * std::abs(fn));  // round-off only
    }
  }
}

TEST(BondLaw, BrittleBondBreaksExactlyAtTheTensileLimit) {
  const Material m = granite();
  Pair pair(m, 1e-4);
  const double s_y = pair.law.fn_max / pair.law.kn;
  const double ds = s_y / 1000.0;
  double fn = 0, min_fn = 0;
  int breaks_at = -1;
  for (int k = 1; k <= 1100; ++k) {
    const PairEvent ev = pair.step_to({ds, 0, 0}, fn);
    if (ev == PairEvent::kTensileCrack) {
      breaks_at = k;
      break;
    }
    min_fn = std::min(min_fn, fn);
  }
  EXPECT_EQ(breaks_at, 1001);  // the first opening past s_y = Fn,max / kn
  EXPECT_NEAR(-min_fn, pair.law.fn_max, 1e-9 * pair.law.fn_max);
  EXPECT_EQ(pair.state.kind, InteractionKind::kNone);
  EXPECT_EQ(fn, 0.0);
}

TEST(BondLaw, SofteningFollowsEquation4AndBreaksAtDRupture) {
  Material m = granite();
  m.softening = 2.0;
  Pair pair(m, 0.0);
  const PairLaw& law = pair.law;
  const double s_y = law.fn_max / law.kn;
  const double s_r = s_y * (1.0 + m.softening);
  const double ds = s_y / 200.0;
  double fn = 0;
  double s = 0;
  int checked = 0;
  for (;;) {
    const PairEvent ev = pair.step_to({ds, 0, 0}, fn);
    s += ds;
    if (ev == PairEvent::kTensileCrack) break;
    ASSERT_LT(s, s_r + 1e-12);
    const double expected =
        s <= s_y ? law.kn * s : law.fn_max - law.kn / m.softening * (s - s_y);  // Eq. 4
    EXPECT_NEAR(-fn, expected, 1e-6 * law.fn_max) << "at opening " << s;
    if (s > s_y) ++checked;
  }
  EXPECT_NEAR(s, s_r, 1.01 * ds);  // D_rupture = s_y (1 + zeta)
  EXPECT_GT(checked, 300);
}

TEST(BondLaw, SoftenedBondUnloadsAlongItsSecant) {
  Material m = granite();
  m.softening = 1.0;
  Pair pair(m, 0.0);
  const double s_y = pair.law.fn_max / pair.law.kn;
  double fn = 0;
  pair.step_to({1.5 * s_y, 0, 0}, fn);  // onto the softening branch
  const double f_peak_soft = -fn;
  EXPECT_NEAR(f_peak_soft, 0.5 * pair.law.fn_max, 1e-9 * pair.law.fn_max);
  pair.step_to({-0.75 * s_y, 0, 0}, fn);  // back to half the opening
  EXPECT_NEAR(-fn, 0.5 * f_peak_soft, 1e-9 * pair.law.fn_max);
  pair.step_to({-1.75 * s_y, 0, 0}, fn);  // into compression: crack closed, full kn
  EXPECT_NEAR(fn, pair.law.kn * 1.0 * s_y, 1e-6 * pair.law.fn_max);
}

TEST(BondLaw, ShearIsElasticUpToMohrCoulombThenBreaksAndSlidesOnResidualFriction) {
  const Material m = granite();
  Pair pair(m, 0.0);
  const PairLaw& law = pair.law;
  double fn = 0;
  const double un = 1e-6;  // compression
  pair.step_to({-un, 0, 0}, fn);
  const double fn0 = law.kn * un;
  ASSERT_NEAR(fn, fn0, 1e-9 * fn0);
  const double fs_max = fn0 * std::tan(m.friction_angle) + law.cohesion;  // Eq. 6
  const double du = (fs_max / law.ks) / 500.5;
  double us = 0;
  PairEvent ev = PairEvent::kNone;
  for (int k = 0; k < 1000 && ev == PairEvent::kNone; ++k) {
    ev = pair.shear(du, fn);
    us += du;
    if (ev == PairEvent::kNone) {
      // Elastic, opposing the sliding of b (+y).
      EXPECT_NEAR(pair.state.shear_force.y, -law.ks * us, 1e-9 * fs_max);
      EXPECT_LT(norm(pair.state.shear_force), fs_max);
    }
  }
  ASSERT_EQ(ev, PairEvent::kShearCrack);
  EXPECT_GE(law.ks * us, fs_max);  // broke at the first increment past Fs,max
  EXPECT_LT(law.ks * (us - du), fs_max);
  EXPECT_EQ(pair.state.kind, InteractionKind::kContact);  // in compression: frictional contact
  // Now sliding at Fn tan(phi_c) (Eq. 7), whatever the further sliding.
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(pair.shear(du, fn), PairEvent::kNone);
    EXPECT_NEAR(fn, fn0, 1e-9 * fn0);
    EXPECT_NEAR(norm(pair.state.shear_force), fn0 * std::tan(m.residual_friction_angle),
                1e-9 * fn0);
  }
}

TEST(BondLaw, BrokenPairInTensionExertsNoForce) {
  const Material m = granite();
  // A contact (broken bond in compression) pulled apart.
  Pair pair(m, 0.0, InteractionKind::kContact);
  double fn = 0;
  pair.step_to({-1e-7, 0, 0}, fn);
  EXPECT_GT(fn, 0.0);
  EXPECT_EQ(pair.step_to({2e-7, 0, 0}, fn), PairEvent::kContactLost);
  EXPECT_EQ(fn, 0.0);
  EXPECT_EQ(pair.state.kind, InteractionKind::kNone);
  EXPECT_EQ(norm(pair.state.shear_force), 0.0);

  // A bond broken in tension carries nothing afterwards.
  Pair bond(m, 1e-4);
  const double s_y = bond.law.fn_max / bond.law.kn;
  EXPECT_EQ(bond.step_to({1.01 * s_y, 0, 0}, fn), PairEvent::kTensileCrack);
  EXPECT_EQ(fn, 0.0);
  EXPECT_EQ(bond.state.kind, InteractionKind::kNone);
}

TEST(BondLaw, ShearCrackInTensionRemovesThePair) {
  Material m = granite();
  m.cohesion = 10e6;  // weak in shear, but Fs,max > 0 at half the tensile limit
  Pair pair(m, 0.0);
  const double s_y = pair.law.fn_max / pair.law.kn;
  double fn = 0;
  pair.step_to({0.5 * s_y, 0, 0}, fn);
  ASSERT_LT(fn, 0.0);
  PairEvent ev = PairEvent::kNone;
  for (int k = 0; k < 100000 && ev == PairEvent::kNone; ++k) ev = pair.shear(1e-8, fn);
  EXPECT_EQ(ev, PairEvent::kShearCrack);
  EXPECT_EQ(pair.state.kind, InteractionKind::kNone);
}

TEST(BondLaw, UnbreakableBondIsPurelyElastic) {
  const Material m = granite();
  Pair pair(m, 0.0);
  pair.state.unbreakable = true;
  const double s_y = pair.law.fn_max / pair.law.kn;
  double fn = 0;
  EXPECT_EQ(pair.step_to({10 * s_y, 0, 0}, fn), PairEvent::kNone);
  EXPECT_NEAR(-fn, 10 * pair.law.fn_max, 1e-6 * pair.law.fn_max);
}

TEST(BondLaw, RigidRotationCarriesTheShearForceWithoutChangingIt) {
  // A bonded, preloaded pair spun rigidly by 90 degrees in 20 000 steps about
  // an oblique axis: no normal force appears and the shear force turns with
  // the pair. The incremental scheme is objective to third order in the
  // rotation per step (7.9e-5 rad here), which leaves a slip of order
  // 1e-6 of the force after the whole quarter turn.
  const Material m = granite();
  const PairLaw law = LawConstants(m).pair(kRa, kRb);
  PairState s;
  s.kind = InteractionKind::kBond;
  const double d = kRa + kRb + 1e-4;
  s.d_eq = d;
  const Vec3 fs0{0, 0.3 * law.cohesion, 0.2 * law.cohesion};
  s.shear_force = fs0;
  const Vec3 centre{0.4e-3, -0.2e-3, 0.1e-3};
  const Vec3 axis = (1.0 / std::sqrt(3.0)) * Vec3{1, 1, 1};  // oblique: turns and twists the pair
  const int steps = 20000;
  const double total = 0.5 * kPi, dtheta = total / steps, dt = 1e-7;
  const double omega = dtheta / dt;
  const Vec3 a0 = centre + Vec3{-0.4 * d, 0, 0}, b0 = centre + Vec3{0.6 * d, 0, 0};
  double fn = 0;
  for (int k = 1; k <= steps; ++k) {
    // Positions at step k; velocities are the chords of the rotation over the step.
    const Vec3 a_prev = centre + rotate_about(a0 - centre, axis, (k - 1) * dtheta);
    const Vec3 b_prev = centre + rotate_about(b0 - centre, axis, (k - 1) * dtheta);
    const Vec3 a = centre + rotate_about(a0 - centre, axis, k * dtheta);
    const Vec3 b = centre + rotate_about(b0 - centre, axis, k * dtheta);
    const Vec3 w = omega * axis;
    const PairKinematics kin = pair_kinematics(a, b, kRa, kRb, (1.0 / dt) * (a - a_prev),
                                               (1.0 / dt) * (b - b_prev), w, w, dt);
    ASSERT_EQ(apply_pair_law(law, s, kin, fn), PairEvent::kNone);
  }
  EXPECT_NEAR(fn, 0.0, 1e-9 * law.fn_max);
  const Vec3 expected = rotate_about(fs0, axis, total);
  EXPECT_LT(norm(s.shear_force - expected), 1e-5 * norm(fs0));
  EXPECT_NEAR(norm(s.shear_force), norm(fs0), 1e-5 * norm(fs0));
}

TEST(BondLaw, ShearKinematicsAreYadesAndAgreeWithContactPointArmsForTouchingSpheres) {
  // b translates along y and both spheres spin about z, over one step.
  const double dt = 1e-7, v = 0.02, wa = 30.0, wb = -20.0;
  for (double gap : {0.0, 2.5e-4}) {
    const double d = kRa + kRb + gap;
    const Vec3 xb{d, v * dt, 0};
    const Vec3 vb{0, v, 0}, w_a{0, 0, wa}, w_b{0, 0, wb};
    const PairKinematics yade = pair_kinematics({}, xb, kRa, kRb, {}, vb, w_a, w_b, dt);
    const PairKinematics arms = pair_kinematics({}, xb, kRa, kRb, {}, vb, w_a, w_b, dt, true);
    // YADE's Ig2_Sphere_Sphere_ScGeom: (Ra + Rb)/D times the translation,
    // spins with arms Ra and Rb: (w x r n) moves a's surface point by +wa Ra.
    const double yade_dy = dt * ((kRa + kRb) / d * v - (kRa * wa + kRb * wb));
    // Contact point in the middle of the gap: arms Ra + gap/2 and Rb + gap/2.
    const double arms_dy = dt * (v - ((kRa + 0.5 * gap) * wa + (kRb + 0.5 * gap) * wb));
    EXPECT_NEAR(yade.shear_increment.y, yade_dy, 1e-6 * std::abs(yade_dy)) << "gap " << gap;
    EXPECT_NEAR(arms.shear_increment.y, arms_dy, 1e-6 * std::abs(arms_dy)) << "gap " << gap;
    if (gap == 0.0)
      EXPECT_NEAR(yade.shear_increment.y, arms.shear_increment.y, 1e-15);
    else
      EXPECT_GT(std::abs(yade.shear_increment.y - arms.shear_increment.y),
                1e-3 * std::abs(yade_dy));
  }
}

TEST(BondLaw, SpinAboutTheNormalTwistsTheShearForce) {
  const Material m = granite();
  const PairLaw law = LawConstants(m).pair(kRa, kRb);
  PairState s;
  s.kind = InteractionKind::kBond;
  s.d_eq = kRa + kRb;
  s.shear_force = {0, 1.0, 0};
  // Both spheres spin about the line of centres (x): rigid, so the shear
  // force must turn with them by the same angle.
  const double dt = 1e-7, angle = 0.3;
  const int steps = 3000;
  const Vec3 w{angle / (steps * dt), 0, 0};
  double fn = 0;
  for (int k = 0; k < steps; ++k) {
    const PairKinematics kin = pair_kinematics({}, {kRa + kRb, 0, 0}, kRa, kRb, {}, {}, w, w, dt);
    apply_pair_law(law, s, kin, fn);
  }
  EXPECT_NEAR(s.shear_force.y, std::cos(angle), 1e-6);
  EXPECT_NEAR(s.shear_force.z, std::sin(angle), 1e-6);
}

}  // namespace
}  // namespace rockdem
