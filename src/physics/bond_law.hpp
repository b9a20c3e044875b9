// The interaction law of the paper (Section 2.1, Eqs. 1-9) for one pair.
//
// Sign convention, the one place it is defined: the normal displacement is
//   un = D_eq - D            (positive when the pair is pushed together),
// and the normal force Fn = kn * un is positive in compression, negative in
// tension. The force the pair exerts on particle b is Fn * n + Fs, with n the
// unit vector from a to b; particle a receives the opposite.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/vec3.hpp"
#include "physics/material.hpp"
#include "physics/pair_kinematics.hpp"

namespace rockdem {

enum class InteractionKind : std::uint8_t {
  kNone = 0,     // a neighbour pair with no interaction (broken bond in tension, or not touching)
  kBond = 1,     // cohesive bond, created before the first step (Eq. 1-6)
  kContact = 2,  // frictional, compression only (Eq. 7): new contact or broken bond
};

enum class PairEvent : std::uint8_t {
  kNone = 0,
  kTensileCrack,  // bond broke in tension: Fn reached the tensile limit (Eq. 3, 4)
  kShearCrack,    // bond broke in shear: |Fs| reached Fs,max (Eq. 6)
  kContactLost,   // a frictional contact opened and was removed
};

// The history a pair carries from step to step.
struct PairState {
  double d_eq = 0.0;         // equilibrium distance D_eq (Eq. 8-9: the distance at bonding)
  Vec3 shear_force{};        // Fs of Eq. 5, on b, in the tangent plane
  double max_opening = 0.0;  // largest tensile opening -un reached (softening history)
  InteractionKind kind = InteractionKind::kNone;
  bool unbreakable = false;  // bonds of the tension test's recovery zones
};

// Magnitude of the tensile force of a bond at opening s = -un > 0 with the
// softening of Eq. 4. Past Fn,max the force falls with slope kn/zeta and is
// zero at D_rupture = s_y (1 + zeta), s_y = Fn,max / kn. A bond that has
// softened unloads and reloads along the secant to the origin (its damaged
// stiffness), so that the energy spent in softening is not given back.
// Returns a negative value when the bond ruptures.
ROCKDEM_INLINE double bond_tension(const PairLaw& law, double s, double max_opening) {
  const double elastic = law.kn * s;
  if (law.softening <= 0.0)
    return elastic > law.fn_max ? -1.0 : elastic;  // brittle: break at Fn,max
  const double s_y = law.fn_max / law.kn;
  const double s_rupture = s_y * (1.0 + law.softening);
  if (s >= s_rupture) return -1.0;
  const double soft_line = law.fn_max - law.kn / law.softening * (s - s_y);  // Eq. 4
  double k = law.kn;
  if (max_opening > s_y)
    k = (law.fn_max - law.kn / law.softening * (max_opening - s_y)) / max_opening;
  return std::min(k * s, soft_line);
}

// |v| > limit without a square root (limit may be negative).
ROCKDEM_INLINE bool exceeds(const Vec3& v, double limit) {
  return limit < 0.0 || norm2(v) > limit * limit;
}

// Eq. 5: the previous shear force carried into the current plane, plus the
// increment -ks * dus (Fs opposes the sliding of b relative to a). This is
// the trial force, before the Mohr-Coulomb limits.
ROCKDEM_INLINE Vec3 trial_shear_force(const PairLaw& law, const PairState& s,
                                      const PairKinematics& k) {
  return carry_shear_force(s.shear_force, k.previous_normal, k.normal, k.twist) -
         law.ks * k.shear_increment;
}

// The constitutive part of the law for a pair that interacts (kind !=
// kNone): from the normal displacement un = D_eq - D and the trial shear
// force, the normal force (through fn), the limits of Eqs. 3-7, the new
// state, and what happened. On return, s.shear_force is the shear force on b.
ROCKDEM_INLINE PairEvent apply_limits(const PairLaw& law, PairState& s, double un, Vec3 fs,
                                      double& fn) {
  if (s.kind == InteractionKind::kContact) {
    // An unbonded pair carries no tension: it separates once it is further
    // apart than when it was made (YADE's JCFpm: D < 0 erases the
    // interaction; at D = 0 it stays, with zero force).
    if (un < 0.0) {
      s = PairState{};
      fn = 0.0;
      return PairEvent::kContactLost;
    }
    fn = law.kn * un;                                  // Eq. 1
    const double fs_max = fn * law.tan_contact;        // Eq. 7
    if (exceeds(fs, fs_max)) fs *= fs_max / norm(fs);  // sliding
    s.shear_force = fs;
    return PairEvent::kNone;
  }

  // Bond.
  if (s.unbreakable) {
    fn = law.kn * un;
    s.shear_force = fs;
    return PairEvent::kNone;
  }
  if (un >= 0.0) {
    fn = law.kn * un;  // Eq. 1
  } else {
    const double opening = -un;
    const double tension = bond_tension(law, opening, s.max_opening);  // Eq. 3-4
    if (tension < 0.0) {
      s = PairState{};
      fn = 0.0;
      return PairEvent::kTensileCrack;
    }
    // Only the softening law reads its history (the brittle bonds the
    // vector pass of engine/pair_forces.cpp finishes keep none either).
    if (law.softening > 0.0 && opening > s.max_opening) s.max_opening = opening;
    fn = -tension;
  }
  const double fs_max = fn * law.tan_bonded + law.cohesion;  // Eq. 6
  if (exceeds(fs, fs_max)) {
    // Shear crack. On the step it breaks the force is held at the bonded
    // limit Fs,max, and a pair that is not in tension stays as a frictional
    // contact (Eq. 7 from the next step on) with its D_eq; a pair in tension
    // has nothing left. Both as YADE's
    // Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM::go.
    if (un >= 0.0) {
      s.kind = InteractionKind::kContact;
      s.max_opening = 0.0;
      s.shear_force = (fs_max / norm(fs)) * fs;
    } else {
      s = PairState{};
      fn = 0.0;
    }
    return PairEvent::kShearCrack;
  }
  s.shear_force = fs;
  return PairEvent::kNone;
}

// The whole law for one interacting pair over one step.
ROCKDEM_INLINE PairEvent apply_pair_law(const PairLaw& law, PairState& s, const PairKinematics& k,
                                        double& fn) {
  return apply_limits(law, s, s.d_eq - k.distance, trial_shear_force(law, s, k), fn);  // Eq. 8
}

}  // namespace rockdem
