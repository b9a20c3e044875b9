// `rockdem envelope CONFIG.toml --confining 0,5,10,20,40,60 [--seeds 1,2,3]`:
// a triaxial series (sigma3 in MPa; 0 is the config's UCS test) on one
// specimen or on the specimens of several packing seeds, its Hoek-Brown,
// Mohr-Coulomb and bilinear fits (and their scatter between specimens),
// envelope.csv and fit.json.
#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "analysis/envelope.hpp"
#include "analysis/quasi_static_check.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/job_farm.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/serialize.hpp"
#include "core/units.hpp"
#include "io/build_identity.hpp"
#include "io/checkpoint_file.hpp"
#include "io/job_config.hpp"
#include "io/packing_cache.hpp"
#include "io/packing_file.hpp"
#include "io/results.hpp"
#include "lab/lab_run.hpp"
#include "lab/triaxial_test.hpp"

namespace rockdem::app {

namespace fs = std::filesystem;

namespace {

struct EnvelopeArgs {
  std::string config;
  std::vector<std::string> set;
  std::string confining = "0,5,10,20,40,60";
  std::string seeds;  // not given: the config's specimen.seed alone
  bool seeds_given = false;
  std::string out;
  std::string reference;  // "sigma_c,m,s" in MPa
  double hb_sigma_c = 0.0;
  int concurrent = 0;
  int threads = 0;
  bool force = false, plot = false, quiet = false;
};

// A point's directory: of the config's own seed as an envelope of one
// specimen names it (so that more seeds add to such an envelope), of
// another seed with the seed beside it.
std::string confinement_dir(double sigma3) {
  return fmt::format("sigma3_{:g}MPa", sigma3 / kMPa);
}
std::string point_dir(double sigma3, std::uint64_t seed, std::uint64_t config_seed) {
  const std::string dir = confinement_dir(sigma3);
  return seed == config_seed ? dir : fmt::format("{}_seed{}", dir, seed);
}
std::string packing_name(std::uint64_t seed, std::uint64_t config_seed) {
  return seed == config_seed ? "packing.txt" : fmt::format("packing_seed{}.txt", seed);
}

// The overrides of a point of seed `seed`: none for the config's own.
std::vector<std::string> seed_set(std::vector<std::string> set, std::uint64_t seed,
                                  std::uint64_t config_seed) {
  if (seed != config_seed) set.push_back(fmt::format("specimen.seed={}", seed));
  return set;
}

// The resolved config of the point at sigma3 (its config.toml, and the
// copy in its summary.json): the envelope's, with that test.
struct PointConfig {
  std::string toml, json;
};
PointConfig point_config(const std::string& config, std::vector<std::string> set, double sigma3) {
  set.push_back(sigma3 > 0 ? "test.type=triaxial" : "test.type=ucs");
  if (sigma3 > 0) set.push_back(fmt::format("test.confining_stress={:.17g}", sigma3));
  Config cfg = Config::load(config, set);
  read_job_config(cfg);
  return {"# resolved configuration of this point of the envelope\n" + made_by_line() +
              cfg.resolved_toml(),
          cfg.resolved_json()};
}

// A point as a farm job: the config and overrides (every rank reads the
// same file), the confinement, the specimen's spheres (so that no rank
// has to make the packing again), and the point's directory and resolved
// config, for its checkpoints.
struct PointInput {
  std::string config;
  std::vector<std::string> set;
  double sigma3 = 0.0;
  Packing packing;
  std::string dir, point_config;
};

std::string encode_point_input(const PointInput& in) {
  ArchiveWriter w;
  w.put(in.config);
  w.put(in.set);
  w.put(in.sigma3);
  w.put(in.packing.pos);
  w.put(in.packing.radius);
  w.put(in.packing.shape);
  w.put(in.dir);
  w.put(in.point_config);
  return w.bytes();
}

PointInput decode_point_input(const std::string& bytes) {
  ArchiveReader r(bytes);
  PointInput in;
  r.get(in.config);
  in.set = r.get<std::vector<std::string>>();
  r.get(in.sigma3);
  r.get(in.packing.pos);
  r.get(in.packing.radius);
  r.get(in.packing.shape);
  r.get(in.dir);
  r.get(in.point_config);
  return in;
}

// A point's checkpoints, in its directory: on the schedule of
// output.checkpoint_minutes (or _steps) and when it is interrupted, so that
// an envelope cut by a batch system's time limit continues each point where
// it stopped; a point that outlasts the job's time limit finishes over
// several jobs. The state follows the point's resolved config, which a
// checkpoint must match to be taken up. Written by the rank that runs the
// point; the finished point's results replace them (write_point).
class PointCheckpoints {
 public:
  PointCheckpoints(const PointInput& in, std::string test, const OutputConfig& output)
      : in_(in), test_(std::move(test)), due_(output.checkpoint_minutes, output.checkpoint_steps) {}

  // The newest checkpoint that verifies and is of this point's config, if any.
  void take_up(LabRun& run) {
    for (const char* name : {kCheckpointName, kPreviousCheckpointName}) {
      const std::string file = path(name);
      if (!fs::exists(file)) continue;
      try {
        std::string test;
        const std::string state = read_checkpoint(file, test);
        ArchiveReader r(state);
        if (test != test_ || r.get<std::string>() != in_.point_config) {
          fmt::print(stderr, "rockdem: {} is of another config: the point starts anew\n", file);
          return;
        }
        run.load(r);
        due_.saved(run.sim().step_count());
        fmt::print(stderr, "rockdem: sigma3 {:g} MPa: continuing from {} at step {}\n",
                   in_.sigma3 / kMPa, file, due_.last_step());
        return;
      } catch (const Error& e) {
        fmt::print(stderr, "rockdem: warning: {}; {}\n", e.what(),
                   name == kCheckpointName ? "trying the one before it" : "the point starts anew");
      }
    }
  }

  void on_record(const LabRun& run) {
    if (run.result().stop_reason.empty() && due_.due(run.sim().step_count())) save(run);
  }

  void save(const LabRun& run) {
    fs::create_directories(in_.dir);
    write_checkpoint(
        path(kCheckpointName), test_,
        [&](ArchiveWriter& w) {
          w.put(in_.point_config);
          run.save(w);
        },
        path(kPreviousCheckpointName));
    due_.saved(run.sim().step_count());
  }

 private:
  std::string path(const char* name) const { return (fs::path(in_.dir) / name).string(); }
  const PointInput& in_;
  std::string test_;
  CheckpointSchedule due_;
};

// The point's whole run (series, cracks, ...) and the threads it ran on.
template <class Archive, class Run>
void point_run_fields(Archive& ar, Run& p, int& threads) {
  auto& r = p.result;  // const when written, not when read
  ar.field(r.series);
  ar.field(r.cracks);
  ar.field(r.stop_reason);
  ar.field(r.interrupted);
  ar.field(r.steps);
  ar.field(r.time_step);
  ar.field(r.wall_seconds);
  ar.field(r.strain_rate);
  ar.field(r.quasi_static_rate);
  ar.field(r.adaptive_rate);
  ar.field(r.stage_seconds);
  ar.field(r.neighbor_rebuilds);
  ar.field(r.steps_with_fewer_threads);
  ar.field(p.particles);
  ar.field(p.bonds);
  ar.field(p.gamma);
  ar.field(p.coordination);
  ar.field(p.interior_coordination);
  ar.field(p.affine_young_modulus);
  ar.field(p.affine_poisson_ratio);
  ar.field(p.rmin);
  ar.field(p.rmax);
  ar.field(p.warnings);
  ar.field(threads);
}

// What a finished point leaves for a rerun of the envelope (point.txt):
// the numbers envelope.csv and the fits take from it, exactly.
void save_point(const std::string& dir, const EnvelopePoint& p) {
  const CurveAnalysis& c = p.analysis;
  write_file_atomically(
      (fs::path(dir) / "point.txt").string(),
      fmt::format("valid {:d}\npeak_stress {:.17g}\npeak_strain {:.17g}\nyoung_modulus {:.17g}\n"
                  "poisson_ratio {:.17g}\nresidual_stress {:.17g}\nci_stress {:.17g}\n"
                  "cd_stress {:.17g}\ntensile_at_peak {}\nshear_at_peak {}\nsteps {}\n"
                  "wall_seconds {:.17g}\npeak_passed {:d}\n",
                  c.valid, c.peak_stress, c.peak_strain, c.young_modulus, c.poisson_ratio,
                  c.residual_stress, c.ci_stress, c.cd_stress, c.tensile_at_peak, c.shear_at_peak,
                  p.run.result.steps, p.run.result.wall_seconds, c.peak_passed));
}

bool load_point(const std::string& dir, EnvelopePoint& p) {
  // ci_stress and cd_stress are "nan" when not found: `in >> double` stopped
  // there, and such a point was run again at every rerun of the envelope.
  std::map<std::string, double> v =
      key_values_in(read_text_if_any((fs::path(dir) / "point.txt").string()));
  // 13 entries; 12 from before peak_passed (2026-12-21), judged then by the
  // last record alone.
  if (v.size() != 13 && !(v.size() == 12 && v.count("peak_passed") == 0)) return false;
  CurveAnalysis& c = p.analysis;
  c.valid = v["valid"] != 0;
  c.peak_stress = v["peak_stress"];
  c.peak_strain = v["peak_strain"];
  c.young_modulus = v["young_modulus"];
  c.poisson_ratio = v["poisson_ratio"];
  c.residual_stress = v["residual_stress"];
  c.ci_stress = v["ci_stress"];
  c.cd_stress = v["cd_stress"];
  c.tensile_at_peak = static_cast<std::size_t>(v["tensile_at_peak"]);
  c.shear_at_peak = static_cast<std::size_t>(v["shear_at_peak"]);
  p.run.result.steps = static_cast<std::uint64_t>(v["steps"]);
  p.run.result.wall_seconds = v["wall_seconds"];
  c.peak_passed = v.count("peak_passed") != 0
                      ? v["peak_passed"] != 0
                      : c.residual_stress < (1.0 - kPeakPassedDrop) * c.peak_stress;
  return true;
}

// A point's directory is a run directory as `rockdem run` writes it, with
// the config of that test (the envelope's, at this sigma3).
void write_point(const std::string& dir, const PointConfig& config, const EnvelopePoint& p,
                 const CurveAnalysisOptions& analysis, const Packing& packing, int threads) {
  prepare_results_dir(dir, true);
  write_file_atomically((fs::path(dir) / "config.toml").string(), config.toml);
  write_series_csv((fs::path(dir) / "series.csv").string(), p.run.result.series);
  write_cracks_csv((fs::path(dir) / "cracks.csv").string(), p.run.result.cracks);
  write_summary_json((fs::path(dir) / "summary.json").string(), envelope_point_test(p.sigma3),
                     specimen_summary(p.run, packing), p.run.result, p.analysis, analysis,
                     config.json, threads);
  save_point(dir, p);
}

}  // namespace

std::string run_envelope_point_job(const std::string& bytes, int threads) {
  const PointInput in = decode_point_input(bytes);
  Config cfg = Config::load(in.config, in.set);
  const JobConfig config = read_job_config(cfg);
  const LabJob job = envelope_point_job(config.job, in.sigma3);
  LabJobResult run;
  if (interrupt_flag().load()) {  // stopped before it started: nothing to keep
    run.result.stop_reason = "interrupted";
    run.result.interrupted = true;
  } else {
    PointCheckpoints checkpoints(in, job.test, config.output);
    run = run_lab_job(
        in.packing, job, {}, [&](const LabRun& r) { checkpoints.on_record(r); },
        [&](LabRun& r) { checkpoints.take_up(r); },
        [&](LabRun& r) {
          if (r.result().interrupted) checkpoints.save(r);
        });
  }
  if (threads <= 0) threads = thread_count();
  ArchiveWriter w;
  point_run_fields(w, run, threads);
  return w.bytes();
}

namespace {

// The peaks of each confinement over the specimens, and the envelope of
// each specimen alone: how far one specimen's envelope can be trusted.
void print_scatter(const EnvelopeScatter& sc, const std::string& seeds, bool s_fixed) {
  // "mean ± sd" (the mean alone of one value), in `unit`, to `digits` decimals.
  const auto pm = [](const Spread& s, double unit, int digits) {
    return s.n >= 2 ? fmt::format("{:.{}f} ± {:.{}f}", s.mean / unit, digits, s.sd / unit, digits)
                    : fmt::format("{:.{}f}", s.mean / unit, digits);
  };
  fmt::print("the peaks of the {} specimens (seeds {}), mean ± standard deviation:\n",
             sc.specimens.size(), seeds);
  for (const ConfinementSpread& c : sc.peaks)
    fmt::print("  sigma3 {:7.2f} MPa: peak sigma1 {} MPa ({} of them)\n", c.sigma3 / kMPa,
               pm(c.sigma1, kMPa, 1), c.sigma1.n);
  if (sc.hb_m.n > 0)
    fmt::print("Hoek-Brown of each specimen alone: sigma_c {} MPa, m {}{} ({} of {})\n",
               pm(sc.hb_sigma_c, kMPa, 1), pm(sc.hb_m, 1.0, 2),
               s_fixed ? std::string() : ", s " + pm(sc.hb_s, 1.0, 3), sc.hb_m.n,
               sc.specimens.size());
  if (sc.mc_cohesion.n > 0)
    fmt::print("Mohr-Coulomb of each specimen alone: c {} MPa, phi {} deg ({} of {})\n",
               pm(sc.mc_cohesion, kMPa, 1), pm(sc.mc_friction_angle, deg_to_rad(1.0), 1),
               sc.mc_cohesion.n, sc.specimens.size());
}

LabJobResult decode_point_run(const std::string& bytes, int& threads) {
  ArchiveReader r(bytes);
  LabJobResult run;
  point_run_fields(r, run, threads);
  return run;
}

int envelope(const EnvelopeArgs& a) {
  stop_runs_on_interrupt();  // a packing being made is finished first, then no point starts
  if (a.threads > 0) set_thread_count(a.threads);
  Config cfg = Config::load(a.config, a.set);
  JobConfig job = read_job_config(cfg);
  cfg.reject_unknown();
  std::vector<double> confining = comma_separated<double>(a.confining, "confining");
  for (double& s : confining) {
    if (s < 0) throw Error(fmt::format("--confining: {} MPa is below zero", s));
    if (s * kMPa >= job.job.material.young_eq)  // Pa given where MPa are asked for
      throw Error(
          fmt::format("--confining: {:g} MPa is not below the material's young_eq "
                      "({:g} MPa), so it would crush the specimen; --confining is in "
                      "MPa (5 MPa is 5, not 5e6)",
                      s, job.job.material.young_eq / kMPa));
    s *= kMPa;
  }
  const std::uint64_t config_seed = job.specimen.packing.seed;
  for (std::size_t i = 0; i < confining.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (confinement_dir(confining[i]) == confinement_dir(confining[j]))
        throw Error(fmt::format("--confining '{}': {:g} MPa is given twice", a.confining,
                                confining[i] / kMPa));
  // The specimens: the config's, or one per packing seed asked for.
  std::vector<std::uint64_t> seeds{config_seed};
  if (a.seeds_given) {
    seeds = comma_separated<std::uint64_t>(a.seeds, "seeds");
    require_distinct(seeds, a.seeds, "seeds");
    if (!job.specimen.packing_file.empty())
      throw Error(fmt::format(
          "--seeds '{}': the specimens of these seeds are generated, but the config reads "
          "the packing '{}', one specimen: remove specimen.packing, or leave --seeds out",
          a.seeds, job.specimen.packing_file));
  }
  const bool several = seeds.size() > 1;
  // Its points above 0 MPa are triaxial tests: refused before a packing is
  // made (or, of a packing file, once it is read) for points that cannot run.
  const auto check_shape = [&](const SpecimenShape& shape) {
    if (std::any_of(confining.begin(), confining.end(), [](double s) { return s > 0.0; }))
      require_triaxial_shape(shape, "--confining '" + a.confining +
                                        "': its points above 0 MPa are triaxial tests, and ");
  };
  if (job.specimen.packing_file.empty()) check_shape(job.specimen.packing.shape);
  std::vector<double> ref;
  if (!a.reference.empty()) {
    ref = comma_separated<double>(a.reference, "reference-hb");
    if (ref.size() != 3 || ref[0] <= 0 || ref[1] < 0 || ref[2] < 0)
      throw Error("--reference-hb needs sigma_c,m,s (MPa, -, -), e.g. 224,28,1");
  }
  const std::string out =
      a.out.empty()
          ? (fs::path("runs") / (fs::path(a.config).stem().string() + "-envelope")).string()
          : a.out;
  const std::string config_text =
      "# resolved configuration of this envelope\n" + made_by_line() +
      (!a.seeds_given ? std::string()
                      : fmt::format("# specimens of the packing seeds {} (--seeds): each point's "
                                    "config.toml has its own\n",
                                    a.seeds)) +
      cfg.resolved_toml();
  // The same envelope again (an earlier run stopped, or a point failed):
  // the points already finished are kept and only the rest run.
  const bool resuming = !a.force && ran_config_in(out, config_text);
  const ResultsLock lock(out);
  // Results there that this envelope cannot continue, said as why (another
  // configuration, another build of rockdem).
  if (!resuming && !a.force && fs::exists(fs::path(out) / "config.toml"))
    throw Error(fmt::format(
        "results directory '{}' holds results {}: choose another --out or pass --force to "
        "replace them",
        out, why_not_reused(out, config_text, "this envelope's")));
  if (!resuming) check_results_dir(out, a.force);
  ProgressLine line("rockdem envelope", a.quiet);
  std::vector<Packing> packings;
  for (std::uint64_t seed : seeds) {
    SpecimenConfig specimen = job.specimen;
    specimen.packing.seed = seed;
    packings.push_back(obtain_packing(specimen, [&](const std::string& what, std::uint64_t steps) {
      line.show(fmt::format("packing {} spheres{}: {} ({} steps)", specimen.packing.count,
                            several ? fmt::format(" of seed {}", seed) : std::string(), what,
                            steps));
    }));
    line.done();
    check_shape(packings.back().shape);
  }
  // With --force the earlier envelope goes only once the packing is good
  // (a bad packing file leaves it as it was).
  if (!resuming) {
    if (const std::size_t removed = remove_earlier_results(out); removed > 0)
      fmt::print(stderr,
                 "rockdem: --force: removed {} files and folders of the earlier run in {}\n",
                 removed, out);
  }
  for (std::size_t si = 0; si < seeds.size(); ++si)
    write_packing((fs::path(out) / packing_name(seeds[si], config_seed)).string(), packings[si],
                  several ? fmt::format("specimen of seed {} of the envelope", seeds[si])
                          : std::string("specimen of the envelope"));
  write_file_atomically((fs::path(out) / "config.toml").string(), config_text);

  const bool figures = job.output.plots || a.plot;
  // The points, specimen by specimen: those of packings[si] are
  // [si * confining.size(), (si + 1) * confining.size()).
  EnvelopeResult r;
  const std::size_t total = confining.size() * seeds.size();
  r.points.resize(total);
  std::vector<PointConfig> configs(total);
  std::vector<std::size_t> to_run;                    // the points not finished yet
  std::vector<std::vector<std::string>> sets(total);  // each point's overrides
  const std::string config_path = fs::absolute(a.config).string();
  const auto dir_of = [&](const EnvelopePoint& p) {
    return (fs::path(out) / point_dir(p.sigma3, p.seed, config_seed)).string();
  };
  // ", seed S" after a point's confinement when there are several specimens.
  const auto seed_note = [&](const EnvelopePoint& p) {
    return several ? fmt::format(", seed {}", p.seed) : std::string();
  };
  const auto label = [&](const EnvelopePoint& p) {
    return fmt::format("sigma3 {:g} MPa{}", p.sigma3 / kMPa, seed_note(p));
  };
  for (std::size_t k = 0; k < total; ++k) {
    const std::size_t si = k / confining.size();
    EnvelopePoint& p = r.points[k];
    p.sigma3 = confining[k % confining.size()];
    p.seed = seeds[si];
    sets[k] = seed_set(a.set, p.seed, config_seed);
    configs[k] = point_config(a.config, sets[k], p.sigma3);
    const std::string dir = dir_of(p);
    if (resuming && ran_config_in(dir, configs[k].toml) && load_point(dir, p)) continue;
    to_run.push_back(k);
  }
  // A point's input holds its specimen's spheres: made as it starts (the
  // packings are shared by the confinements of a seed), not one copy a point.
  const FarmInputs inputs{
      to_run.size(), [&](std::size_t i) {
        const std::size_t k = to_run[i];
        const EnvelopePoint& p = r.points[k];
        return encode_point_input({config_path, sets[k], p.sigma3, packings[k / confining.size()],
                                   fs::absolute(dir_of(p)).string(), configs[k].toml});
      }};
  if (resuming)
    fmt::print("{}: the same envelope as before; {} of {} points finished{}\n", out,
               total - to_run.size(), total,
               to_run.empty() ? ", nothing to run" : ", running the rest");

  std::size_t finished = total - to_run.size(), interrupted = 0;
  std::vector<std::string> failures;
  std::vector<bool> failed(total, false);
  const std::string continues = how_it_continues("envelope", out, "the finished points are kept");
  stop_tests_on_interrupt(continues);
  FarmPlan plan;
  plan.concurrent = a.concurrent;
  plan.spheres_per_job = packings.front().size();
  farm_backend().run(kEnvelopePointJob, inputs, plan, [&](std::size_t i, const FarmResult& res) {
    EnvelopePoint& p = r.points[to_run[i]];
    line.done();
    if (!res.ok) {
      failed[to_run[i]] = true;
      failures.push_back(fmt::format("{}: {}", label(p), res.error));
      fmt::print(stderr, "rockdem: {} failed: {}\n", label(p), res.error);
      return;
    }
    int threads = 0;
    p.run = decode_point_run(res.output, threads);
    const std::string dir = dir_of(p);
    if (p.run.result.interrupted) {
      ++interrupted;
      fmt::print(
          stderr, "rockdem: {}: {}\n", label(p),
          p.run.result.steps > 0
              ? fmt::format("interrupted at step {}, its checkpoint in {}", p.run.result.steps, dir)
              : std::string("interrupted before it started"));
      return;
    }
    p.analysis = analyse_curve(p.run.result.series, job.analysis);
    if (std::string w =
            loading_rate_warning(p.run.result, p.analysis, envelope_point_test(p.sigma3));
        !w.empty())
      p.run.warnings.push_back(std::move(w));
    for (const std::string& w : p.run.warnings)  // each kind once; every point's summary.json
      if (first_of_its_kind(w)) fmt::print(stderr, "rockdem: warning: {}: {}\n", label(p), w);
    ++finished;
    write_point(dir, configs[to_run[i]], p, job.analysis, packings[to_run[i] / confining.size()],
                threads);
    // Written: the fits need only the point's numbers. Held to the end,
    // every point's curve and cracks (millions at 10^6 spheres) added up.
    decltype(p.run.result.series)().swap(p.run.result.series);
    decltype(p.run.result.cracks)().swap(p.run.result.cracks);
    const CurveAnalysis& c = p.analysis;
    fmt::print(
        "  sigma3 {:7.2f} MPa{}: peak sigma1 {:8.2f} MPa at {:.3f} %{}, {}, {} steps in {}  "
        "[{}/{}]\n",
        p.sigma3 / kMPa, seed_note(p), (p.sigma3 + c.peak_stress) / kMPa, 100 * c.peak_strain,
        not_a_peak_note(c.peak_passed),
        c.valid ? fmt::format("E {:.1f} GPa, nu {:.3f}{}", c.young_modulus / 1e9, c.poisson_ratio,
                              not_elastic_note(c.poisson_is_elastic))
                : std::string("E and nu not measured"),
        p.run.result.steps, ProgressLine::duration(p.run.result.wall_seconds), finished, total);
    std::fflush(stdout);
    present_results(dir, figures);
  });
  if (interrupted > 0)
    throw Interrupted(
        fmt::format("interrupted: {} of {} points finished; {}", finished, total, continues));
  fit_envelope(r, a.hb_sigma_c * kMPa);

  // envelope.csv and fit.json of the points finished (all, unless one failed).
  std::string csv =
      "confining_stress,peak_axial_stress,peak_deviator,peak_strain,young_modulus,poisson_ratio,"
      "residual_deviator,crack_initiation_stress,crack_damage_stress,tensile_cracks_at_peak,"
      "shear_cracks_at_peak,steps,wall_seconds,dir,peak_passed,seed\n";
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    if (failed[k]) continue;
    const EnvelopePoint& p = r.points[k];
    const CurveAnalysis& c = p.analysis;
    csv += fmt::format(
        "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.9g},{:.9g},{:.9g},{},{},{},{:.3f},{},{},{}"
        "\n",
        p.sigma3, p.sigma3 + c.peak_stress, c.peak_stress, c.peak_strain, c.young_modulus,
        c.poisson_ratio, c.residual_stress, c.ci_stress, c.cd_stress, c.tensile_at_peak,
        c.shear_at_peak, p.run.result.steps, p.run.result.wall_seconds,
        point_dir(p.sigma3, p.seed, config_seed), c.peak_passed ? 1 : 0, p.seed);
  }
  write_file_atomically((fs::path(out) / "envelope.csv").string(), csv);
  EnvelopeFits fits{r.hoek_brown, a.hb_sigma_c <= 0, r.mohr_coulomb, r.bilinear, {}, {}, {}};
  if (several) fits.scatter = r.scatter;
  if (!ref.empty()) {
    fits.reference = {ref[0] * kMPa, ref[1], ref[2]};
    fits.reference_name = "reference";
  }
  write_envelope_fit_json((fs::path(out) / "fit.json").string(), fits);

  const auto fitted = std::count_if(r.points.begin(), r.points.end(),
                                    [](const EnvelopePoint& p) { return p.analysis.valid; });
  const auto rising = std::count_if(r.points.begin(), r.points.end(), [](const EnvelopePoint& p) {
    return p.analysis.valid && !p.analysis.peak_passed;
  });
  if (rising > 0)
    fmt::print(
        "{} of the points stopped before their stress fell (test.max_strain, test.max_steps): "
        "their sigma1 is a lower bound of the strength, and the fits below take it as a peak\n",
        rising);
  if (several) print_scatter(r.scatter, a.seeds, a.hb_sigma_c <= 0);
  if (fitted < 2) {
    fmt::print("no fit: {} point(s) with a peak, at least 2 needed\n", fitted);
  } else if (r.hoek_brown.confinements == 1) {
    fmt::print("{}\n", envelope_problem(r.hoek_brown));
  } else {
    if (several) fmt::print("through the peaks of all the specimens:\n");
    // A fit that is no envelope is named as such instead of its numbers.
    const std::string hb_problem = envelope_problem(r.hoek_brown);
    const std::string mc_problem = envelope_problem(r.mohr_coulomb);
    fmt::print("Hoek-Brown: {}\n",
               hb_problem.empty()
                   ? fmt::format("sigma_c {:.1f} MPa, m {:.2f}, s {:.3f} (rms {:.2f} MPa)",
                                 r.hoek_brown.sigma_c / kMPa, r.hoek_brown.m, r.hoek_brown.s,
                                 r.hoek_brown.rms / kMPa)
                   : hb_problem);
    fmt::print("Mohr-Coulomb: {}\n",
               mc_problem.empty() ? fmt::format("c {:.1f} MPa, phi {:.1f} deg (rms {:.2f} MPa)",
                                                r.mohr_coulomb.cohesion / kMPa,
                                                rad_to_deg(r.mohr_coulomb.friction_angle),
                                                r.mohr_coulomb.rms / kMPa)
                                  : mc_problem);
  }
  if (r.bilinear.valid)
    fmt::print("bilinear: slope {:.2f} below sigma3 = {:.1f} MPa, {:.2f} above\n",
               r.bilinear.slope_low, r.bilinear.break_sigma3 / kMPa, r.bilinear.slope_high);
  present_results(out, figures);
  fmt::print("results in {} (report.html)\n", out);
  throw_if_any_failed(failures, total, "points of the envelope", out);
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
  CLI::Option* seeds =
      cmd->add_option("--seeds", a->seeds,
                      "Packing seeds, comma separated: every confinement on the specimen of each, "
                      "the fits through all and each specimen's alone (default: specimen.seed)");
  cmd->add_option("--set", a->set, "Override a config value: section.key=value (repeatable)");
  cmd->add_option("--out", a->out, "Results directory (default runs/NAME-envelope)");
  cmd->add_option("--reference-hb", a->reference,
                  "Reference Hoek-Brown sigma_c,m,s [MPa,-,-] for the plot");
  cmd->add_option("--hb-sigma-c", a->hb_sigma_c,
                  "Fit Hoek-Brown m and s for this sigma_c [MPa] (default: s = 1)");
  cmd->add_option("--concurrent", a->concurrent,
                  "Tests run at once, at most --threads (default or 0: one per thread); under "
                  "mpirun one per rank")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_option("--threads", a->threads, "OpenMP threads in all (default: all cores)")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_flag("--force", a->force, "Replace the results already in the directory");
  cmd->add_flag("--plot", a->plot, "Draw the figures even with output.plots = false");
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  cmd->callback([a, seeds] {
    a->seeds_given = seeds->count() > 0;
    command_exit_code() = envelope(*a);
  });
}

}  // namespace rockdem::app
