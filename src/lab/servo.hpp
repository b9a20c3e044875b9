// Stress-controlled walls (PFC's servo mechanism, with an integral term):
// each step the wall moves so that, were the specimen behind it as stiff as
// the contacts touching it, a fraction `gain` of the force error (plus its
// running integral) would close. The contact stiffness is what the wall
// feels within one step, so the proportional part cannot overshoot; the
// integral part removes the lag a purely proportional servo keeps while
// the specimen dilates steadily (which would otherwise bias sigma3 by a
// few per cent near the peak at low confinement). The speed limit keeps the
// wall quasi-static.
#pragma once

#include <algorithm>

#include "engine/walls.hpp"

namespace rockdem {

struct ServoSettings {
  double gain = 0.5;              // fraction of the force error closed per step
  double integral_gain = 0.05;    // fraction of the error added to the integral per step
  double max_speed = 0.0;         // [m/s]
  double fallback_stiffness = 0;  // [N/m], used while nothing touches the wall
};

class WallServo {
 public:
  WallServo() = default;
  explicit WallServo(const ServoSettings& s) : s_(s) {}

  // Sets w.velocity to move toward the target compressive stress [Pa] on area [m^2].
  void control(Wall& w, double area, double target_stress, double dt) {
    const double error = target_stress * area - w.normal_force;  // > 0: push in further
    const double k = w.touching > 0 ? w.stiffness : s_.fallback_stiffness;
    if (k <= 0.0) {
      w.velocity = 0.0;
      return;
    }
    // The integral corrects a lag while the wall presses on the specimen; a
    // wall that lost contact starts it afresh. (Kept, it drove the wall on by
    // the pushes it had felt: at sigma3 = 0 every error is a push outward, so
    // the lateral walls ran away, -19 % lateral strain at the peak and sigma1
    // taken on a 42 % larger area.)
    if (w.touching == 0) integral_ = 0.0;
    const double wanted = s_.gain * (error + integral_) / (k * dt);
    const double inward = std::clamp(wanted, -s_.max_speed, s_.max_speed);
    if (inward == wanted && w.touching > 0) integral_ += s_.integral_gain * error;  // no wind-up
    w.velocity = w.side * inward;  // inward is +normal, normal = side * axis
  }

 private:
  ServoSettings s_;
  double integral_ = 0.0;  // [N]
};

}  // namespace rockdem
