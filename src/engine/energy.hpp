// Diagnostics a user (and the tests) read to judge a run: kinetic and
// elastic energy, and the unbalanced-force ratio that says how close to
// static equilibrium the assembly is.
#pragma once

#include <span>

#include "core/particles.hpp"
#include "engine/interactions.hpp"
#include "physics/material.hpp"

namespace rockdem {

// Translational plus rotational kinetic energy of the free particles [J].
double kinetic_energy(const ParticleStore& p);

// Kinetic energy from two successive half-step velocity sets,
// 1/2 m v(n-1/2) . v(n+1/2): the energy the leapfrog conserves exactly for
// a linear spring system, so the energy test measures the model, not the
// known O(dt^2) oscillation of the integrator.
double kinetic_energy_leapfrog(const ParticleStore& before, const ParticleStore& after);

// Elastic energy stored in the interacting slots, 1/2 Fn^2/kn + 1/2 |Fs|^2/ks,
// at positions pos with the slot states as they are [J]. Exact for intact
// bonds and contacts; a softened bond is counted with its elastic kn.
double elastic_energy(std::span<const Vec3> pos, std::span<const double> radius,
                      const InteractionStore& pairs, const Material& m);

// Mean norm of the resultant force on the free particles over the mean norm
// of the pair forces (slot_force_norm[k] = |F| of slot k, kept by the step:
// Simulation::keep_slot_forces). Near 0 at equilibrium, order 1 in a
// dynamic event.
double unbalanced_force_ratio(const ParticleStore& p, const InteractionStore& pairs,
                              std::span<const double> slot_force_norm);

}  // namespace rockdem
