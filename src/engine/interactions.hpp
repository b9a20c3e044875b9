// Every pair the engine looks at, in flat arrays sorted by (i, j), i < j:
// the bonds, the frictional contacts, and the neighbour pairs within the
// Verlet skin that may come into contact before the next rebuild (kind
// kNone). One array per field (structure of arrays), so the force kernel
// reads and writes them a SIMD pack at a time. Only the state the law
// carries from step to step is stored: the slot forces go straight into
// the particle sums (engine/pair_forces.cpp). Slots never move between
// rebuilds, so the per-particle adjacency below stays valid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec3.hpp"
#include "physics/bond_law.hpp"

namespace rockdem {

struct InteractionStore {
  std::vector<std::uint32_t> i, j;  // particle indices, i < j

  // The bond law history (PairState, field by field). The softening history
  // is kept in single precision: it only sets a damaged bond's secant.
  std::vector<double> d_eq;
  std::vector<float> max_opening;
  std::vector<double> shear_x, shear_y, shear_z;
  std::vector<InteractionKind> kind;
  std::vector<std::uint8_t> unbreakable;

  // Which slots each particle p belongs to, in slot order (so the force sum
  // of every particle has the same order for any thread count): first the
  // slots where p is j, listed in j_slot[j_offset[p] .. j_offset[p+1]) (their
  // i is smaller, so they come first), then the slots where p is i, which
  // are contiguous because slots are sorted by i: [i_begin[p], i_begin[p+1]).
  std::vector<std::uint32_t> i_begin;
  std::vector<std::uint32_t> j_offset;
  std::vector<std::uint32_t> j_slot;
  // The smallest i among the slots where p is j (p itself when there are
  // none): which thread's slots p's sum starts with.
  std::vector<std::uint32_t> first_source;

  std::size_t size() const { return i.size(); }
  void clear();
  void reserve(std::size_t n);
  void push(std::uint32_t a, std::uint32_t b, const PairState& s);

  PairState state(std::size_t k) const {
    return {d_eq[k],
            {shear_x[k], shear_y[k], shear_z[k]},
            static_cast<double>(max_opening[k]),
            kind[k],
            unbreakable[k] != 0};
  }
  void set_state(std::size_t k, const PairState& s) {
    d_eq[k] = s.d_eq;
    shear_x[k] = s.shear_force.x;
    shear_y[k] = s.shear_force.y;
    shear_z[k] = s.shear_force.z;
    max_opening[k] = static_cast<float>(s.max_opening);
    kind[k] = s.kind;
    unbreakable[k] = s.unbreakable;
  }
  Vec3 shear_force(std::size_t k) const { return {shear_x[k], shear_y[k], shear_z[k]}; }

  void build_adjacency(std::size_t particle_count);

  // Rebuilds the arrays so that new slot s is old slot plan[s] when
  // plan[s] >= 0, or a fresh kNone slot for added[-1 - plan[s]] otherwise.
  // One array at a time (peak memory: the store plus one array).
  void rearrange(const std::vector<std::int32_t>& plan,
                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& added);

  std::size_t count(InteractionKind k) const;

  void save(class ArchiveWriter& a) const;
  void load(class ArchiveReader& a);
  // Bytes held by the arrays (capacity), for the memory figures.
  std::size_t bytes() const;
};

}  // namespace rockdem
