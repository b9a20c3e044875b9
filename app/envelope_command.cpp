// `rockdem envelope CONFIG.toml --confining 0,5,10,20,40,60`: a triaxial
// series (sigma3 in MPa; 0 is the config's UCS test), its Hoek-Brown,
// Mohr-Coulomb and bilinear fits, envelope.csv and fit.json.
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "analysis/envelope.hpp"
#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/units.hpp"
#include "io/job_config.hpp"
#include "io/packing_cache.hpp"
#include "io/packing_file.hpp"
#include "io/results.hpp"

namespace rockdem::app {

namespace fs = std::filesystem;

namespace {

struct EnvelopeArgs {
  std::string config;
  std::vector<std::string> set;
  std::string confining = "0,5,10,20,40,60";
  std::string out;
  std::string reference;  // "sigma_c,m,s" in MPa
  double hb_sigma_c = 0.0;
  int concurrent = 0;
  int threads = 0;
  bool force = false, plot = false, quiet = false;
};

std::vector<double> parse_numbers(const std::string& s, const char* what) {
  std::vector<double> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty())
      throw Error(fmt::format("--{} '{}': '{}' is not a number", what, s, item));
    out.push_back(v);
  }
  return out;
}

std::string point_dir(double sigma3) {
  return fmt::format("sigma3_{:g}MPa", sigma3 / kMPa);
}

// A point's directory is a run directory as `rockdem run` writes it, with
// the config of that test (the envelope's, at this sigma3).
void write_point(const std::string& out, const EnvelopePoint& p, const Packing& packing,
                 const EnvelopeArgs& a, bool figures) {
  const std::string dir = (fs::path(out) / point_dir(p.sigma3)).string();
  prepare_results_dir(dir, true);
  std::vector<std::string> set = a.set;
  set.push_back(p.sigma3 > 0 ? "test.type=triaxial" : "test.type=ucs");
  if (p.sigma3 > 0) set.push_back(fmt::format("test.confining_stress={:.17g}", p.sigma3));
  Config cfg = Config::load(a.config, set);
  read_job_config(cfg);
  write_file_atomically(
      (fs::path(dir) / "config.toml").string(),
      "# resolved configuration of this point of the envelope\n" + cfg.resolved_toml());
  write_series_csv((fs::path(dir) / "series.csv").string(), p.run.result.series);
  write_cracks_csv((fs::path(dir) / "cracks.csv").string(), p.run.result.cracks);
  SpecimenSummary sp;
  sp.particles = p.run.particles;
  sp.bonds = p.run.bonds;
  sp.gamma = p.run.gamma;
  sp.coordination = p.run.coordination;
  sp.rmin = p.run.rmin;
  sp.rmax = p.run.rmax;
  sp.shape = packing.shape.describe();
  sp.warnings = p.run.warnings;
  write_summary_json((fs::path(dir) / "summary.json").string(), p.sigma3 > 0 ? "triaxial" : "ucs",
                     sp, p.run.result, p.analysis, CurveAnalysisOptions{}, cfg.resolved_json(),
                     thread_count());
  present_results(dir, figures);
}

int envelope(const EnvelopeArgs& a) {
  if (a.threads > 0) set_thread_count(a.threads);
  Config cfg = Config::load(a.config, a.set);
  JobConfig job = read_job_config(cfg);
  cfg.reject_unknown();
  std::vector<double> confining = parse_numbers(a.confining, "confining");
  for (double& s : confining) {
    if (s < 0) throw Error(fmt::format("--confining: {} MPa is below zero", s));
    s *= kMPa;
  }
  std::vector<double> ref;
  if (!a.reference.empty()) {
    ref = parse_numbers(a.reference, "reference-hb");
    if (ref.size() != 3 || ref[0] <= 0 || ref[1] < 0 || ref[2] < 0)
      throw Error("--reference-hb needs sigma_c,m,s (MPa, -, -), e.g. 224,28,1");
  }
  const std::string out =
      a.out.empty()
          ? (fs::path("runs") / (fs::path(a.config).stem().string() + "-envelope")).string()
          : a.out;
  const ResultsLock lock(out);
  if (const std::size_t removed = prepare_results_dir(out, a.force); removed > 0)
    fmt::print(stderr, "rockdem: --force: removed {} files and folders of the earlier run in {}\n",
               removed, out);
  ProgressLine line("rockdem envelope", a.quiet);
  const Packing packing =
      obtain_packing(job.specimen, [&](const std::string& what, std::uint64_t steps) {
        line.show(fmt::format("packing {} spheres: {} ({} steps)", job.specimen.packing.count, what,
                              steps));
      });
  line.done();
  write_packing((fs::path(out) / "packing.txt").string(), packing, "specimen of the envelope");
  write_file_atomically((fs::path(out) / "config.toml").string(),
                        "# resolved configuration of this envelope\n" + cfg.resolved_toml());

  const bool figures = job.output.plots || a.plot;
  std::size_t finished = 0;
  EnvelopeOptions eo;
  eo.concurrent = a.concurrent;
  eo.hoek_brown_sigma_c = a.hb_sigma_c * kMPa;
  EnvelopeResult r = run_envelope(packing, job.job, confining, eo, [&](const EnvelopePoint& p) {
    ++finished;
    write_point(out, p, packing, a, figures);
    line.done();
    fmt::print(
        "  sigma3 {:7.2f} MPa: peak sigma1 {:8.2f} MPa at {:.3f} %, E {:.1f} GPa, "
        "nu {:.3f}, {} steps in {}  [{}/{}]\n",
        p.sigma3 / kMPa, (p.sigma3 + p.analysis.peak_stress) / kMPa, 100 * p.analysis.peak_strain,
        p.analysis.young_modulus / 1e9, p.analysis.poisson_ratio, p.run.result.steps,
        ProgressLine::duration(p.run.result.wall_seconds), finished, confining.size());
    std::fflush(stdout);
  });

  std::string csv =
      "confining_stress,peak_axial_stress,peak_deviator,peak_strain,young_modulus,poisson_ratio,"
      "residual_deviator,crack_initiation_stress,crack_damage_stress,tensile_cracks_at_peak,"
      "shear_cracks_at_peak,steps,wall_seconds,dir\n";
  for (const EnvelopePoint& p : r.points) {
    const CurveAnalysis& c = p.analysis;
    csv += fmt::format(
        "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.9g},{:.9g},{:.9g},{},{},{},{:.3f},{}\n",
        p.sigma3, p.sigma3 + c.peak_stress, c.peak_stress, c.peak_strain, c.young_modulus,
        c.poisson_ratio, c.residual_stress, c.ci_stress, c.cd_stress, c.tensile_at_peak,
        c.shear_at_peak, p.run.result.steps, p.run.result.wall_seconds, point_dir(p.sigma3));
  }
  write_file_atomically((fs::path(out) / "envelope.csv").string(), csv);

  EnvelopeFits fits{r.hoek_brown, a.hb_sigma_c <= 0, r.mohr_coulomb, r.bilinear, {}, {}};
  if (!ref.empty()) {
    fits.reference = {ref[0] * kMPa, ref[1], ref[2]};
    fits.reference_name = "reference";
  }
  write_envelope_fit_json((fs::path(out) / "fit.json").string(), fits);

  fmt::print("Hoek-Brown: sigma_c {:.1f} MPa, m {:.2f}, s {:.3f} (rms {:.2f} MPa)\n",
             r.hoek_brown.sigma_c / kMPa, r.hoek_brown.m, r.hoek_brown.s, r.hoek_brown.rms / kMPa);
  fmt::print("Mohr-Coulomb: c {:.1f} MPa, phi {:.1f} deg (rms {:.2f} MPa)\n",
             r.mohr_coulomb.cohesion / kMPa, rad_to_deg(r.mohr_coulomb.friction_angle),
             r.mohr_coulomb.rms / kMPa);
  if (r.bilinear.valid)
    fmt::print("bilinear: slope {:.2f} below sigma3 = {:.1f} MPa, {:.2f} above\n",
               r.bilinear.slope_low, r.bilinear.break_sigma3 / kMPa, r.bilinear.slope_high);
  present_results(out, figures);
  fmt::print("results in {} (report.html)\n", out);
  return 0;
}

}  // namespace

void add_envelope_command(CLI::App& app) {
  auto a = std::make_shared<EnvelopeArgs>();
  CLI::App* cmd = app.add_subcommand("envelope", "Triaxial series and failure envelope fits");
  cmd->add_option("config", a->config, "TOML configuration file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--confining", a->confining, "Confining stresses [MPa], comma separated")
      ->capture_default_str();
  cmd->add_option("--set", a->set, "Override a config value: section.key=value (repeatable)");
  cmd->add_option("--out", a->out, "Results directory (default runs/NAME-envelope)");
  cmd->add_option("--reference-hb", a->reference,
                  "Reference Hoek-Brown sigma_c,m,s [MPa,-,-] for the plot");
  cmd->add_option("--hb-sigma-c", a->hb_sigma_c,
                  "Fit Hoek-Brown m and s for this sigma_c [MPa] (default: s = 1)");
  cmd->add_option("--concurrent", a->concurrent, "Tests run at once (default: one per core)");
  cmd->add_option("--threads", a->threads, "OpenMP threads in all (default: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--force", a->force, "Replace the results already in the directory");
  cmd->add_flag("--plot", a->plot, "Draw the figures even with output.plots = false");
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  cmd->callback([a] { command_exit_code() = envelope(*a); });
}

}  // namespace rockdem::app
