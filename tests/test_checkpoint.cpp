// Checkpoints: a run stopped mid-way and continued from its checkpoint
// ends exactly as the uninterrupted run, bit for bit; bad input is refused
// with a message that says what and where.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "core/checksum.hpp"
#include "core/error.hpp"
#include "core/serialize.hpp"
#include "core/units.hpp"
#include "helpers.hpp"
#include "io/build_identity.hpp"
#include "io/checkpoint_file.hpp"
#include "lab/lab_job.hpp"

namespace rockdem {
namespace {

namespace fs = std::filesystem;

LabJob job_for(const std::string& test) {
  LabJob job;
  job.bonding.gamma = 1.4;
  job.material.tensile_strength = 6e6;
  job.material.cohesion = 60e6;
  job.material.friction_angle = job.material.residual_friction_angle = deg_to_rad(25);
  job.test = test;
  job.triaxial.confining_stress = 5e6;
  return job;
}

struct Finished {
  LabResult result;
  ParticleStore particles;
};

// Runs the job; when stop_at_record > 0, interrupts it there, saves, and
// continues in a fresh specimen loaded from the checkpoint bytes.
Finished run(const LabJob& job, std::size_t stop_at_record) {
  const Packing& p = test::small_packing(600);
  auto fresh = [&] { return make_specimen(p, job.material, job.engine, job.bonding); };
  Specimen s = fresh();
  std::unique_ptr<LabTest> test = make_lab_test(job, p.shape);
  LabRun run(*test, *s.sim, job.lab);
  if (stop_at_record == 0) {
    run.run();
    return {run.result(), s.sim->particles()};
  }
  run.run({}, [&](const LabRun& r) {
    if (r.result().series.size() == stop_at_record) interrupt_flag().store(true);
  });
  interrupt_flag().store(false);
  EXPECT_TRUE(run.result().interrupted);
  EXPECT_EQ(run.result().series.size(), stop_at_record);
  ArchiveWriter w;
  run.save(w);

  Specimen s2 = fresh();
  std::unique_ptr<LabTest> test2 = make_lab_test(job, p.shape);
  LabRun again(*test2, *s2.sim, job.lab);
  ArchiveReader r(w.bytes());
  again.load(r);
  EXPECT_TRUE(r.done());
  again.run();
  return {again.result(), s2.sim->particles()};
}

void expect_identical(const Finished& a, const Finished& b) {
  ASSERT_EQ(a.result.series.size(), b.result.series.size());
  EXPECT_EQ(std::memcmp(a.result.series.data(), b.result.series.data(),
                        a.result.series.size() * sizeof(Measurement)),
            0);
  ASSERT_EQ(a.result.cracks.size(), b.result.cracks.size());
  for (std::size_t k = 0; k < a.result.cracks.size();
       ++k) {  // field by field: structs have padding
    const CrackRecord &x = a.result.cracks[k], &y = b.result.cracks[k];
    ASSERT_EQ(x.event.step, y.event.step);
    ASSERT_EQ(x.event.a, y.event.a);
    ASSERT_EQ(x.event.b, y.event.b);
    ASSERT_EQ(x.event.type, y.event.type);
    ASSERT_EQ(x.event.position, y.event.position);
    ASSERT_EQ(x.event.normal, y.event.normal);
    ASSERT_EQ(x.axial_strain, y.axial_strain);
  }
  EXPECT_EQ(std::memcmp(a.particles.pos.data(), b.particles.pos.data(),
                        a.particles.size() * sizeof(Vec3)),
            0);
  EXPECT_EQ(a.result.stop_reason, b.result.stop_reason);
}

TEST(Checkpoint, ResumedTensionIsBitIdenticalToTheUninterruptedRun) {
  const LabJob job = job_for("tension");
  const Finished whole = run(job, 0);
  ASSERT_GT(whole.result.series.size(), 30u);
  ASSERT_GT(whole.result.cracks.size(), 10u);
  expect_identical(whole, run(job, whole.result.series.size() / 2));
}

TEST(Checkpoint, ALabRunHoldsItsCracksOnceWithTheirCountsInTheSimulation) {
  // The simulation kept every crack besides the run's result, which holds
  // each again with its axial strain: at the end of a UCS three in four
  // bonds have broken, and the checkpoint wrote both lists.
  const LabJob job = job_for("tension");
  const Packing& p = test::small_packing(600);
  Specimen s = make_specimen(p, job.material, job.engine, job.bonding);
  std::unique_ptr<LabTest> test = make_lab_test(job, p.shape);
  LabRun run(*test, *s.sim, job.lab);
  run.run();
  ASSERT_GT(run.result().cracks.size(), 10u);
  EXPECT_TRUE(s.sim->cracks().empty());
  EXPECT_EQ(s.sim->crack_count(), run.result().cracks.size());
  EXPECT_EQ(s.sim->tensile_cracks() + s.sim->shear_cracks(), run.result().cracks.size());
}

TEST(Checkpoint, ResumedTriaxialKeepsTheServoStateExactly) {
  LabJob job = job_for("triaxial");
  job.lab.max_strain = 0.002;  // enough for the servo to work, short for the suite
  const Finished whole = run(job, 0);
  ASSERT_GT(whole.result.series.size(), 40u);
  expect_identical(whole, run(job, 25));
}

std::string slurp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Checkpoint, DamagedOrForeignFilesAreRefused) {
  const std::string path = (fs::temp_directory_path() / "rockdem_bad_checkpoint.bin").string();
  std::ofstream(path) << "not a checkpoint at all";
  std::string test;
  try {
    read_checkpoint(path, test);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a complete rockdem checkpoint"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  write_checkpoint(path, "ucs", std::string(1000, 'x'));
  {  // truncated
    std::string bytes;
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    bytes = s.str();
    std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_THROW(read_checkpoint(path, test), Error);

  // One bit flipped near the end: the checksum refuses it.
  write_checkpoint(path, "ucs", std::string(1000, 'x'));
  {
    std::string bytes = slurp_file(path);
    bytes[bytes.size() - 20] ^= 0x01;
    std::ofstream(path, std::ios::binary) << bytes;
  }
  try {
    read_checkpoint(path, test);
    ADD_FAILURE() << "a damaged checkpoint was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(checkpoint_verifies(path));

  // A checkpoint of the format before the checksum (and before the YADE-parity
  // law) is refused by name.
  {
    ArchiveWriter a;
    a.put(std::string("ROCKDEM-CHECKPOINT"));
    a.put(std::uint32_t{2});
    a.put(std::string(ROCKDEM_VERSION));
    std::ofstream(path, std::ios::binary) << a.bytes();
  }
  try {
    read_checkpoint(path, test);
    ADD_FAILURE() << "a format-2 checkpoint was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("format 2"), std::string::npos) << e.what();
  }
}

// A checkpoint names the build that wrote it (its version and the digest of
// its sources, io/build_identity.hpp): another build's, sound in every other
// way (its checksum made again), is refused by name, because the same state
// stepped by other code would not continue the same run.
TEST(Checkpoint, OneWrittenByAnotherBuildIsRefusedByName) {
  const std::string path = (fs::temp_directory_path() / "rockdem_other_build.bin").string();
  write_checkpoint(path, "ucs", std::string(100, 'x'));
  std::string test;
  ASSERT_EQ(read_checkpoint(path, test), std::string(100, 'x'));
  std::string bytes = slurp_file(path);
  const std::size_t at = bytes.find(build_identity());
  ASSERT_NE(at, std::string::npos);
  std::string other = build_identity();
  other.back() = other.back() == '0' ? '1' : '0';  // another digest, the same length
  bytes.replace(at, other.size(), other);
  const std::uint64_t sum = fnv1a(std::string_view(bytes).substr(0, bytes.size() - sizeof sum));
  std::memcpy(bytes.data() + bytes.size() - sizeof sum, &sum, sizeof sum);
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    read_checkpoint(path, test);
    ADD_FAILURE() << "another build's checkpoint was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("was written by rockdem " + other + ", this is rockdem " +
                                         build_identity()),
              std::string::npos)
        << e.what();
  }
}

TEST(Checkpoint, AStateWrittenAsItIsMadeIsTheFileOfItsBytesMadeBefore) {
  // The run's state goes to the file as it is archived, never held whole
  // (it is the run's whole model); the file is the one the bytes made first
  // would give, and reads back as them.
  std::vector<double> big(20000);  // 160 KB: handed to the file straight from the vector
  for (std::size_t k = 0; k < big.size(); ++k) big[k] = 0.5 * static_cast<double>(k);
  const auto state = [&](ArchiveWriter& w) {
    w.put(std::uint32_t{7});
    w.put(big);
    w.put(std::string("after the vector"));
    w.put(3.25);  // the last values, handed on by flush()
  };
  ArchiveWriter held;
  state(held);
  ArchiveWriter size = ArchiveWriter::counting();
  state(size);
  EXPECT_EQ(size.size(), held.bytes().size());
  EXPECT_TRUE(size.bytes().empty());

  const fs::path dir = fs::temp_directory_path() / "rockdem_streamed_checkpoint";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string streamed = (dir / "streamed.bin").string(), made = (dir / "made.bin").string();
  write_checkpoint(streamed, "ucs", state);
  write_checkpoint(made, "ucs", held.bytes());
  EXPECT_EQ(slurp_file(streamed), slurp_file(made));
  std::string test;
  EXPECT_EQ(read_checkpoint(streamed, test), held.bytes());
  EXPECT_EQ(test, "ucs");

  // Read back, the state is not copied: the reader reads bytes it does not
  // own, and a temporary is refused at compile time (it would not outlive it).
  static_assert(!std::is_constructible_v<ArchiveReader, std::string>);
  static_assert(std::is_constructible_v<ArchiveReader, const std::string&>);

  // A state that fails while it is written leaves no file, and no .tmp.
  // (Called once to measure, then to write: the second call fails, once
  // the vector is in the file.)
  const std::string failed = (dir / "failed.bin").string();
  int calls = 0;
  EXPECT_THROW(write_checkpoint(failed, "ucs",
                                [&](ArchiveWriter& w) {
                                  state(w);
                                  if (++calls == 2) throw Error("the disk is full");
                                }),
               Error);
  EXPECT_EQ(calls, 2);
  EXPECT_FALSE(fs::exists(failed));
  EXPECT_FALSE(fs::exists(failed + ".tmp"));
  fs::remove_all(dir);
}

TEST(Checkpoint, WritingKeepsThePreviousCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / "rockdem_rotation";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string now = (dir / kCheckpointName).string();
  const std::string before = (dir / kPreviousCheckpointName).string();
  write_checkpoint(now, "ucs", "first", before);
  EXPECT_FALSE(fs::exists(before));
  write_checkpoint(now, "ucs", "second", before);
  std::string test;
  EXPECT_EQ(read_checkpoint(now, test), "second");
  EXPECT_EQ(read_checkpoint(before, test), "first");
  fs::remove_all(dir);
}

// --- the command line: Ctrl-C, then --resume ---

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rockdem_ckpt_" + name);
  fs::remove_all(p);
  return p.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `rockdem ARGS...` in a child process, stderr in `log`, stdout dropped;
// with its own packing cache when `cache` is given and a per-file size
// limit when `file_limit` > 0 (a write past it then fails with EFBIG).
pid_t spawn(const std::vector<std::string>& args, const std::string& log,
            const std::string& cache = "", std::size_t file_limit = 0) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!cache.empty()) setenv("ROCKDEM_CACHE", cache.c_str(), 1);
    // As a terminal's Ctrl-C finds it: a suite started in the background by
    // a non-interactive shell ignores SIGINT, and a command without its own
    // handler (study) would inherit that and never stop.
    signal(SIGINT, SIG_DFL);
    if (file_limit > 0) {
      signal(SIGXFSZ, SIG_IGN);
      const rlimit lim{file_limit, file_limit};
      setrlimit(RLIMIT_FSIZE, &lim);
    }
    freopen(log.c_str(), "w", stderr);
    freopen("/dev/null", "w", stdout);
    std::vector<char*> argv{const_cast<char*>(ROCKDEM_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(ROCKDEM_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// A test continued from its checkpoint gives the curves of one that never
// stopped, byte for byte.
void expect_same_curves(const fs::path& continued, const fs::path& whole) {
  for (const char* file : {"series.csv", "cracks.csv"})
    EXPECT_EQ(slurp(continued / file), slurp(whole / file)) << continued / file;
}

// Sends sig to a rockdem started by spawn() and waits for it: its exit
// code, or -1 when it did not exit by itself (a signal ended it).
int signal_and_wait(pid_t pid, int sig) {
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Waits (up to `seconds`) until a child's run has written `file`.
void wait_for(const fs::path& file, int seconds = 30) {
  for (int k = 0; k < 100 * seconds && !fs::exists(file); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

pid_t start_run(const std::string& cfg, const std::string& out, const std::string& log,
                const std::string& cache = "") {
  return spawn({"run", cfg, "--out", out, "--quiet"}, log, cache);
}

const char* kConfig =
    "[specimen]\ncount = 800\nwidth = 0.0215\nheight = 0.043\ngamma_int = 1.4\n"
    "[material]\ntensile_strength = 6e6\ncohesion_over_tensile = 10\nfriction_angle_deg = 25\n"
    "[test]\ntype = \"ucs\"\n[output]\ncheckpoint_steps = 500\nplots = false\n";

TEST(Cli, InterruptedRunResumesToByteIdenticalResults) {
  const std::string cfg = temp_dir("cfg.toml");
  std::ofstream(cfg) << kConfig;
  const std::string whole = temp_dir("whole"), part = temp_dir("part"), log = temp_dir("part.log");
  ASSERT_EQ(std::system((std::string(ROCKDEM_BINARY) + " run " + cfg + " --out " + whole +
                         " --quiet >/dev/null 2>&1")
                            .c_str()),
            0);
  // The same run, sent SIGINT part-way.
  const pid_t pid = start_run(cfg, part, log);
  // Wait until the run is under way: its second checkpoint (step 1 000) has
  // moved the first aside. (A fixed 1.5 s after its config was written
  // came after the end on a quiet machine, and the test skipped.)
  wait_for(fs::path(part) / kPreviousCheckpointName, 60);
  const int code = signal_and_wait(pid, SIGINT);
  ASSERT_NE(code, -1);
  if (code == 0) GTEST_SKIP() << "the run finished before the signal came";
  ASSERT_EQ(code, 3);
  EXPECT_NE(slurp(log).find("--resume"), std::string::npos) << slurp(log);
  ASSERT_TRUE(fs::exists(fs::path(part) / kCheckpointName));
  EXPECT_TRUE(fs::exists(fs::path(part) / "series.csv"));  // results so far are kept
  {  // The same command again (not --resume): refused, saying how to continue.
    const std::string again_log = temp_dir("again.log");
    const std::string checkpoint = slurp(fs::path(part) / kCheckpointName);
    EXPECT_NE(std::system((std::string(ROCKDEM_BINARY) + " run " + cfg + " --out " + part +
                           " --quiet >/dev/null 2>" + again_log)
                              .c_str()),
              0);
    EXPECT_NE(slurp(again_log).find("holds an interrupted run and its checkpoint: continue it "
                                    "with rockdem run --resume " +
                                    part),
              std::string::npos)
        << slurp(again_log);
    EXPECT_EQ(slurp(fs::path(part) / kCheckpointName), checkpoint);
  }
  // A copy whose newest checkpoint has one bit flipped near its end: the
  // checksum refuses it and the run resumes from the previous one.
  ASSERT_TRUE(fs::exists(fs::path(part) / kPreviousCheckpointName));
  const std::string damaged = temp_dir("damaged"), damaged_log = temp_dir("damaged.log");
  fs::copy(part, damaged);
  {
    std::string bytes = slurp(fs::path(damaged) / kCheckpointName);
    bytes[bytes.size() - 20] ^= 0x10;
    std::ofstream(fs::path(damaged) / kCheckpointName, std::ios::binary) << bytes;
  }
  // A copy whose config.toml was edited, and one resumed with a --set of
  // the material: refused by name, the checkpoint and the results so far
  // untouched (they used to resume with the new value: results of no config).
  const std::string edited = temp_dir("edited"), edited_log = temp_dir("edited.log");
  fs::copy(part, edited);
  {
    std::string text = slurp(fs::path(edited) / "config.toml");
    const std::size_t at = text.find("damping = 0.4");
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, 13, "damping = 0.2");
    std::ofstream(fs::path(edited) / "config.toml") << text;
  }
  const std::string checkpoint = slurp(fs::path(edited) / kCheckpointName);
  const std::string so_far = slurp(fs::path(edited) / "series.csv");
  for (const std::string& extra :
       {std::string(), std::string(" --set material.tensile_strength=7e6")}) {
    EXPECT_EQ(std::system((std::string(ROCKDEM_BINARY) + " run --resume " + edited + extra +
                           " --quiet >/dev/null 2>" + edited_log)
                              .c_str()),
              2 << 8);
    const std::string said = slurp(edited_log);
    EXPECT_NE(said.find("engine.damping: 0.4 -> 0.2"), std::string::npos) << said;
    if (!extra.empty()) {
      EXPECT_NE(said.find("material.tensile_strength: 6000000 -> 7000000"), std::string::npos)
          << said;
    }
    EXPECT_EQ(slurp(fs::path(edited) / kCheckpointName), checkpoint);
    EXPECT_EQ(slurp(fs::path(edited) / "series.csv"), so_far);
  }
  // What changes no simulated result may differ: the output settings, the
  // threads and where the curve is read (E and nu over 10-30 % here).
  ASSERT_EQ(std::system((std::string(ROCKDEM_BINARY) + " run --resume " + part +
                         " --threads 1 --set output.checkpoint_steps=700"
                         " --set analysis.modulus_fit_to=0.3 --quiet >/dev/null 2>&1")
                            .c_str()),
            0);
  EXPECT_NE(slurp(fs::path(part) / "summary.json")
                .find("\"modulus_fit_range\": [\n      0.1,\n      0.3\n    ]"),
            std::string::npos)
      << slurp(fs::path(part) / "summary.json");
  EXPECT_EQ(slurp(fs::path(part) / "series.csv"), slurp(fs::path(whole) / "series.csv"));
  EXPECT_EQ(slurp(fs::path(part) / "cracks.csv"), slurp(fs::path(whole) / "cracks.csv"));
  EXPECT_FALSE(fs::exists(fs::path(part) / kCheckpointName));  // finished
  EXPECT_FALSE(fs::exists(fs::path(part) / kPreviousCheckpointName));
  ASSERT_EQ(std::system((std::string(ROCKDEM_BINARY) + " run --resume " + damaged +
                         " --quiet >/dev/null 2>" + damaged_log)
                            .c_str()),
            0);
  EXPECT_NE(slurp(damaged_log).find("checksum"), std::string::npos) << slurp(damaged_log);
  EXPECT_NE(slurp(damaged_log).find("previous checkpoint"), std::string::npos);
  EXPECT_EQ(slurp(fs::path(damaged) / "series.csv"), slurp(fs::path(whole) / "series.csv"));
  EXPECT_EQ(slurp(fs::path(damaged) / "cracks.csv"), slurp(fs::path(whole) / "cracks.csv"));
}

TEST(Cli, ASecondInterruptStopsAtOnceAndSaysHowToResume) {
  const std::string cfg = temp_dir("twice.toml");
  std::ofstream(cfg) << kConfig;
  const std::string part = temp_dir("twice"), log = temp_dir("twice.log");
  const std::string cache = temp_dir("twice_cache");  // no cached packing: a setup that lasts
  const pid_t pid = start_run(cfg, part, log, cache);
  // Both while the packing is made (about a second with an empty cache),
  // where the first cannot be acted on yet.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // two signals, not one pending
  kill(pid, SIGINT);                                            // impatient: stop now
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 3) GTEST_SKIP() << "the first interrupt finished the run's checkpoint";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  EXPECT_NE(slurp(log).find("rockdem run --resume " + part), std::string::npos) << slurp(log);
}

// Starts run --tests tension,ucs of cfg into out and interrupts it once its
// UCS has a checkpoint; the exit status (3: interrupted, 0: it finished first).
int interrupt_tests_in_their_ucs(const std::string& cfg, const std::string& out,
                                 const std::string& log) {
  const pid_t pid = spawn({"run", cfg, "--tests", "tension,ucs", "--out", out, "--quiet"}, log);
  wait_for(fs::path(out) / "ucs" / kCheckpointName);
  return signal_and_wait(pid, SIGINT);
}

TEST(Cli, AnInterruptedRunOfTestsContinuesWithTheSameCommand) {
  // run --tests used to say "rockdem run --resume DIR/ucs", which wrote no
  // lab report, while the same command again was refused (the tension's
  // results were there) and with --force discarded the checkpoint.
  const std::string cfg = temp_dir("tests.toml");
  std::ofstream(cfg) << kConfig;
  const std::string whole = temp_dir("tests_whole"), part = temp_dir("tests_part");
  const std::string log = temp_dir("tests_part.log");
  const auto command = [&](const std::string& out, const std::string& extra) {
    return std::string(ROCKDEM_BINARY) + " run " + cfg + " --tests tension,ucs --out " + out +
           extra + " --quiet >/dev/null 2>" + log;
  };
  ASSERT_EQ(std::system(command(whole, "").c_str()), 0) << slurp(log);
  const int stopped = interrupt_tests_in_their_ucs(cfg, part, log);
  if (stopped == 0) GTEST_SKIP() << "the tests finished before the signal came";
  ASSERT_EQ(stopped, 3) << slurp(log);
  const fs::path ucs_checkpoint = fs::path(part) / "ucs" / kCheckpointName;
  EXPECT_NE(slurp(log).find("continue with: the same rockdem run --tests command"),
            std::string::npos)
      << slurp(log);
  const fs::path tension_checkpoint = fs::path(part) / "tension" / kCheckpointName;
  ASSERT_TRUE(fs::exists(tension_checkpoint));  // finished, kept for the lab report
  const std::string kept = slurp(tension_checkpoint.string());

  // Another config: refused by name, the checkpoints untouched.
  EXPECT_EQ(std::system(command(part, " --set material.tensile_strength=7e6").c_str()), 2 << 8);
  EXPECT_NE(slurp(log).find("holds a test of another configuration"), std::string::npos)
      << slurp(log);
  EXPECT_NE(slurp(log).find("material.tensile_strength"), std::string::npos) << slurp(log);
  EXPECT_EQ(slurp(tension_checkpoint.string()), kept);
  ASSERT_TRUE(fs::exists(ucs_checkpoint));

  // The same command: the tension reused, the UCS resumed, the lab report
  // written; the results those of the run never interrupted.
  ASSERT_EQ(std::system(command(part, "").c_str()), 0) << slurp(log);
  for (const char* f : {"tension/series.csv", "tension/cracks.csv", "ucs/series.csv",
                        "ucs/cracks.csv", "lab_report.json"})
    EXPECT_EQ(slurp((fs::path(part) / f).string()), slurp((fs::path(whole) / f).string())) << f;
  for (const char* t : {"tension", "ucs"})
    for (const char* c : {kCheckpointName, kPreviousCheckpointName})
      EXPECT_FALSE(fs::exists(fs::path(part) / t / c)) << t << "/" << c;  // reported: done

  // Two interrupts during the UCS: stopped at once, pointing to the same
  // command too.
  const std::string twice = temp_dir("tests_twice");
  const pid_t again = spawn({"run", cfg, "--tests", "tension,ucs", "--out", twice, "--quiet"}, log);
  wait_for(fs::path(twice) / "ucs" / "config.toml");
  kill(again, SIGINT);
  // The second as soon as the first is taken (the run says so): 50 ms after
  // it, the run had stopped on a quiet machine and the test skipped.
  for (int k = 0; k < 20000 && slurp(log).find("interrupt again") == std::string::npos; ++k)
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  kill(again, SIGINT);
  int status = 0;
  waitpid(again, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) != 128 + SIGINT) GTEST_SKIP() << "the first interrupt stopped the run";
  EXPECT_NE(slurp(log).find("continue with: the same rockdem run --tests command"),
            std::string::npos)
      << slurp(log);
}

TEST(Cli, ATestOfRunTestsResumedByHandStillGoesIntoTheLabReport) {
  // rockdem run --resume DIR/ucs finished the UCS and removed its
  // checkpoint, so the run --tests command could neither reuse it (no
  // checkpoint) nor run it again (its results were there).
  const std::string cfg = temp_dir("by_hand.toml");
  std::ofstream(cfg) << kConfig;
  const std::string whole = temp_dir("by_hand_whole"), part = temp_dir("by_hand_part");
  const std::string log = temp_dir("by_hand.log");
  const auto command = [&](const std::string& out) {
    return std::string(ROCKDEM_BINARY) + " run " + cfg + " --tests tension,ucs --out " + out +
           " --quiet >/dev/null 2>" + log;
  };
  ASSERT_EQ(std::system(command(whole).c_str()), 0) << slurp(log);
  const int stopped = interrupt_tests_in_their_ucs(cfg, part, log);
  if (stopped == 0) GTEST_SKIP() << "the tests finished before the signal came";
  ASSERT_EQ(stopped, 3) << slurp(log);
  const fs::path ucs = fs::path(part) / "ucs";

  // The directory of the tests, not reported yet: it said "not the results
  // directory of a run".
  const std::string resume = std::string(ROCKDEM_BINARY) + " run --quiet --resume ";
  EXPECT_EQ(std::system((resume + part + " >/dev/null 2>" + log).c_str()), 2 << 8);
  EXPECT_NE(slurp(log).find("continue them with the same rockdem run --tests command"),
            std::string::npos)
      << slurp(log);

  // The UCS by hand: finished, its checkpoint kept, and said why.
  ASSERT_EQ(std::system((resume + ucs.string() + " >/dev/null 2>" + log).c_str()), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("its checkpoint stays until the lab report is written"),
            std::string::npos)
      << slurp(log);
  EXPECT_TRUE(fs::exists(ucs / kCheckpointName));

  // The same command reports both, as the run never interrupted did.
  ASSERT_EQ(std::system(command(part).c_str()), 0) << slurp(log);
  for (const char* f : {"ucs/series.csv", "ucs/cracks.csv", "lab_report.json"})
    EXPECT_EQ(slurp((fs::path(part) / f).string()), slurp((fs::path(whole) / f).string())) << f;
  EXPECT_FALSE(fs::exists(ucs / kCheckpointName));
}

TEST(Cli, AStudyKilledPartWayContinuesItsRunFromItsCheckpoint) {
  // A study (or validation) stopped by a signal left its running test's
  // periodic checkpoint, and the same command again started that test anew.
  const std::string cfg = temp_dir("study.toml");
  std::ofstream(cfg) << kConfig;
  const std::string whole = temp_dir("study_whole"), part = temp_dir("study_part");
  const std::string log = temp_dir("study.log"), said = temp_dir("study.out");
  const auto study = [&](const std::string& out) {
    return std::string(ROCKDEM_BINARY) + " study resolution " + cfg +
           " --counts 800 --seeds 1 --tests ucs --quiet --out " + out + " >" + said + " 2>" + log;
  };
  ASSERT_EQ(std::system(study(whole).c_str()), 0) << slurp(log);
  const pid_t pid = spawn({"study", "resolution", cfg, "--counts", "800", "--seeds", "1", "--tests",
                           "ucs", "--quiet", "--out", part},
                          log);
  const fs::path run = fs::path(part) / "n800-seed1-ucs";
  wait_for(run / kCheckpointName);
  // the study has no handler: it stops where it is
  if (signal_and_wait(pid, SIGINT) == 0) GTEST_SKIP() << "the study finished first";
  ASSERT_TRUE(fs::exists(run / kCheckpointName));
  ASSERT_EQ(std::system(study(part).c_str()), 0) << slurp(log);
  EXPECT_NE(slurp(said).find("n800-seed1-ucs: continues from its checkpoint"), std::string::npos)
      << slurp(said);
  EXPECT_NE(slurp(log).find("resuming " + run.string() + " at step"), std::string::npos)
      << slurp(log);
  for (const char* f : {"series.csv", "cracks.csv"})
    EXPECT_EQ(slurp((run / f).string()), slurp((fs::path(whole) / "n800-seed1-ucs" / f).string()))
        << f;
  // The study's table too, but for the wall time.
  const auto without_wall_time = [](const std::string& csv) {
    std::stringstream in(csv), out;
    std::string line;
    std::size_t column = SIZE_MAX;
    while (std::getline(in, line)) {
      std::vector<std::string> cells = test::csv_cells(line);
      if (column == SIZE_MAX)
        column = static_cast<std::size_t>(std::find(cells.begin(), cells.end(), "wall_seconds") -
                                          cells.begin());
      if (column < cells.size()) cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(column));
      for (const std::string& c : cells) out << c << ',';
      out << '\n';
    }
    return out.str();
  };
  EXPECT_EQ(without_wall_time(slurp((fs::path(part) / "resolution.csv").string())),
            without_wall_time(slurp((fs::path(whole) / "resolution.csv").string())));
}

TEST(Cli, SigtermDuringTheSetUpCheckpointsAtTheFirstStepAndResumes) {
  // The promise of every phase: a SIGTERM while the packing is made (an
  // empty cache) stops the run at its first step with a checkpoint.
  const std::string cfg = temp_dir("setup_term.toml");
  std::ofstream(cfg) << kConfig;
  const std::string whole = temp_dir("setup_term_whole"), part = temp_dir("setup_term_part");
  const std::string log = temp_dir("setup_term.log"), cache = temp_dir("setup_term_cache");
  ASSERT_EQ(std::system((std::string(ROCKDEM_BINARY) + " run " + cfg + " --out " + whole +
                         " --quiet >/dev/null 2>&1")
                            .c_str()),
            0);
  const pid_t pid = start_run(cfg, part, log, cache);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const bool in_set_up = !fs::exists(fs::path(part) / "packing.txt");
  const int code = signal_and_wait(pid, SIGTERM);
  ASSERT_NE(code, -1) << slurp(log);
  if (!in_set_up) GTEST_SKIP() << "the packing was made before the signal came";
  ASSERT_EQ(code, 3) << slurp(log);
  // Said at once, so that a long packing does not look like an ignored signal.
  EXPECT_NE(slurp(log).find("a specimen being made is finished first"), std::string::npos)
      << slurp(log);
  ASSERT_TRUE(fs::exists(fs::path(part) / kCheckpointName));
  ASSERT_EQ(std::system(
                (std::string(ROCKDEM_BINARY) + " run --resume " + part + " --quiet >/dev/null 2>&1")
                    .c_str()),
            0);
  EXPECT_EQ(slurp(fs::path(part) / "series.csv"), slurp(fs::path(whole) / "series.csv"));
  EXPECT_EQ(slurp(fs::path(part) / "cracks.csv"), slurp(fs::path(whole) / "cracks.csv"));
  fs::remove_all(cache);
}

// --- a full disk at the end: the finished test is saved before its results ---

// Runs `rockdem ARGS` to its end (spawn's file limit); returns the exit code.
int run_limited(const std::vector<std::string>& args, const std::string& log,
                std::size_t file_limit = 0) {
  const pid_t pid = spawn(args, log, "", file_limit);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Cli, AnEnvelopeStoppedBySigtermContinuesEachPointFromItsCheckpoint) {
  // A batch system's time limit (SIGTERM) ended an envelope at once and
  // its unfinished points started anew at the next job: a point longer
  // than the job's time limit never finished. Two points at once.
  const std::string cfg = temp_dir("envelope_term.toml");
  std::ofstream(cfg) << kConfig;
  const std::string whole = temp_dir("envelope_term_whole"), part = temp_dir("envelope_term_part");
  const std::string log = temp_dir("envelope_term.log");
  const std::vector<std::string> envelope = {"envelope",  cfg, "--confining", "0,5",
                                             "--threads", "2", "--quiet"};
  auto with_out = [&](const std::string& out) {
    std::vector<std::string> args = envelope;
    args.insert(args.end(), {"--out", out});
    return args;
  };
  ASSERT_EQ(run_limited(with_out(whole), log), 0) << slurp(log);
  const pid_t pid = spawn(with_out(part), log);
  // Under way: each point's second checkpoint (step 1 000) has moved its first aside.
  for (const char* point : {"sigma3_0MPa", "sigma3_5MPa"})
    wait_for(fs::path(part) / point / kPreviousCheckpointName, 60);
  const int code = signal_and_wait(pid, SIGTERM);
  ASSERT_NE(code, -1);
  if (fs::exists(fs::path(part) / "envelope.csv"))
    GTEST_SKIP() << "the envelope had finished before the signal came";
  EXPECT_EQ(code, 3) << slurp(log);
  EXPECT_NE(slurp(log).find("rockdem: sigma3 5 MPa: interrupted at step"), std::string::npos)
      << slurp(log);
  EXPECT_NE(slurp(log).find("the same rockdem envelope command continues"), std::string::npos)
      << slurp(log);
  for (const char* point : {"sigma3_0MPa", "sigma3_5MPa"}) {
    EXPECT_TRUE(fs::exists(fs::path(part) / point / kCheckpointName)) << point;
    EXPECT_FALSE(fs::exists(fs::path(part) / point / "point.txt")) << point;
  }
  // The same command again: each point from its checkpoint, to the same
  // curves as the envelope never stopped; the checkpoints go with the end.
  ASSERT_EQ(run_limited(with_out(part), log), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("rockdem: sigma3 0 MPa: continuing from"), std::string::npos)
      << slurp(log);
  for (const char* point : {"sigma3_0MPa", "sigma3_5MPa"}) {
    expect_same_curves(fs::path(part) / point, fs::path(whole) / point);
    EXPECT_FALSE(fs::exists(fs::path(part) / point / kCheckpointName)) << point;
    EXPECT_FALSE(fs::exists(fs::path(part) / point / kPreviousCheckpointName)) << point;
  }
}

TEST(Cli, AStudyStoppedByCtrlCContinuesItsRunsFromTheirCheckpoints) {
  // The study (and validate, calibrate) had no handler: a Ctrl-C or a time
  // limit's SIGTERM ended it at once, its runs back to their last scheduled
  // checkpoint (10 minutes by default).
  const std::string cfg = temp_dir("study_int.toml");
  std::ofstream(cfg) << kConfig;
  const std::string whole = temp_dir("study_int_whole"), part = temp_dir("study_int_part");
  const std::string log = temp_dir("study_int.log");
  auto study = [&](const std::string& out) {
    return std::vector<std::string>{"study", "resolution", cfg,   "--counts", "800", "--seeds",
                                    "1,2",   "--tests",    "ucs", "--out",    out,   "--quiet"};
  };
  ASSERT_EQ(run_limited(study(whole), log), 0) << slurp(log);
  const pid_t pid = spawn(study(part), log);
  wait_for(fs::path(part) / "n800-seed1-ucs" / kPreviousCheckpointName, 60);
  const int code = signal_and_wait(pid, SIGINT);
  ASSERT_NE(code, -1);
  if (fs::exists(fs::path(part) / "resolution.csv"))
    GTEST_SKIP() << "the study had finished before the signal came";
  EXPECT_EQ(code, 3) << slurp(log);
  EXPECT_NE(slurp(log).find("rockdem: interrupted: the same rockdem study command continues"),
            std::string::npos)
      << slurp(log);
  EXPECT_TRUE(fs::exists(fs::path(part) / "n800-seed1-ucs" / kCheckpointName));
  // A run that had not started when the signal came was not started.
  EXPECT_FALSE(fs::exists(fs::path(part) / "n800-seed2-ucs"));
  ASSERT_EQ(run_limited(study(part), log), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("resuming"), std::string::npos) << slurp(log);
  for (const char* run : {"n800-seed1-ucs", "n800-seed2-ucs"}) {
    expect_same_curves(fs::path(part) / run, fs::path(whole) / run);
  }
}

// A small filesystem of its own, unmounted at the end.
struct SmallFilesystem {
  std::string dir;
  bool mounted = false;
  SmallFilesystem(const std::string& path, std::uintmax_t bytes) : dir(path) {
    fs::create_directories(dir);
    mounted = std::system(fmt::format("mount -t tmpfs -o size={}k tmpfs {} 2>/dev/null",
                                      (bytes + 1023) / 1024, dir)
                              .c_str()) == 0;
  }
  bool grow(std::uintmax_t bytes) const {
    return std::system(
               fmt::format("mount -o remount,size={}k {} 2>/dev/null", (bytes + 1023) / 1024, dir)
                   .c_str()) == 0;
  }
  ~SmallFilesystem() {
    if (mounted) (void)std::system(("umount " + dir).c_str());
    fs::remove_all(dir);
  }
};

// Many records: the results (and the checkpoint, which holds them) are then
// much larger than the specimen.
const char* kLongSeriesConfig =
    "[specimen]\ncount = 300\nwidth = 0.0215\nheight = 0.043\ngamma_int = 1.4\n"
    "[material]\ntensile_strength = 6e6\ncohesion_over_tensile = 10\nfriction_angle_deg = 25\n"
    "[test]\ntype = \"ucs\"\nrecord_strain = 2e-7\n[output]\nplots = false\n";

TEST(Cli, AFullDiskAtTheEndLosesNoSimulation) {
  const std::string cfg = temp_dir("full.toml");
  std::ofstream(cfg) << kLongSeriesConfig;
  const std::string whole = temp_dir("full_whole"), log = temp_dir("full.log");
  ASSERT_EQ(run_limited({"run", cfg, "--out", whole, "--quiet"}, log), 0) << slurp(log);
  const auto size = [](const fs::path& p) { return fs::file_size(p); };
  const std::uintmax_t series = size(fs::path(whole) / "series.csv");

  // A filesystem with room for the specimen, its config and the finished
  // test's checkpoint (about as large as series.csv), not for the results.
  const std::uintmax_t start =
      size(fs::path(whole) / "packing.txt") + size(fs::path(whole) / "config.toml") + 64 * 1024;
  for (int k = 3;; ++k) {
    ASSERT_LE(k, 6) << "no room found for the checkpoint without the results";
    const std::uintmax_t room = start + k * series / 2;
    const SmallFilesystem disk(temp_dir("full_disk"), room);
    if (!disk.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (not root)";
    const std::string full = disk.dir + "/run";
    EXPECT_EQ(run_limited({"run", cfg, "--out", full, "--quiet"}, log), 2) << slurp(log);
    EXPECT_NE(slurp(log).find("No space left on device"), std::string::npos) << slurp(log);
    EXPECT_NE(slurp(log).find("kB available now"), std::string::npos) << slurp(log);
    EXPECT_FALSE(fs::exists(fs::path(full) / "series.csv.tmp"));
    EXPECT_FALSE(fs::exists(fs::path(full) / (std::string(kCheckpointName) + ".tmp")));
    if (slurp(log).find("could not be saved either") != std::string::npos) continue;  // more room

    // What the user is told, and what --resume does once space is freed: the
    // results, without a step more, equal to the run that had room.
    EXPECT_NE(slurp(log).find("Nothing simulated is lost"), std::string::npos) << slurp(log);
    EXPECT_NE(slurp(log).find("rockdem run --resume " + full), std::string::npos) << slurp(log);
    ASSERT_TRUE(fs::exists(fs::path(full) / kCheckpointName));
    ASSERT_TRUE(disk.grow(4 * room));
    ASSERT_EQ(run_limited({"run", "--resume", full, "--quiet"}, log), 0) << slurp(log);
    EXPECT_NE(slurp(log).find("the test had finished"), std::string::npos) << slurp(log);
    EXPECT_EQ(slurp(fs::path(full) / "series.csv"), slurp(fs::path(whole) / "series.csv"));
    EXPECT_EQ(slurp(fs::path(full) / "cracks.csv"), slurp(fs::path(whole) / "cracks.csv"));
    EXPECT_FALSE(fs::exists(fs::path(full) / kCheckpointName));  // done: nothing to resume
    break;
  }
}

TEST(Cli, AFinishedTestThatCannotBeSavedStillWritesItsResults) {
  // The default records: the checkpoint is the largest file, and a size
  // limit below it (above every result file) fails the checkpoint alone.
  const std::string cfg = temp_dir("nosave.toml");
  std::ofstream(cfg) << "[specimen]\ncount = 300\nwidth = 0.0215\nheight = 0.043\n"
                        "gamma_int = 1.4\n[test]\ntype = \"ucs\"\n";
  const std::string whole = temp_dir("nosave_whole"), log = temp_dir("nosave.log");
  ASSERT_EQ(run_limited({"run", cfg, "--out", whole, "--quiet"}, log), 0) << slurp(log);
  std::uintmax_t largest = 0;
  for (const auto& e : fs::directory_iterator(whole))
    largest = std::max(largest, fs::file_size(e.path()));
  const std::string part = temp_dir("nosave_part");
  ASSERT_EQ(run_limited({"run", cfg, "--out", part, "--quiet"}, log, largest + 4096), 0)
      << slurp(log);
  EXPECT_NE(slurp(log).find("the finished test could not be saved"), std::string::npos)
      << slurp(log);
  EXPECT_FALSE(fs::exists(fs::path(part) / (std::string(kCheckpointName) + ".tmp")));
  EXPECT_EQ(slurp(fs::path(part) / "series.csv"), slurp(fs::path(whole) / "series.csv"));
  EXPECT_EQ(slurp(fs::path(part) / "cracks.csv"), slurp(fs::path(whole) / "cracks.csv"));
}

}  // namespace
}  // namespace rockdem
