#include "engine/interactions.hpp"

#include <algorithm>

#include "core/serialize.hpp"

namespace rockdem {

namespace {
// Applies f to every per-slot array.
template <class F>
void each_column(InteractionStore& s, F f) {
  f(s.i);
  f(s.j);
  f(s.d_eq);
  f(s.max_opening);
  f(s.shear_x);
  f(s.shear_y);
  f(s.shear_z);
  f(s.kind);
  f(s.unbreakable);
}
}  // namespace

void InteractionStore::clear() {
  each_column(*this, [](auto& v) { v.clear(); });
}

void InteractionStore::reserve(std::size_t n) {
  each_column(*this, [n](auto& v) { v.reserve(n); });
}

void InteractionStore::push(std::uint32_t a, std::uint32_t b, const PairState& s) {
  i.push_back(a);
  j.push_back(b);
  d_eq.push_back(s.d_eq);
  max_opening.push_back(static_cast<float>(s.max_opening));
  shear_x.push_back(s.shear_force.x);
  shear_y.push_back(s.shear_force.y);
  shear_z.push_back(s.shear_force.z);
  kind.push_back(s.kind);
  unbreakable.push_back(s.unbreakable);
}

void InteractionStore::build_adjacency(std::size_t particle_count) {
  i_begin.assign(particle_count + 1, 0);
  j_offset.assign(particle_count + 1, 0);
  for (std::size_t k = 0; k < size(); ++k) {
    ++i_begin[i[k] + 1];
    ++j_offset[j[k] + 1];
  }
  for (std::size_t p = 0; p < particle_count; ++p) {
    i_begin[p + 1] += i_begin[p];
    j_offset[p + 1] += j_offset[p];
  }
  j_slot.resize(size());
  std::vector<std::uint32_t> fill(j_offset.begin(), j_offset.end() - 1);
  for (std::size_t k = 0; k < size(); ++k) j_slot[fill[j[k]]++] = static_cast<std::uint32_t>(k);
  first_source.resize(particle_count);
  for (std::size_t p = 0; p < particle_count; ++p)
    first_source[p] =
        j_offset[p] < j_offset[p + 1] ? i[j_slot[j_offset[p]]] : static_cast<std::uint32_t>(p);
}

void InteractionStore::rearrange(
    const std::vector<std::int32_t>& plan,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& added) {
  const PairState fresh{};
  auto remap = [&](auto& column, auto value_for_added) {
    using T = typename std::decay_t<decltype(column)>::value_type;
    std::vector<T> next(plan.size());
    for (std::size_t s = 0; s < plan.size(); ++s)
      next[s] = plan[s] >= 0
                    ? column[static_cast<std::size_t>(plan[s])]
                    : static_cast<T>(value_for_added(static_cast<std::size_t>(-1 - plan[s])));
    column.swap(next);
  };
  remap(i, [&](std::size_t b) { return added[b].first; });
  remap(j, [&](std::size_t b) { return added[b].second; });
  remap(d_eq, [&](std::size_t) { return fresh.d_eq; });
  remap(max_opening, [&](std::size_t) { return fresh.max_opening; });
  remap(shear_x, [&](std::size_t) { return 0.0; });
  remap(shear_y, [&](std::size_t) { return 0.0; });
  remap(shear_z, [&](std::size_t) { return 0.0; });
  remap(kind, [&](std::size_t) { return InteractionKind::kNone; });
  remap(unbreakable, [&](std::size_t) { return 0; });
}

void InteractionStore::save(ArchiveWriter& a) const {
  each_column(const_cast<InteractionStore&>(*this), [&](auto& v) { a.put(v); });
  a.put(i_begin);
  a.put(j_offset);
  a.put(j_slot);
  a.put(first_source);
}

void InteractionStore::load(ArchiveReader& a) {
  each_column(*this, [&](auto& v) { a.get(v); });
  a.get(i_begin);
  a.get(j_offset);
  a.get(j_slot);
  a.get(first_source);
}

std::size_t InteractionStore::count(InteractionKind k) const {
  return static_cast<std::size_t>(std::count(kind.begin(), kind.end(), k));
}

std::size_t InteractionStore::bytes() const {
  std::size_t b = 0;
  each_column(const_cast<InteractionStore&>(*this),
              [&b](auto& v) { b += v.capacity() * sizeof(v[0]); });
  return b +
         (i_begin.capacity() + j_offset.capacity() + j_slot.capacity() + first_source.capacity()) *
             sizeof(std::uint32_t);
}

}  // namespace rockdem
