// The interaction stage: the bond law evaluated per slot (each slot writes
// only itself), and the per-particle sum of the slot forces in a fixed
// order (each particle writes only itself). No atomics, so the result is
// the same for any number of threads.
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

// The interaction stage of a step: the bond law on every slot (it updates
// the slot state and writes the slot's force and moment), neighbour slots
// (kNone) whose spheres now overlap becoming frictional contacts with
// D_eq = Ra + Rb; then, per particle, force and torque = the sum over its
// slots in a fixed order (assigned, not added). The two are interleaved per
// chunk of particles for cache reuse. Events are appended in slot order.
// Above `interleave_above` slots the particles are gathered chunk by chunk
// right after their slots are computed (see EngineOptions).
void interaction_stage(ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                       double dt, std::vector<SlotEvent>& events, std::size_t interleave_above);

}  // namespace rockdem
