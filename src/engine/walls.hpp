// Rigid plane walls normal to a coordinate axis: the platens of the
// compression tests and the six walls of the triaxial cell.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace rockdem {

struct Wall {
  int axis = 2;           // 0, 1, 2 = x, y, z
  int side = +1;          // +1: the specimen lies on the + side of the plane; -1: on the - side
  double position = 0.0;  // coordinate of the plane along axis [m]
  double velocity = 0.0;  // along +axis [m/s]
  double friction = 0.0;  // Coulomb mu against particles

  // Measured by the force stage every step.
  double normal_force = 0.0;  // total push of the particles on the wall, >= 0 [N]
  double stiffness = 0.0;     // sum of kn of the touching particles [N/m] (servo gain)
  int touching = 0;           // particles in contact

  // Particles that may touch the wall before the next rebuild, sorted, with
  // their friction history.
  std::vector<std::uint32_t> candidates;
  std::vector<Vec3> shear_force;
  double reference_position = 0.0;  // position at the last rebuild

  // Unit normal pointing into the specimen.
  Vec3 normal() const {
    Vec3 n{};
    n[axis] = side;
    return n;
  }
  // Signed distance of point x from the plane, positive on the specimen side.
  double distance(const Vec3& x) const { return side * (x[axis] - position); }
};

}  // namespace rockdem
