// Geometry and relative motion of two spheres a and b, as the bond law needs
// them. Pure functions of the particle state.
#pragma once

#include <cmath>

#include "core/vec3.hpp"

namespace rockdem {

// T is double, or a SIMD pack of doubles for several pairs at once.
template <class T>
struct PairKinematicsT {
  Vec3T<T> normal;           // unit vector from a to b
  Vec3T<T> previous_normal;  // the same one step earlier
  T distance;                // centre distance D [m]
  Vec3T<T> shear_increment;  // tangential displacement of b relative to a at the contact point over
                             // the step [m]
  T twist;                   // rotation of the pair about the normal over the step [rad]
};
using PairKinematics = PairKinematicsT<double>;

// The line of centres now and one step earlier: the part of the kinematics
// with the square roots and divisions. The engine computes it for a block
// of pairs before the rest (pair_kinematics below), so that the latencies of
// many pairs' square roots overlap instead of holding up each pair's chain.
//
// dt is the step over which the velocities (half-step velocities of the
// leapfrog) act: x(n) - x(n-1) = v(n-1/2) dt, so the increment is exact for
// the displacement the positions went through.
template <class T>
struct PairSeparationT {
  Vec3T<T> d;       // xb - xa [m]
  Vec3T<T> dv;      // vb - va [m/s]
  Vec3T<T> d_prev;  // d - dt dv, the separation one step earlier [m]
  T distance;       // |d|, the centre distance D [m]
  T inv_d;          // 1 / |d|
  T inv_prev;       // 1 / |d_prev|
};

template <class T>
ROCKDEM_INLINE PairSeparationT<T> pair_separation(Vec3T<T> xa, Vec3T<T> xb, Vec3T<T> va,
                                                  Vec3T<T> vb, double dt) {
  using std::sqrt;
  PairSeparationT<T> s;
  s.d = xb - xa;
  s.dv = vb - va;
  // The positions one step earlier are x - v dt exactly (leapfrog drift), so
  // the previous normal needs no slot state.
  s.d_prev = s.d - dt * s.dv;
  const T len_prev = sqrt(norm2(s.d_prev));
  s.distance = sqrt(norm2(s.d));
  s.inv_d = 1.0 / s.distance;  // independent of the next: short dependency chain
  s.inv_prev = 1.0 / len_prev;
  return s;
}

// The contact point lies halfway through the gap (or overlap) on the line
// of centres, a distance (D + Ra - Rb)/2 from a: the arm of a's torque (b's
// is D minus it).
template <class T>
ROCKDEM_INLINE T contact_arm_a(T distance, T ra, T rb) {
  return 0.5 * (distance + ra - rb);
}

// The rest of the kinematics, from the separation and the spins.
//
// contact_point_arms chooses the kinematics of the shear increment:
//  - false (default, the paper's code): YADE's, below;
//  - true: the arms of the spins run to the contact point (those of the
//    torques) and the translation is not scaled. Only then do the shear
//    force's work and its elastic energy balance for a bond with a gap: with
//    YADE's arms a gapped bond creates or destroys energy (docs/PARITY.md
//    measures it). Both agree for touching spheres.
template <class T>
ROCKDEM_INLINE PairKinematicsT<T> pair_kinematics(const PairSeparationT<T>& sep, T ra, T rb,
                                                  Vec3T<T> wa, Vec3T<T> wb, double dt,
                                                  bool contact_point_arms = false) {
  using V = Vec3T<T>;
  PairKinematicsT<T> k;
  const V& d = sep.d;
  const V& dv = sep.dv;
  const T len = sep.distance;
  k.distance = len;
  k.normal = sep.inv_d * d;
  k.previous_normal = sep.inv_prev * sep.d_prev;
  const T la = contact_arm_a(len, ra, rb);
  // Relative displacement at the contact over the step, as YADE's
  // ScGeom::getIncidentVel computes it for Ig2_Sphere_Sphere_ScGeom
  // (avoidGranularRatcheting): the translation scaled by (Ra + Rb)/D and the
  // spins with arms Ra and Rb, so that a bond with a gap (gamma_int > 1) has
  // the shear stiffness of the paper's code. The scale is YADE's, (Ra + Rb)/D
  // at the end of the step; the arms lie along the mid-step normal (YADE:
  // the end-of-step one), with 1/|d_mid| taken as the mean of 1/D and
  // 1/D_prev, which makes a rigid rotation of the pair slip-free to third
  // order in the step's rotation angle instead of second (docs/PARITY.md:
  // the difference stays below 1e-9 of the force in the parity cases).
  const V d_mid = d - (0.5 * dt) * dv;
  const V n_mid = (0.5 * (sep.inv_d + sep.inv_prev)) * d_mid;
  const T scale = contact_point_arms ? T(1.0) : (ra + rb) * sep.inv_d;
  const T arm_a = contact_point_arms ? la : ra;
  const T arm_b = contact_point_arms ? len - la : rb;
  const V du = dt * (scale * dv - cross(arm_a * wa + arm_b * wb, n_mid));
  k.shear_increment = du - dot(du, k.normal) * k.normal;
  k.twist = 0.5 * dt * dot(wa + wb, n_mid);
  return k;
}

// Both stages for one pair (or pack of pairs).
template <class T>
ROCKDEM_INLINE PairKinematicsT<T> pair_kinematics(Vec3T<T> xa, Vec3T<T> xb, T ra, T rb, Vec3T<T> va,
                                                  Vec3T<T> vb, Vec3T<T> wa, Vec3T<T> wb, double dt,
                                                  bool contact_point_arms = false) {
  return pair_kinematics<T>(pair_separation<T>(xa, xb, va, vb, dt), ra, rb, wa, wb, dt,
                            contact_point_arms);
}

// The contact point (where a crack is recorded).
template <class T>
ROCKDEM_INLINE Vec3T<T> contact_point(Vec3T<T> xa, const Vec3T<T>& normal, T distance, T ra, T rb) {
  return xa + contact_arm_a(distance, ra, rb) * normal;
}

// Carries the shear force of the previous step into the current tangent
// plane (first part of Eq. 5), so that a rigid motion neither creates nor
// destroys shear force and only turns it with the pair:
//  - the normal's own rotation n_prev -> n, applied as the minimal rotation,
//    which for a vector v of the old plane is exactly
//      R v = v - (v.n) / (1 + c) (n + n_prev),   c = n . n_prev
//    (norm-preserving);
//  - then the pair's mean spin about the normal, a rotation by `twist`.
// This version takes 1/(1 + c) from its series about c = 1 (error
// O((1-c)^3)) and cos/sin of the twist from theirs (error O(twist^4)): no
// division, no branch, so that the engine's inner loop vectorises. Per step
// 1 - c is ~1e-12 and the twist ~1e-7; small_turn() says when it is not so.
template <class T>
ROCKDEM_INLINE Vec3T<T> carry_shear_force_small(Vec3T<T> fs, Vec3T<T> n_prev, Vec3T<T> n, T twist) {
  const T e = 1.0 - dot(n, n_prev);
  const T inv_1pc = 0.5 * (1.0 + e * (0.5 + 0.25 * e));
  const Vec3T<T> r = fs - (dot(fs, n) * inv_1pc) * (n + n_prev);
  const Vec3T<T> f = r - dot(r, n) * n;  // round-off out of the plane
  const T t2 = twist * twist;
  return (1.0 - 0.5 * t2) * f + (twist * (1.0 - t2 / 6.0)) * cross(n, f);
}

// True when the series of carry_shear_force_small are exact to round-off.
// (A bool for double, a mask for a SIMD pack.)
template <class T>
ROCKDEM_INLINE auto small_turn(Vec3T<T> n_prev, Vec3T<T> n, T twist) {
  return (1.0 - dot(n, n_prev) < 1e-4) & (twist * twist < 1e-6);  // no branch
}

// The same for any turn (fragments flying): exact formulas when large.
inline Vec3 carry_shear_force(Vec3 fs, Vec3 n_prev, Vec3 n, double twist) {
  if (small_turn(n_prev, n, twist)) return carry_shear_force_small<double>(fs, n_prev, n, twist);
  const double c = dot(n, n_prev);
  Vec3 f = c > -1.0 + 1e-12 ? fs - (dot(fs, n) / (1.0 + c)) * (n + n_prev) : fs;
  f -= dot(f, n) * n;
  return std::cos(twist) * f + std::sin(twist) * cross(n, f);
}

}  // namespace rockdem
