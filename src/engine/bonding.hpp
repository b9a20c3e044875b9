// Bonds by interaction range (paper Section 2.2): before the first step,
// every pair with D <= gamma_int (Ra + Rb) is bonded, with D_eq = D so that
// nothing is locked in (Eqs. 8-9 as YADE applies them).
#pragma once

#include <cstddef>
#include <vector>

#include "core/particles.hpp"
#include "engine/interactions.hpp"

namespace rockdem {

// Replaces the content of `pairs` by the bonds of range gamma; returns their number.
std::size_t create_bonds(const ParticleStore& p, InteractionStore& pairs, double gamma);

// N = 2 (bonds) / (particles).
double coordination_number(std::size_t bonds, std::size_t particles);

// N that range gamma gives on this packing, without creating anything.
double coordination_for_gamma(const ParticleStore& p, double gamma);

struct GammaChoice {
  double gamma;         // interaction range
  double coordination;  // N it gives
};

// The gamma_int that gives coordination number `target` on this packing.
// N(gamma) is a step function of the sorted ratios D/(Ra+Rb), so the search
// is exact: gamma is placed halfway between the ratio of the last bond
// needed and the next one. Throws Error when target is below N(1) or needs
// gamma above gamma_max.
GammaChoice gamma_for_coordination(const ParticleStore& p, double target, double gamma_max = 2.0);

// The same, with N counted over the particles flagged in `counted` only:
// the ends of their bonds over their number (a bond between two counted
// particles counts twice). With every particle flagged it is the N above.
double coordination_for_gamma(const ParticleStore& p, double gamma,
                              const std::vector<char>& counted);
GammaChoice gamma_for_coordination(const ParticleStore& p, double target,
                                   const std::vector<char>& counted, double gamma_max = 2.0);

// Largest gamma before a sphere of radius Rmin fits in the gap of a bonded
// pair of Rmax spheres: (gamma - 1) 2 Rmax = 2 Rmin, i.e. 1 + Rmin/Rmax
// (1.5 for Rmax/Rmin = 2, as the paper says).
double gamma_limit(double rmin, double rmax);

}  // namespace rockdem
