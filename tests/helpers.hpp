// Shared fixtures of the test suite: small packings made once per process.
#pragma once

#include <cmath>
#include <map>
#include <utility>

#include "geometry/packing.hpp"

namespace rockdem::test {

// A dense packing of `count` spheres in a 1:1:2 prism with Rmin about 1 mm,
// cached by (count, seed) so several tests can share it.
inline const Packing& small_packing(std::size_t count, std::uint64_t seed = 1) {
  static std::map<std::pair<std::size_t, std::uint64_t>, Packing> cache;
  auto it = cache.find({count, seed});
  if (it != cache.end()) return it->second;
  PackingOptions o;
  o.count = count;
  o.seed = seed;
  const double f = std::cbrt(static_cast<double>(count) / 10000.0);
  o.shape = SpecimenShape::prism(0.05 * f, 0.05 * f, 0.10 * f);
  return cache.emplace(std::make_pair(count, seed), generate_packing(o)).first->second;
}

}  // namespace rockdem::test
