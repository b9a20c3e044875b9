// Shared fixtures of the test suite: small packings made once per process.
#pragma once

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/units.hpp"
#include "geometry/packing.hpp"
#include "physics/material.hpp"

namespace rockdem::test {

// The cells of one line of a CSV file that rockdem writes (no quoting).
inline std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

// A dense packing of `count` spheres in a 1:1:2 prism with Rmin about 1 mm,
// cached by (count, seed) so several tests can share it.
inline const Packing& small_packing(std::size_t count, std::uint64_t seed = 1) {
  static std::map<std::pair<std::size_t, std::uint64_t>, Packing> cache;
  auto it = cache.find({count, seed});
  if (it != cache.end()) return it->second;
  PackingOptions o;
  o.count = count;
  o.seed = seed;
  // The scale, correctly rounded: the compiler folds std::cbrt of a constant
  // count exactly, while the library's cbrt at run time may be one ulp off
  // (cbrt(0.1)), so an inlined and a called copy of this function made
  // different packings and the suite's results depended on which test ran
  // first. One Newton step in long double rounds both to the same double.
  const double x = static_cast<double>(count) / 10000.0;
  long double f = std::cbrt(x);
  f -= (f * f * f - x) / (3 * f * f);
  const auto scale = static_cast<double>(f);
  o.shape = SpecimenShape::prism(0.05 * scale, 0.05 * scale, 0.10 * scale);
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
