// Calibration of the micro-parameters to a rock's laboratory properties,
// automating the paper's four steps (Section 4):
//  1. the coordination number N for sigma_c / sigma_t, with c/t taken equal
//     to sigma_c / sigma_t to start;
//  2. E_eq and kn/ks for E and nu, from the elastic part of a compression
//     test (stopped at half the target strength: the cheapest test that
//     answers it);
//  3. t for sigma_t, from direct tension;
//  4. c for sigma_c (and, when an envelope is given, phi for its slope),
//     from full compression tests.
// Each step searches one or two parameters by secant steps on the logarithm
// of the measured property; the others are held. The simulations are run
// by an Evaluator the caller provides (the command line runs real tests
// and caches them; the tests use a fast model), so the search itself is
// plain, testable code.
#pragma once

#include <functional>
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
  std::vector<double> confining;  // [Pa], for the envelope step
  double tolerance = 0.05;        // relative, on every target
  int max_simulations = 40;
};

struct MicroParams {
  double coordination = 13.0;  // N
  double young_eq = 68e9;      // E_eq [Pa]
  double kn_over_ks = 2.5;
  double tensile_strength = 8e6;  // t [Pa]
  double cohesion = 160e6;        // c [Pa]
  double friction_angle_deg = 25.0;
};

// What a probe measures (the fields it does not measure are left NaN).
struct Measured {
  double young_modulus, poisson_ratio, tensile_strength, compressive_strength;
  double friction_angle_deg, hoek_brown_m;
  static Measured none();
};

enum class Probe { kElastic, kTension, kCompression, kEnvelope };
const char* probe_name(Probe p);

using Evaluator = std::function<Measured(const MicroParams&, Probe)>;

// The closest the search has come: a compression test (E, nu, sigma_c)
// with the tension test (sigma_t) of the same N, E_eq, kn/ks and t (c and
// phi do not change a tension test's brittle failure much), by the largest
// relative error on the four lab targets, the norm convergence asks to be
// within the tolerance.
struct ClosestSimulation {
  int simulation = 0;  // of the compression test; 0: none yet
  double error = 0.0;  // largest |measured / target - 1|
  std::string on;      // which target: "E", "nu", "sigma_t", "sigma_c"
  MicroParams params;
  Measured measured;  // its E, nu, sigma_c and the tension test's sigma_t
};

struct CalibrationStep {
  int simulation;     // running count, from 1
  std::string stage;  // which of the four steps
  Probe probe;
  MicroParams params;
  Measured measured;
  ClosestSimulation closest;  // after this step
};

struct CalibrationResult {
  // Converged: the parameters found. Not: those of the closest simulation
  // (or of the last compression test when no pair was measured yet).
  MicroParams params;
  Measured achieved;  // what those parameters gave
  ClosestSimulation closest;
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
