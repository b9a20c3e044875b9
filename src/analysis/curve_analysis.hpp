// What a lab report reads off a stress-strain record: peak, residual,
// Young's modulus and Poisson's ratio as the ISRM suggests (slopes over the
// linear part, here a set fraction range of the peak, reported with the
// result), and the crack initiation and crack damage stresses of Martin &
// Chandler (1994) as the paper uses them (Section 4.1):
//  - sigma_cd: volumetric strain reversal, the stress at the largest
//    volumetric (compaction) strain before the peak;
//  - sigma_ci: onset of dilatancy, where the volumetric strain departs from
//    its linear elastic trend (fitted over the start of the loading, 10-25 %
//    of the peak) by more than a set fraction, for good.
// What cannot be read off is said so: sigma_ci and sigma_cd are NaN ("not
// found") unless sigma_ci < sigma_cd < peak (a curve without volumetric
// reversal before the peak has no sigma_cd); nu outside (-1, 0.5) is not an
// elastic property (cracking inside the fit window): poisson_is_elastic; the
// cracks that fall inside the fit window are counted, and the first crack
// located against it.
#pragma once

#include <limits>
#include <vector>

#include "lab/lab_run.hpp"

namespace rockdem {

struct CurveAnalysisOptions {
  double fit_from = 0.1;       // E and nu over this fraction of the peak ...
  double fit_to = 0.5;         // ... up to this one (pre-peak part)
  double ci_fit_from = 0.1;    // the elastic volumetric trend (and the initial nu) ...
  double ci_fit_to = 0.25;     // ... over this range, whatever the E, nu window
  double ci_threshold = 0.03;  // departure from the trend, as a fraction of the trend's value
  bool compression = true;     // false for the tension test: no ci/cd
  // When > 0: E and nu over this stress range [Pa] instead of the fractions
  // of the peak (an elastic test stopped before the peak, calibration).
  double fit_stress_from = 0.0, fit_stress_to = 0.0;
  // When > 0: initial_poisson_ratio over [fit_stress_from, this] [Pa]
  // instead of ci_fit_from..ci_fit_to of the peak (calibration: below crack
  // initiation, whether or not the test reached its peak).
  double initial_stress_to = 0.0;
  // With initial_stress_to: when the test's first crack falls inside that
  // window, read the initial E and nu before it (window_before_first_crack's
  // rule, in stresses), so that they are elastic (calibration's E_eq, kn/ks).
  bool initial_before_first_crack = false;
  // When > 0: the strength the stress windows above were set from (a
  // calibration's target sigma_c). A test whose own peak is lower reads
  // them scaled by peak / fit_strength, so that a weak point's windows
  // stay as far below its own cracking as the target's are below the
  // target's.
  double fit_strength = 0.0;
};

// E and nu over one window of the rising curve: the platens' and the
// gauge's (NaN when the test has no gauge).
struct ElasticFit {
  double from = 0.0, to = 0.0;  // the window, fractions of the peak (when it was given so)
  double young_modulus = std::numeric_limits<double>::quiet_NaN();
  double poisson_ratio = std::numeric_limits<double>::quiet_NaN();
  double gauge_young_modulus = std::numeric_limits<double>::quiet_NaN();
  double gauge_poisson_ratio = std::numeric_limits<double>::quiet_NaN();
  std::size_t points = 0;  // records in it; 0: no such window
};

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

struct CurveAnalysis {
  bool valid = false;
  double peak_stress = 0.0;  // of the deviator q = sigma1 - sigma3 [Pa]
  double peak_axial_stress = 0.0;
  double peak_strain = 0.0;
  std::size_t peak_index = 0;
  double residual_stress = 0.0;  // deviator at the last record [Pa]
  // Whether the deviator fell by more than kPeakPassedDrop of the peak after
  // it: then the peak is a strength. A test that stopped on its strain or
  // step limit while the stress still rose (or held) gives only a lower
  // bound of it.
  bool peak_passed = false;
  double young_modulus = 0.0;  // [Pa]
  double poisson_ratio = 0.0;
  // The initial_ values are NaN when not measured: a tension test (no such
  // window), or fewer than two records in it.
  double initial_poisson_ratio = kNotMeasured;  // over ci_fit_from..ci_fit_to, before dilatancy
  // E over the same window as initial_poisson_ratio (the platens' and the
  // gauge's): with initial_before_first_crack, calibration's crack-free E.
  double initial_young_modulus = kNotMeasured, initial_gauge_young_modulus = kNotMeasured;
  // E and nu over the same window with the axial strain of the middle half
  // read on its particles (Measurement::gauge_axial_strain), as an
  // extensometer on the specimen reads it; NaN when the test has no gauge.
  double gauge_young_modulus = 0.0, gauge_poisson_ratio = 0.0;
  double initial_gauge_poisson_ratio = kNotMeasured;  // the gauge's, initial_poisson_ratio's window
  std::size_t fit_points = 0;
  // The stress windows used [Pa] when they were given as stresses (after
  // the scaling of fit_strength); 0 otherwise.
  double fit_stress_from = 0.0, fit_stress_to = 0.0, initial_stress_to = 0.0;
  // The initial nu's window in stresses [Pa] when initial_stress_to was
  // given: [fit_stress_from, initial_stress_to], or the part of it before
  // the first crack (initial_before_first_crack); the cracks inside it.
  double initial_stress_from = 0.0;
  std::size_t cracks_in_initial_window = 0;
  // The deviator and axial strain at crack initiation and at crack damage
  // (the volumetric reversal); NaN: not found (none before the peak, or no
  // peak at all: a run stopped before it carried load printed "0.0 MPa").
  double ci_stress = kNotMeasured, ci_strain = kNotMeasured;
  double cd_stress = kNotMeasured, cd_strain = kNotMeasured;
  // An isotropic elastic nu lies in (-1, 0.5); outside, cracking inside the
  // fit window (or before it) made the lateral strain grow faster than
  // elasticity can.
  // The gauge's nu is judged alike (false when the test has no gauge).
  bool poisson_is_elastic = false, gauge_poisson_is_elastic = false;
  // Cracks that formed between the first and the last record of the E, nu
  // fit window, and the first crack of the test before the peak (deviator
  // and axial strain; NaN when none).
  std::size_t cracks_in_fit_window = 0;
  std::size_t cracks_before_fit_window = 0;  // at the window's first record
  double first_crack_stress = 0.0, first_crack_strain = 0.0;
  // When the first crack fell inside a window of fractions of the peak: E
  // and nu again over the one before it (window_before_first_crack, below),
  // the elastic values; points 0 otherwise.
  ElasticFit before_first_crack;
  std::size_t cracks_at_ci = 0, cracks_at_cd = 0, cracks_at_peak = 0;
  std::size_t tensile_at_peak = 0, shear_at_peak = 0;
  double max_unbalanced_before_peak = 0.0;
};

inline constexpr double kPeakPassedDrop = 0.01;

// A curve with fewer records than this up to its peak was sampled too
// coarsely for its peak and for the E, nu fit before it (the stress
// between two records is not seen): test.record_strain is too large for
// that test (the default gives some 60 records to a tension peak).
inline constexpr std::size_t kFewestRecordsToPeak = 10;

// Whether nu can be an isotropic elastic material's: -1 < nu < 0.5.
bool is_elastic_poisson_ratio(double nu);

CurveAnalysis analyse_curve(const std::vector<Measurement>& series,
                            const CurveAnalysisOptions& options = {});

// When the first crack falls inside the E, nu window of fractions of the
// peak: a window [from, to] that ends before it, from the same start (from
// 2 % of the peak if that start leaves less than 2 % before the crack).
// {0, 0} when there is none, the window is in stresses (calibration's) or
// no crack falls inside it.
struct PeakFractions {
  double from = 0.0, to = 0.0;
};
PeakFractions window_before_first_crack(const CurveAnalysis& a, const CurveAnalysisOptions& o);

// Least-squares slope and intercept of y against x.
struct LineFit {
  double slope = 0.0, intercept = 0.0, r2 = 0.0;
  std::size_t n = 0;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace rockdem
