// The Verlet-skin contact update: the neighbour slots (pairs and wall
// candidates within a skin) are rebuilt only when something has moved far
// enough that a pair outside the skin at the last rebuild could now touch.
#pragma once

#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "engine/interactions.hpp"
#include "engine/walls.hpp"

namespace rockdem {

class NeighborUpdate {
 public:
  explicit NeighborUpdate(double skin = 0.0) : skin_(skin) {}

  double skin() const { return skin_; }
  void set_skin(double skin) { skin_ = skin; }

  // True when a rebuild is due: never built, or a particle or a wall moved
  // more than half the skin since the last rebuild (two particles closing
  // in from both sides then need a full skin to meet). A non-finite
  // position (the run blew up) throws NonFiniteState naming the particle:
  // this pass reads every position each step anyway.
  bool due(const ParticleStore& p, const std::vector<Wall>& walls) const;

  // Keeps every interacting slot (bonds and contacts, with their history),
  // drops stale neighbour slots, adds every pair with gap < skin as a kNone
  // slot, keeps the (i, j) order, rebuilds the adjacency and the wall
  // candidates (keeping their friction history).
  void rebuild(const ParticleStore& p, InteractionStore& pairs, std::vector<Wall>& walls);

  // Marks the next call of due() true (after bonds were added, say).
  void invalidate() { built_ = false; }
  std::uint64_t rebuild_count() const { return rebuilds_; }
  std::size_t bytes() const { return reference_.capacity() * sizeof(float); }

  void save(class ArchiveWriter& a) const;
  void load(class ArchiveReader& a);

 private:
  static void throw_non_finite(const ParticleStore& p);

  double skin_;
  bool built_ = false;
  std::uint64_t rebuilds_ = 0;
  // Positions at the last rebuild, in single precision: they only decide
  // when to rebuild (a few nanometres against a skin of ~0.2 mm).
  std::vector<float> reference_;
};

}  // namespace rockdem
