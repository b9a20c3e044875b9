// The interaction stage: the bond law evaluated per slot (each slot writes
// only its own state), and the per-particle sums of the slot forces in a
// fixed order. No atomics, so the result is the same for any number of
// threads.
#pragma once

#include <cstdint>
#include <vector>

#include "core/balanced_split.hpp"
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

// One thread's share of the stage: the particles [first, end) and the slots
// where they are i, which are contiguous because slots are sorted by i.
struct ThreadShare {
  std::size_t first = 0, end = 0;
};

// A slot's output kept for a particle summed after the barrier.
struct KeptSlot {
  std::uint32_t slot;
  double arm_i, arm_j;
  Vec3 force, moment;
};

// In cache: every slot's force F on j, m = n x F and the two arms, for the
// per-particle sums after the barrier. One cache line per slot: the sums
// read the slots where a particle is j at random, one line each (eight
// separate arrays would cost eight).
struct alignas(64) SlotOutput {
  double force_x, force_y, force_z, moment_x, moment_y, moment_z, arm_i, arm_j;
};

// What the stage keeps from one step to the next so that a step allocates
// nothing: whether this step sums directly (out of cache); per share, the
// kept slot outputs and the particles that wait for the barrier (those with
// slots of an earlier share); per slot, where its output is in its share's
// list when it was kept; in cache, every slot's output.
struct InteractionStageScratch {
  bool direct = false;
  std::vector<ThreadShare> shares;
  // How the slots (compute) and, in cache, the particles (sums) are split
  // over the shares: by the time each share took in the steps before, not
  // by count (no bit depends on the split).
  BalancedSplit compute_split, sum_split;
  std::vector<std::vector<KeptSlot>> kept;
  std::vector<std::vector<std::uint32_t>> waiting;
  std::vector<std::uint32_t> kept_at;
  std::vector<SlotOutput> outputs;

  std::size_t bytes() const;  // held (capacity), for the memory figures
};

// The interaction stage of a step: the bond law on every slot (it updates
// the slot state), neighbour slots (kNone) whose spheres now overlap
// becoming frictional contacts with D_eq = Ra + Rb; and, per particle,
// force and torque = the sum over its slots in slot order (assigned, not
// added to). Each thread takes a contiguous range of particles with their
// slots. Out of cache (above direct_sums_above slots), it adds its slots'
// forces to the particles as soon as a block of them is computed, so slot
// forces never go to memory; the few particles that also have slots of an
// earlier thread are summed after a barrier from the kept outputs. In
// cache, every slot's output is stored and every particle summed after the
// barrier (nobody waits for anybody). Events are appended in slot order.
// When slot_force_norm is not null, it receives |F| of every slot (the
// unbalanced-force diagnostic needs it; it costs a square root each).
void interaction_stage(ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                       double dt, std::vector<SlotEvent>& events, InteractionStageScratch& work,
                       std::size_t direct_sums_above, double* slot_force_norm);

}  // namespace rockdem
