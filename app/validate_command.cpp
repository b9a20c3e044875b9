// `rockdem validate`: the paper's studies on rockdem's own 10 000-sphere
// specimens, written up as docs/VALIDATION.md (paper value, rockdem value,
// difference, what ran and how long). Every run is a `rockdem run` of an
// example config with overrides, so each row can be rerun by hand; finished
// runs are kept in the output directory and reused when the command is run
// again (--fresh runs everything anew).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "analysis/envelope_fits.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/job_farm.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/units.hpp"
#include "io/job_config.hpp"
#include "io/packing_cache.hpp"
#include "io/results.hpp"

namespace rockdem::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kQuickOut = "runs/validation-quick";

// What an interrupted validation says.
std::string how_validate_continues() {
  return how_it_continues("validate", "", "the finished runs are reused");
}

struct ValidateArgs {
  std::string out = "runs/validation";
  std::string report = (fs::path(ROCKDEM_SOURCE_DIR) / "docs" / "VALIDATION.md").string();
  bool quick = false;  // 800 spheres: to try the pipeline, not to validate
  bool fresh = false;
  bool report_only = false;  // no new runs: report what has finished
  int concurrent = 0;
};

// One run of the validation.
struct Job {
  std::string id;      // directory name
  std::string config;  // example config
  std::vector<std::string> set;
};

// What the report needs of a finished run (kept as result.txt).
struct Result {
  std::map<std::string, double> v;
  double get(const std::string& k) const {
    auto it = v.find(k);
    return it == v.end() ? std::nan("") : it->second;
  }
};

std::string examples(const char* name) {
  return (fs::path(ROCKDEM_SOURCE_DIR) / "examples" / name).string();
}

void save_result(const std::string& path, const Result& r) {
  std::string s;
  for (const auto& [k, x] : r.v) s += fmt::format("{} {:.17g}\n", k, x);
  write_file_atomically(path, s);
}

bool load_result(const std::string& path, Result& r) {
  r.v = key_values_in(read_text_if_any(path));
  return !r.v.empty();
}

class Runner {
 public:
  Runner(const ValidateArgs& a, std::vector<std::string> common)
      : a_(a), common_(std::move(common)) {}

  // Runs the jobs on the job farm (threads here, or MPI ranks), reusing
  // finished ones. A run that fails does not stop the others; the failures
  // are reported once all have finished (a rerun runs only them).
  void run(const std::vector<Job>& jobs) {
    // Make the packings first, one at a time (the cache is shared).
    if (!a_.report_only)
      for (const Job& j : jobs) {
        Config c = Config::load(j.config, with_common(j.set));
        obtain_packing(read_job_config(c).specimen);
      }
    std::vector<RunJob> todo;
    std::vector<const Job*> todo_jobs;
    for (const Job& j : jobs) {
      const std::string dir = (fs::path(a_.out) / j.id).string();
      const std::vector<std::string> set = with_common(j.set);
      std::string cmd = "rockdem run " + fs::relative(j.config, ROCKDEM_SOURCE_DIR).string();
      for (const auto& s : set) cmd += " --set " + s;
      commands_[j.id] = cmd;
      // Reused only when it ran this very config: a --quick trial's result
      // was read as a 10 000-sphere run's, and the other way round.
      Result r;
      const bool has_result = !a_.fresh && load_result((fs::path(dir) / "result.txt").string(), r);
      const std::string why_not =
          has_result ? why_not_reused(
                           dir, resolved_config(j.config, set),
                           fmt::format("the one validate{} runs there", a_.quick ? " --quick" : ""))
                     : std::string();
      const bool finished = has_result && why_not.empty();
      if (has_result && !finished && !a_.report_only)
        throw Error(fmt::format(
            "{} holds a finished run {}: give validate another --out, or --fresh to run it anew",
            dir, why_not));
      if (finished || a_.report_only) {
        results_[j.id] = finished ? r : Result{};
        if (!finished) missing_.push_back(j.id);
        if (has_result && !finished) {
          not_reusable_.push_back(j.id);
          fmt::print(stderr, "validate: {} holds a run {}: not reported\n", dir, why_not);
        }
        continue;
      }
      RunJob rj;
      rj.args.config = j.config;
      rj.args.force = true;
      rj.args.quiet = true;
      rj.set = set;
      rj.dir = dir;
      if (!a_.fresh && continue_from_checkpoint(rj))
        fmt::print("validate: {} continues from its checkpoint\n", j.id);
      todo.push_back(std::move(rj));
      todo_jobs.push_back(&j);
    }
    FarmPlan plan;
    plan.concurrent = a_.concurrent;
    std::vector<std::string> failures;
    std::size_t interrupted = 0;
    run_on_farm(todo, plan, [&](std::size_t k, const RunOutcome& o, const std::string& error) {
      const Job& j = *todo_jobs[k];
      if (!error.empty()) {
        failures.push_back(j.id + ": " + error);
        fmt::print(stderr, "validate: {} failed: {}\n", j.id, error);
        return;
      }
      if (o.interrupted) {  // its checkpoint is in its directory; no result yet
        ++interrupted;
        return;
      }
      const Result r = result_of(o);
      save_result((fs::path(todo[k].dir) / "result.txt").string(), r);
      results_[j.id] = r;
      fmt::print("validate: {} done ({:.0f} s)\n", j.id, r.get("seconds"));
      std::fflush(stdout);
    });
    if (interrupted > 0)
      throw Interrupted(fmt::format("interrupted: {} of {} runs left to finish; {}", interrupted,
                                    todo.size(), how_validate_continues()));
    throw_if_any_failed(failures, todo.size(), "runs", a_.out);
  }

  const Result& operator[](const std::string& id) const { return results_.at(id); }
  // The runs a --report-only report lacks, in the order of the jobs.
  const std::vector<std::string>& missing() const { return missing_; }
  // Of those, the ones whose directory holds a run of another config.
  const std::vector<std::string>& not_reusable() const { return not_reusable_; }
  std::string command(const std::string& id) const { return commands_.at(id); }

 private:
  static std::string resolved_config(const std::string& config,
                                     const std::vector<std::string>& set) {
    Config c = Config::load(config, set);
    read_job_config(c);
    return c.resolved_toml();
  }

  std::vector<std::string> with_common(std::vector<std::string> set) const {
    set.insert(set.begin(), common_.begin(), common_.end());
    return set;
  }

  static Result result_of(const RunOutcome& o) {
    const CurveAnalysis& c = o.analysis;
    Result r;
    r.v = {{"peak", c.peak_stress},
           {"peak_axial", c.peak_axial_stress},
           {"peak_strain", c.peak_strain},
           {"E", c.young_modulus},
           {"nu", c.poisson_ratio},
           {"nu0", c.initial_poisson_ratio},
           {"ci", c.ci_stress},
           {"cd", c.cd_stress},
           {"cd_strain", c.cd_strain},
           {"cracks_ci", double(c.cracks_at_ci)},
           {"cracks_peak", double(c.cracks_at_peak)},
           {"tensile_peak", double(c.tensile_at_peak)},
           {"shear_peak", double(c.shear_at_peak)},
           {"residual", c.residual_stress},
           {"steps", double(o.steps)},
           {"seconds", o.wall_seconds},
           {"N", o.coordination},
           {"gamma", o.gamma},
           {"particles", double(o.particles)}};
    return r;
  }

  const ValidateArgs& a_;
  std::vector<std::string> common_;
  std::map<std::string, Result> results_;
  std::map<std::string, std::string> commands_;
  std::vector<std::string> missing_, not_reusable_;
};

// How far the triaxial tests above the UCS run (axial strain).
constexpr double kHighConfinementStrain = 0.06;

std::string pct(double rockdem, double paper) {
  if (!std::isfinite(rockdem) || !std::isfinite(paper) || paper == 0.0) return "—";
  return fmt::format("{:+.1f} %", 100.0 * (rockdem / paper - 1.0));
}
double mpa(double pa) {
  return pa / kMPa;
}
double gpa(double pa) {
  return pa / kGPa;
}

// A run's figure in the report: `@@FIG:<run>/<file>@@` in the text, resolved
// by with_figures() for each copy of the report.
std::string figure(const std::string& run_id, const std::string& file, const std::string& alt) {
  return fmt::format("![{}](@@FIG:{}/{}@@)", alt, run_id, file);
}

// The report with its figures: beside the runs (runs_dir set) they are the
// runs' own files; in docs/ they are copied to docs/figures/validation-*.png
// so that the page stands without the runs. A figure a run did not draw
// (no Python plotting on the machine) leaves the link and a warning.
std::string with_figures(std::string md, const fs::path& report, const std::string& runs_dir,
                         bool copy) {
  const std::string open = "@@FIG:", close = "@@";
  for (std::size_t at = md.find(open); at != std::string::npos; at = md.find(open, at)) {
    const std::size_t end = md.find(close, at + open.size());
    const std::string rel = md.substr(at + open.size(), end - at - open.size());
    std::string link = rel;
    if (copy) {
      std::string flat = rel;
      std::replace(flat.begin(), flat.end(), '/', '-');
      link = "figures/validation-" + flat;
      const fs::path from = fs::path(runs_dir) / rel, to = report.parent_path() / link;
      std::error_code ec;
      fs::create_directories(to.parent_path(), ec);
      if (!fs::exists(from) || !fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec))
        fmt::print(stderr, "validate: no figure {} (drawn by `rockdem plot {}`)\n", from.string(),
                   from.parent_path().string());
    }
    md.replace(at, end + close.size() - at, link);
  }
  return md;
}

struct Row2 {
  const char* gamma;
  double n_paper, e_eq, t;
};
const Row2 kTable2[] = {
    {"1.00", 6.1, 230e9, 22e6}, {"1.25", 10.0, 112e9, 11.5e6}, {"1.50", 13.8, 68e9, 7e6}};

// An envelope as a directory `rockdem plot` draws (Fig. 12 style), from the
// finished points (ids: the run of each point), against the laboratory
// Hoek-Brown criterion of Lac du Bonnet; the fits use the points up to
// fit_up_to.
void write_envelope_dir(const fs::path& dir, const std::vector<StrengthPoint>& points,
                        const std::vector<std::string>& ids, double fit_up_to = 1e300) {
  std::vector<StrengthPoint> done, fitted;
  std::string csv = "confining_stress,peak_axial_stress,dir\n";
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!std::isfinite(points[k].sigma1)) continue;
    done.push_back(points[k]);
    if (points[k].sigma3 <= fit_up_to) fitted.push_back(points[k]);
    csv += fmt::format("{:.9g},{:.9g},{}\n", points[k].sigma3, points[k].sigma1, ids[k]);
  }
  if (fitted.size() < 3) return;
  fs::create_directories(dir);
  write_file_atomically((dir / "envelope.csv").string(), csv);
  const EnvelopeFits fits{fit_hoek_brown(fitted),
                          true,
                          fit_mohr_coulomb(fitted),
                          fit_bilinear(done),
                          {224e6, 28.0, 1.0},
                          "laboratory, Martin & Chandler (1994)",
                          {}};
  write_envelope_fit_json((dir / "fit.json").string(), fits);
  present_results(dir.string(), true);
}

int validate(const ValidateArgs& a) {
  stop_tests_on_interrupt(how_validate_continues());
  std::vector<std::string> common;
  if (a.quick) common = {"specimen.count=800", "specimen.width=0.0215", "specimen.height=0.043"};
  Runner run(a, common);
  auto table2 = [](const Row2& r) {
    return examples(fmt::format("table2-gamma{}.toml", r.gamma).c_str());
  };

  // 1. Table 2 as printed, in tension.
  std::vector<Job> first;
  for (const Row2& r : kTable2)
    first.push_back({fmt::format("t2-{}-tension-paper", r.gamma), table2(r), {}});
  run.run(first);

  // rockdem's own E_eq and t for each row (the paper adjusted only these two
  // to one macroscopic response; elastic and brittle, both scale exactly).
  std::map<std::string, std::vector<std::string>> adjusted;
  for (const Row2& r : kTable2) {
    const Result& p = run[fmt::format("t2-{}-tension-paper", r.gamma)];
    double e_eq = r.e_eq * 69e9 / p.get("E");
    double t = r.t * 9.3e6 / p.get("peak");
    // (--report-only before those runs: the jobs that follow are listed as
    // missing whatever their parameters; the printed values stand in.)
    if (!std::isfinite(e_eq) || !std::isfinite(t)) {
      e_eq = r.e_eq;
      t = r.t;
    }
    adjusted[r.gamma] = {fmt::format("material.young_eq={:.4g}", e_eq),
                         fmt::format("material.tensile_strength={:.4g}", t)};
  }

  // 2. Everything else; the long triaxial series of Fig. 12 last.
  std::vector<Job> jobs, envelopes;
  for (const Row2& r : kTable2) {
    const std::string g = r.gamma;
    auto with = [&](std::vector<std::string> extra) {
      std::vector<std::string> s = adjusted[g];
      s.insert(s.end(), extra.begin(), extra.end());
      return s;
    };
    jobs.push_back({"t2-" + g + "-tension", table2(r), with({})});
    jobs.push_back({"t2-" + g + "-ucs-mu0.5", table2(r), with({"test.type=ucs"})});
    jobs.push_back(
        {"t2-" + g + "-ucs-mu0", table2(r), with({"test.type=ucs", "test.platen_friction=0"})});
    jobs.push_back({"t2-" + g + "-ucs-phi40", table2(r),
                    with({"test.type=ucs", "material.friction_angle_deg=40"})});
    jobs.push_back({"t2-" + g + "-ucs-ct50", table2(r),
                    with({"test.type=ucs", "material.cohesion_over_tensile=50"})});
    for (int s3 : {10, 30, 60})
      envelopes.push_back(
          {fmt::format("t2-{}-triaxial-{}", g, s3), table2(r),
           with({"test.type=triaxial", fmt::format("test.confining_stress={}e6", s3)})});
  }
  const std::string granite = examples("granite.toml"), printed = examples("granite-table3.toml"),
                    sandstone = examples("sandstone-table3.toml");
  for (const auto& [name, cfg] :
       {std::pair{"granite", granite}, {"granite-printed", printed}, {"sandstone", sandstone}}) {
    jobs.push_back({std::string(name) + "-tension", cfg, {"test.type=tension"}});
    jobs.push_back({std::string(name) + "-ucs", cfg, {"test.type=ucs"}});
  }
  // Quasi-static? Each test's slow-rate reference, a constant half of the
  // base rate, against the default adaptive rate (up to 4x the base while
  // nothing breaks, down to 1/4 while cracking; docs/loading_rate.md).
  jobs.push_back({"granite-tension-half-rate",
                  granite,
                  {"test.type=tension", "test.loading=constant", "test.strain_per_transit=1e-6"}});
  jobs.push_back({"granite-ucs-half-rate",
                  granite,
                  {"test.type=ucs", "test.loading=constant", "test.strain_per_transit=2e-6"}});
  jobs.push_back({"granite-triaxial-5-half-rate",
                  granite,
                  {"test.type=triaxial", "test.confining_stress=5e6", "test.loading=constant",
                   "test.strain_per_transit=2e-6"}});
  // The two of Fig. 20 write ParaView frames: the last one is drawn as the
  // section of the deformation (deformation.png).
  for (int s3 : {5, 20, 60}) {
    Job j{fmt::format("granite-triaxial-{}", s3),
          granite,
          {"test.type=triaxial", fmt::format("test.confining_stress={}e6", s3)}};
    if (s3 == 5) j.set.push_back("output.vtk_strain=0.001");
    jobs.push_back(j);
  }
  // Above the UCS the model hardens (the paper's Fig. 18): 1.2 % strain did
  // not reach the peak at 150 or 300 MPa, nor did 3 % at 300 MPa (it is at
  // 3.5 %, and the shear fault of Fig. 20 forms after it:
  // docs/high_confinement.md), so these may run to 6 %; the stop rule ends
  // them once the stress has fallen after the peak.
  for (int s3 : {150, 300}) {
    Job j{fmt::format("granite-triaxial-{}", s3),
          granite,
          {"test.type=triaxial", fmt::format("test.confining_stress={}e6", s3),
           fmt::format("test.max_strain={}", kHighConfinementStrain)}};
    if (s3 == 300) j.set.push_back("output.vtk_strain=0.005");
    jobs.push_back(j);
  }
  jobs.insert(jobs.end(), envelopes.begin(), envelopes.end());
  run.run(jobs);

  // --- the report ---
  std::string md;
  auto line = [&](const std::string& s) { md += s + "\n"; };
  // A run's crack history, crack map and section of its deformation side by side.
  auto crack_figures = [&](const std::string& id) {
    line(fmt::format("| {} | {} | {} |", figure(id, "cracks.png", "crack history"),
                     figure(id, "crack_map.png", "crack map"),
                     figure(id, "deformation.png", "deformation section")));
    line("|---|---|---|");
    line("");
  };
  double run_seconds = 0.0;
  for (const auto& list : {first, jobs})
    for (const Job& j : list)
      if (std::isfinite(run[j.id].get("seconds"))) run_seconds += run[j.id].get("seconds");
  const double hours = run_seconds / 3600;
  line("# rockdem against the paper");
  line("");
  line(fmt::format(
      "Produced by `rockdem validate{}` ({}). Every number below comes from a run of "
      "this command on rockdem's own specimen{}: the default packing (seed 1, Rmax/Rmin "
      "= 2, prism 1:1:2), generated by `rockdem pack`. Each row names the command that "
      "ran it (from the repository root) and its wall time on the 2-core machine of "
      "bench/RESULTS.md; the raw results are in `{}/`. Paper values are from "
      "`shared/paper/TARGETS.md`. The runs' wall times add up to {:.1f} h (by default as "
      "many run at once as there are cores, one thread each; `rockdem validate` reuses the "
      "runs that have finished). The law is YADE's JCFpm (docs/PARITY.md) and the tests load "
      "at the adaptive rate (docs/loading_rate.md).",
      a.quick ? " --quick" : "",
      a.quick ? "800 spheres: a trial of the pipeline, not a validation" : "10 000 spheres",
      a.quick ? " of 800 spheres" : " of 10 000 spheres", a.out, hours));
  line("");
  if (!run.missing().empty()) {
    const auto listed = [](const std::vector<std::string>& ids) {
      std::string text;
      for (const auto& id : ids) text += (text.empty() ? "`" : ", `") + id + "`";
      return text;
    };
    const std::string others =
        run.not_reusable().empty()
            ? ""
            : fmt::format(
                  "Of them, {} {} a run of another configuration or build than this report's, "
                  "whose numbers are not these: remove those directories from `{}` (or "
                  "give another `--out`). ",
                  listed(run.not_reusable()), run.not_reusable().size() == 1 ? "holds" : "hold",
                  a.out);
    line(fmt::format(
        "**Incomplete report** (`rockdem validate --report-only`): {} of {} runs are missing "
        "and show as `nan` below: {}. {}`rockdem validate` runs them (the others are reused) "
        "and rewrites this file.",
        run.missing().size(), first.size() + jobs.size(), listed(run.missing()), others));
    line("");
  }

  line("## Table 2: one rock, three interaction ranges (direct tension)");
  line("");
  line(
      "The paper adjusted only E_eq and t between the rows to give the same macroscopic response "
      "(E ≈ 69 GPa, σt ≈ 9.3 MPa). rockdem's packing differs from YADE's, so the rows are run "
      "twice: with the paper's values, then with E_eq and t rescaled so the first run's E and σt "
      "land on 69 GPa and 9.3 MPa (both scale exactly in the elastic-brittle law).");
  line("");
  line(
      "| γint | N paper | N rockdem | ΔN | E with paper values [GPa] | σt with paper values [MPa] "
      "| rockdem E_eq, t | E adjusted [GPa] | ΔE | σt adjusted [MPa] | Δσt | run |");
  line("|---|---|---|---|---|---|---|---|---|---|---|---|");
  for (const Row2& r : kTable2) {
    const Result& p = run[fmt::format("t2-{}-tension-paper", r.gamma)];
    const Result& q = run[fmt::format("t2-{}-tension", r.gamma)];
    const auto& adj = adjusted[r.gamma];
    line(
        fmt::format("| {} | {} | {:.2f} | {} | {:.1f} | {:.2f} | {}, {} | {:.1f} | {} | {:.2f} | "
                    "{} | `{}` ({:.0f} s) |",
                    r.gamma, r.n_paper, q.get("N"), pct(q.get("N"), r.n_paper), gpa(p.get("E")),
                    mpa(p.get("peak")), adj[0].substr(adj[0].find('=') + 1),
                    adj[1].substr(adj[1].find('=') + 1), gpa(q.get("E")), pct(q.get("E"), 69e9),
                    mpa(q.get("peak")), pct(q.get("peak"), 9.3e6),
                    run.command(fmt::format("t2-{}-tension", r.gamma)), q.get("seconds")));
  }
  line("");

  line("## Fig. 7 and Fig. 9: platen friction and σc/σt against N");
  line("");
  line(
      "Adjusted Table 2 rows, uniaxial compression. The paper: any μ > 0 raises the UCS over "
      "frictionless platens for every N, the more so the stronger; σc/σt rises with N.");
  line("");
  line(
      "| γint | N | UCS μ = 0 [MPa] | UCS μ = 0.5 [MPa] | gain | σt [MPa] | σc/σt (μ = 0.5) | runs "
      "|");
  line("|---|---|---|---|---|---|---|---|");
  for (const Row2& r : kTable2) {
    const std::string g = r.gamma;
    const Result &u0 = run["t2-" + g + "-ucs-mu0"], &u5 = run["t2-" + g + "-ucs-mu0.5"],
                 &t = run["t2-" + g + "-tension"];
    line(fmt::format(
        "| {} | {:.2f} | {:.1f} | {:.1f} | {} | {:.2f} | {:.1f} | {:.0f} s + {:.0f} s |", g,
        u5.get("N"), mpa(u0.get("peak")), mpa(u5.get("peak")), pct(u5.get("peak"), u0.get("peak")),
        mpa(t.get("peak")), u5.get("peak") / t.get("peak"), u0.get("seconds"), u5.get("seconds")));
  }
  line("");
  line(fmt::format("Commands: `{}`, and the same with `--set test.platen_friction=0`.",
                   run.command("t2-1.50-ucs-mu0.5")));
  line("");

  line("## Figs. 10 and 11: σc/σt against φ and against c/t");
  line("");
  line(
      "The paper: φ barely changes σc/σt; c/t does little at N = 6.1 (σc/σt saturates near 5) "
      "while at high N σc/σt passes 20. Checked here: σc/σt at N ≈ 6 with high c/t stays below 7, "
      "at N ≈ 13.8 with high c/t it exceeds 15.");
  line("");
  line("| γint | N | σc/σt, φ = 25°, c/t = 10 | φ = 40° | c/t = 50 |");
  line("|---|---|---|---|---|");
  for (const Row2& r : kTable2) {
    const std::string g = r.gamma;
    const double st = run["t2-" + g + "-tension"].get("peak");
    line(fmt::format("| {} | {:.2f} | {:.1f} | {:.1f} | {:.1f} |", g,
                     run["t2-" + g + "-ucs-mu0.5"].get("N"),
                     run["t2-" + g + "-ucs-mu0.5"].get("peak") / st,
                     run["t2-" + g + "-ucs-phi40"].get("peak") / st,
                     run["t2-" + g + "-ucs-ct50"].get("peak") / st));
  }
  line("");
  line(fmt::format("Commands: `{}`; `{}`.", run.command("t2-1.50-ucs-phi40"),
                   run.command("t2-1.50-ucs-ct50")));
  line("");

  line("## Fig. 12: envelopes for the three N");
  line("");
  line(
      "Peak σ1 [MPa] (σ3 = 0 is the UCS between μ = 0.5 platens); Hoek–Brown fit with s = 1; the "
      "paper: linear at N = 6.1, non-linear (Hoek–Brown-like) for γint > 1. Lac du Bonnet "
      "reference: σc = 224 MPa, m = 28, s = 1.");
  line("");
  line(
      "| γint | σ3 = 0 | 10 | 30 | 60 | Hoek–Brown σc [MPa], m | Mohr–Coulomb c [MPa], φ [°] | "
      "curvature: slope 0-10 / 30-60 |");
  line("|---|---|---|---|---|---|---|---|");
  for (const Row2& r : kTable2) {
    const std::string g = r.gamma;
    std::vector<StrengthPoint> pts{{0.0, run["t2-" + g + "-ucs-mu0.5"].get("peak_axial")}};
    for (int s3 : {10, 30, 60})
      pts.push_back({s3 * kMPa, run[fmt::format("t2-{}-triaxial-{}", g, s3)].get("peak_axial")});
    write_envelope_dir(fs::path(a.out) / ("t2-" + g + "-envelope"), pts,
                       {"t2-" + g + "-ucs-mu0.5", "t2-" + g + "-triaxial-10",
                        "t2-" + g + "-triaxial-30", "t2-" + g + "-triaxial-60"});
    const HoekBrown hb = fit_hoek_brown(pts);
    const MohrCoulomb mc = fit_mohr_coulomb(pts);
    const double s_low = (pts[1].sigma1 - pts[0].sigma1) / (pts[1].sigma3 - pts[0].sigma3);
    const double s_high = (pts[3].sigma1 - pts[2].sigma1) / (pts[3].sigma3 - pts[2].sigma3);
    // A fit that is no envelope (coarse --quick specimens) is shown as none.
    const std::string hb_text = envelope_problem(hb).empty()
                                    ? fmt::format("{:.0f}, {:.1f}", mpa(hb.sigma_c), hb.m)
                                    : "none";
    const std::string mc_text =
        envelope_problem(mc).empty()
            ? fmt::format("{:.1f}, {:.1f}", mpa(mc.cohesion), rad_to_deg(mc.friction_angle))
            : "none";
    line(fmt::format("| {} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {} | {} | {:.2f} / {:.2f} |", g,
                     mpa(pts[0].sigma1), mpa(pts[1].sigma1), mpa(pts[2].sigma1), mpa(pts[3].sigma1),
                     hb_text, mc_text, s_low, s_high));
  }
  line("");
  line(fmt::format("Command of a point: `{}`.", run.command("t2-1.50-triaxial-30")));
  line("");

  line("## Table 3: the calibrated rocks");
  line("");
  line(
      "Table 1 (laboratory, Lac du Bonnet): E 69 GPa, ν 0.26, σc 200 MPa, σt 9.3 MPa; the "
      "paper's granite model: UCS ≈ 190 MPa, σc/σt ≈ 20; sandstone model σc/σt ≈ 10. "
      "`granite` is Table 3 with c = 160 MPa (see examples/granite.toml for why), "
      "`granite-printed` is Table 3 as printed (c = 1600 MPa).");
  line("");
  line(
      "| rock | N | E [GPa] (UCS, 10-50 %) | ν (10-50 %) | ν (10-25 %) | σt [MPa] | σc [MPa] | "
      "σc/σt | target σc/σt | time |");
  line("|---|---|---|---|---|---|---|---|---|---|");
  for (const auto& [name, target] :
       {std::pair{"granite", 20.0}, {"granite-printed", 20.0}, {"sandstone", 10.0}}) {
    const Result &t = run[std::string(name) + "-tension"], &u = run[std::string(name) + "-ucs"];
    line(fmt::format(
        "| {} | {:.2f} | {:.1f} | {:.3f} | {:.3f} | {:.2f} | {:.1f} | {:.1f} | {:.0f} | {:.0f} s |",
        name, u.get("N"), gpa(u.get("E")), u.get("nu"), u.get("nu0"), mpa(t.get("peak")),
        mpa(u.get("peak")), u.get("peak") / t.get("peak"), target,
        t.get("seconds") + u.get("seconds")));
  }
  line("");
  line(fmt::format(
      "Granite differences: UCS {} against 190 MPa, σt {} against 9.3 MPa, E {} "
      "against 69 GPa, ν {} against 0.26. Commands: `{}`, `{}`.",
      pct(run["granite-ucs"].get("peak"), 190e6), pct(run["granite-tension"].get("peak"), 9.3e6),
      pct(run["granite-ucs"].get("E"), 69e9), pct(run["granite-ucs"].get("nu"), 0.26),
      run.command("granite-tension"), run.command("granite-ucs")));
  line("");

  line("## Quasi-static: the default loading rate against a slow constant rate");
  line("");
  line(
      "Each test at its default (the adaptive rate of docs/loading_rate.md) and at a constant "
      "half of its base rate, the slow-rate reference; the granite of examples/granite.toml.");
  line("");
  line(
      "| test | default: peak [MPa], steps | half rate, constant: peak [MPa], steps | peak "
      "difference | steps saved |");
  line("|---|---|---|---|---|");
  for (const auto& [name, id] : {std::pair{"direct tension", "granite-tension"},
                                 {"UCS", "granite-ucs"},
                                 {"triaxial σ3 = 5 MPa (σ1 − σ3)", "granite-triaxial-5"}}) {
    const Result &d = run[id], &h = run[std::string(id) + "-half-rate"];
    line(fmt::format("| {} | {:.2f}, {:.0f} | {:.2f}, {:.0f} | {} | {:.1f}× |", name,
                     mpa(d.get("peak")), d.get("steps"), mpa(h.get("peak")), h.get("steps"),
                     pct(d.get("peak"), h.get("peak")), h.get("steps") / d.get("steps")));
  }
  line("");
  line(fmt::format(
      "A UCS peak of one specimen is chaotic: near 0.28 % strain a local failure either runs "
      "away or is arrested and the specimen reloads, so that single runs at one rate differ by "
      "up to 15 % when only the time step changes by 2 %, while the rising curve agrees within "
      "0.9 % to 70 % of the peak at every rate (docs/loading_rate.md measures it at four rates "
      "and, for the default and the half rate, over eight time steps: their means are 1.1 % "
      "apart with a standard error of 2.8 %). The triaxial peak at σ3 = 5 MPa scatters by a few "
      "per cent too (local failures before the peak): docs/loading_rate.md has both rates at "
      "three time steps. Commands: `{}` ({:.0f} s), `{}` ({:.0f} s), `{}` ({:.0f} s).",
      run.command("granite-tension-half-rate"), run["granite-tension-half-rate"].get("seconds"),
      run.command("granite-ucs-half-rate"), run["granite-ucs-half-rate"].get("seconds"),
      run.command("granite-triaxial-5-half-rate"),
      run["granite-triaxial-5-half-rate"].get("seconds")));
  line("");
  line("## Resolution");
  line("");
  line(
      "The granite with more and smaller spheres in the same prism (several packing seeds "
      "each) is docs/resolution.md (`rockdem study resolution`); the same granite at a fixed "
      "grain size in specimens of several widths, against the size effect of rock, is "
      "docs/size.md (`rockdem study size`).");
  line("");
  line("## Section 4.1: fracturing of the granite at σ3 = 5 MPa");
  line("");
  const Result& f = run["granite-triaxial-5"];
  line("| quantity | paper | rockdem | difference |");
  line("|---|---|---|---|");
  line(fmt::format("| σci / σpk | 1/3 | {:.2f} | {} |", f.get("ci") / f.get("peak"),
                   pct(f.get("ci") / f.get("peak"), 1.0 / 3)));
  line(fmt::format("| cracks at σci / cracks at peak | ≈ 2 % | {:.1f} % | — |",
                   100 * f.get("cracks_ci") / f.get("cracks_peak")));
  line(fmt::format("| σcd / σpk | 2/3 (lab 0.7) | {:.2f} | {} |", f.get("cd") / f.get("peak"),
                   pct(f.get("cd") / f.get("peak"), 2.0 / 3)));
  line(fmt::format("| axial strain at σcd | 0.32 % | {:.3f} % | {} |", 100 * f.get("cd_strain"),
                   pct(f.get("cd_strain"), 0.0032)));
  line(fmt::format("| crack type at peak | tensile only | {:.0f} tensile, {:.0f} shear | — |",
                   f.get("tensile_peak"), f.get("shear_peak")));
  line(fmt::format("| peak σ1 [MPa] | — | {:.1f} | — |", mpa(f.get("peak_axial"))));
  line("");
  line(fmt::format(
      "σci is where the volumetric strain leaves its linear trend of 10-25 % of the peak "
      "by 3 %; σcd is its reversal. Command: `{}` ({:.0f} s).",
      run.command("granite-triaxial-5"), f.get("seconds")));
  line("");
  line(
      "Fig. 17: the crack history at σ3 = 5 MPa with the phases II (linear elastic, to σci), III "
      "(stable crack growth, to σcd) and IV (unstable, to the peak); phase I, the closure of "
      "pre-existing cracks, has no counterpart in a specimen whose bonds are all intact at the "
      "start. Beside it the cracks of the central third of the specimen and the section y = "
      "depth / 2 of the last frame, each sphere coloured by its displacement beyond the "
      "specimen's best-fit homogeneous deformation and by its broken bonds (Fig. 20, left: "
      "the paper's axial splitting).");
  line("");
  crack_figures("granite-triaxial-5");

  line("## Section 4.2: high confinement");
  line("");
  std::vector<StrengthPoint> g{{0.0, run["granite-ucs"].get("peak_axial")}};
  for (int s3 : {5, 20, 60, 150, 300})
    g.push_back({s3 * kMPa, run[fmt::format("granite-triaxial-{}", s3)].get("peak_axial")});
  const BilinearEnvelope bi = fit_bilinear(g);
  const HoekBrown ghb = fit_hoek_brown({g.begin(), g.begin() + 4});
  line("| σ3 [MPa] | 0 | 5 | 20 | 60 | 150 | 300 |");
  line("|---|---|---|---|---|---|---|");
  std::string row = "| peak σ1 [MPa] |", at = "| axial strain at the peak |";
  for (const auto& p : g) row += fmt::format(" {:.0f} |", mpa(p.sigma1));
  at += fmt::format(" {:.2f} % |", 100 * run["granite-ucs"].get("peak_strain"));
  std::vector<int> unreached;
  for (int s3 : {5, 20, 60, 150, 300}) {
    const double e = run[fmt::format("granite-triaxial-{}", s3)].get("peak_strain");
    at += fmt::format(" {:.2f} % |", 100 * e);
    if (s3 >= 150 && e >= 0.99 * kHighConfinementStrain) unreached.push_back(s3);
  }
  line(row);
  line(at);
  line("");
  for (int s3 : unreached)
    line(fmt::format(
        "At σ3 = {} MPa the stress still rose at {:.0f} % axial strain, where the test stops: "
        "its \"peak\" is the stress there, a lower bound of the strength.",
        s3, 100 * kHighConfinementStrain));
  if (!unreached.empty()) line("");
  write_envelope_dir(fs::path(a.out) / "granite-envelope", g,
                     {"granite-ucs", "granite-triaxial-5", "granite-triaxial-20",
                      "granite-triaxial-60", "granite-triaxial-150", "granite-triaxial-300"},
                     60e6);  // as the report: the fits to sigma3 <= 60 MPa
  const Result& h = run["granite-triaxial-300"];
  line(fmt::format(
      "Hoek–Brown fit to σ3 ≤ 60 MPa: σc {:.0f} MPa, m {:.1f} (laboratory: 224 MPa, m = 28). "
      "Bilinear fit: slope {:.2f} below σ3 = {:.0f} MPa, {:.2f} above (paper: the slope "
      "changes near the UCS, ≈ 190 MPa). At 300 MPa, at the peak: {:.0f} shear and {:.0f} "
      "tensile cracks, ratio {:.2f} (paper ≈ 2; docs/high_confinement.md runs this test to "
      "its peak and measures the ratio against c/t). Command: `{}` ({:.0f} s).",
      mpa(ghb.sigma_c), ghb.m, bi.slope_low, mpa(bi.break_sigma3), bi.slope_high,
      h.get("shear_peak"), h.get("tensile_peak"), h.get("shear_peak") / h.get("tensile_peak"),
      run.command("granite-triaxial-300"), h.get("seconds")));
  line("");
  line(
      "Fig. 19 and Fig. 20 (right): the crack history at σ3 = 300 MPa, the cracks of the "
      "central third of the specimen and the section of the deformation at the end of the "
      "test, past the peak (the paper: an inclined shear fault; the local shear strain shows "
      "it).");
  line("");
  crack_figures("granite-triaxial-300");
  write_file_atomically(a.report, with_figures(md, a.report, a.out, true));
  // The same report as one page beside the runs, with the envelopes' figures.
  fs::create_directories(a.out);
  write_file_atomically((fs::path(a.out) / "report.md").string(),
                        with_figures(md, a.report, a.out, false));
  present_results(a.out, false);
  fmt::print("validation report written to {} and {}\n", a.report,
             (fs::path(a.out) / "report.html").string());
  return 0;
}

}  // namespace

void add_validate_command(CLI::App& app) {
  auto a = std::make_shared<ValidateArgs>();
  CLI::App* cmd =
      app.add_subcommand("validate", "Run the paper's studies and write docs/VALIDATION.md");
  CLI::Option* out =
      cmd->add_option("--out", a->out, "Directory for the runs (reused when run again)")
          ->capture_default_str();
  CLI::Option* report =
      cmd->add_option("--report", a->report, "Markdown report to write")->capture_default_str();
  cmd->add_flag("--quick", a->quick,
                "800-sphere specimens: try the pipeline (not a validation); by default its runs "
                "and report go to " +
                    std::string(kQuickOut) + ", not over the validation's");
  cmd->add_flag("--fresh,--force", a->fresh,
                "Run everything again instead of reusing finished runs (--force as in run and "
                "envelope)");
  cmd->add_flag("--report-only", a->report_only,
                "Start no run: write the report from the finished runs, listing the others");
  cmd->add_option("--concurrent", a->concurrent,
                  "Runs at once, at most the threads (default or 0: one per thread); under mpirun "
                  "one per rank")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->callback([a, out, report] {
    // A trial is no validation: unless told otherwise it neither reuses nor
    // replaces the validation's runs and report (docs/VALIDATION.md).
    if (a->quick && out->count() == 0) a->out = kQuickOut;
    if (a->quick && report->count() == 0) a->report = (fs::path(a->out) / "VALIDATION.md").string();
    command_exit_code() = validate(*a);
  });
}

}  // namespace rockdem::app
