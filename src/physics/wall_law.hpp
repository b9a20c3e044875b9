// Contact between a sphere and a rigid plane wall (platen): a linear spring
// in compression and Coulomb friction, DESIGN.md section 1.
#pragma once

#include <cmath>

#include "core/vec3.hpp"
#include "physics/material.hpp"
#include "physics/pair_kinematics.hpp"

namespace rockdem {

struct WallLaw {
  double kn;        // normal stiffness [N/m]
  double ks;        // shear stiffness [N/m]
  double friction;  // Coulomb coefficient mu
};

// kn = E r: YADE's sphere-box contact (Ig2_Box_Sphere_ScGeom gives both
// radii as r, so Ip2_FrictMat_FrictMat_FrictPhys's 2 E1 R1 E2 R2/(E1 R1 +
// E2 R2) is E r for a wall of the particles' modulus), and ks = kn/(kn/ks)
// as for the bonds.
inline WallLaw wall_law(const Material& m, double r, double friction) {
  const double kn = m.young_eq * r;
  return {kn, kn / m.kn_over_ks, friction};
}

struct WallContactResult {
  Vec3 force;           // on the particle [N]
  Vec3 contact_point;   // on the wall plane [m]
  double normal_force;  // >= 0 [N]
};

// n points from the wall into the specimen; h is the distance of the centre
// from the wall plane along n; v and w are the particle's (half-step)
// velocity and angular velocity, and the wall moves only along n, so the
// sliding velocity is the particle's tangential velocity at the contact point.
// shear_force carries the friction history and is updated in place.
// As YADE's Ig2_Box_Sphere_ScGeom with Law2_ScGeom_FrictPhys_CundallStrack:
// the contact point is in the middle of the overlap, and the shear force is
// turned about n by half the particle's spin about n (ScGeom's twist with a
// wall that does not spin).
inline WallContactResult apply_wall_law(const WallLaw& law, const Vec3& x, double r, double h,
                                        const Vec3& n, const Vec3& v, const Vec3& w, double dt,
                                        Vec3& shear_force) {
  const Vec3 arm = (-0.5 * (r + h)) * n;  // centre to contact point
  WallContactResult out{{}, x + arm, 0.0};
  const double overlap = r - h;
  if (overlap < 0.0) {
    shear_force = {};
    return out;
  }
  out.normal_force = law.kn * overlap;
  Vec3 fs{};
  if (law.friction > 0.0) {
    const Vec3 vc = v + cross(w, arm);
    const Vec3 vt = vc - dot(vc, n) * n;
    fs = carry_shear_force(shear_force, n, n, 0.5 * dt * dot(w, n)) - (law.ks * dt) * vt;
    const double cap = law.friction * out.normal_force;
    const double mag = norm(fs);
    if (mag > cap) fs *= cap / mag;
  }
  shear_force = fs;
  out.force = out.normal_force * n + fs;
  return out;
}

}  // namespace rockdem
