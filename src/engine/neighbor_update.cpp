#include "engine/neighbor_update.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/serialize.hpp"
#include "geometry/cell_grid.hpp"

namespace rockdem {

void NeighborUpdate::save(ArchiveWriter& a) const {
  a.put(skin_);
  a.put(built_);
  a.put(rebuilds_);
  a.put(reference_);
}

void NeighborUpdate::load(ArchiveReader& a) {
  a.get(skin_);
  a.get(built_);
  a.get(rebuilds_);
  a.get(reference_);
}

void NeighborUpdate::throw_non_finite(const ParticleStore& p) {
  std::size_t first = p.size(), count = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3& x = p.pos[k];
    if (std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z)) continue;
    if (first == p.size()) first = k;
    ++count;
  }
  if (count == 0) return;
  const Vec3& x = p.pos[first];
  const Vec3& f = p.force[first];
  throw NonFiniteState(fmt::format(
      "the simulation blew up: particle {} (and {} more) has position ({:g}, {:g}, {:g}) and "
      "force ({:g}, {:g}, {:g}); a smaller engine.time_step or time_step_safety may help",
      first, count - 1, x.x, x.y, x.z, f.x, f.y, f.z));
}

namespace {

// |x - r|^2 of particle k, NaN as infinitely far.
double moved2_of(const ParticleStore& p, const std::vector<float>& reference, std::size_t k) {
  const Vec3 r{reference[3 * k], reference[3 * k + 1], reference[3 * k + 2]};
  const double d2 = norm2(p.pos[k] - r);
  return d2 == d2 ? d2 : std::numeric_limits<double>::infinity();
}

#if defined(__AVX512F__)
// The largest moved2_of of particles 8b .. 8b + 7: their 24 position and
// reference components by three loads each (contiguous), the squared
// differences turned from rows into x, y and z packs by two permutes each,
// and (x^2 + y^2) + z^2 as norm2 sums it, so every particle's value has
// moved2_of's bits (the check is 2 % of a step done one particle at a time).
// (GCC 12 reports a false -Wmaybe-uninitialized inside its own conversion
// and reduction intrinsics: the undefined pass-through of the masked
// builtins.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
double moved2_pack(const ParticleStore& p, const std::vector<float>& reference, std::size_t b) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "positions read as a flat array");
  const double* x = &p.pos[8 * b].x;
  const float* r = reference.data() + 24 * b;
  __m512d sq[3];
  for (std::size_t h = 0; h < 3; ++h) {
    const __m512d d =
        _mm512_sub_pd(_mm512_loadu_pd(x + 8 * h), _mm512_cvtps_pd(_mm256_loadu_ps(r + 8 * h)));
    sq[h] = _mm512_mul_pd(d, d);
  }
  // Component c of particle l is element 3 l + c of the 24 (sq[0] holds
  // 0-7): the first permute takes those in sq[0] and sq[1], the second the
  // rest from sq[2] (indices 8-15 pick the second operand).
  const auto component = [&](__m512i from_first_two, __m512i from_third) {
    return _mm512_permutex2var_pd(_mm512_permutex2var_pd(sq[0], from_first_two, sq[1]), from_third,
                                  sq[2]);
  };
  const __m512d sx = component(_mm512_setr_epi64(0, 3, 6, 9, 12, 15, 6, 7),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13));
  const __m512d sy = component(_mm512_setr_epi64(1, 4, 7, 10, 13, 5, 6, 7),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14));
  const __m512d sz = component(_mm512_setr_epi64(2, 5, 8, 11, 14, 5, 6, 7),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15));
  const __m512d d2 = _mm512_add_pd(_mm512_add_pd(sx, sy), sz);
  if (_mm512_cmp_pd_mask(d2, d2, _CMP_UNORD_Q) != 0) return std::numeric_limits<double>::infinity();
  return _mm512_reduce_max_pd(d2);
}
#pragma GCC diagnostic pop
#endif

}  // namespace

bool NeighborUpdate::due(const ParticleStore& p, const std::vector<Wall>& walls) const {
  if (!built_ || reference_.size() != 3 * p.size()) return true;
  const double limit = 0.5 * skin_;
  for (const Wall& w : walls)
    if (std::abs(w.position - w.reference_position) > limit) return true;
#if defined(__AVX512F__)
  const std::size_t packs = p.size() / 8;
  double moved2 = parallel_max(packs, [&](std::size_t b) { return moved2_pack(p, reference_, b); });
  for (std::size_t k = 8 * packs; k < p.size(); ++k)
    moved2 = std::max(moved2, moved2_of(p, reference_, k));
#else
  const double moved2 =
      parallel_max(p.size(), [&](std::size_t k) { return moved2_of(p, reference_, k); });
#endif
  if (std::isinf(moved2)) throw_non_finite(p);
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

  // Merge the interacting slots (sorted) with the new neighbour pairs
  // (sorted) into a plan: for each new slot, the old slot it keeps (>= 0)
  // or the neighbour pair it adds (-1 - b). The store is then rebuilt one
  // array at a time, so the peak memory is the store plus one array, not
  // two stores.
  auto key = [](std::uint32_t x, std::uint32_t y) {
    return (static_cast<std::uint64_t>(x) << 32) | y;
  };
  std::vector<std::int32_t> plan;
  plan.reserve(pairs.size() + near.size() / 8);
  {
    std::size_t a = 0, b = 0;
    while (true) {
      while (a < pairs.size() && pairs.kind[a] == InteractionKind::kNone) ++a;
      const bool has_a = a < pairs.size(), has_b = b < near.size();
      if (!has_a && !has_b) break;
      const std::uint64_t ka = has_a ? key(pairs.i[a], pairs.j[a]) : UINT64_MAX;
      const std::uint64_t kb = has_b ? key(near[b].first, near[b].second) : UINT64_MAX;
      if (ka <= kb) {
        plan.push_back(static_cast<std::int32_t>(a++));
        if (ka == kb) ++b;
      } else {
        plan.push_back(-1 - static_cast<std::int32_t>(b++));
      }
    }
  }
  pairs.rearrange(plan, near);
  pairs.build_adjacency(p.size());

  for (Wall& w : walls) rebuild_wall(p, w, skin_);
  reference_.resize(3 * p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    for (int a = 0; a < 3; ++a) reference_[3 * k + a] = static_cast<float>(p.pos[k][a]);
  built_ = true;
  ++rebuilds_;
}

}  // namespace rockdem
