// Stress-controlled walls (PFC's servo mechanism): each step the wall moves
// so that, were the specimen behind it as stiff as the contacts touching it,
// a fraction `gain` of the force error would close. The contact stiffness
// overestimates the specimen's, so the real correction is smaller and the
// loop cannot overshoot; the speed limit keeps the wall quasi-static.
#pragma once

#include <algorithm>

#include "engine/walls.hpp"

namespace rockdem {

struct ServoSettings {
  double gain = 0.5;             // fraction of the force error closed per step
  double max_speed = 0.0;        // [m/s]
  double fallback_stiffness = 0; // [N/m], used while nothing touches the wall
};

// Sets w.velocity to move toward the target compressive stress [Pa] on area [m^2].
inline void servo_wall(Wall& w, double area, double target_stress, double dt,
                       const ServoSettings& s) {
  const double error = target_stress * area - w.normal_force;  // > 0: push in further
  const double k = w.touching > 0 ? w.stiffness : s.fallback_stiffness;
  double inward = k > 0.0 ? s.gain * error / (k * dt) : 0.0;
  inward = std::clamp(inward, -s.max_speed, s.max_speed);
  w.velocity = w.side * inward;  // inward is +normal, normal = side * axis
}

}  // namespace rockdem
