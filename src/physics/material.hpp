// The micro-parameters of the bonded-particle model (paper Section 2, Tables
// 2 and 3) and the per-pair quantities derived from them.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/units.hpp"
#include "core/vec3.hpp"

namespace rockdem {

struct Material {
  double density = 2640.0;                            // rho of the particles [kg/m^3]
  double young_eq = 68.0e9;                           // E_eq, the equivalent modulus of Eq. 2 [Pa]
  double kn_over_ks = 2.5;                            // kn/ks
  double tensile_strength = 8.0e6;                    // t of Eq. 3 [Pa]
  double cohesion = 1600.0e6;                         // c of Eq. 6 [Pa]
  double friction_angle = deg_to_rad(10.0);           // phi_b of Eq. 6 [rad]
  double residual_friction_angle = deg_to_rad(10.0);  // phi_c of Eq. 7 [rad]
  double softening = 0.0;                             // zeta of Eq. 4; 0 = brittle
  // Shear kinematics (physics/pair_kinematics.hpp): false = YADE's (the
  // paper's code), true = spin arms to the contact point, energy-consistent
  // for bonds with a gap. An option, off by default.
  bool contact_point_arms = false;
};

// What the bond law needs for one pair, derived from the material and the
// two radii. Cheap enough to recompute every step instead of storing it.
struct PairLaw {
  double kn;           // normal stiffness [N/m]
  double ks;           // shear stiffness [N/m]
  double fn_max;       // tensile limit t * A_int [N]
  double cohesion;     // c * A_int [N]
  double tan_bonded;   // tan(phi_b)
  double tan_contact;  // tan(phi_c)
  double softening;    // zeta
};

// Interaction area A_int = pi * min(Ra, Rb)^2 (text after Eq. 3).
inline double interaction_area(double ra, double rb) {
  const double r = std::min(ra, rb);
  return kPi * r * r;
}

// kn = 2 E_eq Ra Rb / (Ra + Rb). The paper's Eq. 2 prints it without the
// factor 2, but YADE's JCFpm law, which produced Tables 2 and 3, has it; the
// factor is kept so that those tables reproduce.
inline double normal_stiffness(double young_eq, double ra, double rb) {
  return 2.0 * young_eq * ra * rb / (ra + rb);
}

// Precomputed material constants, so the per-pair work is a few products.
struct LawConstants {
  double two_e, inv_kn_ks, t_pi, c_pi, tan_b, tan_c, zeta;
  bool contact_point_arms;

  explicit LawConstants(const Material& m)
      : two_e(2.0 * m.young_eq),
        inv_kn_ks(1.0 / m.kn_over_ks),
        t_pi(m.tensile_strength * kPi),
        c_pi(m.cohesion * kPi),
        tan_b(std::tan(m.friction_angle)),
        tan_c(std::tan(m.residual_friction_angle)),
        zeta(m.softening),
        contact_point_arms(m.contact_point_arms) {}

  template <class T>
  ROCKDEM_INLINE T normal_stiffness(T ra, T rb) const {
    return two_e * ra * rb / (ra + rb);  // Eq. 2 with the factor 2
  }
  ROCKDEM_INLINE PairLaw pair(double ra, double rb) const {
    return pair(ra, rb, normal_stiffness(ra, rb));
  }
  // The same with kn already known.
  ROCKDEM_INLINE PairLaw pair(double ra, double rb, double kn) const {
    const double rmin = std::min(ra, rb);
    const double r2 = rmin * rmin;  // A_int / pi
    return {kn, kn * inv_kn_ks, t_pi * r2, c_pi * r2, tan_b, tan_c, zeta};
  }
};

}  // namespace rockdem
