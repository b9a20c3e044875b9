// Failure envelopes through peak strengths (sigma3, sigma1): the Hoek-Brown
// criterion of the paper's Eq. 10, Mohr-Coulomb, and a bilinear envelope
// whose change of slope Section 4.2 looks for.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rockdem {

struct StrengthPoint {
  double sigma3;  // confining stress [Pa]
  double sigma1;  // axial stress at peak [Pa]
};

// sigma1 = sigma3 + sigma_c sqrt(m sigma3 / sigma_c + s)   (Eq. 10)
struct HoekBrown {
  double sigma_c = 0.0, m = 0.0, s = 1.0;
  double rms = 0.0;        // root mean square residual in sigma1 [Pa]
  std::size_t points = 0;  // the peaks it was fitted to (0: not fitted)
  // Their distinct sigma3 (set by the fit): peaks of several specimens at
  // one confinement alone fix no envelope, and are not fitted.
  std::size_t confinements = 0;
  double sigma1(double sigma3) const;
};

// Least squares in sigma1 (Gauss-Newton from the classical linearisation
// (sigma1 - sigma3)^2 = m sigma_c sigma3 + s sigma_c^2). The data fix only
// the two products m sigma_c and s sigma_c^2, so one of sigma_c, s must be
// given: with known_sigma_c = 0, s = 1 and (sigma_c, m) are fitted (intact
// rock); with known_sigma_c > 0, (m, s) are fitted for that sigma_c. Peaks
// at fewer than 2 confinements are not fitted (envelope_problem says so).
HoekBrown fit_hoek_brown(const std::vector<StrengthPoint>& points, double known_sigma_c = 0.0);

// sigma1 = intercept + slope sigma3, with slope = (1 + sin phi)/(1 - sin phi)
// and cohesion c = intercept (1 - sin phi) / (2 cos phi). A slope below 1
// has no friction angle >= 0: phi and c are then NaN.
struct MohrCoulomb {
  double intercept = 0.0, slope = 0.0;
  double friction_angle = 0.0;  // [rad]
  double cohesion = 0.0;        // [Pa]
  double rms = 0.0;
  std::size_t points = 0;        // the peaks it was fitted to (0: not fitted)
  std::size_t confinements = 0;  // their distinct sigma3, as HoekBrown's
};
MohrCoulomb fit_mohr_coulomb(const std::vector<StrengthPoint>& points);

// Empty when the fit is a failure envelope; otherwise what is wrong with it,
// for the user: fewer than 2 peaks, or peaks at one confinement only (no
// fit), or points whose peaks fall as
// the confinement rises (too few or too coarse specimens), which give a
// Hoek-Brown m < 0 and a Mohr-Coulomb slope below 1, which no rock has.
std::string envelope_problem(const HoekBrown& fit);
std::string envelope_problem(const MohrCoulomb& fit);

// Two Mohr-Coulomb lines meeting at sigma3 = break_sigma3 (continuous),
// the break chosen by least squares among the data's sigma3 range; not
// valid with peaks at fewer than 4 confinements.
struct BilinearEnvelope {
  double break_sigma3 = 0.0;
  double slope_low = 0.0, slope_high = 0.0;
  double intercept = 0.0;  // of the low-confinement line
  double rms = 0.0;
  bool valid = false;
};
BilinearEnvelope fit_bilinear(const std::vector<StrengthPoint>& points);

}  // namespace rockdem
