#include "engine/neighbor_update.hpp"

#include <cmath>

#include "core/parallel.hpp"
#include "geometry/cell_grid.hpp"

namespace rockdem {

bool NeighborUpdate::due(const ParticleStore& p, const std::vector<Wall>& walls) const {
  if (!built_ || reference_.size() != p.size()) return true;
  const double limit = 0.5 * skin_;
  for (const Wall& w : walls)
    if (std::abs(w.position - w.reference_position) > limit) return true;
  const double moved2 =
      parallel_max(p.size(), [&](std::size_t k) { return norm2(p.pos[k] - reference_[k]); });
  return moved2 > limit * limit;
}

namespace {

// Wall candidates: particles whose surface is within the skin of the plane.
void rebuild_wall(const ParticleStore& p, Wall& w, double skin) {
  std::vector<std::uint32_t> cand;
  std::vector<Vec3> shear;
  std::size_t old = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (w.distance(p.pos[k]) - p.radius[k] >= skin) continue;
    const auto id = static_cast<std::uint32_t>(k);
    while (old < w.candidates.size() && w.candidates[old] < id) ++old;
    const bool kept = old < w.candidates.size() && w.candidates[old] == id;
    cand.push_back(id);
    shear.push_back(kept ? w.shear_force[old] : Vec3{});
  }
  w.candidates.swap(cand);
  w.shear_force.swap(shear);
  w.reference_position = w.position;
}

}  // namespace

void NeighborUpdate::rebuild(const ParticleStore& p, InteractionStore& pairs,
                             std::vector<Wall>& walls) {
  const PairList near = find_pairs(p.pos, p.radius, 1.0, skin_);

  // Merge the interacting slots (sorted) with the new neighbour pairs (sorted).
  InteractionStore next;
  next.reserve(pairs.size() + near.size() / 4);
  std::size_t a = 0, b = 0;
  auto key = [](std::uint32_t x, std::uint32_t y) {
    return (static_cast<std::uint64_t>(x) << 32) | y;
  };
  while (true) {
    while (a < pairs.size() && pairs.kind[a] == InteractionKind::kNone) ++a;
    const bool has_a = a < pairs.size(), has_b = b < near.size();
    if (!has_a && !has_b) break;
    const std::uint64_t ka = has_a ? key(pairs.i[a], pairs.j[a]) : UINT64_MAX;
    const std::uint64_t kb = has_b ? key(near[b].first, near[b].second) : UINT64_MAX;
    if (ka <= kb) {
      next.push(pairs.i[a], pairs.j[a], pairs.state(a));
      ++a;
      if (ka == kb) ++b;
    } else {
      next.push(near[b].first, near[b].second, PairState{});
      ++b;
    }
  }
  pairs = std::move(next);
  pairs.build_adjacency(p.size());

  for (Wall& w : walls) rebuild_wall(p, w, skin_);
  reference_ = p.pos;
  built_ = true;
  ++rebuilds_;
}

}  // namespace rockdem
