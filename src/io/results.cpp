#include "io/results.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <ostream>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analysis/quasi_static_check.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "geometry/packing.hpp"
#include "io/build_identity.hpp"
#include "io/checkpoint_file.hpp"
#include "io/job_config.hpp"
#include "io/json.hpp"
#include "io/memory_limit.hpp"

namespace rockdem {

namespace fs = std::filesystem;

namespace {
// What a run (or an envelope, or a calibration) writes into its directory.
bool written_by_rockdem(const fs::path& p) {
  static const char* kNames[] = {
      "series.csv", "cracks.csv",  "summary.json",    "config.toml",   "packing.txt",
      "vtk",        "points.csv",  "fit.json",        kCheckpointName, kPreviousCheckpointName,
      "report.md",  "report.html", "lab_report.json", "history.csv",   "calibration.json"};
  const std::string name = p.filename().string();
  for (const char* n : kNames)
    if (name == n) return true;
  if (name == "envelope.csv" || name.rfind("sigma3_", 0) == 0) return true;  // an envelope's
  if (name.rfind("packing_seed", 0) == 0) return true;  // an envelope's on several specimens
  const std::string ext = p.extension().string();
  return ext == ".png" || ext == ".tmp";
}
}  // namespace

std::string start_again_command(const std::string& dir) {
  return fmt::format("rockdem run {} --out {} --force", (fs::path(dir) / "config.toml").string(),
                     dir);
}

void check_results_dir(const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw Error(fmt::format("results path '{}' exists and is not a directory", dir));
    std::size_t files = 0, set_up = 0;  // set up: a run's config.toml and packing.txt
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const fs::path name = e.path().filename();
      if (name == kResultsLockName) continue;
      ++files;
      if (name == "config.toml" || name == "packing.txt") ++set_up;
    }
    if (files > 0 && !force) {
      if (has_checkpoint(dir))
        throw Error(fmt::format(
            "results directory '{}' holds an interrupted run and its checkpoint: continue it "
            "with rockdem run --resume {}, or pass --force to start anew (the checkpoint goes "
            "with its results)",
            dir, dir));
      // A run that failed or was killed before its first checkpoint (its
      // config.toml is a run's, not an envelope's).
      if (set_up == files &&
          read_text_if_any((fs::path(dir) / "config.toml").string()).rfind(kRunConfigHeader, 0) ==
              0)
        throw Error(fmt::format(
            "results directory '{}' holds a run that stopped before its first checkpoint (its "
            "config.toml and packing.txt, no results): start it again with {}, or choose another "
            "--out",
            dir, start_again_command(dir)));
      throw Error(fmt::format(
          "results directory '{}' already holds results; choose another --out or pass --force "
          "to replace them",
          dir));
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create results directory '{}': {}", dir, ec.message()));
  // Writable?
  const std::string probe = (fs::path(dir) / ".rockdem_write_test").string();
  {
    std::ofstream f(probe);
    if (!f) throw Error(fmt::format("results directory '{}' is not writable", dir));
  }
  fs::remove(probe, ec);
}

std::size_t remove_earlier_results(const std::string& dir) {
  std::error_code ec;
  std::vector<fs::path> old;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (written_by_rockdem(e.path())) old.push_back(e.path());
  for (const fs::path& p : old) {
    fs::remove_all(p, ec);
    if (ec) throw Error(fmt::format("--force: cannot remove '{}': {}", p.string(), ec.message()));
  }
  return old.size();
}

std::size_t prepare_results_dir(const std::string& dir, bool force) {
  check_results_dir(dir, force);
  return force ? remove_earlier_results(dir) : 0;
}

ResultsLock::ResultsLock(const std::string& dir)
    : path_((fs::path(dir) / kResultsLockName).string()), dir_(dir) {
  std::error_code ec;
  made_dir_ = !fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec)  // said as the directory it is (it was "cannot create the lock file")
    throw Error(fmt::format("cannot create the results directory '{}': {}", dir, ec.message()));
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw Error(fmt::format("cannot create the lock file '{}': {}", path_, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const auto n = ::read(fd_, pid, sizeof pid - 1);
    ::close(fd_);
    fd_ = -1;
    throw Error(fmt::format(
        "results directory '{}' is in use by another rockdem run{}: wait for it to finish or "
        "choose another --out",
        dir,
        n > 0 ? fmt::format(" (process {})", std::string(pid, static_cast<std::size_t>(n))) : ""));
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0 && ::write(fd_, me.data(), me.size()) < 0) {
    // The pid is only a courtesy for the message above.
  }
}

ResultsLock::~ResultsLock() {
  if (fd_ < 0) return;
  std::error_code ec;
  fs::remove(path_, ec);  // while still held: no other run can hold it now
  ::close(fd_);
  if (made_dir_) fs::remove(dir_, ec);  // only when empty
}

std::string read_text_if_any(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string why_not_reused(const std::string& dir, const std::string& resolved,
                           const std::string& whose) {
  const std::string ran = read_text_if_any((fs::path(dir) / "config.toml").string());
  if (ran.empty()) return "of an unknown configuration (it has no config.toml)";
  if (!ran_same_config(ran, resolved))
    return fmt::format("of another configuration (its config.toml differs from {})", whose);
  const std::string by = made_by(ran);
  if (by == build_identity()) return "";
  return fmt::format(
      "made by another build of rockdem ({}, this is rockdem {}: a change of the code changes "
      "what a config gives)",
      by.empty() ? "one that did not record its sources" : "rockdem " + by, build_identity());
}

bool ran_config_in(const std::string& dir, const std::string& resolved) {
  return why_not_reused(dir, resolved, "").empty();
}

std::vector<double> numbers_in(const std::string& text) {
  std::vector<double> v;
  const char* p = text.c_str();
  for (char* end = nullptr;; p = end) {
    const double x = std::strtod(p, &end);
    if (end == p) break;
    v.push_back(x);
  }
  return v;
}

std::map<std::string, double> key_values_in(const std::string& text) {
  std::map<std::string, double> v;
  std::istringstream in(text);
  std::string key, value;
  while (in >> key >> value) v[key] = std::strtod(value.c_str(), nullptr);
  return v;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& f) {
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
  });
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  // A failed write leaves neither a partial file nor its .tmp behind, and
  // says why (a full disk, a size limit, permissions).
  const auto fail = [&](const char* what) {
    const int err = errno;
    std::error_code ec;
    fs::remove(tmp, ec);
    throw Error(fmt::format("{} '{}': {}", what, tmp, std::strerror(err)));
  };
  errno = 0;
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) fail("cannot write");
    try {
      write(f);
    } catch (...) {
      f.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
    f.flush();
    if (!f) fail("error while writing");
    f.close();
    if (!f) fail("error while closing");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw Error(fmt::format("cannot rename '{}' to '{}': {}", tmp, path, why));
  }
}

namespace {

// A CSV file of a header and a row per item, written atomically in pieces
// of some 64 KB: the cracks of a large specimen make megabytes of text,
// which would otherwise be held whole beside the run.
template <class Items, class Row>
void write_csv(const std::string& path, std::string_view header, const Items& items, Row row) {
  write_file_atomically(path, [&](std::ostream& f) {
    std::string text(header);
    const auto write = [&] { f.write(text.data(), static_cast<std::streamsize>(text.size())); };
    for (const auto& item : items) {
      row(std::back_inserter(text), item);
      if (text.size() >= (1u << 16)) {
        write();
        text.clear();
      }
    }
    write();
  });
}

}  // namespace

void write_series_csv(const std::string& path, const std::vector<Measurement>& series) {
  const std::string header = fmt::format("{}\n", fmt::join(kSeriesColumns, ","));
  write_csv(path, header, series, [](auto out, const Measurement& m) {
    fmt::format_to(
        out, "{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.6g},{:.6g},{:.6g},{:.9g}\n",
        m.step, m.time, m.axial_strain, m.lateral_strain, m.volumetric_strain, m.axial_stress,
        m.lateral_stress, m.tensile_cracks, m.shear_cracks, m.kinetic_energy, m.unbalanced,
        m.rate_factor, m.gauge_axial_strain);
  });
}

void write_cracks_csv(const std::string& path, const std::vector<CrackRecord>& cracks) {
  write_csv(path, "step,axial_strain,x,y,z,nx,ny,nz,type,radius\n", cracks,
            [](auto out, const CrackRecord& c) {
              const CrackEvent& e = c.event;
              fmt::format_to(out, "{},{:.9g},{:.9g},{:.9g},{:.9g},{:.6f},{:.6f},{:.6f},{},{:.9g}\n",
                             e.step, c.axial_strain, e.position.x, e.position.y, e.position.z,
                             e.normal.x, e.normal.y, e.normal.z, crack_type_name(e.type), e.radius);
            });
}

namespace {

// A [from, to] pair under key: a fit window, a range of factors.
void write_range(JsonWriter& w, const char* key, double from, double to) {
  w.key(key).begin_array().value(from).value(to).end_array();
}

}  // namespace

void write_elastic_fit(JsonWriter& w, const ElasticFit& e) {
  if (e.points == 0) {
    w.raw("null");
    return;
  }
  w.begin_object();
  write_range(w, "modulus_fit_range", e.from, e.to);
  w.field("modulus_fit_points", e.points);
  w.field("young_modulus", e.young_modulus).field("poisson_ratio", e.poisson_ratio);
  w.field("gauge_young_modulus", e.gauge_young_modulus)
      .field("gauge_poisson_ratio", e.gauge_poisson_ratio);
  w.end_object();
}

void write_curve_analysis(JsonWriter& w, const CurveAnalysis& a, const CurveAnalysisOptions& ao) {
  w.field("peak_stress", a.peak_stress);
  w.field("peak_axial_stress", a.peak_axial_stress);
  w.field("peak_strain", a.peak_strain);
  w.field("residual_stress", a.residual_stress);
  w.field("peak_passed", a.peak_passed);  // false: a lower bound (the stress still rose)
  // A fit of fewer than two records (a.valid false) measured nothing: null,
  // not the 0 the analysis leaves.
  const auto measured = [&](double v) {
    return a.valid ? v : std::numeric_limits<double>::quiet_NaN();
  };
  const auto flag = [&](const char* key, bool value, double of) {
    w.key(key);  // null when there is no such nu
    if (std::isfinite(measured(of)))
      w.value(value);
    else
      w.raw("null");
  };
  w.field("young_modulus", measured(a.young_modulus));
  w.field("poisson_ratio", measured(a.poisson_ratio));
  flag("poisson_ratio_is_elastic", a.poisson_is_elastic, a.poisson_ratio);
  w.field("initial_young_modulus", measured(a.initial_young_modulus));
  w.field("initial_poisson_ratio", measured(a.initial_poisson_ratio));
  w.field("gauge_young_modulus", measured(a.gauge_young_modulus));
  w.field("gauge_poisson_ratio", measured(a.gauge_poisson_ratio));
  flag("gauge_poisson_ratio_is_elastic", a.gauge_poisson_is_elastic, a.gauge_poisson_ratio);
  w.field("initial_gauge_young_modulus", measured(a.initial_gauge_young_modulus));
  w.field("initial_gauge_poisson_ratio", measured(a.initial_gauge_poisson_ratio));
  // Fractions of the peak, or the stresses [Pa] used when a stress range
  // was given (scaled to a peak below fit_strength), with the initial nu's.
  if (ao.fit_stress_to > 0.0) {
    write_range(w, "modulus_fit_range", a.fit_stress_from, a.fit_stress_to);
    if (ao.initial_stress_to > 0.0) {
      write_range(w, "initial_poisson_fit_range", a.initial_stress_from, a.initial_stress_to);
      w.field("cracks_in_initial_poisson_window", a.cracks_in_initial_window);
    }
  } else {
    write_range(w, "modulus_fit_range", ao.fit_from, ao.fit_to);
  }
  w.field("modulus_fit_points", a.fit_points);
  w.field("cracks_in_fit_window", a.cracks_in_fit_window);
  w.field("cracks_before_fit_window", a.cracks_before_fit_window);
  // E and nu again before the first crack when it fell inside the window.
  w.key("before_first_crack");
  write_elastic_fit(w, a.before_first_crack);
  w.field("first_crack_stress", a.first_crack_stress)
      .field("first_crack_strain", a.first_crack_strain);
  if (ao.compression) {
    w.field("crack_initiation_stress", measured(a.ci_stress))
        .field("crack_initiation_strain", measured(a.ci_strain));
    w.field("crack_damage_stress", measured(a.cd_stress))
        .field("crack_damage_strain", measured(a.cd_strain));
    w.field("cracks_at_crack_initiation", a.cracks_at_ci);
    w.field("cracks_at_crack_damage", a.cracks_at_cd);
  }
  w.field("cracks_at_peak", a.cracks_at_peak);
  w.field("tensile_cracks_at_peak", a.tensile_at_peak)
      .field("shear_cracks_at_peak", a.shear_at_peak);
  w.field("max_unbalanced_force_ratio_before_peak", a.max_unbalanced_before_peak);
}

SpecimenSummary specimen_summary(const LabJobResult& r, const Packing& packing) {
  SpecimenSummary sp;
  sp.particles = r.particles;
  sp.bonds = r.bonds;
  sp.gamma = r.gamma;
  sp.coordination = r.coordination;
  sp.interior_coordination = r.interior_coordination;
  sp.affine_young_modulus = r.affine_young_modulus;
  sp.affine_poisson_ratio = r.affine_poisson_ratio;
  sp.porosity = describe_packing(packing).porosity;
  sp.rmin = r.rmin;
  sp.rmax = r.rmax;
  sp.shape = packing.shape.describe();
  sp.warnings = r.warnings;
  return sp;
}

std::string curve_analysis_json(const CurveAnalysis& a, const CurveAnalysisOptions& ao) {
  JsonWriter w;
  w.begin_object();
  write_curve_analysis(w, a, ao);
  w.end_object();
  return w.str();
}

void write_summary_json(const std::string& path, const std::string& test, const SpecimenSummary& sp,
                        const LabResult& r, const CurveAnalysis& a, const CurveAnalysisOptions& ao,
                        const std::string& resolved_config_json, int threads) {
  JsonWriter w;
  w.begin_object();
  w.field("rockdem_version", ROCKDEM_VERSION);
  w.field("rockdem_build", build_identity());
  w.field("test", test);
  w.key("specimen").begin_object();
  w.field("shape", sp.shape).field("particles", sp.particles).field("bonds", sp.bonds);
  w.field("gamma_int", sp.gamma).field("coordination_number", sp.coordination);
  w.field("interior_coordination_number", sp.interior_coordination);
  w.field("affine_young_modulus", sp.affine_young_modulus);
  w.field("affine_poisson_ratio", sp.affine_poisson_ratio);
  w.field("porosity", sp.porosity).field("rmin", sp.rmin).field("rmax", sp.rmax);
  w.key("warnings").begin_array();
  for (const auto& s : sp.warnings) w.value(s);
  w.end_array();
  w.end_object();

  w.key("results").begin_object();
  write_curve_analysis(w, a, ao);
  std::size_t tensile = 0, shear = 0;
  for (const auto& c : r.cracks) (c.event.type == CrackType::kTensile ? tensile : shear)++;
  w.field("tensile_cracks", tensile).field("shear_cracks", shear);
  w.end_object();

  w.key("run").begin_object();
  w.field("time_step", r.time_step).field("steps", r.steps).field("strain_rate", r.strain_rate);
  // The loading rate: the base strain_rate times each record's rate_factor.
  w.field("loading", r.adaptive_rate ? "adaptive" : "constant");
  const RateFactorRange factors = rate_factor_range(r.series);
  write_range(w, "rate_factor_range", factors.slowest, factors.fastest);
  // What the rate is judged against (analysis/quasi_static_check.hpp).
  w.field("quasi_static_strain_rate", r.quasi_static_rate);
  w.field("rate_at_peak_over_quasi_static", rate_at_peak_over_quasi_static(r, a));
  w.field("wall_seconds", r.wall_seconds).field("threads", threads);
  // Of the process (with envelope's tests run at once, of all of them).
  w.field("process_peak_memory_bytes", peak_resident_bytes());
  w.field("process_peak_address_space_bytes", peak_address_space_bytes());  // of ulimit -v
  w.field("stop_reason", r.stop_reason);
  w.field("neighbor_rebuilds", r.neighbor_rebuilds);
  w.field("steps_with_fewer_threads", r.steps_with_fewer_threads);
  w.key("stage_seconds").begin_object();
  w.field("neighbors", r.stage_seconds.neighbors)
      .field("interactions", r.stage_seconds.interactions);
  w.field("walls", r.stage_seconds.walls).field("integrate", r.stage_seconds.integrate);
  w.field("cracks", r.stage_seconds.events).end_object();
  w.field("records", r.series.size());
  w.end_object();
  w.key("config").raw(resolved_config_json);
  w.end_object();
  write_file_atomically(path, w.str() + "\n");
}

namespace {
// "specimens" of fit.json: the spread of the fits and peaks between them.
void write_scatter(JsonWriter& w, const EnvelopeScatter& sc) {
  const auto spread = [&](const char* key, const Spread& s, double unit = 1.0) {
    w.key(key).begin_object();
    w.field("mean", s.mean / unit).field("sd", s.sd / unit).field("n", s.n).end_object();
  };
  w.key("specimens").begin_object();
  w.field("count", sc.specimens.size());
  w.key("hoek_brown").begin_object();
  spread("sigma_c", sc.hb_sigma_c);
  spread("m", sc.hb_m);
  spread("s", sc.hb_s);
  w.end_object();
  w.key("mohr_coulomb").begin_object();
  spread("cohesion", sc.mc_cohesion);
  spread("friction_angle_deg", sc.mc_friction_angle, deg_to_rad(1.0));
  w.end_object();
  w.key("peaks").begin_array();
  for (const ConfinementSpread& c : sc.peaks) {
    w.begin_object().field("sigma3", c.sigma3);
    spread("sigma1", c.sigma1);
    w.end_object();
  }
  w.end_array();
  w.key("each").begin_array();
  for (const SpecimenEnvelope& e : sc.specimens) {
    w.begin_object().field("seed", e.seed);
    w.key("hoek_brown").begin_object();
    w.field("sigma_c", e.hoek_brown.sigma_c).field("m", e.hoek_brown.m).field("s", e.hoek_brown.s);
    const std::string hb_problem = envelope_problem(e.hoek_brown);
    w.field("valid", hb_problem.empty()).field("problem", hb_problem).end_object();
    w.key("mohr_coulomb").begin_object();
    w.field("cohesion", e.mohr_coulomb.cohesion)
        .field("friction_angle_deg", rad_to_deg(e.mohr_coulomb.friction_angle));
    const std::string mc_problem = envelope_problem(e.mohr_coulomb);
    w.field("valid", mc_problem.empty()).field("problem", mc_problem).end_object();
    w.end_object();
  }
  w.end_array();
  w.end_object();
}
}  // namespace

void write_envelope_fit_json(const std::string& path, const EnvelopeFits& f) {
  JsonWriter w;
  w.begin_object();
  w.key("hoek_brown").begin_object();
  w.field("sigma_c", f.hoek_brown.sigma_c).field("m", f.hoek_brown.m).field("s", f.hoek_brown.s);
  w.field("s_fixed", f.s_fixed).field("rms", f.hoek_brown.rms);
  const std::string hb_problem = envelope_problem(f.hoek_brown);
  w.field("valid", hb_problem.empty()).field("problem", hb_problem).end_object();
  w.key("mohr_coulomb").begin_object();
  w.field("cohesion", f.mohr_coulomb.cohesion)
      .field("friction_angle_deg", rad_to_deg(f.mohr_coulomb.friction_angle));
  w.field("intercept", f.mohr_coulomb.intercept).field("slope", f.mohr_coulomb.slope);
  w.field("rms", f.mohr_coulomb.rms);
  const std::string mc_problem = envelope_problem(f.mohr_coulomb);
  w.field("valid", mc_problem.empty()).field("problem", mc_problem).end_object();
  w.key("bilinear").begin_object();
  w.field("valid", f.bilinear.valid).field("break_sigma3", f.bilinear.break_sigma3);
  w.field("slope_low", f.bilinear.slope_low).field("slope_high", f.bilinear.slope_high);
  w.field("intercept", f.bilinear.intercept).field("rms", f.bilinear.rms).end_object();
  if (!f.reference_name.empty()) {
    w.key("reference_hoek_brown").begin_object();
    w.field("sigma_c", f.reference.sigma_c).field("m", f.reference.m).field("s", f.reference.s);
    w.field("name", f.reference_name).end_object();
  }
  if (f.scatter.specimens.size() >= 2) write_scatter(w, f.scatter);
  w.end_object();
  write_file_atomically(path, w.str() + "\n");
}

}  // namespace rockdem
