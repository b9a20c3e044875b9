// `rockdem calibrate TARGETS.toml`: micro-parameters for a rock's laboratory
// properties (analysis/calibration.hpp). Each point of the search is a
// tension and a UCS test (and the triaxial tests of an envelope target) of
// the base config with the trial parameters, run side by side on the job
// farm and kept in the output directory, so that an interrupted search
// resumes where it stopped.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "analysis/calibration.hpp"
#include "analysis/envelope_fits.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/job_farm.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/units.hpp"
#include "engine/bonding.hpp"
#include "geometry/packing.hpp"
#include "io/build_identity.hpp"
#include "io/config.hpp"
#include "io/job_config.hpp"
#include "io/json.hpp"
#include "io/packing_cache.hpp"
#include "io/results.hpp"
#include "lab/specimen.hpp"
#include "lab/triaxial_test.hpp"

namespace rockdem::app {

namespace fs = std::filesystem;

namespace {

// What an interrupted search says.
std::string how_the_search_continues() {
  return how_it_continues("calibrate", "", "the simulations finished are reused");
}

// Below this sphere count the granite's UCS moves by more than 10 % when the
// resolution doubles (docs/resolution.md); from it up the change is smaller
// (10 000 against 40 000: +10.9 %).
constexpr std::size_t kResolvedSpheres = 10000;

// The highest nu the elastic part of a UCS test gives read from the
// platens (calibrate.strain = "platens"): on rockdem's 4 000-sphere
// specimens nu (10-25 % of sigma_c) rises with kn/ks from 0.13 at 2.5 to
// 0.15 at 3.5 and reached 0.16-0.17 from 4.4 to 6.4 in two searches (N
// 10-16), below the bonded-sphere estimate (1 - ks/kn)/(4 + ks/kn), while
// sigma_c keeps falling as (kn/ks)^-0.8 (a crack-free scan at N 13: 0.166
// at kn/ks 5, 0.190 at 10). Read before the first crack (2026-12-21,
// 4 000 spheres, the benchmark's rocks with strain = "platens") the best
// points have 0.155-0.160 for the sandstone (sigma_c/sigma_t 10), 0.127 for
// the granite (21.5), which with 0.17 (aimed at 0.136-0.204) never entered
// the band and ran its 25 simulations; 0.15 (0.12-0.18) holds both.
constexpr double kElasticPoissonLimit = 0.15;
// The same with the axial strain of the gauge on the middle half
// (calibrate.strain = "gauge"), which the platen contacts do not soften:
// at N 13 on 4 000 spheres (10-25 % of 40 MPa, no crack inside) 0.150 at
// kn/ks 2.5, 0.177 at 3.5, 0.198 at 5, 0.212 at 7, 0.224 at 10, 0.233 at
// 15 (the platens': 0.122 ... 0.198); but sigma_c/sigma_t falls with kn/ks
// and N is held below its ceiling, so the higher a rock's sigma_c/sigma_t
// the lower its nu: read before the first crack, the best points of the
// calibration benchmark (docs/calibration_benchmark.md, 2026-12-21) have
// 0.180-0.182 at sigma_c/sigma_t 10, 0.162-0.181 at 12, 0.174-0.178 at
// 14.3, 0.150-0.158 at 18.7, 0.158-0.159 at 21.5 (the limestone's search of
// 2026-12-17 had 0.198 at kn/ks 5.0 with sigma_c/sigma_t 9.3). Aimed at
// with twice its tolerance (0.144-0.216), 0.18 holds them all; 0.20 did
// not (0.16-0.24), and the granite and basalt searches ran their budgets.
// (With E read before the first crack too, 2026-12-22: 0.153-0.191.)
constexpr double kGaugePoissonLimit = 0.18;
// A poisson_fit_to up to this reads E and nu as elastic properties, both
// over nu's window, which on each UCS specimen ends before its first crack
// when that falls inside it (the first cracks of the calibration
// benchmark's 81 specimens came at 0.08-0.33 of their peak; over the whole
// 10-25 % the granite's best point read nu 5 % above the crack-free value,
// with 435 cracks in it). E over 10-50 % of sigma_c held a quarter of the
// bonds broken (the marble's best point, 2026-12-22: 6 892 cracks, E 49.4
// GPa against 58.6 before the first crack and 58.9 in tension), and how
// many broke there depends on the resolution: with the same parameters E
// over 10-50 % moves by -1.6 to +20 % from 4 000 to 10 000 spheres, before
// the first crack by -3.3 to +2.2 % (docs/calibration_benchmark.md,
// 2026-12-22). Above it, E is read over 10-50 % and nu as a lab's tangent,
// first cracks included.
constexpr double kElasticPoissonFitTo = 0.3;
// Otherwise E over the ISRM range, 10 % to this fraction of the target sigma_c.
constexpr double kModulusFitTo = 0.5;
// Whether E and nu are so read (before the first crack) for this poisson_fit_to.
bool reads_elastic(double poisson_fit_to) {
  return poisson_fit_to <= kElasticPoissonFitTo;
}

struct CalibrateArgs {
  std::string targets;
  std::vector<std::string> set;
  std::string out;
  int threads = 0;
  bool without_envelope = false;
  std::size_t check_spheres = 0;
  std::string check_seeds;  // comma separated; empty: the base config's seed
};

// The check's values over its specimens: the mean of each, and the
// standard deviation (NaN for one specimen).
struct CheckResult {
  std::size_t spheres = 0;           // 0: no check
  std::vector<std::uint64_t> seeds;  // of the specimens checked
  std::vector<Measured> by_seed;
  Measured mean = Measured::none(), sd = Measured::none();
};

void summarise(CheckResult& c) {
  const auto n = static_cast<double>(c.by_seed.size());
  for (double Measured::*f :
       {&Measured::young_modulus, &Measured::poisson_ratio, &Measured::tensile_strength,
        &Measured::compressive_strength, &Measured::friction_angle_deg, &Measured::hoek_brown_m}) {
    double sum = 0.0;
    for (const Measured& m : c.by_seed) sum += m.*f;
    const double mean = sum / n;
    double sq = 0.0;
    for (const Measured& m : c.by_seed) sq += (m.*f - mean) * (m.*f - mean);
    c.mean.*f = mean;
    c.sd.*f = n > 1 ? std::sqrt(sq / (n - 1)) : std::numeric_limits<double>::quiet_NaN();
  }
}

std::vector<std::string> overrides(const MicroParams& p) {
  return {fmt::format("specimen.coordination={:.6g}", p.coordination),
          fmt::format("material.young_eq={:.6g}", p.young_eq),
          fmt::format("material.kn_over_ks={:.6g}", p.kn_over_ks),
          fmt::format("material.tensile_strength={:.6g}", p.tensile_strength),
          fmt::format("material.cohesion={:.6g}", p.cohesion),
          fmt::format("material.friction_angle_deg={:.6g}", p.friction_angle_deg)};
}

// Runs (or reuses) one probe of the search.
class Simulations {
 public:
  // compression_seeds: the packing seeds of each point's UCS specimens, the
  // base config's own first.
  Simulations(std::string base, std::vector<std::string> set, std::string out,
              const CalibrationTargets& t, double poisson_fit_to, bool gauge, int threads,
              std::vector<std::uint64_t> compression_seeds)
      : base_(std::move(base)),
        set_(std::move(set)),
        out_(std::move(out)),
        t_(t),
        poisson_fit_to_(poisson_fit_to),
        gauge_(gauge),
        threads_(threads),
        compression_seeds_(std::move(compression_seeds)) {
    // What the kept results were read with: the targets, and how E and nu
    // are read from them (result.txt keeps the values, not the rule; a
    // search made before weak points read their own sigma_c is not reused).
    const std::string targets = fmt::format(
        "{:.17g} {:.17g} {:.17g} {:.17g} nu-to {:.17g} windows-on-the-weaker-peak{}{}\n",
        t.young_modulus, t.poisson_ratio, t.tensile_strength, t.compressive_strength,
        poisson_fit_to, gauge ? " strain-of-the-gauge" : "",
        elastic() ? " E-and-nu-before-the-first-crack" : "");
    const std::string file = (fs::path(out_) / "targets.txt").string();
    const std::string before = read_text_if_any(file);
    stale_ = !before.empty() && before != targets;
    if (stale_)
      fmt::print(
          "the targets (or how E and nu are read) have changed since {} was made: no run is "
          "reused\n",
          out_);
    write_file_atomically(file, targets);
  }

  // One point: the tension and the compression test (and the triaxial
  // tests of an envelope target) of these parameters, side by side.
  Measured operator()(const MicroParams& p, bool envelope) {
    ++count_;
    return measure(p, envelope, (fs::path(out_) / fmt::format("point-{:02d}", count_)).string(), {},
                   true);
  }

  // The same tests with more --set values (a check on another specimen),
  // in directories DIR-tension, DIR-ucs (with every_specimen, DIR-ucs-seed-S
  // for the point's other compression specimens), DIR-triaxial-*.
  Measured measure(const MicroParams& p, bool envelope, const std::string& dir,
                   const std::vector<std::string>& more, bool every_specimen) {
    std::vector<std::string> set = set_;
    for (const auto& s : more) set.push_back(s);
    for (const auto& s : overrides(p)) set.push_back(s);
    const double sc = t_.compressive_strength;
    RunArgs a;
    a.config = base_;
    a.force = true;
    a.quiet = true;
    a.figures = false;  // each simulation gets its report.html; figures: rockdem plot DIR
    a.brief = true;     // the point's line says what calibrate read
    a.threads = threads_;
    std::vector<RunJob> jobs;
    jobs.push_back({a, set, dir + "-tension"});
    jobs.back().set.push_back("test.type=tension");
    a.fit_stress_from = 0.1 * sc;  // E over the ISRM range of the target strength ...
    a.fit_stress_to = kModulusFitTo * sc;
    // ... unless E and nu are both read below crack initiation (about a
    // third of the peak, the paper's Section 4.1) and before the first
    // crack (the default), so that E_eq and kn/ks are calibrated on
    // elasticity.
    a.initial_stress_to = poisson_fit_to_ * sc;
    a.initial_before_first_crack = elastic();
    a.fit_strength = sc;  // a point weaker than the target reads them on its own peak
    jobs.push_back({a, set, dir + "-ucs"});
    jobs.back().set.push_back("test.type=ucs");
    for (std::size_t k = 1; every_specimen && k < compression_seeds_.size(); ++k) {
      jobs.push_back({a, set, dir + fmt::format("-ucs-seed-{}", compression_seeds_[k])});
      jobs.back().set.push_back("test.type=ucs");
      jobs.back().set.push_back(fmt::format("specimen.seed={}", compression_seeds_[k]));
    }
    const std::size_t first_triaxial = jobs.size();
    if (envelope)
      for (double s3 : t_.confining) {
        jobs.push_back({a, set, dir + fmt::format("-triaxial-{:g}MPa", s3 / kMPa)});
        jobs.back().set.push_back("test.type=triaxial");
        // Six digits where they are exact (the key of the runs a rerun reuses
        // has always been written so), all of them where not.
        const std::string short_s3 = fmt::format("{:.6g}", s3);
        jobs.back().set.push_back("test.confining_stress=" + (std::stod(short_s3) == s3
                                                                  ? short_s3
                                                                  : fmt::format("{:.17g}", s3)));
      }
    const std::vector<RunOutcome> runs = run_all(jobs);
    Measured m = Measured::none();
    m.young_over_poisson_window = elastic();
    m.tensile_strength = runs[0].analysis.peak_stress;
    // E, nu and sigma_c: the means over the UCS specimens.
    m.young_modulus = m.poisson_ratio = m.compressive_strength = 0.0;
    for (std::size_t k = 1; k < first_triaxial; ++k) {
      const CurveAnalysis& ucs = runs[k].analysis;
      const double e = elastic()
                           ? (gauge_ ? ucs.initial_gauge_young_modulus : ucs.initial_young_modulus)
                           : (gauge_ ? ucs.gauge_young_modulus : ucs.young_modulus);
      const double nu = gauge_ ? ucs.initial_gauge_poisson_ratio : ucs.initial_poisson_ratio;
      if (gauge_ && !(std::isfinite(e) && std::isfinite(nu)))
        throw Error(fmt::format(
            "{}: no gauge reading (E {:.4g}, nu {:.4g}) for calibrate.strain = \"gauge\"; "
            "strain = \"platens\" reads E and nu from the platens",
            jobs[k].dir, e, nu));
      if (!(std::isfinite(e) && std::isfinite(nu)))
        throw Error(fmt::format(
            "{}: no elastic reading (E {:.4g}, nu {:.4g}): fewer than two records in the "
            "window of nu; a smaller test.record_strain records more",
            jobs[k].dir, e, nu));
      const auto n = static_cast<double>(first_triaxial - 1);
      m.young_modulus += e / n;
      m.poisson_ratio += nu / n;
      m.compressive_strength += ucs.peak_stress / n;
      if (ucs.initial_stress_to > 0.0 && !(ucs.initial_stress_to / sc >= m.poisson_to)) {
        m.poisson_from = ucs.initial_stress_from / sc;
        m.poisson_to = ucs.initial_stress_to / sc;
        m.poisson_before_first_crack = ucs.initial_stress_to == ucs.first_crack_stress;
        m.poisson_window_cracks = ucs.cracks_in_initial_window;
      }
    }
    if (envelope) {
      std::vector<StrengthPoint> pts{{0.0, m.compressive_strength}};
      for (std::size_t k = 0; k < t_.confining.size(); ++k)
        pts.push_back(
            {t_.confining[k], t_.confining[k] + runs[first_triaxial + k].analysis.peak_stress});
      // An envelope that is none (peaks that rise less than sigma3)
      // measures nothing: NaN, which the search counts as a target missed.
      m.friction_angle_deg = rad_to_deg(fit_mohr_coulomb(pts).friction_angle);
      const HoekBrown hb = fit_hoek_brown(pts);
      m.hoek_brown_m =
          envelope_problem(hb).empty() ? hb.m : std::numeric_limits<double>::quiet_NaN();
    }
    return m;
  }

  int runs() const { return runs_; }
  int reused() const { return reused_; }

 private:
  // What a simulation's overrides.txt holds: its --set list, a line each.
  static std::string overrides_key(const std::vector<std::string>& set) {
    std::string key;
    for (const auto& s : set) key += s + "\n";
    return key;
  }

  // Several at once: those finished before are read back, the rest run on
  // the job farm (one at a time unless there are several).
  std::vector<RunOutcome> run_all(const std::vector<RunJob>& jobs) {
    std::vector<RunOutcome> out(jobs.size());
    std::vector<RunJob> todo;
    std::vector<std::size_t> which;
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      if (reuse(jobs[k], out[k])) {
        ++reused_;
        continue;
      }
      if (!other_build_.empty() && !said_other_build_) {  // once: every such one runs again
        said_other_build_ = true;
        fmt::print(stderr,
                   "rockdem: {} holds simulations of this search made by another build of rockdem "
                   "({}, this is rockdem {}): they are run again, as a change of the code "
                   "changes what a config gives\n",
                   out_, other_build_, build_identity());
      }
      // An interrupted run leaves nothing that looks finished.
      fs::remove(fs::path(jobs[k].dir) / "overrides.txt");
      fs::remove(fs::path(jobs[k].dir) / "result.txt");
      todo.push_back(jobs[k]);
      continue_from_checkpoint(todo.back());  // one stopped part-way, from its checkpoint
      which.push_back(k);
    }
    std::string failed;
    bool interrupted = false;
    FarmPlan plan;
    plan.concurrent = static_cast<int>(todo.size());  // as many as the cores allow
    run_on_farm(todo, plan, [&](std::size_t i, const RunOutcome& o, const std::string& error) {
      if (!error.empty()) {
        if (failed.empty()) failed = todo[i].dir + ": " + error;
        return;
      }
      if (o.interrupted) {  // its checkpoint is in its directory; no result yet
        interrupted = true;
        return;
      }
      out[which[i]] = o;
      ++runs_;
      write_file_atomically((fs::path(todo[i].dir) / "overrides.txt").string(),
                            overrides_key(todo[i].set));
      write_file_atomically(
          (fs::path(todo[i].dir) / "result.txt").string(),
          fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} "
                      "{:.17g} {:.17g}\n",
                      o.analysis.peak_stress, o.analysis.young_modulus, o.analysis.poisson_ratio,
                      o.analysis.initial_poisson_ratio, o.analysis.gauge_young_modulus,
                      o.analysis.initial_gauge_poisson_ratio, o.analysis.initial_stress_from,
                      o.analysis.initial_stress_to, o.analysis.first_crack_stress,
                      o.analysis.cracks_in_initial_window, o.analysis.initial_young_modulus,
                      o.analysis.initial_gauge_young_modulus));
    });
    if (interrupted) throw Interrupted("interrupted: " + how_the_search_continues());
    if (!failed.empty()) throw Error(failed);
    return out;
  }

  // A finished simulation of the search's directory with the same
  // overrides and the same resolved config (the base may have been edited)
  // is read back, not rerun; targets.txt keeps the targets it was made for
  // (they set the range E and nu are read over).
  bool reuse(const RunJob& job, RunOutcome& o) {
    if (stale_) return false;
    const std::string key = overrides_key(job.set);
    Config c = Config::load(job.args.config, job.set);
    read_job_config(c);
    c.reject_unknown();
    // (config.toml's comments name the thread count, which changes no result.)
    const std::string config = c.resolved_toml();
    for (const auto& entry : fs::directory_iterator(out_)) {
      const fs::path& d = entry.path();
      if (!entry.is_directory() || read_text_if_any((d / "overrides.txt").string()) != key)
        continue;
      if (!ran_config_in(d.string(), config)) {
        const std::string ran = read_text_if_any((d / "config.toml").string());
        if (ran_same_config(ran, config)) {  // said by run_all
          const std::string by = made_by(ran);
          other_build_ = by.empty() ? "one that did not record its sources" : "rockdem " + by;
        }
        continue;
      }
      // (A result of an older build, without the initial nu, is run again;
      // without the gauge's E and nu, again when the gauge is read; without
      // the E before the first crack, again when that is read.)
      const std::vector<double> v = numbers_in(read_text_if_any((d / "result.txt").string()));
      if (v.size() < 4 || (gauge_ && v.size() < 6) || (elastic() && v.size() < 12)) continue;
      CurveAnalysis& r = o.analysis;
      r.peak_stress = v[0];
      r.young_modulus = v[1];
      r.poisson_ratio = v[2];
      r.initial_poisson_ratio = v[3];
      if (v.size() >= 6) {
        r.gauge_young_modulus = v[4];
        r.initial_gauge_poisson_ratio = v[5];
      }
      if (v.size() >= 10) {  // where nu was read (for the report)
        r.initial_stress_from = v[6];
        r.initial_stress_to = v[7];
        r.first_crack_stress = v[8];
        r.cracks_in_initial_window = static_cast<std::size_t>(v[9]);
      }
      if (v.size() >= 12) {
        r.initial_young_modulus = v[10];
        r.initial_gauge_young_modulus = v[11];
      }
      return true;
    }
    return false;
  }

  std::string base_;
  std::vector<std::string> set_;
  std::string out_;
  const CalibrationTargets& t_;
  double poisson_fit_to_;
  // E and nu are read as elastic properties (over nu's window, before the
  // first crack)
  bool elastic() const { return reads_elastic(poisson_fit_to_); }
  bool gauge_;  // E and nu from the gauge's axial strain, not the platens'
  int threads_;
  std::vector<std::uint64_t> compression_seeds_;
  int count_ = 0, runs_ = 0, reused_ = 0;
  bool stale_ = false;
  std::string other_build_;  // of a simulation found that another build made, if any
  bool said_other_build_ = false;
};

std::string describe(const MicroParams& p) {
  return fmt::format(
      "N {:.2f}, E_eq {:.1f} GPa, kn/ks {:.2f}, t {:.2f} MPa, c {:.1f} MPa, phi {:.1f}",
      p.coordination, p.young_eq / kGPa, p.kn_over_ks, p.tensile_strength / kMPa, p.cohesion / kMPa,
      p.friction_angle_deg);
}

// The elastic nu of the specimen's bonds under a uniform strain at the base
// kn/ks, and the kn/ks the target's nu needs by the isotropic formula
// (engine/affine_elasticity.hpp), or that no kn/ks gives it.
std::string affine_poisson_line(const AffineElasticity& e, double kn_over_ks, double target_nu) {
  const double needed = kn_over_ks_for_affine_poisson_ratio(target_nu, e.beta);
  const std::string need =
      std::isfinite(needed)
          ? fmt::format("nu {:.3g} needs kn/ks {:.3g}", target_nu, needed)
          : fmt::format("nu {:.3g} needs ks = 0 (nu tends to 0.25 as kn/ks grows)", target_nu);
  return fmt::format(
      "nu of the bonds under a uniform strain at N's ceiling, the gauge's elastic nu on a dense "
      "packing (docs/elasticity.md): {:.3f} at kn/ks {:g}; {}",
      e.poisson_ratio, kn_over_ks, need);
}

// What a point measured, each with its difference to the target.
std::string measured(const Measured& m, const CalibrationTargets& t) {
  std::string s;
  auto add = [&](const char* name, double v, double target, double scale, const char* unit) {
    if (!std::isfinite(v)) return;
    s += fmt::format("{}{} {:.4g}{}", s.empty() ? "" : ", ", name, v / scale, unit);
    if (target > 0) s += fmt::format(" ({:+.1f} %)", 100 * (v / target - 1));
  };
  add("E", m.young_modulus, t.young_modulus, kGPa, " GPa");
  add("nu", m.poisson_ratio, t.poisson_ratio, 1.0, "");
  if (std::isfinite(m.poisson_ratio) && std::isfinite(m.poisson_to))
    s += fmt::format(
        " [{} over {:.0f}-{:.0f} % of sigma_c{}]", m.young_over_poisson_window ? "E and nu" : "nu",
        100 * m.poisson_from, 100 * m.poisson_to,
        m.poisson_before_first_crack  ? ", before the first crack"
        : m.poisson_window_cracks > 0 ? fmt::format(", {} cracks in it", m.poisson_window_cracks)
                                      : "");
  add("sigma_t", m.tensile_strength, t.tensile_strength, kMPa, " MPa");
  add("sigma_c", m.compressive_strength, t.compressive_strength, kMPa, " MPa");
  if (t.has_envelope()) {
    add("envelope phi", m.friction_angle_deg, t.friction_angle_deg.value_or(0), 1.0, " deg");
    add("HB m", m.hoek_brown_m, t.hoek_brown_m.value_or(0), 1.0, "");
  }
  return s;
}

// What report.html and calibration.png read: the targets, the outcome and
// the achieved values.
void write_calibration_json(const std::string& path, const CalibrationTargets& t,
                            const CalibrationResult& r, const std::string& config_name,
                            const std::string& specimen, const std::string& strain,
                            const std::vector<std::string>& warnings, const CheckResult& check) {
  JsonWriter w;
  w.begin_object().field("rockdem_version", ROCKDEM_VERSION);
  w.field("rockdem_build", build_identity());
  w.field("specimen", specimen);
  w.field("strain", strain);  // where E and nu were read: "gauge" or "platens"
  w.field("poisson_limit", t.poisson_limit);
  w.field("max_coordination", t.max_coordination);
  w.field("compression_specimens", t.compression_specimens);
  w.key("warnings").begin_array();
  for (const auto& x : warnings) w.value(x);
  w.end_array();
  w.field("converged", r.converged).field("simulations", r.simulations);
  w.field("points", static_cast<int>(r.history.size()));
  // The parameters written are always those of this point.
  w.field("best_point", r.best_point);
  w.field("best_error", r.error.relative).field("best_error_on", r.error.on);
  w.field("best_error_in_tolerances", r.error.scaled);
  // The norm the best point was chosen on (nu aimed at its limit when out of reach).
  w.field("best_aimed_error", r.aimed_error.relative)
      .field("best_aimed_error_on", r.aimed_error.on);
  w.field("best_aimed_error_in_tolerances", r.aimed_error.scaled);
  w.field("tolerance", t.tolerance).field("poisson_tolerance", t.poisson_tolerance);
  w.field("envelope_tolerance", t.envelope_tolerance).field("config", config_name);
  auto object = [&](const Measured& m) {
    w.begin_object();
    w.field("young_modulus", m.young_modulus).field("poisson_ratio", m.poisson_ratio);
    w.field("tensile_strength", m.tensile_strength);
    w.field("compressive_strength", m.compressive_strength);
    w.field("friction_angle_deg", m.friction_angle_deg).field("hoek_brown_m", m.hoek_brown_m);
    w.end_object();
  };
  auto values = [&](const char* name, const Measured& m) {
    w.key(name);
    object(m);
  };
  Measured target = Measured::none();
  target.young_modulus = t.young_modulus;
  target.poisson_ratio = t.poisson_ratio;
  target.tensile_strength = t.tensile_strength;
  target.compressive_strength = t.compressive_strength;
  target.friction_angle_deg = t.friction_angle_deg.value_or(target.friction_angle_deg);
  target.hoek_brown_m = t.hoek_brown_m.value_or(target.hoek_brown_m);
  values("targets", target);
  values("achieved", r.achieved);
  if (check.spheres > 0) {  // the same parameters on other specimens
    w.field("check_spheres", check.spheres);
    w.key("check_seeds").begin_array();
    for (std::uint64_t seed : check.seeds) w.value(static_cast<unsigned long long>(seed));
    w.end_array();
    values("check", check.mean);  // the mean over the seeds
    if (check.seeds.size() > 1) values("check_sd", check.sd);
    w.key("check_by_seed").begin_array();
    for (const Measured& m : check.by_seed) object(m);
    w.end_array();
  }
  w.key("notes").begin_array();
  for (const auto& n : r.notes) w.value(n);
  w.end_array().end_object();
  write_file_atomically(path, w.str() + "\n");
}

// The best point (analysis/calibration.hpp says by what norm). With the
// nu target out of reach the best is chosen with nu aimed at the model's
// limit, so the largest error against the targets themselves (on nu) may be
// larger than an earlier point's: say both.
std::string describe_best(const CalibrationTargets& t, int point, const TargetError& e,
                          const TargetError& aimed) {
  if (!t.poisson_out_of_reach())
    return fmt::format("point {} (largest error {:.1f} %, on {})", point, 100 * e.relative, e.on);
  return fmt::format(
      "point {} (chosen with nu aimed at {:.2f} +- {:.0f} %: largest error {:.1f} %, on {}, {:.2f} "
      "of its tolerance; against the targets {:.1f} %, on {})",
      point, t.aimed_poisson_ratio(), 100 * t.aimed_poisson_tolerance(), 100 * aimed.relative,
      aimed.on, aimed.scaled, 100 * e.relative, e.on);
}

int calibrate_command(const CalibrateArgs& a) {
  stop_tests_on_interrupt(how_the_search_continues());
  if (a.threads > 0) set_thread_count(a.threads);
  // --set calibrate.KEY=VALUE changes a target (the targets file's
  // [calibrate] section); any other --set, the base config the simulations
  // run (it was all given to the base config, where a target's was
  // silently ignored).
  std::vector<std::string> target_set, base_set;
  for (const std::string& s : a.set)
    (s.rfind("calibrate.", 0) == 0 ? target_set : base_set).push_back(s);
  Config cfg = Config::load(a.targets, target_set);
  const char* sec = "calibrate";
  const std::string base_rel = cfg.text(sec, "base", "");
  if (base_rel.empty())
    throw Error(fmt::format("{}: [calibrate] base = \"config.toml\" is required", a.targets));
  const fs::path base = fs::path(a.targets).parent_path() / base_rel;
  if (!fs::exists(base))
    throw Error(
        fmt::format("{}: base config '{}' not found", cfg.where(sec, "base"), base.string()));
  CalibrationTargets t;
  t.young_modulus = cfg.number(sec, "young_modulus", 69e9, Range::positive());
  t.poisson_ratio = cfg.number(sec, "poisson_ratio", 0.26, Range::open(0.0, 0.5));
  t.tensile_strength = cfg.number(sec, "tensile_strength", 9.3e6, Range::positive());
  t.compressive_strength = cfg.number(sec, "compressive_strength", 200e6, Range::positive());
  if (auto v = cfg.optional_number(sec, "friction_angle_deg", Range::open(0.0, 89.0)))
    t.friction_angle_deg = *v;
  if (auto v = cfg.optional_number(sec, "hoek_brown_m", Range::positive())) t.hoek_brown_m = *v;
  t.confining = cfg.numbers(sec, "confining", {}, Range::positive());
  t.tolerance = cfg.number(sec, "tolerance", 0.05, Range::open(0.0, 0.5));
  t.poisson_tolerance = cfg.number(sec, "poisson_tolerance", 0.10, Range::open(0.0, 0.5));
  t.envelope_tolerance = cfg.number(sec, "envelope_tolerance", 0.10, Range::open(0.0, 0.5));
  t.max_simulations =
      static_cast<int>(cfg.integer(sec, "max_simulations", 25, Range::closed(2, 1000)));
  // UCS specimens per point: the base config's packing and those of the
  // next seeds; sigma_c, E and nu are their means.
  t.compression_specimens =
      static_cast<int>(cfg.integer(sec, "compression_specimens", 1, Range::closed(1, 20)));
  // E and nu over 10 % to this fraction of the target sigma_c: 0.25
  // (default) stays below crack initiation, and before the first crack;
  // 0.5 reads nu as a lab's tangent at 50 %, first cracks included (E then
  // over 10-50 %).
  const double poisson_fit_to = cfg.number(sec, "poisson_fit_to", 0.25, Range::open(0.1, 1.0));
  // E and nu from the axial strain of the middle half (a lab's strain
  // gauges on the specimen) or from the platens' approach (summary.json's
  // young_modulus, poisson_ratio).
  const std::string strain = cfg.text(sec, "strain", "gauge");
  if (strain != "gauge" && strain != "platens")
    throw Error(fmt::format("{}: strain = \"{}\": use \"gauge\" or \"platens\"",
                            cfg.where(sec, "strain"), strain));
  const bool gauge = strain == "gauge";
  if (reads_elastic(poisson_fit_to))
    t.poisson_limit = gauge ? kGaugePoissonLimit : kElasticPoissonLimit;
  cfg.reject_unknown();
  if (a.without_envelope) {
    t.friction_angle_deg.reset();
    t.hoek_brown_m.reset();
  }
  if ((t.friction_angle_deg || t.hoek_brown_m) && t.confining.empty())
    throw Error(
        fmt::format("{}: an envelope target needs [calibrate] confining = [..] (Pa)", a.targets));
  if (t.friction_angle_deg && t.hoek_brown_m)
    throw Error(fmt::format("{}: give friction_angle_deg or hoek_brown_m, not both", a.targets));
  for (std::size_t k = 0; k < t.confining.size(); ++k)
    if (std::count(t.confining.begin(), t.confining.begin() + k, t.confining[k]))
      throw Error(
          fmt::format("{}: confining stress {:g} Pa is given twice (each point would run "
                      "the same triaxial test twice)",
                      cfg.where(sec, "confining"), t.confining[k]));
  for (const double s3 : t.confining)
    if (s3 >= t.young_modulus)  // MPa written where Pa are asked for, or a typo
      throw Error(
          fmt::format("{}: confining stress {:g} Pa is not below the target young_modulus "
                      "({:g} Pa), so it would crush the specimen (stresses are in Pa)",
                      cfg.where(sec, "confining"), s3, t.young_modulus));
  // A lab value in GPa or MPa where Pa is asked for starts a search for a
  // rock that is none (its first point's strengths warn of the same).
  const auto require_si = [&](const char* key, double value, double least, const char* unit,
                              double scale) {
    if (value < least)
      throw Error(fmt::format(
          "{}: {} = {:g} Pa is below {:g} Pa, beyond any rock: targets are in Pa ({:g} {} is "
          "{:g})",
          cfg.where(sec, key), key, value, least, value, unit, value * scale));
  };
  require_si("young_modulus", t.young_modulus, kSoftestRockModulus, "GPa", kGPa);
  require_si("tensile_strength", t.tensile_strength, kWeakestRockStrength, "MPa", kMPa);
  require_si("compressive_strength", t.compressive_strength, kWeakestRockStrength, "MPa", kMPa);
  if (t.compressive_strength <= t.tensile_strength)  // swapped, most likely
    throw Error(fmt::format(
        "{}: compressive_strength = {:g} Pa is not above tensile_strength = {:g} Pa: a rock's "
        "sigma_c is several times its sigma_t (5-25 for most; this model reaches 3 at "
        "gamma_int 1 and about 20 at N 13)",
        cfg.where(sec, "compressive_strength"), t.compressive_strength, t.tensile_strength));
  if (t.max_simulations < t.tests_per_point())
    throw Error(fmt::format(
        "{}: max_simulations = {} is below the {} tests of one point of the search (tension, "
        "compression_specimens UCS tests and one triaxial test per confinement)",
        cfg.where(sec, "max_simulations"), t.max_simulations, t.tests_per_point()));

  // The check after the search: the result's parameters on specimens of
  // another size (--check-spheres) or other packings (--check-seeds).
  CheckResult check;
  const bool checking = a.check_spheres > 0 || !a.check_seeds.empty();
  if (!a.check_seeds.empty())
    check.seeds = comma_separated<std::uint64_t>(a.check_seeds, "check-seeds");
  require_distinct(check.seeds, a.check_seeds, "check-seeds", seed_name);

  const std::string out =
      a.out.empty() ? (fs::path("runs") / (fs::path(a.targets).stem().string())).string() : a.out;
  std::string history =
      "| point | simulations | how chosen | parameters | measured | largest error |\n"
      "|---|---|---|---|---|---|\n";
  // The same, machine-readable (calibration.png is drawn from it).
  std::string history_csv =
      "point,simulations,coordination,young_eq,kn_over_ks,tensile_strength_t,cohesion,"
      "friction_angle_deg_b,young_modulus,poisson_ratio,tensile_strength,compressive_strength,"
      "friction_angle_deg,hoek_brown_m,error,error_on,error_in_tolerances,best_point,"
      "poisson_from,poisson_to,poisson_before_first_crack\n";
  MicroParams start = initial_guess(t);
  std::vector<std::string> warnings;
  std::vector<std::uint64_t> compression_seeds;  // of each point's UCS specimens
  std::string specimen;
  double gamma_max = 0.0;
  std::string affine_line;
  {  // phi_b: the base config's, which the envelope step (if any) adjusts.
    Config b = Config::load(base.string(), base_set);
    const JobConfig job = read_job_config(b);
    b.reject_unknown();  // a misspelt --set, before any packing is made
    start.friction_angle_deg = rad_to_deg(job.job.material.friction_angle);
    // The search runs on the base config's specimen: the size the result is for.
    const PackingOptions& p = job.specimen.packing;
    if (checking && !job.specimen.packing_file.empty())
      throw Error(fmt::format(
          "--check-spheres and --check-seeds make specimens of their own, but {} reads its "
          "packing from {}",
          base.string(), job.specimen.packing_file));
    if (checking) {  // --check-seeds alone: specimens of the search's size
      check.spheres = a.check_spheres > 0 ? a.check_spheres : p.count;
      if (check.seeds.empty()) check.seeds = {p.seed};
    }
    if (t.compression_specimens > 1 && !job.specimen.packing_file.empty())
      throw Error(fmt::format(
          "{}: compression_specimens = {} makes packings of other seeds, but {} reads its "
          "packing from {}",
          cfg.where(sec, "compression_specimens"), t.compression_specimens, base.string(),
          job.specimen.packing_file));
    for (int k = 0; k < t.compression_specimens; ++k)
      compression_seeds.push_back(p.seed + static_cast<std::uint64_t>(k));
    // The envelope target's points are triaxial tests: refused before the
    // packing is made (of a packing file, once it is read), not at the
    // envelope step after the search's simulations.
    const auto check_shape = [&](const SpecimenShape& shape) {
      if (!t.confining.empty())
        require_triaxial_shape(shape,
                               cfg.where(sec, "confining") +
                                   ": the envelope target's points are triaxial tests, and ");
    };
    if (job.specimen.packing_file.empty()) check_shape(p.shape);
    const Packing packing = obtain_packing(job.specimen);  // the search's tests' spheres
    check_shape(packing.shape);
    specimen = job.specimen.packing_file.empty()
                   ? fmt::format("{} spheres in {}", p.count, p.shape.describe())
                   : fmt::format("the {} spheres of {}", packing.size(), job.specimen.packing_file);
    if (packing.size() < kResolvedSpheres)  // a packing file's too
      warnings.push_back(fmt::format(
          "calibrated on {} spheres: below {} spheres this model's UCS depends strongly on the "
          "resolution (docs/resolution.md: +15 % at 5 000 and +49 % at 2 500 spheres against "
          "20 000 in the same prism); check the calibrated config on the specimen that will "
          "be used",
          packing.size(), kResolvedSpheres));
    // N's ceiling: the N of this specimen at the paper's largest interaction
    // range (Section 2.2), less one bond (gamma_int for a given N lies
    // halfway to the next bond's range).
    const auto [rmin, rmax] = std::minmax_element(packing.radius.begin(), packing.radius.end());
    gamma_max = gamma_limit(*rmin, *rmax);
    // Counted as the config counts N (specimen.coordination_of).
    const ParticleStore ps = to_particles(packing, job.job.material.density);
    std::vector<char> counted(ps.size(), 1);
    const auto count = [&] { return std::count(counted.begin(), counted.end(), 1); };
    if (job.job.bonding.coordination_of == CoordinationOf::kInterior) {
      counted = interior_particles(packing.shape, ps.pos, *rmin, *rmax);
      require_interior(static_cast<std::size_t>(count()), packing.size(), *rmin, *rmax);
    }
    const auto n_counted = static_cast<double>(count());
    const double at_limit = coordination_for_gamma(ps, gamma_max, counted);
    // Rounded down to the 6 digits the search writes N with.
    t.max_coordination =
        std::min(t.max_coordination, std::floor(1e4 * (at_limit - 2.0 / n_counted)) / 1e4);
    start.coordination = std::min(start.coordination, t.max_coordination);
    // The nu kn/ks allows on this specimen (docs/elasticity.md): the gauge's
    // elastic nu is that of its bonds under a uniform strain, at N's ceiling.
    if (gauge) {
      BondingChoice at_ceiling = job.job.bonding;
      at_ceiling.gamma = gamma_max;
      at_ceiling.coordination = 0.0;
      const Specimen sp = make_specimen(packing, job.job.material, job.job.engine, at_ceiling);
      if (const auto e = interior_affine_elasticity(sp, job.job.material))
        affine_line = affine_poisson_line(*e, job.job.material.kn_over_ks, t.poisson_ratio);
    }
  }
  fs::create_directories(out);  // once the base config and its specimen are known to be good
  Simulations sims(base.string(), base_set, out, t, poisson_fit_to, gauge,
                   a.threads > 0 ? a.threads : -1, compression_seeds);
  if (t.poisson_out_of_reach())
    warnings.push_back(fmt::format(
        "nu {:.3g} is above what this model's elastic response gives read {} (about {:.2f} "
        "before the first crack, less for a higher sigma_c/sigma_t, which a higher kn/ks "
        "lowers: at N's ceiling sigma_c/sigma_t is about 10 at nu 0.20 and 7 at 0.225, and nu "
        "tends to 0.25 as kn/ks grows, docs/elasticity.md): "
        "nu is aimed at {:.2f} as a secondary target and E, sigma_t, sigma_c decide; "
        "poisson_fit_to = 0.5 reads nu as a lab's tangent at 50 % of sigma_c instead (and E "
        "over 10-50 %), first cracks included",
        t.poisson_ratio, gauge ? "on the middle half" : "from the platens", t.poisson_limit,
        t.poisson_limit));
  for (const auto& w : warnings) fmt::print("warning: {}\n", w);
  fmt::print("calibrating {} to E {:.1f} GPa, nu {:.3f}, sigma_t {:.2f} MPa, sigma_c {:.1f} MPa\n",
             base.string(), t.young_modulus / kGPa, t.poisson_ratio, t.tensile_strength / kMPa,
             t.compressive_strength / kMPa);
  fmt::print(
      "N at most {:.2f} (gamma_int {:.3f}, the largest for this specimen's radii, paper "
      "Section 2.2)\n",
      t.max_coordination, gamma_max);
  if (!affine_line.empty()) fmt::print("{}\n", affine_line);
  fmt::print("first guess (Section 4, step 1): {}\n", describe(start));
  std::fflush(stdout);
  const auto started = std::chrono::steady_clock::now();
  const CalibrationResult r = calibrate(t, start, std::ref(sims), [&](const CalibrationStep& s) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const int left = t.max_simulations - s.simulations;
    fmt::print("  point {:2d}, simulation {} of at most {} ({}): {}\n    -> {}\n", s.point,
               s.simulations, t.max_simulations, s.why, describe(s.params),
               measured(s.measured, t));
    // The time left from the simulations run here (reused ones took none).
    const std::string time_left =
        sims.runs() > 0
            ? fmt::format("at most {} more", ProgressLine::duration(elapsed / sims.runs() * left))
            : std::string("all reused so far");
    fmt::print("    best so far: {}; {} so far, {}\n",
               describe_best(t, s.best_point, s.best_error, s.best_aimed_error),
               ProgressLine::duration(elapsed), time_left);
    std::fflush(stdout);
    history += fmt::format("| {} | {} | {} | {} | {} | {:.1f} % on {} |\n", s.point, s.simulations,
                           s.why, describe(s.params), measured(s.measured, t),
                           100 * s.error.relative, s.error.on);
    const Measured& m = s.measured;
    history_csv += fmt::format(
        "{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},"
        "{:.6g},{:.6g},{},{:.6g},{},{:.6g},{:.6g},{:d}\n",
        s.point, s.simulations, s.params.coordination, s.params.young_eq, s.params.kn_over_ks,
        s.params.tensile_strength, s.params.cohesion, s.params.friction_angle_deg, m.young_modulus,
        m.poisson_ratio, m.tensile_strength, m.compressive_strength, m.friction_angle_deg,
        m.hoek_brown_m, s.error.relative, s.error.on, s.error.scaled, s.best_point, m.poisson_from,
        m.poisson_to, m.poisson_before_first_crack ? 1 : 0);
  });

  // The calibrated config: the base with the parameters found (under
  // another name if a target was missed, so it is never taken for one).
  const std::string config_name = r.converged ? "calibrated.toml" : "not-calibrated.toml";
  Config final_cfg = Config::load(base.string(), [&] {
    std::vector<std::string> set = base_set;
    for (const auto& s : overrides(r.params)) set.push_back(s);
    return set;
  }());
  read_job_config(final_cfg);
  final_cfg.reject_unknown();
  write_file_atomically((fs::path(out) / config_name).string(),
                        fmt::format("# {} by rockdem calibrate {} ({} simulations)\n",
                                    r.converged ? "calibrated" : "NOT calibrated (see report.md)",
                                    a.targets, r.simulations) +
                            final_cfg.resolved_toml());

  // (Counted before the check, whose tests are not the search's.)
  const int search_runs = sims.runs(), search_reused = sims.reused();
  // The best point's parameters on the check's specimens, one seed after
  // the other (each seed's tests side by side). Without --check-seeds the
  // directory is check-N, as before there were seeds (a rerun reuses it).
  const bool several = check.seeds.size() > 1 || !a.check_seeds.empty();
  for (std::uint64_t seed : check.seeds) {
    fmt::print("checking the result on {} spheres{}\n", check.spheres,
               several ? fmt::format(", packing seed {}", seed) : std::string());
    std::fflush(stdout);
    const std::string dir = several ? fmt::format("check-{}-seed-{}", check.spheres, seed)
                                    : fmt::format("check-{}", check.spheres);
    // (One UCS specimen each: the check's seeds are its specimens.)
    std::vector<std::string> more{fmt::format("specimen.count={}", check.spheres)};
    if (several) more.push_back(fmt::format("specimen.seed={}", seed));
    check.by_seed.push_back(
        sims.measure(r.params, t.has_envelope(), (fs::path(out) / dir).string(), more, false));
    if (several) fmt::print("  seed {}: {}\n", seed, measured(check.by_seed.back(), t));
  }
  if (check.spheres > 0) summarise(check);
  auto row = [&](const char* name, double target, double got, double checked, double sd,
                 double scale, const char* unit) {
    std::string line =
        fmt::format("| {} | {:.4g} {} | {:.4g} {} | {:+.1f} % |", name, target / scale, unit,
                    got / scale, unit, 100 * (got / target - 1));
    if (check.spheres > 0) {
      line += fmt::format(" {:.4g}", checked / scale);
      if (std::isfinite(sd)) line += fmt::format(" ± {:.2g}", sd / scale);
      line += fmt::format(" {} | {:+.1f} % |", unit, 100 * (checked / target - 1));
    }
    return line + "\n";
  };
  std::string md = fmt::format(
      "# Calibration of {}\n\n{} ({} point{}, {} simulations: {} run, {} reused "
      "from an earlier run of the search), on the base config's specimen: {}. The result is "
      "{}, the best of the search. E and nu are read with {}.\n\n",
      base.filename().string(), r.converged ? "Converged" : "Did not converge", r.history.size(),
      r.history.size() == 1 ? "" : "s", r.simulations, search_runs, search_reused, specimen,
      describe_best(t, r.best_point, r.error, r.aimed_error),
      gauge ? "the axial strain of the specimen's middle half, as strain gauges on a lab "
              "specimen read it (strain = \"gauge\")"
            : "the platens' approach as the axial strain (strain = \"platens\")");
  if (compression_seeds.size() > 1)
    md += fmt::format(
        "Each point's E, nu and sigma_c are the means of its {} UCS specimens (packing seeds "
        "{}).\n\n",
        compression_seeds.size(), fmt::join(compression_seeds, ", "));
  for (const auto& x : warnings) md += "**Warning:** " + x + ".\n\n";
  md += "| property | target | achieved | difference |";
  if (check.spheres > 0) {
    md += fmt::format(" same parameters, {} spheres", check.spheres);
    if (check.seeds.size() > 1)
      md += fmt::format(" (mean ± s.d. of packing seeds {})", fmt::join(check.seeds, ", "));
    else if (several)
      md += fmt::format(" (packing seed {})", check.seeds.front());
    md += " | difference |";
  }
  md += check.spheres > 0 ? "\n|---|---|---|---|---|---|\n" : "\n|---|---|---|---|\n";
  const Measured& g = r.achieved;
  const char* strain_from = gauge ? "middle half" : "platens";
  // Both over nu's window, before the first crack, unless nu is read as a
  // lab's tangent (E then over 10-50 %).
  const bool elastic = reads_elastic(poisson_fit_to);
  const char* before = elastic ? ", before the first crack" : "";
  const std::string e_name = fmt::format("E (UCS, {}, 10-{:.0f} % of sigma_c{})", strain_from,
                                         100 * (elastic ? poisson_fit_to : kModulusFitTo), before);
  const Measured &c = check.mean, &sd = check.sd;
  md += row(e_name.c_str(), t.young_modulus, g.young_modulus, c.young_modulus, sd.young_modulus,
            kGPa, "GPa");
  const std::string nu_name =
      fmt::format("nu ({}, 10-{:.0f} % of sigma_c{})", strain_from, 100 * poisson_fit_to, before);
  md += row(nu_name.c_str(), t.poisson_ratio, g.poisson_ratio, c.poisson_ratio, sd.poisson_ratio,
            1.0, "");
  md += row("sigma_t", t.tensile_strength, g.tensile_strength, c.tensile_strength,
            sd.tensile_strength, kMPa, "MPa");
  md += row("sigma_c", t.compressive_strength, g.compressive_strength, c.compressive_strength,
            sd.compressive_strength, kMPa, "MPa");
  if (t.has_envelope() && t.friction_angle_deg)
    md += row("envelope phi", *t.friction_angle_deg, g.friction_angle_deg, c.friction_angle_deg,
              sd.friction_angle_deg, 1.0, "deg");
  if (t.has_envelope() && t.hoek_brown_m)
    md += row("Hoek-Brown m", *t.hoek_brown_m, g.hoek_brown_m, c.hoek_brown_m, sd.hoek_brown_m, 1.0,
              "");
  md += fmt::format("\nParameters: {}.\n\nConfig with these parameters: `{}`.\n",
                    describe(r.params), config_name);
  for (const auto& n : r.notes) md += "\n- " + n;
  md += "\n\n## Search\n\n" + history;
  write_file_atomically((fs::path(out) / "report.md").string(), md);
  write_file_atomically((fs::path(out) / "history.csv").string(), history_csv);
  write_calibration_json((fs::path(out) / "calibration.json").string(), t, r, config_name, specimen,
                         strain, warnings, check);
  present_results(out, true);

  fmt::print("\n{} after {} simulations ({} run, {} reused): the best point, {}\n",
             r.converged ? "converged" : "NOT converged", r.simulations, search_runs, search_reused,
             r.best_point);
  fmt::print("  parameters: {}\n  achieved:   {}\n", describe(r.params), measured(r.achieved, t));
  if (check.spheres > 0)
    fmt::print("  on {} spheres{}: {}\n", check.spheres,
               check.seeds.size() > 1
                   ? fmt::format(", mean of {} packing seeds", check.seeds.size())
                   : std::string(),
               measured(check.mean, t));
  for (const auto& n : r.notes) fmt::print("  note: {}\n", n);
  fmt::print("  {}, report.md and report.html in {}\n", config_name, out);
  return r.converged ? 0 : kNotCalibratedExit;
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Find the micro-parameters for a rock's lab properties");
  cmd->add_option("targets", a->targets, "TOML file with a [calibrate] section")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", a->set,
                  "Override a value of the base config, or with calibrate.KEY=VALUE a target "
                  "(repeatable)");
  cmd->add_option("--out", a->out,
                  "Directory of the search (default runs/NAME); rerunning resumes it");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_option("--check-spheres", a->check_spheres,
                  "After the search, rerun the result's tests on a specimen of this many "
                  "spheres (same size) and report the difference")
      ->check(CLI::Range(100, 10000000));
  cmd->add_option("--check-seeds", a->check_seeds,
                  "After the search, rerun the result's tests on the packings of these seeds "
                  "(comma separated; with --check-spheres at that size) and report each and "
                  "their mean");
  cmd->add_flag("--without-envelope", a->without_envelope,
                "Calibrate E, nu, sigma_t and sigma_c only (no triaxial tests)");
  cmd->callback([a] { command_exit_code() = calibrate_command(*a); });
}

}  // namespace rockdem::app
