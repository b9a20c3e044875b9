// The outline of a specimen: a rectangular prism [0,wx]x[0,wy]x[0,wz] or a
// cylinder of axis z standing on z = 0 with its axis at (d/2, d/2). The
// loading axis of every lab test is z.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "core/units.hpp"
#include "core/vec3.hpp"

namespace rockdem {

struct SpecimenShape {
  enum class Kind { kPrism, kCylinder };
  Kind kind = Kind::kPrism;
  double wx = 0.05, wy = 0.05;  // prism sides; for a cylinder wx = wy = diameter [m]
  double height = 0.10;         // along z [m]

  static SpecimenShape prism(double wx, double wy, double h) { return {Kind::kPrism, wx, wy, h}; }
  static SpecimenShape cylinder(double d, double h) { return {Kind::kCylinder, d, d, h}; }

  bool is_cylinder() const { return kind == Kind::kCylinder; }
  double diameter() const { return wx; }
  double volume() const { return is_cylinder() ? 0.25 * kPi * wx * wx * height : wx * wy * height; }
  // Volume of the points deeper than `depth` below the surface (0 when none).
  double volume_deeper_than(double depth) const {
    const double w = std::max(0.0, wx - 2 * depth), h = std::max(0.0, height - 2 * depth);
    return is_cylinder() ? 0.25 * kPi * w * w * h : w * std::max(0.0, wy - 2 * depth) * h;
  }
  // Area of a cross-section normal to z.
  double cross_section() const { return is_cylinder() ? 0.25 * kPi * wx * wx : wx * wy; }
  Vec3 centre() const { return {0.5 * wx, 0.5 * wy, 0.5 * height}; }

  // Distance from x (inside) to the nearest lateral surface, and to the
  // nearest end (z = 0 or z = height).
  double lateral_clearance(const Vec3& x) const {
    if (is_cylinder()) {
      const double rx = x.x - 0.5 * wx, ry = x.y - 0.5 * wy;
      return 0.5 * wx - std::sqrt(rx * rx + ry * ry);
    }
    return std::min({x.x, wx - x.x, x.y, wy - x.y});
  }
  double end_clearance(const Vec3& x) const { return std::min(x.z, height - x.z); }
  // Distance to the nearest surface (negative outside).
  double clearance(const Vec3& x) const { return std::min(lateral_clearance(x), end_clearance(x)); }

  std::string describe() const;
};

}  // namespace rockdem
