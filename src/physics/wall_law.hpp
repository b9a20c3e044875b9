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

// kn of Eq. 2 for a sphere of radius r against a wall, the limit Rb -> infinity
// of 2 E Ra Rb/(Ra + Rb), i.e. 2 E r.
inline WallLaw wall_law(const Material& m, double r, double friction) {
  const double kn = 2.0 * m.young_eq * r;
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
inline WallContactResult apply_wall_law(const WallLaw& law, const Vec3& x, double r, double h,
                                        const Vec3& n, const Vec3& v, const Vec3& w, double dt,
                                        Vec3& shear_force) {
  WallContactResult out{{}, x - h * n, 0.0};
  const double overlap = r - h;
  if (overlap <= 0.0) {
    shear_force = {};
    return out;
  }
  out.normal_force = law.kn * overlap;
  Vec3 fs{};
  if (law.friction > 0.0) {
    const Vec3 arm = -h * n;
    const Vec3 vc = v + cross(w, arm);
    const Vec3 vt = vc - dot(vc, n) * n;
    fs = carry_shear_force(shear_force, n, n, 0.0) - (law.ks * dt) * vt;
    const double cap = law.friction * out.normal_force;
    const double mag = norm(fs);
    if (mag > cap) fs *= cap / mag;
  }
  shear_force = fs;
  out.force = out.normal_force * n + fs;
  return out;
}

}  // namespace rockdem
