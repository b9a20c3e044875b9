// Shared fixtures of the test suite: small packings made once per process.
#pragma once

#include <cmath>
#include <map>
#include <utility>

#include "core/units.hpp"
#include "geometry/packing.hpp"
#include "physics/material.hpp"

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

// Granite-like micro-parameters of the engine tests (Table 3's E_eq and
// kn/ks, lower strengths).
inline Material test_material() {
  Material m;
  m.density = 2640;
  m.young_eq = 68e9;
  m.kn_over_ks = 2.5;
  m.tensile_strength = 8e6;
  m.cohesion = 80e6;
  m.friction_angle = deg_to_rad(30);
  m.residual_friction_angle = deg_to_rad(30);
  return m;
}

}  // namespace rockdem::test
