// The two halves of the interaction stage: the bond law evaluated per slot
// (parallel, each slot writes only itself), then the per-particle gather
// that sums the slot forces in adjacency order (parallel, each particle
// writes only itself). No atomics, so the result is the same for any number
// of threads.
#pragma once

#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "engine/interactions.hpp"
#include "physics/material.hpp"

namespace rockdem {

// Something that happened to one slot during the force stage.
struct SlotEvent {
  std::uint32_t slot;
  PairEvent event;
  Vec3 normal;
  Vec3 point;
};

// Evaluates the bond law on every slot: updates the slot state and writes
// its force and point of action. Neighbour slots (kNone) whose spheres now
// overlap become frictional contacts with D_eq = Ra + Rb. Events are
// appended to `events` in slot order.
void compute_pair_forces(const ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                         double dt, std::vector<SlotEvent>& events);

// force[p] and torque[p] = the sum over p's slots (assigned, not added).
void gather_pair_forces(ParticleStore& p, const InteractionStore& pairs);

}  // namespace rockdem
