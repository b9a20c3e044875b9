// The explicit time step, DESIGN.md section 1: a safety factor times the
// P-wave estimate, never above the largest step that is stable for the
// actual bonds.
#pragma once

#include <vector>

#include "core/particles.hpp"
#include "engine/interactions.hpp"
#include "engine/walls.hpp"
#include "physics/material.hpp"

namespace rockdem {

// min over particles of R sqrt(rho / E_eq): the time a P wave needs to cross
// a particle.
double pwave_time_step(const ParticleStore& p, const Material& m);

// min over particles of sqrt(m / K) and sqrt(I / K_rot), where K sums the
// normal (or shear, if stiffer) stiffness of the particle's interacting
// slots and wall candidates and K_rot sums ks |arm|^2. By Gershgorin's
// bound the highest frequency of the assembly is at most sqrt(2 K / m), so
// this is at least sqrt(2) below the critical step 2/omega_max, and below
// the two-body bound 2 sqrt(mu / k) of every single bond.
double stability_time_step(const ParticleStore& p, const InteractionStore& pairs,
                           const std::vector<Wall>& walls, const Material& m);

// How far above stability_time_step an undamped bonded specimen stays
// stable, with a margin: measured (tests/test_time_step.cpp), the critical
// step is 2.16-2.92 times stability_time_step for gamma_int 1.0-1.8 (500
// and 2000 spheres); 1.3 times it is at most 0.60 of the critical step, and
// below sqrt(2) keeps every step under the two-body bound 2 sqrt(mu / k)
// of each bond.
inline constexpr double kStableMultiple = 1.3;

// The largest step allowed: kStableMultiple x stability_time_step. A step
// set by hand above it is refused.
double largest_stable_time_step(const ParticleStore& p, const InteractionStore& pairs,
                                const std::vector<Wall>& walls, const Material& m);

double choose_time_step(const ParticleStore& p, const InteractionStore& pairs,
                        const std::vector<Wall>& walls, const Material& m, double safety);

}  // namespace rockdem
