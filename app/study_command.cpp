// `rockdem study resolution CONFIG`: the same rock at several resolutions
// (sphere counts in the same specimen, N held by gamma_int as the config
// asks), several packing seeds each, tension and UCS: E, nu, sigma_t and
// sigma_c against the particles across the specimen, with the seeds'
// scatter and the difference to the finest resolution (the paper's
// Sections 2.1-2.2: resolution-independent from about 10 000 spheres).
// `rockdem study size CONFIG`: the same rock and grain size in specimens of
// several widths (the sphere count grows with the volume): the strength
// against the specimen size, beside the size effect of real rock, Hoek and
// Brown's sigma_c(d) = sigma_c(50 mm) (50 mm / d)^0.18.
// Every run is a `rockdem run` into its own directory, kept and reused when
// the command is run again with the same config (--fresh: all anew). The
// table and figure hold every finished run of the study in its directory:
// a study run again with other counts, widths or seeds adds to them.
#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "analysis/curve_analysis.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/job_farm.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/units.hpp"
#include "io/build_identity.hpp"
#include "io/config.hpp"
#include "io/job_config.hpp"
#include "io/packing_cache.hpp"
#include "io/results.hpp"

namespace rockdem::app {

namespace fs = std::filesystem;

namespace {

struct StudyArgs {
  std::string config;
  std::vector<std::string> set;
  std::string counts = "2500,5000,10000,20000";
  std::string widths = "0.025,0.035,0.05,0.07";  // [m], the size study
  std::string seeds = "1,2,3";
  std::string tests = "tension,ucs";
  std::string out;
  int threads = 0;
  bool fresh = false, quiet = false;
};

// What the table needs of one run (kept as result.txt beside its results).
struct RunNumbers {
  double young_modulus = NAN, poisson_ratio = NAN, peak = NAN, rmin = NAN, rmax = NAN;
  double seconds = NAN;
  std::uint64_t particles = 0, steps = 0;
  double gamma = NAN, coordination = NAN, interior_coordination = NAN;
  double gauge_young_modulus = NAN;  // the middle half's, without the platen contacts
  // 1: the stress fell from the peak (a strength); 0: it had not when the
  // run stopped (a lower bound); NaN: not written (before 2026-12-21).
  double peak_passed = NAN;
};

bool read_numbers(const fs::path& file, RunNumbers& n) {
  const std::vector<double> v = numbers_in(read_text_if_any(file.string()));
  if (v.size() < 8) return false;
  n.young_modulus = v[0];
  n.poisson_ratio = v[1];
  n.peak = v[2];
  n.rmin = v[3];
  n.rmax = v[4];
  n.seconds = v[5];
  n.particles = static_cast<std::uint64_t>(v[6]);
  n.steps = static_cast<std::uint64_t>(v[7]);
  // The bonding and the gauge's E, written since 2026-12-17: an older run is
  // reused without them.
  const bool bonding = v.size() >= 12;
  n.gamma = bonding ? v[8] : NAN;
  n.coordination = bonding ? v[9] : NAN;
  n.interior_coordination = bonding ? v[10] : NAN;
  n.gauge_young_modulus = bonding ? v[11] : NAN;
  n.peak_passed = v.size() >= 13 ? v[12] : NAN;
  return true;
}

void write_numbers(const fs::path& file, const RunNumbers& n) {
  write_file_atomically(
      file.string(),
      fmt::format(
          "{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.6g} {} {} {:.17g} {:.17g} {:.17g} {:.17g} "
          "{:g}\n",
          n.young_modulus, n.poisson_ratio, n.peak, n.rmin, n.rmax, n.seconds, n.particles, n.steps,
          n.gamma, n.coordination, n.interior_coordination, n.gauge_young_modulus, n.peak_passed));
}

// The specimens of a study: a sphere count with the overrides that make it.
struct StudySpecimen {
  std::string name;  // run directory prefix
  std::size_t count;
  double width;  // [m]
  std::vector<std::string> set;
};

// Resolution: the config's specimen with each count.
std::vector<StudySpecimen> resolution_specimens(const std::string& counts, double width) {
  std::vector<StudySpecimen> out;
  for (std::size_t n : positive_comma_separated<std::size_t>(counts, "counts"))
    out.push_back({fmt::format("n{}", n), n, width, {fmt::format("specimen.count={}", n)}});
  require_distinct(out, counts, "counts", [](const StudySpecimen& s) { return s.count; });
  return out;
}

// Size: the config's specimen scaled to each width, its proportions kept,
// and the count scaled with the volume so that the spheres keep their size.
std::vector<StudySpecimen> size_specimens(const std::string& widths, const PackingOptions& base) {
  const SpecimenShape& sh = base.shape;
  std::vector<StudySpecimen> out;
  for (double w : positive_comma_separated<double>(widths, "widths")) {
    if (w > kLargestLabSpecimen)
      throw Error(
          fmt::format("--widths: {} m is not a laboratory specimen (widths are in metres, "
                      "e.g. 0.025,0.05)",
                      w));
    const double f = w / sh.wx;
    const auto n = static_cast<std::size_t>(std::llround(double(base.count) * f * f * f));
    if (n < 100)
      throw Error(fmt::format("--widths: {} m holds only {} spheres of the config's size", w, n));
    StudySpecimen s{fmt::format("w{:g}mm", 1e3 * w), n, w, {}};
    s.set = {fmt::format("specimen.count={}", n), fmt::format("specimen.width={:.9g}", w),
             fmt::format("specimen.height={:.9g}", sh.height * f)};
    if (!sh.is_cylinder()) s.set.push_back(fmt::format("specimen.depth={:.9g}", sh.wy * f));
    out.push_back(std::move(s));
  }
  // By the run's name: two widths that round to one name would share its runs.
  require_distinct(out, widths, "widths", [](const StudySpecimen& s) { return s.name; });
  return out;
}

int series_study(const StudyArgs& a, bool size) {
  stop_runs_on_interrupt();  // a packing being made is finished first, then no run starts
  if (a.threads > 0) set_thread_count(a.threads);
  const auto seeds = positive_comma_separated<std::uint64_t>(a.seeds, "seeds");
  require_distinct(seeds, a.seeds, "seeds", seed_name);
  const std::vector<std::string> tests = test_list(a.tests);
  Config base = Config::load(a.config, a.set);
  const JobConfig job = read_job_config(base);
  base.reject_unknown();
  if (!job.specimen.packing_file.empty())
    throw Error(fmt::format(
        "{}: the {} study makes its own packings (count, size and seed vary), but the config "
        "reads the packing '{}': remove specimen.packing",
        a.config, size ? "size" : "resolution", job.specimen.packing_file));
  const PackingOptions& packing = job.specimen.packing;
  const std::vector<StudySpecimen> specimens =
      size ? size_specimens(a.widths, packing) : resolution_specimens(a.counts, packing.shape.wx);
  const std::string kind = size ? "size" : "resolution";
  const std::string out =
      a.out.empty()
          ? (fs::path("runs") / (fs::path(a.config).stem().string() + "-" + kind)).string()
          : a.out;
  fs::create_directories(out);
  const std::string continues = how_it_continues("study", out, "the finished runs are reused");
  stop_tests_on_interrupt(continues);
  if (size)
    fmt::print("size study of {}: widths {} m (the spheres of {} in {}) x {} seeds x {}\n",
               a.config, a.widths, packing.count, packing.shape.describe(), seeds.size(), a.tests);
  else
    fmt::print("resolution study of {}: {} spheres x {} seeds x {}, the specimen {}\n", a.config,
               a.counts, seeds.size(), a.tests, packing.shape.describe());

  // Every run of the study: reused when it finished with this very config,
  // else a job for the farm (one at a time here, one per rank under MPI).
  struct Row {
    std::string name, test;
    const StudySpecimen* specimen;
    std::uint64_t seed;
    RunNumbers r;
    bool reused = false, finished = false;
    bool earlier = false;  // not in this invocation's grid: a run an earlier one left
  };
  auto run_set = [&](const StudySpecimen& sp, std::uint64_t seed, const std::string& test) {
    std::vector<std::string> set = a.set;
    set.insert(set.end(), sp.set.begin(), sp.set.end());
    set.push_back(fmt::format("specimen.seed={}", seed));
    set.push_back("test.type=" + test);
    return set;
  };
  // Finished in dir with the config c (the one the study would run there)?
  auto finished_as = [&](const fs::path& dir, const Config& c, RunNumbers& r) {
    return read_numbers(dir / "result.txt", r) && ran_config_in(dir.string(), c.resolved_toml());
  };
  std::vector<Row> rows;
  std::vector<RunJob> todo;
  std::vector<std::size_t> todo_rows;
  for (const StudySpecimen& sp : specimens)
    for (std::uint64_t seed : seeds)
      for (const std::string& test : tests) {
        Row row{fmt::format("{}-seed{}-{}", sp.name, seed, test), test, &sp, seed, {}};
        const fs::path dir = fs::path(out) / row.name;
        const std::vector<std::string> set = run_set(sp, seed, test);
        Config c = Config::load(a.config, set);
        const JobConfig jc = read_job_config(c);
        c.reject_unknown();
        row.reused = row.finished = !a.fresh && finished_as(dir, c, row.r);
        RunNumbers other;
        if (!row.reused && !a.fresh && read_numbers(dir / "result.txt", other))
          throw Error(fmt::format(
              "{} holds a finished run {}: give the study another --out, or --fresh to replace "
              "the runs of its grid",
              dir.string(),
              why_not_reused(dir.string(), c.resolved_toml(), "this study's for that run")));
        if (!row.reused) {
          fs::remove(dir / "result.txt");  // an interrupted run leaves nothing that looks finished
          // One at a time, before the runs: the packing cache is shared.
          ProgressLine line("rockdem study", a.quiet);
          obtain_packing(jc.specimen, [&](const std::string& what, std::uint64_t steps) {
            line.show(fmt::format("packing {} spheres, seed {}: {} ({} steps)", sp.count, seed,
                                  what, steps));
          });
          line.done();
          RunJob job;
          job.args.config = a.config;
          job.args.force = true;
          job.args.quiet = a.quiet;
          job.args.threads = a.threads > 0 ? a.threads : -1;
          job.args.figures =
              false;  // each run gets its report.html; the study draws its own figure
          job.set = set;
          job.dir = dir.string();
          if (!a.fresh && continue_from_checkpoint(job))
            fmt::print("  {}: continues from its checkpoint\n", row.name);
          todo.push_back(std::move(job));
          todo_rows.push_back(rows.size());
        }
        rows.push_back(std::move(row));
      }
  // The study's runs that earlier invocations left in the directory with
  // other counts (widths) or seeds, finished with the config this one would
  // give them: they stay in the table and figure (a study extended by a few
  // seeds at one resolution keeps the rest). --fresh tabulates its grid only.
  std::deque<StudySpecimen> earlier_specimens;  // stable addresses for the rows
  if (!a.fresh) {
    const std::regex named(size ? R"(w([0-9.]+)mm-seed([0-9]+)-(tension|ucs|triaxial))"
                                : R"(n([0-9]+)-seed([0-9]+)-(tension|ucs|triaxial))");
    std::vector<fs::path> dirs;
    for (const fs::directory_entry& e : fs::directory_iterator(out))
      if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& dir : dirs) {
      const std::string name = dir.filename().string();
      std::smatch m;
      if (!std::regex_match(name, m, named)) continue;
      if (std::any_of(rows.begin(), rows.end(), [&](const Row& r) { return r.name == name; }))
        continue;
      std::vector<StudySpecimen> sp;
      Row row{name, m[3].str(), nullptr, 0, {}};
      try {  // a name no run of this study has (a count of 0, a seed too large) is not one
        sp = size ? size_specimens(fmt::format("{}", std::stod(m[1]) / 1e3), packing)
                  : resolution_specimens(m[1].str(), packing.shape.wx);
        if (sp.size() != 1 || sp[0].name + "-" != name.substr(0, sp[0].name.size() + 1)) continue;
        row.seed = std::stoull(m[2]);
        Config c = Config::load(a.config, run_set(sp[0], row.seed, row.test));
        read_job_config(c);  // resolves the defaults, as for a run of the grid
        if (!finished_as(dir, c, row.r)) continue;  // another config's run: not this study's
      } catch (const std::exception&) {
        continue;
      }
      earlier_specimens.push_back(std::move(sp[0]));
      row.specimen = &earlier_specimens.back();
      row.reused = row.finished = row.earlier = true;
      rows.push_back(std::move(row));
    }
  }
  std::size_t done = 0, reused = 0, earlier = 0;
  auto show = [&](const Row& row) {
    ++done;
    // Uniform radii in [Rmin, Rmax]: the mean diameter is Rmin + Rmax.
    const RunNumbers& r = row.r;
    fmt::print(
        "  [{}/{}] {}: {} spheres, {:.1f} across, E {:.1f} GPa, nu {:.3f}{}, peak {:.2f} MPa{}{}\n",
        done, rows.size(), row.name, r.particles, row.specimen->width / (r.rmin + r.rmax),
        r.young_modulus / kGPa, r.poisson_ratio,
        not_elastic_note(is_elastic_poisson_ratio(r.poisson_ratio)), r.peak / kMPa,
        not_a_peak_note(r.peak_passed != 0.0),  // NaN (not written): no word
        row.earlier  ? " (an earlier run)"
        : row.reused ? " (reused)"
                     : "");
    std::fflush(stdout);
  };
  for (const Row& row : rows)
    if (row.reused) {
      ++(row.earlier ? earlier : reused);
      show(row);
    }
  bool interrupted = false;
  std::vector<std::string> failures;
  FarmPlan plan;
  plan.concurrent = 1;  // each run on all the threads, its progress line shown
  run_on_farm(todo, plan, [&](std::size_t k, const RunOutcome& o, const std::string& error) {
    Row& row = rows[todo_rows[k]];
    if (!error.empty() || o.interrupted) {
      interrupted = interrupted || o.interrupted;
      if (!error.empty()) failures.push_back(row.name + ": " + error);
      return;
    }
    row.r = {o.analysis.young_modulus,
             o.analysis.poisson_ratio,
             o.analysis.peak_stress,
             o.rmin,
             o.rmax,
             o.wall_seconds,
             o.particles,
             o.steps,
             o.gamma,
             o.coordination,
             o.interior_coordination,
             o.analysis.gauge_young_modulus,
             o.analysis.peak_passed ? 1.0 : 0.0};
    write_numbers(fs::path(todo[k].dir) / "result.txt", row.r);
    row.finished = true;
    show(row);
  });
  if (interrupted) throw Interrupted("interrupted: " + continues);

  // The same columns for both studies (the size study's width varies).
  std::string csv =
      "spheres,seed,test,particles,width,particles_across,young_modulus,poisson_ratio,"
      "peak_stress,steps,wall_seconds,gamma_int,coordination,interior_coordination,"
      "gauge_young_modulus,dir,peak_passed\n";
  // In the order of the specimens, then seeds (earlier runs among the new).
  const auto test_rank = [&](const std::string& t) {
    return t == "tension" ? 0 : t == "ucs" ? 1 : 2;
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& x, const Row& y) {
    const auto key = [&](const Row& r) {
      return std::tuple(r.specimen->width, r.specimen->count, r.seed, test_rank(r.test));
    };
    return key(x) < key(y);
  });
  for (const Row& row : rows) {
    if (!row.finished) continue;
    const RunNumbers& r = row.r;
    csv += fmt::format(
        "{},{},{},{},{:.9g},{:.6g},{:.9g},{:.6g},{:.9g},{},{:.3f},{:.9g},{:.6g},{:.6g},{:.9g},{},{}"
        "\n",
        row.specimen->count, row.seed, row.test, r.particles, row.specimen->width,
        row.specimen->width / (r.rmin + r.rmax), r.young_modulus, r.poisson_ratio, r.peak, r.steps,
        r.seconds, r.gamma, r.coordination, r.interior_coordination, r.gauge_young_modulus,
        row.name, std::isnan(r.peak_passed) ? std::string() : fmt::format("{:g}", r.peak_passed));
  }
  write_file_atomically((fs::path(out) / (kind + ".csv")).string(), csv);
  write_file_atomically(
      (fs::path(out) / "config.toml").string(),
      fmt::format("# resolved configuration of this study ({} set per run)\n",
                  size ? "size, count, seed and test are" : "count, seed and test are") +
          made_by_line() + base.resolved_toml());
  present_results(out, true);
  fmt::print("{0}.csv, {0}.png and report.html in {1} ({2} run{3}, {4} reused{5})\n", kind, out,
             done - earlier, done - earlier == 1 ? "" : "s", reused,
             earlier > 0 ? fmt::format(", {} from earlier runs of the study", earlier) : "");
  throw_if_any_failed(failures, rows.size(), "runs", out);
  return 0;
}

}  // namespace

// The options both studies take, beside what they vary.
void add_common_options(CLI::App* cmd, StudyArgs& a, const char* kind) {
  cmd->add_option("config", a.config, "TOML configuration file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", a.seeds, "Packing seeds, comma separated")->capture_default_str();
  cmd->add_option("--tests", a.tests, "Tests on each specimen")->capture_default_str();
  cmd->add_option("--set", a.set, "Override a config value: section.key=value (repeatable)");
  cmd->add_option("--out", a.out, fmt::format("Results directory (default runs/NAME-{})", kind));
  cmd->add_option("--threads", a.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_flag("--fresh,--force", a.fresh,
                "Run everything again instead of reusing finished runs (--force as in run and "
                "envelope)");
  cmd->add_flag("--quiet", a.quiet, "No progress line");
}

void add_study_command(CLI::App& app) {
  CLI::App* study = app.add_subcommand("study", "Studies of the model itself");
  study->require_subcommand(1);
  auto a = std::make_shared<StudyArgs>();
  CLI::App* cmd = study->add_subcommand(
      "resolution", "The same rock at several sphere counts and seeds: E, nu, sigma_t, sigma_c");
  cmd->add_option("--counts", a->counts, "Sphere counts in the same specimen, comma separated")
      ->capture_default_str();
  add_common_options(cmd, *a, "resolution");
  cmd->callback([a] { command_exit_code() = series_study(*a, false); });

  auto b = std::make_shared<StudyArgs>();
  b->tests = "ucs";
  CLI::App* sz = study->add_subcommand(
      "size", "The same rock and grain size in specimens of several widths: the size effect");
  sz->add_option("--widths", b->widths,
                 "Specimen widths [m], comma separated; the other sides and the sphere count "
                 "scale with them")
      ->capture_default_str();
  add_common_options(sz, *b, "size");
  sz->callback([b] { command_exit_code() = series_study(*b, true); });
}

}  // namespace rockdem::app
