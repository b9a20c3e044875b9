// `rockdem run CONFIG.toml [--set section.key=value ...] [--out DIR]`: one lab
// test from a config, results written to DIR.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "analysis/curve_analysis.hpp"
#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "geometry/packing.hpp"
#include "io/job_config.hpp"
#include "io/packing_cache.hpp"
#include "io/packing_file.hpp"
#include "io/results.hpp"
#include "io/vtk_writer.hpp"

namespace rockdem::app {

namespace fs = std::filesystem;

namespace {

struct RunArgs {
  std::string config;
  std::vector<std::string> set;
  std::string out;
  std::string tests;  // "tension,ucs": several tests, one subdirectory each
  bool force = false;
  bool quiet = false;
  bool plot = false;
  int threads = -1;
};

struct RunOutcome {
  std::string test;
  CurveAnalysis analysis;
  std::string dir;
};

RunOutcome run_one(const RunArgs& a, const std::vector<std::string>& set, std::string out) {
  Config cfg = Config::load(a.config, set);
  JobConfig job = read_job_config(cfg);
  cfg.reject_unknown();
  const int threads = a.threads >= 0 ? a.threads : job.threads;
  if (threads > 0) set_thread_count(threads);
  if (out.empty()) out = job.output.dir;
  if (out.empty())
    out = (fs::path("runs") / (fs::path(a.config).stem().string() + "-" + job.job.test)).string();
  prepare_results_dir(out, a.force);

  ProgressLine line("rockdem " + job.job.test, a.quiet);
  const Packing packing = obtain_packing(job.specimen, [&](double f, std::uint64_t steps) {
    line.show(fmt::format("packing {} spheres: {:3.0f}% ({} steps)", job.specimen.packing.count,
                          100 * f, steps));
  });
  line.done();
  write_packing((fs::path(out) / "packing.txt").string(), packing,
                fmt::format("specimen of {}", a.config));
  const PackingReport report = describe_packing(packing);

  // ParaView frames every output.vtk_strain of axial strain (and the last).
  std::unique_ptr<VtkSeries> vtk;
  double next_frame = 0.0;
  RecordHook on_record;
  if (job.output.vtk_strain > 0.0)
    on_record = [&](const Simulation& sim, const LabResult& so_far) {
      const Measurement& m = so_far.series.back();
      if (!vtk) vtk = std::make_unique<VtkSeries>((fs::path(out) / "vtk").string(), sim);
      if (m.axial_strain + 1e-15 < next_frame && so_far.stop_reason.empty()) return;
      vtk->write_frame(sim, so_far.cracks, m.time);
      next_frame = m.axial_strain + job.output.vtk_strain;
    };
  const LabJobResult r =
      run_lab_job(packing, job.job, [&](const Progress& p) { line.lab(p); }, on_record);
  line.done();
  for (const std::string& w : r.warnings) fmt::print(stderr, "rockdem: warning: {}\n", w);

  CurveAnalysisOptions ao;
  ao.compression = job.job.test != "tension";
  const CurveAnalysis an = analyse_curve(r.result.series, ao);

  write_series_csv((fs::path(out) / "series.csv").string(), r.result.series);
  write_cracks_csv((fs::path(out) / "cracks.csv").string(), r.result.cracks);
  SpecimenSummary sp;
  sp.particles = r.particles;
  sp.bonds = r.bonds;
  sp.gamma = r.gamma;
  sp.coordination = r.coordination;
  sp.porosity = report.porosity;
  sp.rmin = r.rmin;
  sp.rmax = r.rmax;
  sp.shape = packing.shape.describe();
  sp.warnings = r.warnings;
  write_summary_json((fs::path(out) / "summary.json").string(), job.job.test, sp, r.result, an, ao,
                     cfg.resolved_json(), thread_count());
  write_file_atomically((fs::path(out) / "config.toml").string(),
                        "# resolved configuration of this run\n" + cfg.resolved_toml());

  const bool tension = job.job.test == "tension";
  fmt::print("{} test on {} spheres (gamma_int {:.3f}, N {:.2f}), {} steps in {}\n",
             job.job.test, r.particles, r.gamma, r.coordination, r.result.steps,
             ProgressLine::duration(r.result.wall_seconds));
  fmt::print("  {} {:.2f} MPa at {:.4f} % strain\n",
             tension ? "tensile strength" : "peak deviator", an.peak_stress / 1e6,
             100 * an.peak_strain);
  fmt::print("  E {:.2f} GPa, nu {:.3f} (fit {:.0f}-{:.0f} % of the peak)\n", an.young_modulus / 1e9,
             an.poisson_ratio, 100 * ao.fit_from, 100 * ao.fit_to);
  if (!tension)
    fmt::print("  crack initiation {:.1f} MPa ({:.2f} of peak), crack damage {:.1f} MPa ({:.2f})\n",
               an.ci_stress / 1e6, an.ci_stress / an.peak_stress, an.cd_stress / 1e6,
               an.cd_stress / an.peak_stress);
  std::size_t shear = 0;
  for (const CrackRecord& c : r.result.cracks) shear += c.event.type == CrackType::kShear;
  fmt::print("  cracks: {} tensile, {} shear; stop: {}\n", r.result.cracks.size() - shear, shear,
             r.result.stop_reason);
  fmt::print("  results in {}\n", out);
  std::fflush(stdout);
  if (job.output.plots || a.plot)
    if (plot_results(out) != 0) throw Error(fmt::format("plotting '{}' failed", out));
  return {job.job.test, an, out};
}

int run(const RunArgs& a) {
  if (a.tests.empty()) {
    run_one(a, a.set, a.out);
    return 0;
  }
  // Several tests on the same specimen: one subdirectory each, then what a
  // lab report gives.
  std::vector<RunOutcome> outcomes;
  std::stringstream list(a.tests);
  const std::string base = a.out.empty()
                               ? (fs::path("runs") / fs::path(a.config).stem()).string()
                               : a.out;
  for (std::string test; std::getline(list, test, ',');) {
    std::vector<std::string> set = a.set;
    set.push_back("test.type=" + test);
    outcomes.push_back(run_one(a, set, (fs::path(base) / test).string()));
  }
  const RunOutcome* tension = nullptr;
  const RunOutcome* ucs = nullptr;
  for (const RunOutcome& o : outcomes) {
    if (o.test == "tension") tension = &o;
    if (o.test == "ucs") ucs = &o;
  }
  fmt::print("\n{}: ", a.config);
  if (ucs)
    fmt::print("E {:.1f} GPa, nu {:.3f} (UCS, {:.0f}-{:.0f} % of the peak), sigma_c {:.1f} MPa",
               ucs->analysis.young_modulus / 1e9, ucs->analysis.poisson_ratio, 10.0, 50.0,
               ucs->analysis.peak_stress / 1e6);
  if (tension) fmt::print("{}sigma_t {:.2f} MPa", ucs ? ", " : "", tension->analysis.peak_stress / 1e6);
  if (ucs && tension && tension->analysis.peak_stress > 0)
    fmt::print(", sigma_c/sigma_t {:.1f}", ucs->analysis.peak_stress / tension->analysis.peak_stress);
  fmt::print("\n");
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run one lab test from a TOML config");
  cmd->add_option("config", a->config, "TOML configuration file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", a->set, "Override a config value: section.key=value (repeatable)");
  cmd->add_option("--out", a->out, "Results directory (default: output.dir or runs/NAME-TEST)");
  cmd->add_option("--tests", a->tests,
                  "Several tests on the same specimen, e.g. tension,ucs: one subdirectory each "
                  "and a combined report");
  cmd->add_flag("--force", a->force, "Replace the results already in the directory");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: engine.threads, or all)");
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  cmd->add_flag("--plot", a->plot, "Draw the PNG figures at the end (as rockdem plot)");
  cmd->callback([a] { std::exit(run(*a)); });
}

}  // namespace rockdem::app
