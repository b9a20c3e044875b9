// Units: SI everywhere inside rockdem (m, kg, s, N, Pa, rad). These helpers
// exist only at the edges, where users write degrees or MPa.
#pragma once

#include <numbers>

namespace rockdem {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kMPa = 1.0e6;
inline constexpr double kGPa = 1.0e9;

constexpr double deg_to_rad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / kPi;
}

}  // namespace rockdem
