// `rockdem run CONFIG.toml [--set section.key=value ...] [--out DIR]`: one lab
// test from a config, results written to DIR.
#include <unistd.h>
#include <algorithm>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "analysis/curve_analysis.hpp"
#include "analysis/quasi_static_check.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "geometry/packing.hpp"
#include "io/build_identity.hpp"
#include "io/checkpoint_file.hpp"
#include "io/job_config.hpp"
#include "io/json.hpp"
#include "io/memory_limit.hpp"
#include "io/packing_cache.hpp"
#include "io/packing_file.hpp"
#include "io/results.hpp"
#include "io/vtk_writer.hpp"

namespace rockdem::app {

namespace fs = std::filesystem;

bool first_of_its_kind(const std::string& warning) {
  static std::set<std::string> said;
  return said.insert(std::regex_replace(warning, std::regex("[0-9][0-9.e+-]*"), "#")).second;
}

namespace {

std::string in(const std::string& dir, const char* name) {
  return (fs::path(dir) / name).string();
}

// What continues a run stopped in out: --resume, or for one test of run
// --tests the same command (which also writes the lab report).
std::string how_to_continue(const std::string& out, bool one_of_tests) {
  return one_of_tests ? "the same rockdem run --tests command (the finished tests are kept)"
                      : "rockdem run --resume " + out;
}

void set_stop_hint(const std::string& out, bool one_of_tests) {
  const std::string hint = fmt::format(
      "rockdem: stopped at once, without a new checkpoint; if {} holds one (checkpoint.bin or "
      "checkpoint.prev.bin), continue with: {}\n",
      out, how_to_continue(out, one_of_tests));
  set_interrupt_hint(hint);
}

void write_summary(const std::string& out, const JobConfig& job, const Config& cfg,
                   const Packing& packing, const LabJobResult& r, const CurveAnalysis& an,
                   const CurveAnalysisOptions& ao) {
  write_summary_json(in(out, "summary.json"), job.job.test, specimen_summary(r, packing), r.result,
                     an, ao, cfg.resolved_json(), thread_count());
}

// What a failed write of a finished test's results says: what to free, and
// how to get the results without simulating again.
std::string results_not_written(const std::string& out, const std::string& why, const LabResult& r,
                                bool saved, std::uint64_t checkpoint_step) {
  std::error_code ec;
  const fs::space_info space = fs::space(out, ec);
  // series.csv and cracks.csv take about 110 bytes a line.
  const double need_kb =
      (110.0 * static_cast<double>(r.series.size() + r.cracks.size()) + 20e3) / 1e3;
  const std::string free_space =
      ec ? fmt::format("free about {:.0f} kB where {} is", need_kb, out)
         : fmt::format("free about {:.0f} kB where {} is ({:.0f} kB available now)", need_kb, out,
                       static_cast<double>(space.available) / 1e3);
  std::string msg = fmt::format("could not write the results of the finished test: {}. ", why);
  if (saved) {
    msg += fmt::format(
        "Nothing simulated is lost: the finished test is saved in {}; {}, then write its "
        "results with: rockdem run --resume {}",
        in(out, kCheckpointName), free_space, out);
  } else {
    bool named = false;
    for (const char* name : {kCheckpointName, kPreviousCheckpointName})
      if (!named && checkpoint_verifies(in(out, name))) {
        msg += fmt::format(
            "The finished test could not be saved either; a good checkpoint is {} (step {} or "
            "before): {}, then continue with: rockdem run --resume {}",
            in(out, name), checkpoint_step, free_space, out);
        named = true;
      }
    if (!named)
      msg += fmt::format("The finished test could not be saved either: {} and run it again",
                         free_space);
  }
  return msg;
}

// A resumed run continues the run it was, bit for bit: its config.toml
// edited since (or a --set given with --resume) would make its results those
// of no config. Only what changes no simulated result may differ: the
// output, the thread count and the analysis of the curve.
struct ConfigChanged : Error {
  using Error::Error;
};

// The config values a resumed run may change: they are not part of the
// simulation.
const std::vector<std::string> kNotOfTheSimulation = {
    "output.", "engine.threads", "engine.adapt_threads",
    // read from the results directory's packing.txt, not from it
    "specimen.packing",
    // what is read off the curve at the end, not the curve
    "analysis."};

void check_same_config(const std::string& out, const std::vector<std::string>& ran,
                       const std::vector<std::string>& now) {
  const std::vector<std::string> changed = changed_entries(ran, now, kNotOfTheSimulation);
  if (changed.empty()) return;
  std::string list;
  for (const std::string& c : changed) list += "\n  " + c;
  throw ConfigChanged(fmt::format(
      "{}: the configuration is not the one the checkpoint ran ({} changed):{}\na resumed run "
      "continues that run, bit for bit: put {} back as it was (or leave out the --set), or "
      "start a new run from it",
      out, changed.size() == 1 ? "one value" : fmt::format("{} values", changed.size()), list,
      in(out, "config.toml")));
}

void remove_checkpoints(const std::string& dir) {
  std::error_code ec;
  fs::remove(in(dir, kCheckpointName), ec);
  fs::remove(in(dir, kPreviousCheckpointName), ec);
}

// A directory --resume cannot continue, said as what it holds (it used to
// be "cannot open checkpoint ..." or "cannot open config file ...").
void require_resumable(const std::string& dir) {
  const auto has = [&](const char* name) { return fs::exists(in(dir, name)); };
  if (has_checkpoint(dir)) return;
  if (!fs::is_directory(dir)) throw Error(fmt::format("--resume {}: no such directory", dir));
  // The directory of run --tests: one subdirectory per test.
  std::size_t tests = 0;
  std::vector<std::string> with_checkpoint;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string test = e.path().string();
    if (!e.is_directory()) continue;
    if (has_checkpoint(test))
      with_checkpoint.push_back(test);
    else if (!fs::exists(in(test, "config.toml")))
      continue;
    ++tests;
  }
  std::sort(with_checkpoint.begin(), with_checkpoint.end());
  if (has("lab_report.json") || (!has("config.toml") && tests > 0)) {
    if (with_checkpoint.empty())
      throw Error(fmt::format(
          "--resume {}: this directory holds several tests (run --tests), each in its own "
          "directory, and none of them has a checkpoint: they have finished{}",
          dir, has("lab_report.json") ? " (lab_report.json)" : ""));
    throw Error(fmt::format(
        "--resume {}: this directory holds several tests (run --tests), each in its own "
        "directory: continue them with the same rockdem run --tests command (the finished "
        "tests are kept, an interrupted one resumes, then the lab report is written), or one "
        "at a time with rockdem run --resume on {}",
        dir, fmt::join(with_checkpoint, ", ")));
  }
  if (has("summary.json"))
    throw Error(fmt::format(
        "--resume {}: the run there has finished (summary.json; a finished run keeps no "
        "checkpoint): nothing to resume; its results are in place (rockdem plot {} draws its "
        "figures again)",
        dir, dir));
  if (!has("config.toml"))
    throw Error(
        fmt::format("--resume {}: not the results directory of a run (no {}, no "
                    "config.toml)",
                    dir, kCheckpointName));
  throw Error(fmt::format(
      "--resume {}: no checkpoint there ({}): a run checkpoints every "
      "output.checkpoint_minutes and when it is interrupted; one stopped before its first "
      "checkpoint starts again: {}",
      dir, kCheckpointName, start_again_command(dir)));
}

}  // namespace

std::vector<std::string> config_changes(const std::string& dir, const std::string& config,
                                        const std::vector<std::string>& set) {
  Config now = Config::load(config, set);
  read_job_config(now);
  now.reject_unknown();
  Config was = Config::load(in(dir, "config.toml"));
  read_job_config(was);
  return changed_entries(was.resolved_entries(), now.resolved_entries(), kNotOfTheSimulation);
}

RunOutcome run_one(const RunArgs& a, const std::vector<std::string>& set, std::string out) {
  const bool resuming = !a.resume.empty();
  if (resuming) {
    require_resumable(a.resume);
    out = a.resume;
  }
  // A resumed run reads the resolved config and the specimen it was started with.
  Config cfg = resuming ? Config::load(in(out, "config.toml"), set) : Config::load(a.config, set);
  JobConfig job = read_job_config(cfg);
  cfg.reject_unknown();
  const int threads = a.threads >= 0 ? a.threads : job.threads;
  if (threads > 0) set_thread_count(threads);
  if (out.empty()) out = job.output.dir;
  if (out.empty())
    out = (fs::path("runs") / (fs::path(a.config).stem().string() + "-" + job.job.test)).string();
  // One test of run --tests keeps its checkpoint until the lab report is
  // written; a checkpoint says so, so that --resume of such a test keeps it too.
  bool one_of_tests = a.one_of_tests;
  set_stop_hint(out, one_of_tests);

  // One run at a time in a results directory. A run refused before its
  // first step (a bad packing, an impossible specimen) leaves nothing
  // behind: it writes nothing before its test starts, and the directory
  // goes with the lock if this run made it.
  const ResultsLock lock(out);
  std::string state_file, state_test;
  if (resuming) {
    // The newest checkpoint, or the one before it when the newest does not
    // verify (the run is deterministic: both lead to the same results).
    // Checked here, read again once the specimen is bonded: the state is
    // the run's whole model, and held through the bonding it would set the
    // resumed run's peak of memory.
    state_file = in(out, kCheckpointName);
    try {
      read_checkpoint(state_file, state_test);
    } catch (const Error& e) {
      if (!checkpoint_verifies(in(out, kPreviousCheckpointName))) throw;
      fmt::print(stderr, "rockdem: warning: {}; resuming from the previous checkpoint {}\n",
                 e.what(), in(out, kPreviousCheckpointName));
      state_file = in(out, kPreviousCheckpointName);
      read_checkpoint(state_file, state_test);
    }
    if (state_test != job.job.test)
      throw Error(fmt::format("{}: the checkpoint is of a {} test, the config of a {} test", out,
                              state_test, job.job.test));
  } else {
    check_results_dir(out, a.force);  // the earlier results go when the test starts
  }

  ProgressLine line("rockdem " + job.job.test, a.quiet);
  const Packing packing =
      resuming ? read_packing(in(out, "packing.txt"))
               : obtain_packing(job.specimen, [&](const std::string& what, std::uint64_t steps) {
                   line.show(fmt::format("packing {} spheres: {} ({} steps)",
                                         job.specimen.packing.count, what, steps));
                 });
  line.done();
  // The test starts: with --force the earlier run's results go only now,
  // once the packing and the specimen are known to be good; then the
  // packing and the config are written first, so that an interrupted run
  // can be continued from them.
  const auto start_results = [&] {
    if (const std::size_t removed = remove_earlier_results(out); removed > 0) {
      line.done();
      fmt::print(stderr,
                 "rockdem: --force: removed {} files and folders of the earlier run in {}\n",
                 removed, out);
    }
    write_packing(in(out, "packing.txt"), packing, fmt::format("specimen of {}", a.config));
    write_file_atomically(in(out, "config.toml"),
                          kRunConfigHeader + made_by_line() +
                              fmt::format("# run with {} OpenMP thread(s) (results do not depend "
                                          "on the count)\n",
                                          thread_count()) +
                              cfg.resolved_toml());
  };

  // ParaView frames every output.vtk_strain of axial strain (and the last);
  // checkpoints on the schedule of output.checkpoint_*.
  std::unique_ptr<VtkSeries> vtk;
  double next_frame = 0.0;
  auto save_state = [&](const LabRun& run) {
    const auto archive = [&](ArchiveWriter& w) {
      run.save(w);
      w.put(next_frame);
      w.put(static_cast<bool>(vtk));
      if (vtk) vtk->save(w);
      w.put(cfg.resolved_entries());  // what resuming checks the config against
      w.put(one_of_tests);
    };
    write_checkpoint(in(out, kCheckpointName), job.job.test, archive,
                     in(out, kPreviousCheckpointName));
  };
  auto save_checkpoint = [&](const LabRun& run) {
    save_state(run);
    write_series_csv(in(out, "series.csv"), run.result().series);  // results so far
    write_cracks_csv(in(out, "cracks.csv"), run.result().cracks);
  };
  CheckpointSchedule due(job.output.checkpoint_minutes, job.output.checkpoint_steps);
  const RecordHook on_record = [&](const LabRun& run) {
    const Simulation& sim = run.sim();
    const LabResult& so_far = run.result();
    if (job.output.vtk_strain > 0.0) {
      const Measurement& m = so_far.series.back();
      if (!vtk) vtk = std::make_unique<VtkSeries>(in(out, "vtk"), sim);
      if (m.axial_strain + 1e-15 >= next_frame || !so_far.stop_reason.empty()) {
        vtk->write_frame(sim, so_far.cracks, m.time);
        next_frame = m.axial_strain + job.output.vtk_strain;
      }
    }
    if (!so_far.stop_reason.empty() || !due.due(sim.step_count())) return;
    save_checkpoint(run);
    due.saved(sim.step_count());
  };
  bool was_finished = false;  // resumed from the checkpoint of a finished test
  const auto before = [&](LabRun& run) {
    if (!resuming) {
      start_results();
      // Displacements count from the specimen as the test starts.
      if (job.output.vtk_strain > 0.0) vtk = std::make_unique<VtkSeries>(in(out, "vtk"), run.sim());
      return;
    }
    const std::string state = read_checkpoint(state_file, state_test);
    ArchiveReader r(state);
    run.load(r);
    r.get(next_frame);
    if (r.get<bool>()) {
      vtk = std::make_unique<VtkSeries>(in(out, "vtk"), run.sim());
      vtk->load(r);
    }
    if (!r.done()) {  // checkpoints since 2026-12-21 carry the config they ran
      std::vector<std::string> ran;
      r.get(ran);
      check_same_config(out, ran, cfg.resolved_entries());
    }
    if (!r.done() && r.get<bool>() && !one_of_tests) {  // since 2026-12-24
      one_of_tests = true;
      set_stop_hint(out, one_of_tests);
    }
    due.saved(run.sim().step_count());
    line.done();
    was_finished = run.finished();
    if (was_finished)
      fmt::print(stderr, "rockdem: {}: the test had finished; writing its results\n", out);
    else
      fmt::print(stderr, "rockdem: resuming {} at step {}\n", out, run.sim().step_count());
  };
  // A finished test is saved before its results are written: a full disk
  // at the end then costs no simulation.
  std::string final_checkpoint_error;
  const auto after = [&](LabRun& run) {
    if (run.result().interrupted) return save_checkpoint(run);
    if (was_finished) return;  // its checkpoint is on disk already
    try {
      save_state(run);
      due.saved(run.sim().step_count());
    } catch (const Error& e) {
      final_checkpoint_error = e.what();
      fmt::print(stderr, "rockdem: warning: the finished test could not be saved: {}\n",
                 final_checkpoint_error);
    }
  };
  LabJobResult r;
  try {
    r = run_lab_job(
        packing, job.job, [&](const Progress& p) { line.lab(p); }, on_record, before, after);
  } catch (const ConfigChanged&) {
    line.done();  // the checkpoint is fine; its config is what to restore
    throw;
  } catch (const Error& e) {
    line.done();
    // Named only when it verifies.
    for (const char* name : {kCheckpointName, kPreviousCheckpointName})
      if (checkpoint_verifies(in(out, name)))
        throw Error(
            fmt::format("{}; a good checkpoint is {} (written at or before step {}): "
                        "rockdem run --resume {}",
                        e.what(), in(out, name), due.last_step(), out));
    throw;
  }
  line.done();
  for (const std::string& w : r.warnings)
    if (first_of_its_kind(w)) fmt::print(stderr, "rockdem: warning: {}\n", w);

  CurveAnalysisOptions ao = job.analysis;
  ao.compression = job.job.test != "tension";
  ao.fit_stress_from = a.fit_stress_from;
  ao.fit_stress_to = a.fit_stress_to;
  ao.initial_stress_to = a.initial_stress_to;
  ao.initial_before_first_crack = a.initial_before_first_crack;
  ao.fit_strength = a.fit_strength;
  const CurveAnalysis an = analyse_curve(r.result.series, ao);
  // (A test stopped on its step or strain limit before then says "not a
  // peak" instead: its records may be fine.)
  if (an.peak_passed && an.peak_index < kFewestRecordsToPeak) {
    r.warnings.push_back(fmt::format(
        "the peak came at record {} of the test ({:.4f} % strain): test.record_strain = {:g} is "
        "too coarse for this test, whose stress between two records is not seen, so its "
        "strength, E and nu are not measured; give a smaller one (the default is 2e-6)",
        an.peak_index + 1, 100 * an.peak_strain, job.job.lab.record_strain));
    if (first_of_its_kind(r.warnings.back()))
      fmt::print(stderr, "rockdem: warning: {}\n", r.warnings.back());
  }
  if (std::string w = loading_rate_warning(r.result, an, job.job.test); !w.empty()) {
    if (first_of_its_kind(w)) fmt::print(stderr, "rockdem: warning: {}\n", w);
    r.warnings.push_back(std::move(w));
  }
  const std::string range =
      ao.fit_stress_to > 0.0
          ? fmt::format("{:.0f}-{:.0f} MPa", an.fit_stress_from / 1e6, an.fit_stress_to / 1e6)
          : fmt::format("{:.0f}-{:.0f} % of the peak", 100 * ao.fit_from, 100 * ao.fit_to);
  auto outcome = [&](bool interrupted) {
    return RunOutcome{job.job.test,
                      an,
                      out,
                      interrupted,
                      r.result.steps,
                      r.result.wall_seconds,
                      r.coordination,
                      r.gamma,
                      r.interior_coordination,
                      r.particles,
                      job.job.triaxial.confining_stress,
                      r.rmin,
                      r.rmax,
                      range};
  };
  try {
    write_series_csv(in(out, "series.csv"), r.result.series);
    write_cracks_csv(in(out, "cracks.csv"), r.result.cracks);
    write_summary(out, job, cfg, packing, r, an, ao);
  } catch (const Error& e) {
    throw Error(results_not_written(out, e.what(), r.result, final_checkpoint_error.empty(),
                                    due.last_step()));
  }
  if (r.result.interrupted) {
    fmt::print(stderr,
               "rockdem: interrupted at step {} (axial strain {:.4f} %): results so far and a "
               "checkpoint are in {}; continue with: {}\n",
               r.result.steps,
               r.result.series.empty() ? 0.0 : 100 * r.result.series.back().axial_strain, out,
               how_to_continue(out, one_of_tests));
    return outcome(true);
  }
  if (!one_of_tests)
    remove_checkpoints(out);  // finished: nothing to resume
  else if (!a.one_of_tests)   // resumed by hand with --resume
    fmt::print(stderr,
               "rockdem: {} is one test of run --tests: its checkpoint stays until the lab "
               "report is written; write it with: {}\n",
               out, how_to_continue(out, true));

  const bool tension = job.job.test == "tension";
  std::size_t shear = 0;
  for (const CrackRecord& c : r.result.cracks) shear += c.event.type == CrackType::kShear;
  if (a.brief) {
    fmt::print(
        "  ran {}: {} {:.2f} MPa at {:.4f} % strain{}, {} tensile and {} shear cracks, {} "
        "steps in {}\n",
        fs::path(out).filename().string(), tension ? "tensile strength" : "peak deviator",
        an.peak_stress / 1e6, 100 * an.peak_strain,
        an.peak_passed ? "" : " (not a peak: a lower bound)", r.result.cracks.size() - shear, shear,
        r.result.steps, ProgressLine::duration(r.result.wall_seconds));
    std::fflush(stdout);
    present_results(out, a.figures && (job.output.plots || a.plot));
    return outcome(false);
  }
  const std::string inside = r.interior_coordination > 0.0
                                 ? fmt::format(", {:.2f} inside", r.interior_coordination)
                                 : std::string();
  fmt::print(
      "{} test on {} spheres (gamma_int {:.3f}, N {:.2f}{}), {} steps in {}, {:.0f} MB of "
      "memory at most\n",
      job.job.test, r.particles, r.gamma, r.coordination, inside, r.result.steps,
      ProgressLine::duration(r.result.wall_seconds), peak_resident_bytes() / 1e6);
  fmt::print("  {} {:.2f} MPa at {:.4f} % strain\n", tension ? "tensile strength" : "peak deviator",
             an.peak_stress / 1e6, 100 * an.peak_strain);
  if (!an.peak_passed)
    fmt::print(
        "  not a peak: the stress had not fallen from it when the test stopped ({}); a lower "
        "bound of the strength (raise test.max_strain or test.max_steps)\n",
        r.result.stop_reason);
  const auto cracking = [&](bool elastic) {
    return elastic ? std::string() : " NOT ELASTIC: " + not_elastic_cause(an);
  };
  if (!an.valid)
    fmt::print("  E and nu not measured: {} record(s) in the fit window {}\n", an.fit_points,
               range);
  else
    fmt::print(
        "  E {:.2f} GPa, nu {:.3f}{} (fit {}; {} cracks inside it{})\n", an.young_modulus / 1e9,
        an.poisson_ratio, cracking(an.poisson_is_elastic), range, an.cracks_in_fit_window,
        std::isfinite(an.first_crack_stress) ? fmt::format(", the first at {:.2f} of the peak",
                                                           an.first_crack_stress / an.peak_stress)
                                             : std::string());
  if (an.valid && std::isfinite(an.gauge_young_modulus))
    fmt::print(
        "  E {:.2f} GPa, nu {:.3f} by a gauge on the middle half (no platen or wall contacts in "
        "it){}\n",
        an.gauge_young_modulus / 1e9, an.gauge_poisson_ratio,
        cracking(an.gauge_poisson_is_elastic));
  // Cracks inside the window: E and nu again before the first.
  if (an.before_first_crack.points > 0)
    fmt::print("  {}\n", before_first_crack_line(an.before_first_crack));
  // What kn/ks allows: the elastic nu of this model is this (docs/elasticity.md).
  if (std::isfinite(r.affine_poisson_ratio))
    fmt::print(
        "  nu {:.3f} of the bonds under a uniform strain (kn/ks {:g}; towards 0.25 as kn/ks "
        "grows)\n",
        r.affine_poisson_ratio, job.job.material.kn_over_ks);
  auto threshold = [&](double stress) {
    return std::isfinite(stress)
               ? fmt::format("{:.1f} MPa ({:.2f} of peak)", stress / 1e6, stress / an.peak_stress)
               : std::string("not found");
  };
  if (!tension)
    fmt::print("  crack initiation {}, crack damage {}\n", threshold(an.ci_stress),
               threshold(an.cd_stress));
  fmt::print("  cracks: {} tensile, {} shear; stop: {}\n", r.result.cracks.size() - shear, shear,
             r.result.stop_reason);
  fmt::print("  results in {}\n", out);
  std::fflush(stdout);
  present_results(out, a.figures && (job.output.plots || a.plot));
  return outcome(false);
}

namespace {

// The lab report of several tests on one specimen: E and nu of the UCS
// test, sigma_c, sigma_t and their ratio, the triaxial peaks; printed and
// written to lab_report.json beside the tests' directories.
void write_lab_report(const std::string& base, const std::string& config,
                      const std::vector<RunOutcome>& outcomes) {
  const RunOutcome* tension = nullptr;
  const RunOutcome* ucs = nullptr;
  for (const RunOutcome& o : outcomes) {
    if (o.test == "tension") tension = &o;
    if (o.test == "ucs") ucs = &o;
  }
  JsonWriter w;
  w.begin_object()
      .field("rockdem_version", ROCKDEM_VERSION)
      .field("rockdem_build", build_identity())
      .field("config", config);
  w.key("tests").begin_object();
  for (const RunOutcome& o : outcomes) w.field(o.test, fs::path(o.dir).filename().string());
  w.end_object();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double sc = ucs ? ucs->analysis.peak_stress : nan;
  const double st = tension ? tension->analysis.peak_stress : nan;
  w.key("properties").begin_object();
  w.field("young_modulus", ucs ? ucs->analysis.young_modulus : nan);
  w.field("poisson_ratio", ucs ? ucs->analysis.poisson_ratio : nan);
  // The same judgement as the test's own summary.json (and its names): a
  // nu outside (-1, 0.5) is cracking in the fit window, and a peak the
  // stress had not fallen from is a lower bound of the strength. A value of
  // a test not run, or of a gauge it has not, is null.
  const auto field_of = [&](const char* key, const RunOutcome* o, auto value) {
    w.key(key);
    if (o)
      w.value(value(o->analysis));
    else
      w.raw("null");
  };
  const RunOutcome* gauged =
      ucs && std::isfinite(ucs->analysis.gauge_poisson_ratio) ? ucs : nullptr;
  field_of("poisson_ratio_is_elastic", ucs,
           [](const CurveAnalysis& c) { return c.poisson_is_elastic; });
  w.field("gauge_young_modulus", ucs ? ucs->analysis.gauge_young_modulus : nan);
  w.field("gauge_poisson_ratio", ucs ? ucs->analysis.gauge_poisson_ratio : nan);
  field_of("gauge_poisson_ratio_is_elastic", gauged,
           [](const CurveAnalysis& c) { return c.gauge_poisson_is_elastic; });
  w.field("fit_window", ucs ? ucs->fit_window : std::string());
  field_of("cracks_in_fit_window", ucs,
           [](const CurveAnalysis& c) { return c.cracks_in_fit_window; });
  w.key("before_first_crack");  // the UCS's E and nu before it, when it fell inside the window
  write_elastic_fit(w, ucs ? ucs->analysis.before_first_crack : ElasticFit{});
  w.field("compressive_strength", sc).field("tensile_strength", st);
  const auto peak_passed = [](const CurveAnalysis& c) { return c.peak_passed; };
  field_of("compressive_peak_passed", ucs, peak_passed);
  field_of("tensile_peak_passed", tension, peak_passed);
  w.field("strength_ratio", st > 0 ? sc / st : nan);
  w.end_object();
  w.key("triaxial").begin_array();
  for (const RunOutcome& o : outcomes)
    if (o.test == "triaxial")
      w.begin_object()
          .field("dir", fs::path(o.dir).filename().string())
          .field("confining_stress", o.confining_stress)
          .field("peak_axial_stress", o.confining_stress + o.analysis.peak_stress)
          .field("peak_passed", o.analysis.peak_passed)
          .end_object();
  w.end_array().end_object();
  write_file_atomically((fs::path(base) / "lab_report.json").string(), w.str() + "\n");

  fmt::print("\n{}: ", config);
  if (ucs) {
    const CurveAnalysis& u = ucs->analysis;
    // The crack count says how elastic the window was (the ucs lines above
    // say where the first crack fell).
    fmt::print("E {:.1f} GPa, nu {:.3f}{} (UCS, {}, {} cracks inside it", u.young_modulus / 1e9,
               u.poisson_ratio, not_elastic_note(u.poisson_is_elastic), ucs->fit_window,
               u.cracks_in_fit_window);
    if (gauged)
      fmt::print("; gauge E {:.1f} GPa, nu {:.3f}{}", u.gauge_young_modulus / 1e9,
                 u.gauge_poisson_ratio, not_elastic_note(u.gauge_poisson_is_elastic));
    fmt::print("), sigma_c {:.1f} MPa{}", u.peak_stress / 1e6,
               not_a_peak_note(ucs->analysis.peak_passed));
  }
  if (tension)
    fmt::print("{}sigma_t {:.2f} MPa{}", ucs ? ", " : "", tension->analysis.peak_stress / 1e6,
               not_a_peak_note(tension->analysis.peak_passed));
  if (ucs && tension && tension->analysis.peak_stress > 0)
    fmt::print(
        ", sigma_c/sigma_t {:.1f}{}", ucs->analysis.peak_stress / tension->analysis.peak_stress,
        ucs->analysis.peak_passed && tension->analysis.peak_passed ? "" : " (of a lower bound)");
  for (const RunOutcome& o : outcomes)
    if (o.test == "triaxial")
      fmt::print("{}peak sigma1 {:.1f} MPa at sigma3 {:g} MPa{}", ucs || tension ? ", " : "",
                 (o.confining_stress + o.analysis.peak_stress) / 1e6, o.confining_stress / 1e6,
                 not_a_peak_note(o.analysis.peak_passed));
  fmt::print("\n");
  if (ucs && ucs->analysis.before_first_crack.points > 0)
    fmt::print("  UCS: {}\n", before_first_crack_line(ucs->analysis.before_first_crack));
  if (ucs && !(ucs->analysis.poisson_is_elastic &&
               (gauged == nullptr || ucs->analysis.gauge_poisson_is_elastic)))
    fmt::print(
        "  NOT ELASTIC: {} of the UCS test, so its nu is not the rock's elastic one (the ucs "
        "lines above say where the first crack fell)\n",
        not_elastic_cause(ucs->analysis));
}

// The test in dir ran the config `config` with `set` (what it may change
// apart, as for --resume).
void require_config_of(const std::string& dir, const std::string& config,
                       const std::vector<std::string>& set) {
  const std::vector<std::string> changed = config_changes(dir, config, set);
  if (!changed.empty())
    throw Error(fmt::format(
        "{} holds a test of another configuration ({} changed, e.g. {}): give the config it "
        "ran ({}) back, another --out, or --force to run the tests anew",
        dir, changed.size(), changed.front(), in(dir, "config.toml")));
}

int run(const RunArgs& a) {
  if (a.config.empty() == a.resume.empty())
    throw Error("give a config file to run, or --resume DIR to continue a run (not both)");
  stop_runs_on_interrupt();
  if (!a.resume.empty() && !a.tests.empty())
    throw Error("--resume continues one test's directory: give it without --tests");
  if (a.tests.empty()) return run_one(a, a.set, a.out).interrupted ? kInterruptedExit : 0;
  // Several tests on the same specimen: one subdirectory each, then what a
  // lab report gives.
  const std::vector<std::string> tests = test_list(a.tests);
  const auto set_of = [&](const std::string& test) {
    std::vector<std::string> set = a.set;
    set.push_back("test.type=" + test);
    return set;
  };
  // Every test's config is read before the first one runs: a test that is
  // refused (a triaxial test on a cylinder) is refused before the others ran.
  for (const std::string& test : tests) {
    try {
      Config cfg = Config::load(a.config, set_of(test));
      read_job_config(cfg);
      cfg.reject_unknown();
    } catch (const Error& e) {
      throw Error(fmt::format("--tests {}: {}", test, e.what()));
    }
  }
  std::vector<RunOutcome> outcomes;
  const std::string base =
      a.out.empty() ? (fs::path("runs") / fs::path(a.config).stem()).string() : a.out;
  for (const std::string& test : tests) {
    const std::vector<std::string> set = set_of(test);
    const std::string dir = (fs::path(base) / test).string();
    RunArgs one = a;
    one.one_of_tests = true;
    // The same command after an interruption: a test with a checkpoint
    // (finished, or interrupted) continues from it, on the same config.
    if (!a.force && has_checkpoint(dir)) {
      require_config_of(dir, a.config, set);
      one.resume = dir;  // with its --set, as --resume takes them
      one.config.clear();
    }
    outcomes.push_back(run_one(one, set, dir));
    if (outcomes.back().interrupted) return kInterruptedExit;
  }
  write_lab_report(base, a.config, outcomes);
  for (const RunOutcome& o : outcomes) remove_checkpoints(o.dir);  // all finished and reported
  present_results(base, false);  // the page shows each test's figures
  fmt::print("  lab report: {}\n", (fs::path(base) / "report.html").string());
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run one lab test from a TOML config");
  cmd->add_option("config", a->config, "TOML configuration file")->check(CLI::ExistingFile);
  cmd->add_option("--resume", a->resume,
                  "Continue the interrupted run in this results directory from its checkpoint");
  cmd->add_option("--set", a->set, "Override a config value: section.key=value (repeatable)");
  cmd->add_option("--out", a->out, "Results directory (default: output.dir or runs/NAME-TEST)");
  cmd->add_option("--tests", a->tests,
                  "Several tests on the same specimen, e.g. tension,ucs: one subdirectory each "
                  "and a combined report");
  cmd->add_flag("--force", a->force, "Replace the results already in the directory");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: engine.threads, or all)")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  cmd->add_flag("--plot", a->plot, "Draw the PNG figures at the end (as rockdem plot)");
  cmd->callback([a] { command_exit_code() = run(*a); });
}

}  // namespace rockdem::app
