#include "engine/interactions.hpp"

#include <algorithm>

namespace rockdem {

void InteractionStore::clear() {
  i.clear();
  j.clear();
  state.clear();
  force.clear();
  point.clear();
}

void InteractionStore::reserve(std::size_t n) {
  i.reserve(n);
  j.reserve(n);
  state.reserve(n);
  force.reserve(n);
  point.reserve(n);
}

void InteractionStore::push(std::uint32_t a, std::uint32_t b, const PairState& s) {
  i.push_back(a);
  j.push_back(b);
  state.push_back(s);
  force.push_back({});
  point.push_back({});
}

void InteractionStore::build_adjacency(std::size_t particle_count) {
  offset.assign(particle_count + 1, 0);
  for (std::size_t k = 0; k < size(); ++k) {
    ++offset[i[k] + 1];
    ++offset[j[k] + 1];
  }
  for (std::size_t p = 0; p < particle_count; ++p) offset[p + 1] += offset[p];
  adjacency.resize(offset[particle_count]);
  std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
  for (std::size_t k = 0; k < size(); ++k) {
    const auto slot = static_cast<std::uint32_t>(k);
    adjacency[fill[i[k]]++] = slot;
    adjacency[fill[j[k]]++] = slot | kSlotIsJ;
  }
}

std::size_t InteractionStore::count(InteractionKind kind) const {
  return static_cast<std::size_t>(std::count_if(
      state.begin(), state.end(), [kind](const PairState& s) { return s.kind == kind; }));
}

std::size_t InteractionStore::bytes() const {
  return i.capacity() * sizeof(std::uint32_t) + j.capacity() * sizeof(std::uint32_t) +
         state.capacity() * sizeof(PairState) + force.capacity() * sizeof(Vec3) +
         point.capacity() * sizeof(Vec3) + offset.capacity() * sizeof(std::uint32_t) +
         adjacency.capacity() * sizeof(std::uint32_t);
}

}  // namespace rockdem
