#include "app/job_farm.hpp"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <mutex>
#include <set>
#include <type_traits>

#include <fmt/format.h>

#include "core/concurrent_jobs.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/serialize.hpp"
#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "io/job_config.hpp"
#include "io/packing_cache.hpp"
#include "io/packing_file.hpp"
#include "lab/lab_run.hpp"

namespace rockdem::app {

namespace {

// This process's threads: `concurrent` workers, each job on its share of
// the cores.
class LocalFarm final : public FarmBackend {
 public:
  void run(const std::string& kind, const FarmInputs& inputs, const FarmPlan& plan,
           const FarmDone& done) override {
    if (inputs.count == 0) return;
    const int cores = std::max(1, thread_count());
    int concurrent = std::clamp(plan.concurrent > 0 ? std::min(plan.concurrent, cores) : cores, 1,
                                static_cast<int>(inputs.count));
    if (plan.spheres_per_job > 0) {  // each job holds its own specimen
      const RunsInMemory fit = runs_that_fit_in_memory(plan.spheres_per_job, concurrent);
      // Said once: a calibration's every simulation would say it again.
      if (!fit.note.empty() && first_time(fit.note)) fmt::print(stderr, "rockdem: {}\n", fit.note);
      concurrent = fit.runs;
    }
    const int threads =
        plan.threads_per_job > 0 ? plan.threads_per_job : std::max(1, cores / concurrent);
    std::mutex m;
    run_concurrently(inputs.count, concurrent, [&](std::size_t k) {
      const FarmResult r = run_farm_job(kind, inputs.make(k), threads);
      std::lock_guard<std::mutex> lock(m);
      done(k, r);
    });
  }

 private:
  // run() may be called from several threads at once (Python threads calling rockdem.cli).
  bool first_time(const std::string& note) {
    std::lock_guard<std::mutex> lock(said_mutex_);
    return said_.insert(note).second;
  }
  std::mutex said_mutex_;
  std::set<std::string> said_;  // the memory notes printed
};

FarmBackend*& installed() {
  static FarmBackend* backend = nullptr;
  return backend;
}

// One list of fields for both directions (ArchiveWriter::field / ArchiveReader::field).
template <class Archive, class Args>
void args_fields(Archive& ar, Args& a) {
  ar.field(a.config);
  ar.field(a.out);
  ar.field(a.tests);
  ar.field(a.resume);
  ar.field(a.force);
  ar.field(a.quiet);
  ar.field(a.plot);
  ar.field(a.figures);
  ar.field(a.brief);
  ar.field(a.threads);
  ar.field(a.fit_stress_from);
  ar.field(a.fit_stress_to);
  ar.field(a.initial_stress_to);
  ar.field(a.initial_before_first_crack);
  ar.field(a.fit_strength);
  ar.field(a.one_of_tests);
}

template <class Archive, class Outcome>
void outcome_fields(Archive& ar, Outcome& o) {
  static_assert(std::is_trivially_copyable_v<CurveAnalysis>);
  ar.field(o.test);
  ar.field(o.analysis);
  ar.field(o.dir);
  ar.field(o.interrupted);
  ar.field(o.steps);
  ar.field(o.wall_seconds);
  ar.field(o.coordination);
  ar.field(o.gamma);
  ar.field(o.interior_coordination);
  ar.field(o.particles);
  ar.field(o.confining_stress);
  ar.field(o.rmin);
  ar.field(o.rmax);
}

}  // namespace

void set_farm_backend(FarmBackend* backend) {
  installed() = backend;
}

RanksWithJobs ranks_with_jobs(std::size_t spheres, const RankLayout& layout) {
  RanksWithJobs r;
  r.takes.assign(layout.node_of_rank.size(), true);
  r.threads = layout.threads_of_rank;
  for (std::size_t node = 0; node < layout.node_memory.size(); ++node) {
    std::vector<std::size_t> ranks;
    for (std::size_t k = 0; k < layout.node_of_rank.size(); ++k)
      if (layout.node_of_rank[k] == static_cast<int>(node)) ranks.push_back(k);
    if (ranks.empty()) continue;
    const RunsInMemory fit =
        runs_that_fit_in_memory(spheres, static_cast<int>(ranks.size()), layout.node_memory[node]);
    if (fit.note.empty()) continue;
    const std::size_t taking = static_cast<std::size_t>(fit.runs);
    int budget = 0;  // the threads of all the node's ranks, for its ranks with jobs
    for (std::size_t k : ranks) budget += std::max(1, layout.threads_of_rank[k]);
    bool bound = false;  // a rank with jobs bound to fewer cores than its share
    for (std::size_t i = 0; i < ranks.size(); ++i) {
      const std::size_t k = ranks[i];
      if (i >= taking) {
        r.takes[k] = false;
        continue;
      }
      const int share = budget / static_cast<int>(taking) +
                        (static_cast<int>(i) < budget % static_cast<int>(taking) ? 1 : 0);
      const int cores = std::max(1, layout.cores_of_rank[k]);
      bound = bound || (cores < share && cores < layout.node_cores[node]);
      r.threads[k] = std::max(layout.threads_of_rank[k], std::min(share, cores));
    }
    std::vector<int> used;
    for (std::size_t i = 0; i < taking; ++i) used.push_back(r.threads[ranks[i]]);
    const auto [fewest, most] = std::minmax_element(used.begin(), used.end());
    const std::string threads = *fewest == *most
                                    ? fmt::format("{} thread{}", *most, *most == 1 ? "" : "s")
                                    : fmt::format("{}-{} threads", *fewest, *most);
    r.notes.push_back(fmt::format(
        "on {} ({} ranks): {}; the other ranks there wait, and {} on {}{}{}",
        layout.node_names[node], ranks.size(), fit.note,
        taking == 1 ? std::string("the one with jobs runs")
                    : fmt::format("the {} with jobs run", taking),
        threads, taking == 1 ? "" : " each",
        bound ? " (held to the cores the launcher bound them to: fewer ranks per node, with "
                "more threads each, use all its cores)"
              : ""));
  }
  return r;
}

FarmBackend& farm_backend() {
  static LocalFarm local;
  return installed() ? *installed() : local;
}

FarmResult run_farm_job(const std::string& kind, const std::string& input, int threads) {
  FarmResult r;
  try {
    if (threads > 0) set_thread_count(threads);
    if (kind == kRunJob) {
      RunJob job = decode_run_job(input);
      // The farm's share caps what the run asks for; a run that asks for
      // nothing (-1) takes its config's engine.threads, else the share.
      if (threads > 0 && job.args.threads > threads) job.args.threads = threads;
      RunOutcome not_started;  // after an interrupt: nothing to run, nor to keep
      not_started.dir = job.dir;
      not_started.interrupted = true;
      r.output = encode_run_outcome(interrupt_flag().load() ? not_started
                                                            : run_one(job.args, job.set, job.dir));
    } else if (kind == kEnvelopePointJob) {
      r.output = run_envelope_point_job(input, threads);
    } else {
      throw Error(fmt::format("job farm: no job of kind '{}'", kind));
    }
    r.ok = true;
  } catch (const std::exception& e) {
    r.error = e.what();
  } catch (...) {
    r.error = "an unknown error";
  }
  return r;
}

bool continue_from_checkpoint(RunJob& job) {
  if (!has_checkpoint(job.dir)) return false;
  try {
    if (!config_changes(job.dir, job.args.config, job.set).empty()) return false;  // another run
  } catch (const Error&) {
    return false;  // no config.toml, or one that no longer reads: the run starts anew
  }
  job.args.resume = job.dir;
  job.args.config.clear();
  return true;
}

std::string encode_run_job(const RunJob& job) {
  ArchiveWriter w;
  args_fields(w, job.args);
  w.put(job.set);
  w.put(job.dir);
  return w.bytes();
}

RunJob decode_run_job(const std::string& bytes) {
  ArchiveReader r(bytes);
  RunJob job;
  args_fields(r, job.args);
  job.set = r.get<std::vector<std::string>>();
  r.get(job.dir);
  return job;
}

std::string encode_run_outcome(const RunOutcome& o) {
  ArchiveWriter w;
  outcome_fields(w, o);
  return w.bytes();
}

RunOutcome decode_run_outcome(const std::string& bytes) {
  ArchiveReader r(bytes);
  RunOutcome o;
  outcome_fields(r, o);
  return o;
}

std::size_t spheres_of(const RunJob& job) {
  try {
    // The config run_one reads: the resumed run's own, or the job's.
    const std::string path =
        job.args.resume.empty() ? job.args.config
                                : (std::filesystem::path(job.args.resume) / "config.toml").string();
    Config c = Config::load(path, job.set);
    const SpecimenConfig s = read_specimen_config(c);
    return s.packing_file.empty() ? s.packing.count : count_packing_spheres(s.packing_file);
  } catch (const Error&) {
    return 0;  // the run itself says what is wrong with its config
  }
}

std::vector<RunOutcome> run_on_farm(
    const std::vector<RunJob>& jobs, const FarmPlan& plan,
    const std::function<void(std::size_t, const RunOutcome&, const std::string&)>& done) {
  const FarmInputs inputs{jobs.size(), [&](std::size_t k) { return encode_run_job(jobs[k]); }};
  FarmPlan sized = plan;
  if (sized.spheres_per_job == 0 && jobs.size() > 1)
    for (const RunJob& j : jobs)
      sized.spheres_per_job = std::max(sized.spheres_per_job, spheres_of(j));
  std::vector<RunOutcome> out(jobs.size());
  farm_backend().run(kRunJob, inputs, sized, [&](std::size_t k, const FarmResult& r) {
    if (r.ok) out[k] = decode_run_outcome(r.output);
    if (done) done(k, out[k], r.ok ? std::string() : r.error);
  });
  return out;
}

void throw_if_any_failed(const std::vector<std::string>& failures, std::size_t total,
                         const std::string& what, const std::string& dir) {
  if (failures.empty()) return;
  std::string list;
  for (const auto& f : failures) list += "\n  " + f;
  throw Error(
      fmt::format("{} of {} {} failed:{}\nthe finished {} are kept in {}: the same "
                  "command again runs only the missing ones",
                  failures.size(), total, what, list, what, dir));
}

}  // namespace rockdem::app
