// Units: SI everywhere inside rockdem (m, kg, s, N, Pa, rad). These helpers
// exist only at the edges, where users write degrees or MPa.
#pragma once

#include <numbers>

namespace rockdem {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kMPa = 1.0e6;
inline constexpr double kGPa = 1.0e9;

// Below these a value is, most likely, in another unit (a modulus in GPa,
// a strength in MPa, a density in g/cm3 written where SI is asked for):
// no rock is so soft (its E is some 1e8 Pa at the least), its bonds so weak
// (the weakest rocks' strengths are some 1e5 Pa) or its grains so light.
inline constexpr double kSoftestRockModulus = 1.0e6;   // Pa
inline constexpr double kWeakestRockStrength = 1.0e4;  // Pa
inline constexpr double kLightestRockDensity = 100.0;  // kg/m3
// ... and above this, a specimen's side in mm written where m is asked for.
inline constexpr double kLargestLabSpecimen = 5.0;  // m

constexpr double deg_to_rad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / kPi;
}

}  // namespace rockdem
