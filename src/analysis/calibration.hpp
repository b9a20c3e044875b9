// Calibration of the micro-parameters to a rock's laboratory properties
// (the paper's Section 4), as one problem: every point of the search runs
// the tension and the compression test (and the triaxial tests of an
// envelope target) of one parameter set, side by side, and measures every
// target at once; the next point comes from a linear model on log scales,
//   log(property) = a + J log(lever),
// fitted (ridge regression towards the Jacobian the paper's Section 3
// describes: N -> sigma_c/sigma_t, E_eq -> E, kn/ks -> nu, t -> sigma_t,
// c and phi_b -> sigma_c and the envelope) on the points already run, and a
// damped step towards the targets inside a trust region that grows after a
// better point and shrinks after a worse one. The best point so far, by the
// largest error relative to its tolerance, is kept and returned. The
// simulations are run by an Evaluator the caller provides (the command line
// runs real tests and caches them; the tests use a fast model), so the
// search itself is plain, testable code.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace rockdem {

struct CalibrationTargets {
  double young_modulus = 69e9;          // E [Pa]
  double poisson_ratio = 0.26;          // nu
  double tensile_strength = 9.3e6;      // sigma_t [Pa]
  double compressive_strength = 200e6;  // sigma_c [Pa]
  // Optional envelope target at the given confinements: a Mohr-Coulomb
  // friction angle of the peak envelope [deg] or a Hoek-Brown m.
  std::optional<double> friction_angle_deg;
  std::optional<double> hoek_brown_m;
  std::vector<double> confining;     // [Pa], the triaxial tests of the envelope
  double tolerance = 0.05;           // relative, on E, sigma_t and sigma_c
  double poisson_tolerance = 0.10;   // relative, on nu (a noisier measurement)
  double envelope_tolerance = 0.10;  // relative, on m or the friction angle
  int max_simulations = 25;          // lab tests in all (a point: tests_per_point())
  // UCS specimens per point (packings of several seeds): sigma_c, E and nu
  // of a point are their means. One specimen's sigma_c is one of two
  // failure modes 10-30 % apart (docs/resolution.md).
  int compression_specimens = 1;
  // > 0: the highest nu the model can give where nu is read beside a
  // rock's sigma_c/sigma_t (the bonds' elastic nu tends to 0.25 as kn/ks
  // grows, while sigma_c/sigma_t falls: docs/elasticity.md). A target
  // whose tolerance band lies wholly above it is a secondary one: aimed at
  // this value with twice its tolerance, so that E and the strengths decide
  // the step and the best point, and as a band, not a value: the step leaves
  // nu free inside most of it; convergence still asks for the target.
  double poisson_limit = 0.0;
  // The highest N the search may set: the N of the paper's largest
  // interaction range on the specimen (Section 2.2: gamma_int <= 1 +
  // Rmin/Rmax, 1.5 for Rmax/Rmin = 2; beyond it spheres fit between bonded
  // pairs). `rockdem calibrate` measures it on the run's packing.
  double max_coordination = 16.0;

  // (A band whose edge is the limit reaches it: 0.20 (1 - 0.1) is
  // 0.18000000000000002 in doubles, not above 0.18.)
  bool poisson_out_of_reach() const {
    return poisson_limit > 0 &&
           poisson_ratio * (1.0 - poisson_tolerance) > poisson_limit * (1.0 + 1e-12);
  }
  double aimed_poisson_ratio() const {
    return poisson_out_of_reach() ? poisson_limit : poisson_ratio;
  }
  double aimed_poisson_tolerance() const {
    return poisson_out_of_reach() ? 2.0 * poisson_tolerance : poisson_tolerance;
  }

  bool has_envelope() const { return (friction_angle_deg || hoek_brown_m) && !confining.empty(); }
  int tests_per_point() const {
    return 1 + compression_specimens + (has_envelope() ? static_cast<int>(confining.size()) : 0);
  }
};

struct MicroParams {
  double coordination = 13.0;  // N
  double young_eq = 68e9;      // E_eq [Pa]
  double kn_over_ks = 2.5;
  double tensile_strength = 8e6;  // t [Pa]
  double cohesion = 160e6;        // c [Pa]
  double friction_angle_deg = 25.0;

  bool operator==(const MicroParams&) const = default;
};

// What a point measures (the fields it does not measure are left NaN): E
// and nu of the compression test (nu below crack initiation), sigma_t of
// the tension test, sigma_c, and the envelope when asked for.
struct Measured {
  double young_modulus, poisson_ratio, tensile_strength, compressive_strength;
  double friction_angle_deg, hoek_brown_m;
  // Where nu was read, for the report: fractions of the target sigma_c
  // (NaN: not said), whether that window ends at the first crack, and the
  // cracks inside it (on several specimens: the narrowest window's).
  double poisson_from = std::numeric_limits<double>::quiet_NaN();
  double poisson_to = std::numeric_limits<double>::quiet_NaN();
  bool poisson_before_first_crack = false;
  std::size_t poisson_window_cracks = 0;
  bool young_over_poisson_window = false;  // E read over the same window (else 10-50 %)
  static Measured none();
};

// Runs the tests of one point; with `envelope`, the triaxial tests too.
using Evaluator = std::function<Measured(const MicroParams&, bool envelope)>;

// How far a point is from the targets: the largest |measured/target - 1|
// divided by that target's tolerance (converged: <= 1), and on which; with
// `aimed`, against the nu aimed at rather than the target (the norm the best
// point is chosen by).
struct TargetError {
  double scaled = 0.0;    // largest error / tolerance
  double relative = 0.0;  // that target's |measured/target - 1|
  std::string on;         // "E", "nu", "sigma_t", "sigma_c", "m" or "phi"
};
TargetError target_error(const CalibrationTargets& t, const Measured& m, bool aimed = false);

struct CalibrationStep {
  int point;        // from 1
  int simulations;  // lab tests run so far, this point's included
  MicroParams params;
  Measured measured;
  TargetError error;
  int best_point;  // the best so far, after this one
  TargetError best_error;
  TargetError best_aimed_error;  // the best's error by the norm it is chosen on (nu aimed)
  std::string why;               // how these parameters were chosen
};

struct CalibrationResult {
  // Always those of the best point (converged or not); error is against the
  // targets themselves.
  MicroParams params;
  Measured achieved;
  int best_point = 0;  // 0: no point could be run
  TargetError error;
  // The best point's error by the norm it was chosen on: against the nu aimed
  // at (the same as `error` unless the nu target is out of reach).
  TargetError aimed_error;
  std::vector<CalibrationStep> history;
  bool converged = false;
  int simulations = 0;
  std::vector<std::string> notes;  // what could not be reached, and why
};

// The paper's first step: N from sigma_c/sigma_t (its two rocks, N = 13 for
// a ratio of 20 and N = 10 for 10, on a line), c/t = sigma_c/sigma_t, and
// first guesses for the rest.
MicroParams initial_guess(const CalibrationTargets& t);

CalibrationResult calibrate(const CalibrationTargets& targets, const MicroParams& start,
                            const Evaluator& evaluate,
                            const std::function<void(const CalibrationStep&)>& progress = {});

}  // namespace rockdem
