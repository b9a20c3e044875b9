// The job farm (app/job_farm.hpp): jobs survive the trip through bytes, a
// failed job does not stop the others, and under mpirun the envelope's
// results directory is the serial one's, byte for byte apart from wall times.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/job_farm.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "helpers.hpp"
#include "io/checkpoint_file.hpp"
#include "io/packing_cache.hpp"

namespace rockdem::app {
namespace {

namespace fs = std::filesystem;

TEST(JobFarm, ARunJobAndItsOutcomeSurviveTheirBytes) {
  RunJob j;
  j.args.config = "examples/granite.toml";
  j.args.quiet = true;
  j.args.threads = 3;
  j.args.fit_stress_from = 1.5e7;
  j.set = {"test.type=ucs", "specimen.count=800", ""};
  j.dir = "runs/x";
  const RunJob back = decode_run_job(encode_run_job(j));
  EXPECT_EQ(back.args.config, j.args.config);
  EXPECT_TRUE(back.args.quiet);
  EXPECT_FALSE(back.args.force);
  EXPECT_EQ(back.args.threads, 3);
  EXPECT_EQ(back.args.fit_stress_from, 1.5e7);
  EXPECT_EQ(back.set, j.set);
  EXPECT_EQ(back.dir, j.dir);

  RunOutcome o;
  o.test = "triaxial";
  o.analysis.peak_stress = 2.5e8;
  o.analysis.valid = true;
  o.steps = 12345;
  o.particles = 800;
  o.confining_stress = 5e6;
  o.dir = "runs/x";
  const RunOutcome ob = decode_run_outcome(encode_run_outcome(o));
  EXPECT_EQ(ob.test, o.test);
  EXPECT_EQ(ob.analysis.peak_stress, o.analysis.peak_stress);
  EXPECT_TRUE(ob.analysis.valid);
  EXPECT_EQ(ob.steps, o.steps);
  EXPECT_EQ(ob.particles, o.particles);
  EXPECT_EQ(ob.confining_stress, o.confining_stress);
  EXPECT_EQ(ob.dir, o.dir);
  // Truncated bytes are an error, not a half-read job.
  const std::string bytes = encode_run_job(j);
  EXPECT_THROW(decode_run_job(bytes.substr(0, bytes.size() / 2)), Error);
}

TEST(JobFarm, AFailedJobIsReportedAndTheOthersStillRun) {
  // A run whose config does not exist fails; the job of an unknown kind
  // fails; every job is answered once.
  std::vector<RunJob> jobs(4);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    jobs[k].args.config = "/nonexistent/rock.toml";
    jobs[k].dir = (fs::temp_directory_path() / ("rockdem_farm_" + std::to_string(k))).string();
  }
  std::vector<int> answered(jobs.size(), 0);
  std::vector<std::string> errors(jobs.size());
  FarmPlan plan;
  plan.concurrent = 2;
  run_on_farm(jobs, plan, [&](std::size_t k, const RunOutcome&, const std::string& error) {
    ++answered[k];
    errors[k] = error;
  });
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    EXPECT_EQ(answered[k], 1) << k;
    EXPECT_NE(errors[k].find("/nonexistent/rock.toml"), std::string::npos) << errors[k];
  }
  const FarmResult r = run_farm_job("no-such-kind", "", 1);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no-such-kind"), std::string::npos) << r.error;
}

// An envelope point's input carries its specimen's spheres (32 MB at 10^6):
// the farm makes each input as its job starts, so that only the jobs
// running hold one, not every point at once.
TEST(JobFarm, EachJobsInputIsMadeAsItStarts) {
  for (const int concurrent : {1, 2}) {
    std::mutex m;
    int held = 0, most_held = 0;  // inputs made whose jobs have not answered
    std::vector<int> made(6, 0), answered(6, 0);
    FarmInputs inputs{made.size(), [&](std::size_t k) {
                        std::lock_guard<std::mutex> lock(m);
                        ++made[k];
                        most_held = std::max(most_held, ++held);
                        return std::string("input ") + std::to_string(k);
                      }};
    FarmPlan plan;
    plan.concurrent = concurrent;
    plan.threads_per_job = 1;
    // A kind no backend knows: each job answers at once, with an error.
    farm_backend().run("no-such-kind", inputs, plan, [&](std::size_t k, const FarmResult& r) {
      std::lock_guard<std::mutex> lock(m);
      EXPECT_FALSE(r.ok);
      ++answered[k];
      --held;
    });
    for (std::size_t k = 0; k < made.size(); ++k) {
      EXPECT_EQ(made[k], 1) << k;
      EXPECT_EQ(answered[k], 1) << k;
    }
    EXPECT_GE(most_held, 1);
    EXPECT_LE(most_held, concurrent) << "inputs made ahead of their jobs";
  }
}

TEST(JobFarm, ARunJobsSpheresAreThoseOfItsConfigsSpecimen) {
  // What the farm holds in memory at once: calibrate's tests and validate's
  // runs did not say, so any number of them ran at once, whatever their size.
  const fs::path dir = fs::temp_directory_path() / "rockdem_farm_spheres";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "rock.toml") << "[specimen]\ncount = 1234\n";
  std::ofstream(dir / "three.txt") << "# shape prism 1 1 1\n0 0 0 0.1\n\n1 0 0 0.1\n  2 0 0 0.1\n";
  RunJob j;
  j.args.config = (dir / "rock.toml").string();
  EXPECT_EQ(spheres_of(j), 1234u);
  j.set = {"specimen.count=4321"};
  EXPECT_EQ(spheres_of(j), 4321u);
  j.set = {"specimen.packing=" + (dir / "three.txt").string()};  // comments and blank lines aside
  EXPECT_EQ(spheres_of(j), 3u);
  // A resumed run's specimen is that of its own config.toml.
  fs::create_directories(dir / "run");
  std::ofstream(dir / "run" / "config.toml") << "[specimen]\ncount = 777\n";
  RunJob resumed;
  resumed.args.resume = (dir / "run").string();
  EXPECT_EQ(spheres_of(resumed), 777u);
  // Not known: the run itself will say what is wrong.
  j.args.config = (dir / "missing.toml").string();
  j.set.clear();
  EXPECT_EQ(spheres_of(j), 0u);
  fs::remove_all(dir);
}

RankLayout two_nodes() {
  // node-a: ranks 0-2, 16 GB; node-b: ranks 3-6, a cgroup of 8 GB. Four
  // cores each, not bound: every rank may run on all of its node's.
  RankLayout l;
  l.node_of_rank = {0, 0, 0, 1, 1, 1, 1};
  l.threads_of_rank = {1, 1, 1, 1, 1, 1, 1};
  l.cores_of_rank = {4, 4, 4, 4, 4, 4, 4};
  l.node_cores = {4, 4};
  l.node_memory = {{16e9, kMachineMemory}, {8e9, kCgroupMemory}};
  l.node_names = {"node-a", "node-b"};
  return l;
}

TEST(JobFarm, UnderMpiANodeIsGivenNoMoreJobsAtOnceThanItsMemoryHolds) {
  // Each rank ran a job whatever its node's memory: 16 ranks of a
  // million-sphere envelope (3 GB each) on a 32 GB node.
  const RankLayout layout = two_nodes();
  const RanksWithJobs small = ranks_with_jobs(10000, layout);
  EXPECT_EQ(small.takes, std::vector<bool>(7, true));
  EXPECT_EQ(small.threads, layout.threads_of_rank);
  EXPECT_TRUE(small.notes.empty());
  // 3 GB a job: node-a holds 4 (all 3 of its ranks), node-b 2 of its 4.
  const RanksWithJobs large = ranks_with_jobs(1000000, layout);
  EXPECT_EQ(large.takes, (std::vector<bool>{true, true, true, true, true, false, false}));
  ASSERT_EQ(large.notes.size(), 1u);
  EXPECT_EQ(large.notes[0],
            "on node-b (4 ranks): 4 runs of 1000000 spheres at once need about 12.0 GB and this "
            "process's cgroup (a job or container limit) allows 8.0 GB of memory: 2 at a time; "
            "the other ranks there wait, and the 2 with jobs run on 2 threads each");
  // Rank 0 always takes jobs (it runs one beside handing them out).
  const RanksWithJobs huge = ranks_with_jobs(100000000, layout);
  EXPECT_TRUE(huge.takes[0]);
  EXPECT_TRUE(huge.takes[3]);
  EXPECT_EQ(std::count(huge.takes.begin(), huge.takes.end(), true), 2);
}

TEST(JobFarm, UnderMpiTheRanksWithJobsTakeTheWaitingRanksCores) {
  // The waiting ranks' cores were left idle: node-b's two ranks with jobs
  // ran on one thread each while four were free.
  RankLayout layout = two_nodes();
  const RanksWithJobs large = ranks_with_jobs(1000000, layout);
  EXPECT_EQ(large.threads, (std::vector<int>{1, 1, 1, 2, 2, 1, 1}));
  // Three threads over two ranks: the first takes the odd one.
  layout.threads_of_rank = {1, 1, 1, 1, 1, 1, 1};
  layout.node_of_rank = {0, 0, 0, 1, 1, 1, 0};  // node-b has three ranks
  const RanksWithJobs odd = ranks_with_jobs(1000000, layout);
  EXPECT_EQ(odd.takes, (std::vector<bool>{true, true, true, true, true, false, true}));
  EXPECT_EQ(odd.threads, (std::vector<int>{1, 1, 1, 2, 1, 1, 1}));
  EXPECT_NE(odd.notes.back().find("the 2 with jobs run on 1-2 threads each"), std::string::npos)
      << odd.notes.back();
  // One rank with jobs takes them all, up to the cores it may run on; a
  // rank that asked for more keeps its own.
  layout = two_nodes();
  const RanksWithJobs one = ranks_with_jobs(2000000, layout);
  EXPECT_EQ(one.threads[3], 4);
  EXPECT_NE(one.notes.back().find(
                "1 at a time; the other ranks there wait, and the one with jobs runs on 4 threads"),
            std::string::npos)
      << one.notes.back();
  layout.threads_of_rank[3] = 6;
  EXPECT_EQ(ranks_with_jobs(2000000, layout).threads[3], 6);
  // Bound by the launcher to one core each, they cannot, and are told how.
  layout = two_nodes();
  layout.cores_of_rank = {1, 1, 1, 1, 1, 1, 1};
  const RanksWithJobs bound = ranks_with_jobs(1000000, layout);
  EXPECT_EQ(bound.threads, layout.threads_of_rank);
  EXPECT_NE(bound.notes.back().find("run on 1 thread each (held to the cores the launcher bound "
                                    "them to: fewer ranks per node, with more threads each, use "
                                    "all its cores)"),
            std::string::npos)
      << bound.notes.back();
}

TEST(JobFarm, ItsMemoryNoteIsSaidOnceNotAtEachCalibrationStep) {
  // calibrate runs its tests on the farm at each simulation, and a farm
  // capped by memory said so each time. Two jobs of 45 % of the memory
  // each: one at a time. Their configs fail before any specimen is made.
  const double memory = memory_limit().bytes;
  ASSERT_GT(memory, 0.0);
  const fs::path dir = fs::temp_directory_path() / "rockdem_farm_note";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto spheres = static_cast<std::size_t>(0.45 * memory / kRunBytesPerSphere);
  std::ofstream(dir / "big.toml") << "[specimen]\ncount = " << spheres
                                  << "\n[test]\ntype = \"no-such-test\"\n";
  std::vector<RunJob> jobs(2);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    jobs[k].args.config = (dir / "big.toml").string();
    jobs[k].dir = (dir / ("run" + std::to_string(k))).string();
  }
  const int saved = thread_count();
  set_thread_count(2);  // two at once were asked for
  FarmPlan plan;
  plan.concurrent = 2;
  testing::internal::CaptureStderr();
  std::vector<std::string> errors;
  for (int step = 0; step < 2; ++step)
    run_on_farm(jobs, plan, [&](std::size_t, const RunOutcome&, const std::string& error) {
      errors.push_back(error);
    });
  const std::string said = testing::internal::GetCapturedStderr();
  set_thread_count(saved);
  ASSERT_EQ(errors.size(), 4u);
  for (const std::string& e : errors) EXPECT_NE(e.find("no-such-test"), std::string::npos) << e;
  const std::string note = fmt::format("2 runs of {} spheres at once", spheres);
  const auto first = said.find(note);
  EXPECT_NE(first, std::string::npos) << said;
  EXPECT_EQ(said.find(note, first + 1), std::string::npos) << said;
  fs::remove_all(dir);
}

// --- under mpirun ---

std::string tmp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rockdem_mpi_" + name);
  fs::remove_all(p);
  return p.string();
}

int shell(const std::string& cmd, std::string* output = nullptr) {
  const std::string log = tmp("log.txt");
  const int rc = std::system((cmd + " >" + log + " 2>&1").c_str());
  if (output) {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    *output = s.str();
  }
  return rc;
}

// A results directory as text, file by file, without what may differ from
// one run to the next: wall times (and the per-stage times), the process's
// peak of memory, and the directory's own path.
std::map<std::string, std::string> contents(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == ".rockdem.lock") continue;
    std::ifstream in(e.path());
    std::string text, line;
    int wall_column = -1;
    bool in_stage_times = false;
    for (int row = 0; std::getline(in, line); ++row) {
      for (std::size_t at; (at = line.find(dir)) != std::string::npos;)
        line.replace(at, dir.size(), "DIR");
      if (in_stage_times) {
        in_stage_times = line.find('}') == std::string::npos;
        continue;
      }
      if (line.find("\"stage_seconds\"") != std::string::npos) {
        in_stage_times = true;
        continue;
      }
      if (e.path().extension() == ".csv") {
        std::vector<std::string> cells = test::csv_cells(line);
        if (row == 0) {
          auto it = std::find(cells.begin(), cells.end(), "wall_seconds");
          if (it != cells.end()) wall_column = static_cast<int>(it - cells.begin());
        }
        if (wall_column >= 0 && wall_column < static_cast<int>(cells.size()))
          cells[static_cast<std::size_t>(wall_column)] = "-";
        line.clear();
        for (const auto& c : cells) line += c + ",";
      } else if (line.find("wall") != std::string::npos ||
                 line.find("\"process_peak_memory_bytes\"") != std::string::npos ||
                 line.find("\"process_peak_address_space_bytes\"") != std::string::npos) {
        continue;
      }
      text += line + "\n";
    }
    files[fs::relative(e.path(), dir).string()] = text;
  }
  return files;
}

void expect_same_directory(const std::string& serial, const std::string& mpi) {
  const auto a = contents(serial), b = contents(mpi);
  std::vector<std::string> names_a, names_b;
  for (const auto& [n, t] : a) names_a.push_back(n);
  for (const auto& [n, t] : b) names_b.push_back(n);
  ASSERT_EQ(names_a, names_b);
  EXPECT_GE(names_a.size(), 20u);  // 3 points x 6 files, and the envelope's own
  for (const auto& [name, text] : a) EXPECT_EQ(text, b.at(name)) << name << " differs";
}

#ifdef ROCKDEM_MPIEXEC
const std::string kMpirun =
    std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") + ROCKDEM_MPIEXEC +
    " --oversubscribe -n 3 ";
#endif

const char* kTinyEnvelope =
    "[specimen]\ncount = 300\nwidth = 0.0155\nheight = 0.031\ngamma_int = 1.3\n"
    "[test]\ntype = \"ucs\"\n[output]\nplots = false\n";

TEST(JobFarmMpi, TheEnvelopeOnThreeRanksIsTheSerialEnvelopeAndAStoppedOneResumes) {
#ifndef ROCKDEM_MPIEXEC
  GTEST_SKIP() << "built without MPI (scripts/setup.sh installs libopenmpi-dev)";
#else
  const std::string cfg = tmp("envelope.toml");
  std::ofstream(cfg) << kTinyEnvelope;
  const std::string bin = ROCKDEM_BINARY;
  const std::string serial = tmp("serial"), ranks = tmp("ranks");
  const std::string common = " --threads 1 --quiet --set specimen.seed=7 ";
  ASSERT_EQ(shell(bin + " envelope " + cfg + " --confining 0,5,10" + common + "--out " + serial),
            0);
  // Two points on three ranks, then all three: the two are kept, only the
  // third runs, and the directory is the serial one.
  std::string said;
  ASSERT_EQ(
      shell(kMpirun + bin + " envelope " + cfg + " --confining 0,5" + common + "--out " + ranks,
            &said),
      0)
      << said;
  const auto first = contents(ranks);
  ASSERT_EQ(
      shell(kMpirun + bin + " envelope " + cfg + " --confining 0,5,10" + common + "--out " + ranks,
            &said),
      0)
      << said;
  EXPECT_NE(said.find("2 of 3 points finished"), std::string::npos) << said;
  EXPECT_EQ(contents(ranks).at("sigma3_0MPa/point.txt"), first.at("sigma3_0MPa/point.txt"));
  expect_same_directory(serial, ranks);
#endif
}

TEST(JobFarmMpi, AnEnvelopeOnRanksStoppedBySigtermContinuesFromEachRanksCheckpoints) {
#ifndef ROCKDEM_MPIEXEC
  GTEST_SKIP() << "built without MPI (scripts/setup.sh installs libopenmpi-dev)";
#else
  // mpirun passes a time limit's SIGTERM on to every rank; the ranks other
  // than 0 had no handler and ended at once, their points lost.
  const std::string cfg = tmp("envelope_term.toml");
  std::ofstream(cfg) << "[specimen]\ncount = 800\nwidth = 0.0215\nheight = 0.043\ngamma_int = "
                        "1.4\n[test]\ntype = \"ucs\"\n[output]\nplots = false\n";
  const std::string bin = ROCKDEM_BINARY;
  const std::string serial = tmp("term_serial"), ranks = tmp("term_ranks");
  const std::string common =
      " --confining 0,5,10 --threads 1 --quiet --set output.checkpoint_steps=500 ";
  ASSERT_EQ(shell(bin + " envelope " + cfg + common + "--out " + serial), 0);
  // SIGTERM to mpirun once every point has checkpointed twice.
  std::string said;
  shell("(" + kMpirun + bin + " envelope " + cfg + common + "--out " + ranks + " & p=$!; " +
            "for i in $(seq 600); do n=$(ls " + ranks +
            "/sigma3_*/checkpoint.prev.bin 2>/dev/null | wc -l); [ $n -eq 3 ] && break; "
            "sleep 0.05; done; kill -TERM $p; wait $p)",
        &said);
  if (fs::exists(fs::path(ranks) / "envelope.csv"))
    GTEST_SKIP() << "the envelope had finished before the signal came";
  int interrupted = 0;
  for (const char* point : {"sigma3_0MPa", "sigma3_5MPa", "sigma3_10MPa"})
    interrupted += fs::exists(fs::path(ranks) / point / kCheckpointName) &&
                   !fs::exists(fs::path(ranks) / point / "point.txt");
  EXPECT_GE(interrupted, 2) << said;  // rank 0's and at least one other rank's
  EXPECT_NE(said.find("rockdem: interrupted: "), std::string::npos) << said;
  // Said once for the job, by rank 0 (every rank said it).
  const std::string stopping = "rockdem: stopping at the next step";
  const std::size_t first = said.find(stopping);
  EXPECT_NE(first, std::string::npos) << said;
  EXPECT_EQ(said.find(stopping, first + 1), std::string::npos) << said;
  ASSERT_EQ(shell(kMpirun + bin + " envelope " + cfg + common + "--out " + ranks, &said), 0)
      << said;
  EXPECT_NE(said.find("continuing from"), std::string::npos) << said;
  expect_same_directory(serial, ranks);
#endif
}

TEST(JobFarmMpi, APointThatFailsOnARankIsReportedAndTheOthersAreKept) {
#ifndef ROCKDEM_MPIEXEC
  GTEST_SKIP() << "built without MPI (scripts/setup.sh installs libopenmpi-dev)";
#else
  // A file where a point's directory goes: the rank that runs the point
  // cannot write its checkpoint there, and the point fails; the others are
  // kept. (A cylinder's triaxial points did it before they were refused up
  // front.)
  const std::string cfg = tmp("fails.toml");
  std::ofstream(cfg) << "[specimen]\ncount = 300\nwidth = 0.0155\nheight = 0.031\n"
                        "gamma_int = 1.3\n[test]\ntype = \"ucs\"\n[output]\nplots = false\n";
  const std::string out = tmp("fails");
  const std::string command = kMpirun + ROCKDEM_BINARY + " envelope " + cfg +
                              " --confining 0,5,10 --threads 1 --quiet "
                              "--set output.checkpoint_steps=500 --out " +
                              out;
  std::string said;
  ASSERT_EQ(shell(command, &said), 0) << said;
  fs::remove_all(fs::path(out) / "sigma3_5MPa");
  std::ofstream(fs::path(out) / "sigma3_5MPa") << "in the way\n";
  EXPECT_NE(shell(command, &said), 0);
  EXPECT_NE(said.find("1 of 3 points of the envelope failed"), std::string::npos) << said;
  EXPECT_NE(said.find("sigma3 5 MPa: "), std::string::npos) << said;
  EXPECT_NE(said.find("Not a directory"), std::string::npos) << said;
  EXPECT_TRUE(fs::exists(fs::path(out) / "sigma3_0MPa" / "summary.json"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "sigma3_5MPa"));
  std::ifstream csv(fs::path(out) / "envelope.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 3);  // the header and the two points kept
#endif
}

}  // namespace
}  // namespace rockdem::app
