// Particle order along a space-filling curve, so that particles near in
// space are near in memory: bonded neighbours then share cache lines and
// the (i, j)-sorted interaction list walks memory almost sequentially.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.hpp"

namespace rockdem {

// The permutation that sorts the points along a Morton (Z-order) curve over
// their bounding box; ties keep their original order.
std::vector<std::uint32_t> morton_order(std::span<const Vec3> pos);

}  // namespace rockdem
