// The subcommands of the rockdem command line, one file each.
#pragma once

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "analysis/curve_analysis.hpp"
#include "core/error.hpp"

namespace rockdem::app {

// The values of a comma-separated option ("--counts 2500,5000"), each item
// whole a T (no sign for an unsigned T), at least one; else an Error that
// names the option and the item.
template <class T>
std::vector<T> comma_separated(const std::string& s, const char* what) {
  std::vector<T> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    std::istringstream v(item);
    T x{};
    const bool sign_ok = std::is_signed_v<T> || item.find('-') == std::string::npos;
    if (!sign_ok || !(v >> x) || !v.eof())
      throw Error(fmt::format("--{} '{}': '{}' is not a {}", what, s, item,
                              !std::is_integral_v<T>  ? "number"
                              : std::is_unsigned_v<T> ? "whole number >= 0"
                                                      : "whole number"));
    out.push_back(x);
  }
  if (out.empty()) throw Error(fmt::format("--{}: give at least one value", what));
  return out;
}

// Each item of an option once: a repeated one would run the same thing
// twice, the second run removing the first's directory. `key` is what makes
// two items the same (a value, or the run name it gives).
template <class T, class Key>
void require_distinct(const std::vector<T>& items, const std::string& s, const char* what,
                      Key key) {
  for (std::size_t i = 0; i < items.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (key(items[i]) == key(items[j]))
        throw Error(fmt::format("--{} '{}': {} is given twice", what, s, key(items[i])));
}
template <class T>
void require_distinct(const std::vector<T>& items, const std::string& s, const char* what) {
  require_distinct(items, s, what, [](const T& x) { return x; });
}
inline std::string seed_name(std::uint64_t seed) {
  return fmt::format("seed {}", seed);
}

// The lab tests of a --tests list ("tension,ucs"): each a known test, once,
// at least one, all checked before the first runs.
inline std::vector<std::string> test_list(const std::string& s) {
  std::vector<std::string> tests;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');) {
    if (t != "tension" && t != "ucs" && t != "triaxial")
      throw Error(fmt::format("--tests: '{}' is not tension, ucs or triaxial", t));
    tests.push_back(t);
  }
  if (tests.empty()) throw Error("--tests: give at least one of tension, ucs, triaxial");
  require_distinct(tests, s, "tests");
  return tests;
}

// The same, every value > 0.
template <class T>
std::vector<T> positive_comma_separated(const std::string& s, const char* what) {
  std::vector<T> out = comma_separated<T>(s, what);
  for (const T& x : out)
    if (!(x > T{})) throw Error(fmt::format("--{} '{}': {} is not a positive number", what, s, x));
  return out;
}

// What `rockdem run` is asked (and what other commands ask it).
struct RunArgs {
  std::string config;
  std::vector<std::string> set;
  std::string out;
  std::string tests;   // "tension,ucs": several tests, one subdirectory each
  std::string resume;  // a results directory to continue from its checkpoint
  bool force = false;
  bool quiet = false;
  bool plot = false;    // figures even with output.plots = false
  bool figures = true;  // false: report.html only (a calibration's simulations)
  // One line for the finished test instead of its lab report (a
  // calibration's simulations: calibrate prints E and nu as it reads them,
  // over its own window, not the run's).
  bool brief = false;
  int threads = -1;
  // When set, E and nu are fitted over this stress range [Pa] instead of
  // the ISRM fractions of the peak (calibration's elastic tests).
  double fit_stress_from = 0.0, fit_stress_to = 0.0;
  // And the initial (crack-free) nu up to this stress [Pa] from fit_stress_from.
  double initial_stress_to = 0.0;
  // Then read it before the first crack when that falls inside
  // (CurveAnalysisOptions::initial_before_first_crack).
  bool initial_before_first_crack = false;
  // The strength those stresses were set from: a weaker test scales them
  // to its own peak (CurveAnalysisOptions::fit_strength).
  double fit_strength = 0.0;
  // One test of run --tests: its checkpoint is kept when it finishes (the
  // same command again reuses it) until the lab report is written, and an
  // interruption says to give the same command again.
  bool one_of_tests = false;
};

struct RunOutcome {
  std::string test;
  CurveAnalysis analysis;
  std::string dir;
  bool interrupted = false;
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;
  double coordination = 0.0, gamma = 1.0;
  double interior_coordination = 0.0;  // N deeper than 2 (Rmax + Rmin) in (lab/specimen.hpp)
  std::size_t particles = 0;
  double confining_stress = 0.0;  // sigma3 of a triaxial test [Pa]
  double rmin = 0.0, rmax = 0.0;  // the specimen's radii [m]
  std::string fit_window;         // where E and nu were read, e.g. "10-50 % of the peak"
};

// Beside a value on a command's line, what the curve analysis judged of it:
// a peak the stress had not fallen from (a lower bound of the strength), a
// nu outside (-1, 0.5) (cracking in the fit window).
inline const char* not_a_peak_note(bool peak_passed) {
  return peak_passed ? "" : " (not a peak: still rising, a lower bound)";
}
inline const char* not_elastic_note(bool elastic) {
  return elastic ? "" : " (not elastic)";
}

// Why a nu outside (-1, 0.5) is not the rock's elastic one, as the record
// shows it: bonds broke inside the fit window or before it (a weak bond
// law), or none did (then it is the fit's, not cracking's).
inline std::string not_elastic_cause(const CurveAnalysis& an) {
  if (an.cracks_in_fit_window > 0) return "cracking in the fit window";
  if (an.cracks_before_fit_window > 0)
    return fmt::format("cracking before the fit window ({} cracks)", an.cracks_before_fit_window);
  return "outside (-1, 0.5) though no bond broke before or in the fit window";
}

// The line of E and nu over the window before the first crack
// (CurveAnalysis::before_first_crack), for a run's lines and its lab report.
inline std::string before_first_crack_line(const ElasticFit& e) {
  return fmt::format(
      "E {:.2f} GPa, nu {:.3f} before the first crack (fit {:.0f}-{:.0f} % of the peak{})",
      e.young_modulus / 1e9, e.poisson_ratio, 100 * e.from, 100 * e.to,
      std::isfinite(e.gauge_young_modulus)
          ? fmt::format("; the gauge's E {:.2f} GPa, nu {:.3f}", e.gauge_young_modulus / 1e9,
                        e.gauge_poisson_ratio)
          : std::string());
}

// A calibration, --tests or an envelope runs many tests in one process:
// each kind of warning (its text, numbers aside) is printed once, and the
// summary.json of every test keeps its own. True the first time.
bool first_of_its_kind(const std::string& warning);

// One test from a config (with overrides) into results directory out.
RunOutcome run_one(const RunArgs& a, const std::vector<std::string>& set, std::string out);

// The values of the run in dir (its config.toml) that differ from `config`
// with `set`, as "section.key: was -> now", leaving out what a resumed run
// may change (output, analysis, threads); empty: the same simulation.
std::vector<std::string> config_changes(const std::string& dir, const std::string& config,
                                        const std::vector<std::string>& set);

// The whole command line, as `rockdem ARGS...` runs it (the executable's
// main and the Python module's rockdem.cli): returns the exit code.
int run_command_line(int argc, const char* const* argv);

// Where a subcommand's callback leaves its exit code.
int& command_exit_code();

// For the executable: an exception that no catch reaches, one leaving an
// OpenMP parallel region (std::bad_alloc in a loop over the particles),
// ends the process as a refused command does, said on stderr with exit
// code 2, instead of the default abort ("terminate called after throwing an
// instance of ...", a core dump, exit 134).
void end_uncaught_exceptions_as_errors();

// What both executables (app/main.cpp, mpi/mpi_main.cpp) do first, before
// any thread starts: under ulimit -v one heap for all threads
// (share_one_heap_under_address_space_limit), and uncaught exceptions
// ended as errors.
void set_up_process();

// What running out of memory says: the memory this process may take
// (the machine's, ulimit -v's or the cgroup's) and what to do.
std::string out_of_memory_message();

// The exit codes of every command (README, "Exit codes"): 0 done; 2 refused
// or failed (a wrong argument, config or file, a run that failed), said on
// stderr; 3 interrupted, with a checkpoint to continue from; 4 calibrate's
// targets not met within its budget (its best point is returned).
inline constexpr int kErrorExit = 2, kInterruptedExit = 3, kNotCalibratedExit = 4;

// Each adds its subcommand to the parser; the callback runs it.
void add_demo_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_pack_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_envelope_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_study_command(CLI::App& app);
void add_cache_command(CLI::App& app);

// Runs scripts/rockdem_plot.py on a results directory: the figures (with
// `figures`) and report.html. Returns the script's exit code:
// kFiguresNotAllDrawn when report.html is written but some figures could
// not be drawn (out of memory, or the figures' own failure; it says why).
// memory_left: what the process's memory cgroup has left
// (cgroup_memory_left_bytes; negative: no limit); the figures are not
// drawn where it is less than they need.
inline constexpr int kFiguresNotAllDrawn = 3;
int plot_results(const std::string& dir, bool figures, double memory_left);
int plot_results(const std::string& dir, bool figures);
// The end of every command that writes results: the figures (with
// `figures`) and report.html; a failure is a warning, since the results are
// written already. Returns whether the page was made.
bool present_results(const std::string& dir, bool figures);

}  // namespace rockdem::app
