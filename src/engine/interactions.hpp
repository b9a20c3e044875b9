// Every pair the engine looks at, in flat arrays sorted by (i, j), i < j:
// the bonds, the frictional contacts, and the neighbour pairs within the
// Verlet skin that may come into contact before the next rebuild (kind
// kNone). Slots never move between rebuilds, so the per-particle adjacency
// that gathers forces in a fixed order stays valid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "physics/bond_law.hpp"

namespace rockdem {

struct InteractionStore {
  std::vector<std::uint32_t> i, j;  // particle indices, i < j
  std::vector<PairState> state;     // bond law history
  // Written by the force stage, read by the gather: the force on j (i gets
  // the opposite) and the point it acts at.
  std::vector<Vec3> force;
  std::vector<Vec3> point;

  // Adjacency in compressed rows: the slots of particle p are
  // adjacency[offset[p] .. offset[p+1]), each a slot index with kSlotIsJ set
  // when p is the pair's j. Built in slot order, so the force sum of every
  // particle has the same order for any thread count.
  static constexpr std::uint32_t kSlotIsJ = 1u << 31;
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> adjacency;

  std::size_t size() const { return i.size(); }
  void clear();
  void reserve(std::size_t n);
  void push(std::uint32_t a, std::uint32_t b, const PairState& s);

  void build_adjacency(std::size_t particle_count);

  std::size_t count(InteractionKind kind) const;
  // Bytes held by the arrays (capacity), for the memory figures.
  std::size_t bytes() const;
};

}  // namespace rockdem
