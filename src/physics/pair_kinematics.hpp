// Geometry and relative motion of two spheres a and b, as the bond law needs
// them. Pure functions of the particle state.
#pragma once

#include <cmath>

#include "core/vec3.hpp"

namespace rockdem {

struct PairKinematics {
  Vec3 normal;           // unit vector from a to b
  Vec3 previous_normal;  // the same one step earlier
  double distance;       // centre distance D [m]
  Vec3 contact_point;    // middle of the gap (or overlap) on the line of centres [m]
  Vec3 shear_increment;  // tangential displacement of b relative to a at the contact point over the step [m]
  double twist;          // rotation of the pair about the normal over the step [rad]
};

// dt is the step over which the velocities (half-step velocities of the
// leapfrog) act: x(n) - x(n-1) = v(n-1/2) dt, so the increment is exact for
// the displacement the positions went through.
inline PairKinematics pair_kinematics(const Vec3& xa, const Vec3& xb, double ra, double rb,
                                      const Vec3& va, const Vec3& vb, const Vec3& wa,
                                      const Vec3& wb, double dt) {
  PairKinematics k;
  const Vec3 d = xb - xa;
  k.distance = norm(d);
  const double inv_d = 1.0 / k.distance;
  k.normal = inv_d * d;
  // Contact point halfway through the gap: a distance (D + Ra - Rb)/2 from a.
  const double la = 0.5 * (k.distance + ra - rb);
  k.contact_point = xa + la * k.normal;
  // The positions one step earlier are x - v dt exactly (leapfrog drift), so
  // the previous normal needs no storage.
  const Vec3 d_prev = d - dt * (vb - va);
  k.previous_normal = (1.0 / norm(d_prev)) * d_prev;
  // Relative displacement of the two material points at the contact point
  // over the step, with the arms taken at mid-step: then a rigid rotation of
  // the pair gives zero to third order in the step's rotation angle (arms at
  // the end of the step leave a second-order slip that adds up over a large
  // rotation).
  const Vec3 d_mid = d - (0.5 * dt) * (vb - va);
  const Vec3 arm_a = (la * inv_d) * d_mid;
  const Vec3 arm_b = arm_a - d_mid;
  const Vec3 du = dt * ((vb - va) + cross(wb, arm_b) - cross(wa, arm_a));
  k.shear_increment = du - dot(du, k.normal) * k.normal;
  k.twist = 0.5 * dt * dot(wa + wb, inv_d * d_mid);
  return k;
}

// Carries the shear force of the previous step into the current tangent
// plane (first part of Eq. 5). The normal's own rotation n_prev -> n is
// applied exactly (Rodrigues' formula with sin and cos read off the cross and
// dot products, no trigonometry), then the pair's mean spin about the normal
// as a rotation by `twist` (first order, magnitude restored, so exact to
// O(twist^3)). A rigid motion therefore neither creates nor destroys shear
// force and only turns it with the pair.
inline Vec3 carry_shear_force(const Vec3& fs, const Vec3& n_prev, const Vec3& n, double twist) {
  const double before = norm2(fs);
  if (before == 0.0) return fs;
  const Vec3 s = cross(n_prev, n);  // sin(angle) * axis
  const double c = dot(n_prev, n);  // cos(angle)
  Vec3 f = c * fs + cross(s, fs) + (dot(s, fs) / (1.0 + c)) * s;
  f -= dot(f, n) * n;        // remove round-off out of the plane
  f += twist * cross(n, f);  // spin about the normal
  const double after = norm2(f);
  return after > 0.0 ? std::sqrt(before / after) * f : Vec3{};
}

}  // namespace rockdem
