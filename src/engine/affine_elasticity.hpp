// The elastic constants of the bond network when every bond follows one
// uniform strain (the affine, or Voigt, estimate): what kn/ks and the
// bonds' geometry allow, before any test is run.
//
// Under a uniform strain eps, a bond of length D along n stretches by
// D (n.eps.n) and shears by s (eps n)_t, where s is the arm of the
// relative translation in the shear increment (physics/pair_kinematics.hpp):
// Ra + Rb with YADE's kinematics (the translation scaled by (Ra + Rb)/D),
// D with the contact-point arms. Its force, f = kn D (n.eps.n) n +
// ks s (eps n)_t, gives the stress of a volume V by Love-Weber's
// sigma = (1/V) sum f (x) D n over the bonds in it. For isotropic bond
// directions this is
//   nu = (1 - beta ks/kn) / (4 + beta ks/kn),
//   beta = sum(kn s D) / sum(kn D^2),
// which rises with kn/ks towards 1/4 and never reaches it. (The usual
// bonded-sphere estimate, (1 - ks/kn) / (4 + ks/kn), is beta = 1:
// touching spheres.) Measured on rockdem's specimens of 2 000 to 10 000
// spheres (docs/elasticity.md), the gauge's nu of a crack-free UCS is the
// full estimate below to within 0.005 for kn/ks from 1 to 1000, while E is
// 12-18 % below it (the particles relax away from the uniform strain), and
// YADE's JCFpm reads the same nu on the same spheres. (On YADE's looser
// packing, porosity 0.425 against 0.354, direct tension reads it within
// 0.01; a UCS there, loaded through few platen contacts, reads 0.05 more.)
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/particles.hpp"
#include "engine/interactions.hpp"
#include "physics/material.hpp"

namespace rockdem {

struct AffineElasticity {
  // The stiffness in Voigt order (xx, yy, zz, yz, xz, xy; engineering shear
  // strains) [Pa].
  std::array<std::array<double, 6>, 6> stiffness{};
  double young_modulus = 0.0;  // along z, under a uniaxial stress along z [Pa]
  double poisson_ratio = 0.0;  // -(eps_xx + eps_yy) / (2 eps_zz) under that stress
  double beta = 0.0;           // sum(kn s D) / sum(kn D^2), of the formula above
  std::size_t bonds = 0;       // the bonds counted
};

// A bond's geometry and stiffnesses, as a uniform strain loads it.
struct AffineBond {
  Vec3 n;         // unit vector from i to j
  double d;       // centre distance D [m]
  double arm;     // s: the arm of the relative translation in the shear increment [m]
  double kn, ks;  // [N/m]
};

// The bonds (kind kBond) whose midpoint `in_region` accepts.
std::vector<AffineBond> affine_bonds(const ParticleStore& p, const InteractionStore& pairs,
                                     const Material& m,
                                     const std::function<bool(const Vec3&)>& in_region);

// Their elasticity in a region of volume `volume` [m^3]. Throws Error when
// there is no bond or the stiffness is singular (a network that is not
// rigid).
AffineElasticity affine_elasticity(const std::vector<AffineBond>& bonds, double volume);

// Both at once.
inline AffineElasticity affine_elasticity(const ParticleStore& p, const InteractionStore& pairs,
                                          const Material& m, double volume,
                                          const std::function<bool(const Vec3&)>& in_region) {
  return affine_elasticity(affine_bonds(p, pairs, m, in_region), volume);
}

// The isotropic formula above, and its inverse: the kn/ks that gives nu
// (-1 < nu < 1/4; a nu of 1/4 or more needs ks = 0: infinity; Error at
// nu <= -1).
double isotropic_affine_poisson_ratio(double kn_over_ks, double beta);
double kn_over_ks_for_affine_poisson_ratio(double nu, double beta);

}  // namespace rockdem
