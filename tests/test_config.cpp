// Config validation: every kind of bad input is refused with a message that
// names the file, the key and the value; the command line does not run.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "helpers.hpp"
#include "io/build_identity.hpp"
#include "io/config.hpp"
#include "io/job_config.hpp"
#include "io/memory_limit.hpp"
#include "io/packing_cache.hpp"
#include "io/packing_file.hpp"
#include "io/results.hpp"

namespace rockdem {
namespace {

namespace fs = std::filesystem;

JobConfig parse(const std::string& text, const std::vector<std::string>& set = {}) {
  Config c = Config::parse(text, "test.toml", set);
  JobConfig j = read_job_config(c);
  c.reject_unknown();
  return j;
}

// Expects an Error whose message holds every fragment.
void expect_error(const std::string& text, const std::vector<std::string>& fragments,
                  const std::vector<std::string>& set = {}) {
  try {
    parse(text, set);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const Error& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos)
          << "message '" << e.what() << "' lacks '" << f << "'";
  }
}

TEST(Config, ReadsValuesAndKeepsDefaults) {
  const JobConfig j = parse(
      "[specimen]\ncount = 500\ngamma_int = 1.25\n"
      "[material]\nyoung_eq = 50e9\ntensile_strength = 7e6\ncohesion_over_tensile = 10\n"
      "friction_angle_deg = 25\n"
      "[test]\ntype = \"tension\"\n");
  EXPECT_EQ(j.specimen.packing.count, 500u);
  EXPECT_DOUBLE_EQ(j.job.bonding.gamma, 1.25);
  EXPECT_DOUBLE_EQ(j.job.material.young_eq, 50e9);
  EXPECT_DOUBLE_EQ(j.job.material.cohesion, 70e6);
  EXPECT_NEAR(j.job.material.friction_angle, 25.0 * 3.14159265358979 / 180, 1e-12);
  EXPECT_DOUBLE_EQ(j.job.material.residual_friction_angle, j.job.material.friction_angle);
  EXPECT_EQ(j.job.test, "tension");
  EXPECT_DOUBLE_EQ(j.job.engine.damping, 0.4);       // default
  EXPECT_DOUBLE_EQ(j.job.ucs.platen_friction, 0.5);  // default
}

TEST(Config, SetOverridesAFileValue) {
  const JobConfig j =
      parse("[material]\nyoung_eq = 50e9\n",
            {"material.young_eq=60e9", "test.type=triaxial", "test.confining_stress=5e6"});
  EXPECT_DOUBLE_EQ(j.job.material.young_eq, 60e9);
  EXPECT_EQ(j.job.test, "triaxial");
  EXPECT_DOUBLE_EQ(j.job.triaxial.confining_stress, 5e6);
}

TEST(Config, UnknownKeyIsNamedWithItsFile) {
  expect_error("[material]\nyoung = 5e9\n", {"test.toml", "[material] young", "unknown key"});
}

TEST(Config, UnknownSectionIsNamed) {
  expect_error("[materials]\nyoung_eq = 5e9\n", {"test.toml", "unknown section [materials]"});
}

TEST(Config, WrongTypeNamesKeyAndValue) {
  expect_error("[material]\nyoung_eq = \"big\"\n",
               {"test.toml", "[material] young_eq", "\"big\"", "must be a number"});
  expect_error("[specimen]\ncount = 10.5\n", {"[specimen] count", "10.5", "must be an integer"});
  // 1e4 is a float in TOML: it read "count = 10000: must be an integer".
  expect_error("[specimen]\ncount = 1e4\n",
               {"[specimen] count = 10000.0: must be an integer: write 10000 (TOML reads"});
  expect_error("[test]\ntype = 3\n", {"[test] type", "must be a string"});
  expect_error("[output]\nplots = 1\n", {"[output] plots", "must be true or false"});
}

TEST(Config, OutOfRangeNamesKeyValueAndRange) {
  expect_error("[material]\nyoung_eq = -5e9\n", {"[material] young_eq", "-5", "must be > 0"});
  // A modulus in GPa where Pa is meant is named by its own key (it was
  // refused as a confining stress above E_eq, for a UCS test too).
  expect_error("[material]\nyoung_eq = 68\n",
               {"[material] young_eq", "68 Pa", "are in Pa (68 GPa is 6.8e+10)"});
  expect_error("[engine]\ndamping = 1.5\n", {"[engine] damping", "1.5", "in [0, 0.99]"});
  expect_error("[specimen]\ngamma_int = 0.8\n", {"[specimen] gamma_int", "0.8"});
  expect_error("[test]\ntype = \"shear\"\n",
               {"[test] type", "\"shear\"", "tension, ucs, triaxial"});
  expect_error("[test]\nstrain_rate = 0\n", {"[test] strain_rate", "0", "must be > 0"});
  expect_error("[test]\nconfining_stress = -1e6\n", {"[test] confining_stress", "must be >= 0"});
}

TEST(Config, TheModulusWindowIsTwoFractionsOfThePeakInOrder) {
  const JobConfig isrm = parse("");
  EXPECT_EQ(isrm.analysis.fit_from, 0.1);
  EXPECT_EQ(isrm.analysis.fit_to, 0.5);
  const JobConfig j = parse("[analysis]\nmodulus_fit_from = 0.4\nmodulus_fit_to = 0.6\n");
  EXPECT_EQ(j.analysis.fit_from, 0.4);
  EXPECT_EQ(j.analysis.fit_to, 0.6);
  EXPECT_EQ(j.analysis.ci_fit_from, isrm.analysis.ci_fit_from);  // sigma_ci's trend stays
  expect_error("[analysis]\nmodulus_fit_from = 0.5\nmodulus_fit_to = 0.3\n",
               {"[analysis] modulus_fit_to", "0.3 is not above modulus_fit_from = 0.5"});
  expect_error("[analysis]\nmodulus_fit_to = 10\n", {"[analysis] modulus_fit_to", "(0, 1]"});
  expect_error("[analysis]\nmodulus_fit_from = 0\n", {"[analysis] modulus_fit_from", "(0, 1)"});
  expect_error("[analysis]\nmodulus_from = 0.2\n", {"modulus_from"});  // a misspelt key
}

TEST(Config, ARunOfAnEarlierBuildWithoutALaterKeyRanTheSameConfig) {
  Config now = Config::parse("[material]\ntensile_strength = 9e6\n", "rock.toml");
  read_job_config(now);
  const std::string resolved = now.resolved_toml();
  EXPECT_TRUE(ran_same_config("# a comment\n" + resolved, resolved));
  // The file of a build before [analysis]: the same once resolved here.
  const std::size_t at = resolved.find("[analysis]");
  ASSERT_NE(at, std::string::npos) << resolved;
  const std::size_t end = resolved.find("\n[", at + 1);
  std::string earlier = resolved;
  earlier.erase(at, end == std::string::npos ? std::string::npos : end + 1 - at);
  ASSERT_EQ(earlier.find("modulus_fit"), std::string::npos) << earlier;
  EXPECT_TRUE(ran_same_config(earlier, resolved));
  // Another value, a key this build does not know, nothing: another config.
  std::string other = earlier;
  other.replace(other.find("tensile_strength = 9000000"), 26, "tensile_strength = 8000000");
  EXPECT_FALSE(ran_same_config(other, resolved));
  EXPECT_FALSE(ran_same_config(earlier + "[retired]\nkey = 1\n", resolved));
  EXPECT_FALSE(ran_same_config("", resolved));
}

TEST(Config, ContradictoryKeysAreRefused) {
  expect_error("[specimen]\ngamma_int = 1.2\ncoordination = 10\n", {"gamma_int or coordination"});
  expect_error("[material]\ncohesion = 1e6\ncohesion_over_tensile = 10\n",
               {"cohesion or cohesion_over_tensile"});
  expect_error("[test]\nstrain_rate = 1e-3\nstrain_per_transit = 1e-6\n",
               {"[test] strain_per_transit", "strain_rate or strain_per_transit"});
  expect_error("[specimen]\ngamma_int = 1.2\ncoordination_of = \"interior\"\n",
               {"[specimen] coordination_of", "with gamma_int given there is none"});
  expect_error("[specimen]\ncoordination_of = \"surface\"\n", {"coordination_of", "interior"});
  EXPECT_EQ(parse("[specimen]\ncoordination = 14\ncoordination_of = \"interior\"\n")
                .job.bonding.coordination_of,
            CoordinationOf::kInterior);
  EXPECT_EQ(parse("").job.bonding.coordination_of, CoordinationOf::kAllParticles);
}

TEST(Config, ControlCharactersAreRefusedBeforeParsing) {
  expect_error("[material]\ndensity = 2640\x01\n", {"control character 0x01"});
}

TEST(Config, BadOverridesAreNamedAsSuch) {
  expect_error("", {"--set material.youngs", "unknown key"}, {"material.youngs=1"});
  expect_error("", {"--set material.young_eq", "must be > 0"}, {"material.young_eq=-1"});
  expect_error("", {"--set 'nodot=1'", "section.key=value"}, {"nodot=1"});
}

TEST(Config, FramesCloserThanTheRecordsAreRefused) {
  // 1e-7 for 1e-3 would have written a frame at every record (thousands of
  // 10 000-sphere files); at the record spacing or above it is taken.
  expect_error("[output]\nvtk_strain = 1e-7\n",
               {"test.toml", "vtk_strain = 1e-07 is below test.record_strain = 2e-06"});
  expect_error("[output]\nvtk_strain = 1e-5\n[test]\nrecord_strain = 2e-5\n",
               {"below test.record_strain = 2e-05"});
  EXPECT_DOUBLE_EQ(parse("[output]\nvtk_strain = 2e-6\n").output.vtk_strain, 2e-6);
  EXPECT_DOUBLE_EQ(parse("[output]\nvtk_strain = 0\n").output.vtk_strain, 0.0);
}

TEST(Config, SyntaxErrorGivesLineAndColumn) {
  expect_error("[material]\nyoung_eq = = 5\n", {"test.toml:2:"});
}

TEST(Config, ResolvedConfigHoldsEveryValueUsed) {
  Config c = Config::parse("[material]\nyoung_eq = 50e9\n", "test.toml");
  read_job_config(c);
  const std::string toml = c.resolved_toml();
  EXPECT_NE(toml.find("young_eq = 50000000000"), std::string::npos);
  EXPECT_NE(toml.find("damping = 0.4"), std::string::npos);  // defaults too
  // And it reads back to the same job.
  Config again = Config::parse(toml, "resolved.toml");
  const JobConfig j = read_job_config(again);
  again.reject_unknown();
  EXPECT_DOUBLE_EQ(j.job.material.young_eq, 50e9);
}

TEST(Config, APackingPathIsTakenFromTheConfigFilesFolder) {
  // A config and its packing kept together ran only from their folder
  // ("cannot open packing file 'p.txt'" anywhere else).
  const fs::path folder = fs::temp_directory_path() / "rockdem_paths";
  fs::remove_all(folder);
  fs::create_directories(folder);
  std::ofstream(folder / "p.txt") << "0 0 0 1e-3\n";
  const std::string source = (folder / "c.toml").string();
  const auto packing = [&](const std::string& text, const std::vector<std::string>& set = {}) {
    Config c = Config::parse(text, source, set);
    const std::string used = read_job_config(c).specimen.packing_file;
    EXPECT_NE(c.resolved_toml().find("packing = \"" + used + "\""), std::string::npos) << used;
    return used;
  };
  EXPECT_EQ(packing("[specimen]\npacking = \"p.txt\"\n"), (folder / "p.txt").string());
  EXPECT_EQ(packing("[specimen]\npacking = \"/abs/p.txt\"\n"), "/abs/p.txt");
  EXPECT_EQ(packing("", {"specimen.packing=p.txt"}), "p.txt");  // --set: the working directory's
  EXPECT_EQ(packing(""), "");                                   // generated
  // Found only from the working directory: read from there, as before.
  const std::string here = "rockdem_paths_only_here.txt";
  std::ofstream(here) << "0 0 0 1e-3\n";
  EXPECT_EQ(packing("[specimen]\npacking = \"" + here + "\"\n"), here);
  fs::remove(here);
  // Neither: the folder's path, which the error will name.
  EXPECT_EQ(packing("[specimen]\npacking = \"q.txt\"\n"), (folder / "q.txt").string());
}

// --- the command line ---

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rockdem_cli_" + name);
  fs::remove_all(p);
  return p.string();
}

// `rockdem ARGS`: its exit status, and what it wrote to stderr (and stdout).
int run_cli(const std::string& args, std::string* err = nullptr, std::string* out = nullptr) {
  const std::string log = temp_dir("stderr.txt"), printed = temp_dir("stdout.txt");
  const std::string cmd = std::string(ROCKDEM_BINARY) + " " + args + " >" +
                          (out ? printed : std::string("/dev/null")) + " 2>" + log;
  const int rc = std::system(cmd.c_str());
  const auto read = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  if (err) *err = read(log);
  if (out) *out = read(printed);
  return rc;
}

std::string write_config(const std::string& name, const std::string& text) {
  const std::string path = temp_dir(name);
  std::ofstream(path) << text;
  return path;
}

// An envelope's specimen (200 spheres, about a second a point), no figures.
const char* kTinyEnvelope =
    "[specimen]\ncount = 200\nwidth = 0.0136\nheight = 0.027\ngamma_int = 1.3\n"
    "[output]\nplots = false\n";

// No figures: drawing them is tested once (python/tests/test_outputs.py and
// the plot command's test below) and would add a second to every run here.
const char* kTinyTension =
    "[specimen]\ncount = 300\nwidth = 0.0155\nheight = 0.031\ngamma_int = 1.3\n"
    "[test]\ntype = \"tension\"\n[output]\nplots = false\n";

TEST(Cli, ARunIntoTheDirectoryOfOneThatStoppedBeforeItsFirstCheckpointSaysHowToStartItAgain) {
  // A run killed or failed (out of memory) before its first checkpoint
  // leaves its config.toml and packing.txt; a run into that directory was
  // told it "already holds results".
  const std::string cfg = write_config("set_up.toml", kTinyTension);
  const fs::path out = temp_dir("set_up_out");
  fs::create_directories(out);
  std::ofstream(out / "config.toml") << kRunConfigHeader << kTinyTension;  // as a run writes it
  ASSERT_EQ(run_cli("pack " + cfg + " --quiet --out " + (out / "packing.txt").string()), 0);
  std::string err;
  EXPECT_EQ(run_cli("run " + cfg + " --quiet --out " + out.string(), &err), 2 << 8);
  const std::string again =
      "rockdem run " + (out / "config.toml").string() + " --out " + out.string() + " --force";
  EXPECT_NE(err.find("holds a run that stopped before its first checkpoint (its config.toml and "
                     "packing.txt, no results): start it again with " +
                     again),
            std::string::npos)
      << err;
  // --resume of it gives the same command.
  EXPECT_EQ(run_cli("run --resume " + out.string(), &err), 2 << 8);
  EXPECT_NE(err.find("one stopped before its first checkpoint starts again: " + again),
            std::string::npos)
      << err;
  // And that command does.
  EXPECT_EQ(run_cli(again.substr(std::string("rockdem ").size()) + " --quiet", &err), 0) << err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(Cli, ResumeSaysWhatADirectoryWithoutACheckpointHolds) {
  // It said "cannot open checkpoint ..." for a finished run and "cannot
  // open config file ..." for the directory of run --tests.
  const std::string cfg = write_config("resume.toml", kTinyTension);
  const std::string base = temp_dir("resume_out");
  ASSERT_EQ(run_cli("run " + cfg + " --tests tension --out " + base), 0);
  const std::string finished = (fs::path(base) / "tension").string();
  const std::string interrupted = (fs::path(base) / "ucs").string();
  const std::string nothing = temp_dir("resume_nothing");
  fs::create_directories(nothing);
  const struct {
    std::string dir, says;
  } cases[] = {
      {finished, "the run there has finished"},
      {base, "none of them has a checkpoint: they have finished"},
      {nothing, "not the results directory of a run"},
      {temp_dir("resume_none"), "no such directory"},
  };
  for (const auto& c : cases) {
    std::string err;
    EXPECT_NE(run_cli("run --resume " + c.dir, &err), 0) << c.dir;
    EXPECT_NE(err.find(c.says), std::string::npos) << c.dir << ": " << err;
  }
  fs::create_directories(interrupted);
  std::ofstream(fs::path(interrupted) / "checkpoint.bin") << "x";
  std::string err;
  EXPECT_NE(run_cli("run --resume " + base, &err), 0);
  for (const std::string& says :
       {std::string("continue them with the same rockdem run --tests command"),
        "rockdem run --resume on " + interrupted})
    EXPECT_NE(err.find(says), std::string::npos) << err;
  // Not reported yet (no lab_report.json): it said "not the results
  // directory of a run".
  fs::remove(fs::path(base) / "lab_report.json");
  EXPECT_NE(run_cli("run --resume " + base, &err), 0);
  EXPECT_NE(err.find("continue them with the same rockdem run --tests command"), std::string::npos)
      << err;
  EXPECT_TRUE(fs::exists(fs::path(finished) / "summary.json"));  // nothing was touched
}

TEST(Cli, ANuOfCrackingSaysWhereTheCracksFell) {
  // A bond strength in MPa typed as Pa: every bond breaks before the fit
  // window, and nu was flagged as "cracking in the fit window" beside "0
  // cracks inside it".
  const std::string cfg = write_config("weak.toml", kTinyTension);
  std::string err, out;
  ASSERT_EQ(run_cli("run " + cfg + " --set test.type=ucs --set material.tensile_strength=9 --out " +
                        temp_dir("weak_out"),
                    &err, &out),
            0)
      << err;
  EXPECT_NE(err.find("below 10000 Pa"), std::string::npos) << err;  // warned
  EXPECT_NE(out.find("NOT ELASTIC: cracking before the fit window ("), std::string::npos) << out;
  EXPECT_EQ(out.find("cracking in the fit window"), std::string::npos) << out;
}

TEST(Cli, ACurveSampledTooCoarselyForItsPeakIsSaidNotMeasured) {
  // record_strain 5e-4 against a tension peak near 1.2e-4: it printed the
  // stress of the first record, after the failure, as the strength (2.49
  // against 10 MPa on 1 000 spheres) and "E 0.00 GPa, nu -0.000".
  const std::string cfg = write_config("coarse.toml", kTinyTension);
  const std::string out = temp_dir("coarse_out");
  std::string said, printed;
  ASSERT_EQ(run_cli("run " + cfg +
                        " --set test.record_strain=5e-4 --set test.max_strain=2e-3 "
                        "--out " +
                        out,
                    &said, &printed),
            0)
      << said;
  EXPECT_NE(said.find("test.record_strain = 0.0005 is too coarse"), std::string::npos) << said;
  EXPECT_NE(printed.find("E and nu not measured"), std::string::npos) << printed;
  EXPECT_EQ(printed.find("E 0.00 GPa"), std::string::npos) << printed;
  std::ifstream summary(fs::path(out) / "summary.json");
  const std::string json((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(json.find("is too coarse for this test"), std::string::npos);
  // The default sampling gives no such word.
  ASSERT_EQ(run_cli("run " + cfg + " --force --out " + out, &said), 0) << said;
  EXPECT_EQ(said.find("too coarse"), std::string::npos) << said;
  // Nor a test stopped (by its step limit) before its peak: that is "not a
  // peak", and neither E nor the gauge's is printed as 0.
  ASSERT_EQ(
      run_cli("run " + cfg + " --set test.max_steps=30 --force --out " + out, &said, &printed), 0)
      << said;
  EXPECT_EQ(said.find("too coarse"), std::string::npos) << said;
  EXPECT_NE(printed.find("not a peak"), std::string::npos) << printed;
  EXPECT_EQ(printed.find("E 0.00 GPa"), std::string::npos) << printed;
}

TEST(Cli, AnEnvelopePointWithoutAFitSaysSo) {
  // It printed "E 0.0 GPa, nu 0.000" for a point stopped before its curve
  // had a fit window.
  const std::string cfg = write_config("nofit.toml", kTinyTension);
  const std::string out = temp_dir("nofit_out");
  std::string said, printed;
  ASSERT_EQ(
      run_cli("envelope " + cfg + " --set test.max_steps=20 --confining 0,5 --quiet --out " + out,
              &said, &printed),
      0)
      << said;
  EXPECT_NE(printed.find("(not a peak: still rising, a lower bound), E and nu not measured"),
            std::string::npos)
      << printed;
  EXPECT_EQ(printed.find("E 0.0 GPa"), std::string::npos) << printed;
}

TEST(Cli, ARunWithCracksInsideItsFitWindowGivesEAndNuBeforeTheFirst) {
  const std::string cfg = write_config("window.toml", kTinyTension);
  const std::string out = temp_dir("window_out");
  std::string said, printed;
  ASSERT_EQ(run_cli("run " + cfg + " --set test.type=ucs --out " + out, &said, &printed), 0)
      << said;
  // "  E 38.15 GPa, nu 0.148 before the first crack (fit 10-23 % of the peak; ..."
  const std::string words = " before the first crack (fit 10-";
  const std::size_t at = printed.find(words);
  ASSERT_NE(at, std::string::npos) << printed;  // the first crack comes inside 10-50 %
  const std::size_t line = printed.rfind('\n', at) + 1;
  const std::string values = printed.substr(line, at - line);  // "  E 38.15 GPa, nu 0.148"
  const int to = std::stoi(printed.substr(at + words.size()));
  EXPECT_GT(to, 15);
  EXPECT_LT(to, 50);
  // That window given: no crack inside it, the same E and nu, and no such line.
  ASSERT_EQ(run_cli(fmt::format("run {} --set test.type=ucs --set analysis.modulus_fit_to={} "
                                "--force --out {}",
                                cfg, to / 100.0, out),
                    &said, &printed),
            0)
      << said;
  EXPECT_NE(
      printed.find(fmt::format("{} (fit 10-{} % of the peak; 0 cracks inside it", values, to)),
      std::string::npos)
      << values << "\n"
      << printed;
  EXPECT_EQ(printed.find("before the first crack"), std::string::npos) << printed;
}

TEST(Cli, BadConfigIsRefusedAndNothingRuns) {
  const std::string cfg = write_config("bad.toml", "[material]\nyoung_eq = -1\n");
  const std::string out = temp_dir("bad_out");
  std::string err;
  EXPECT_NE(run_cli("run " + cfg + " --out " + out, &err), 0);
  EXPECT_NE(err.find("young_eq"), std::string::npos) << err;
  EXPECT_NE(err.find(cfg), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, EveryRefusedInputExitsWithTwoAndHelpWithZero) {
  // CLI11's own codes (105 a missing file, 106 no command, 109 an unknown
  // option) and plot's 1 each meant what 2 means everywhere else.
  const std::string cfg = write_config("exit.toml", kTinyTension);
  const std::string empty = temp_dir("exit_not_a_run");
  fs::create_directories(empty);
  const std::string broken = temp_dir("exit_broken_envelope");  // the figure fails: Python's 1
  fs::create_directories(broken);
  std::ofstream(fs::path(broken) / "envelope.csv")
      << "confining_stress,peak_axial_stress,dir\n0,2e8,sigma3_0MPa\n";
  std::ofstream(fs::path(broken) / "fit.json") << "not json";
  const struct {
    std::string args, says;
  } refused[] = {
      {"run no_such_config.toml", "no_such_config.toml"},
      {"run " + cfg + " --bogus", "--bogus"},
      {"run " + cfg + " --threads -3", "--threads"},
      {"frob", "unknown command 'frob' (the commands: run, pack,"},
      {"", "A subcommand is required"},
      {"run " + cfg + " --set material.young_eq=-1 --out " + temp_dir("exit_out"), "young_eq"},
      {"plot " + empty, "not a rockdem results directory"},
      {"plot " + broken, "JSONDecodeError"},
  };
  for (const auto& c : refused) {
    std::string err;
    EXPECT_EQ(run_cli(c.args, &err), 2 << 8) << c.args << ": " << err;
    EXPECT_NE(err.find(c.says), std::string::npos) << c.args << ": " << err;
  }
  for (const char* asked : {"--help", "run --help", "--version"})
    EXPECT_EQ(run_cli(asked), 0) << asked;
}

TEST(Cli, ABadListOfValuesNamesTheOptionAndTheItem) {
  const std::string cfg = write_config("lists.toml", kTinyTension);
  const std::string out = temp_dir("lists_out");
  const std::pair<std::string, std::string> cases[] = {
      {"study resolution " + cfg + " --counts 300,-5",
       "--counts '300,-5': '-5' is not a whole number >= 0"},
      {"study resolution " + cfg + " --counts 0", "--counts '0': 0 is not a positive number"},
      {"study size " + cfg + " --widths 0.02,2cm", "--widths '0.02,2cm': '2cm' is not a number"},
      {"envelope " + cfg + " --confining 1,,2", "--confining '1,,2': '' is not a number"},
      {"bench --threads 1,0", "--threads '1,0': 0 is not a positive number"}};
  for (const auto& [args, message] : cases) {
    std::string err;
    EXPECT_NE(run_cli(args + (args.rfind("bench", 0) == 0 ? "" : " --out " + out), &err), 0)
        << args;
    EXPECT_NE(err.find(message), std::string::npos) << args << ": " << err;
  }
  EXPECT_FALSE(fs::exists(out));
}

// A study run again into its directory with another seed keeps the runs the
// first call left there (and skips a directory that only looks like one);
// a finished run of another config there is neither replaced nor tabulated.
TEST(Cli, AStudyRunAgainAddsToWhatItHasAndReplacesNoOtherConfigsRun) {
  const std::string cfg = write_config("study.toml", kTinyTension);
  const fs::path out = temp_dir("study_out");
  const std::string study = "study resolution " + cfg + " --counts 300 --tests tension --quiet";
  ASSERT_EQ(run_cli(study + " --seeds 1 --out " + out.string()), 0);
  fs::create_directories(out / "n0-seed1-tension");  // a count no study has
  fs::create_directories(out / "n300-seed99999999999999999999999-tension");
  std::string err;
  ASSERT_EQ(run_cli(study + " --seeds 2 --out " + out.string(), &err), 0) << err;
  std::ifstream csv(out / "resolution.csv");
  std::string header, line;
  std::getline(csv, header);
  std::vector<std::string> seeds;
  while (std::getline(csv, line)) seeds.push_back(line.substr(0, line.find(",tension")));
  EXPECT_EQ(seeds, (std::vector<std::string>{"300,1", "300,2"}));

  const fs::path result = out / "n300-seed1-tension" / "result.txt";
  std::ifstream before_in(result);
  const std::string before{std::istreambuf_iterator<char>(before_in), {}};
  EXPECT_NE(
      run_cli(study + " --seeds 1 --set material.tensile_strength=5e6 --out " + out.string(), &err),
      0);
  EXPECT_NE(err.find("n300-seed1-tension holds a finished run of another configuration"),
            std::string::npos)
      << err;
  std::ifstream after_in(result);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(after_in), {}), before);
}

// The command of a study of one run (300 spheres, seed 1, tension) of the
// tiny config into a fresh directory `name`_out, and that directory.
struct OneRunStudy {
  std::string command;
  fs::path out;
};
OneRunStudy one_run_study(const std::string& name) {
  const std::string cfg = write_config(name + ".toml", kTinyTension);
  const fs::path out = temp_dir(name + "_out");
  return {"study resolution " + cfg + " --counts 300 --seeds 1 --tests tension --quiet --out " +
              out.string(),
          out};
}

// A finished run is reused only by the build that made it (the made-by line
// of its config.toml, io/build_identity.hpp): the same config gives other
// numbers once the law or the analysis changes, and a study or validate
// that reused an older build's run reported it as this one's.
TEST(Cli, AStudyReusesNoRunOfAnotherBuildOfRockdem) {
  EXPECT_EQ(made_by(made_by_line()), build_identity());
  EXPECT_EQ(made_by("# resolved configuration of this run\n[specimen]\ncount = 300\n"), "");
  const auto [study, out] = one_run_study("study_build");
  ASSERT_EQ(run_cli(study), 0);
  const fs::path ran = out / "n300-seed1-tension" / "config.toml";
  const fs::path result = out / "n300-seed1-tension" / "result.txt";
  const std::string text = read_text_if_any(ran.string()),
                    numbers = read_text_if_any(result.string());
  const std::size_t line = text.find(made_by_line());
  ASSERT_NE(line, std::string::npos) << text;
  std::string err, printed;
  for (const std::string& by :
       {std::string("# made by rockdem 0.0.9, sources 000000000000\n"), std::string()}) {
    std::ofstream(ran) << std::string(text).replace(line, made_by_line().size(), by);
    EXPECT_NE(run_cli(study, &err), 0);
    const std::string named =
        by.empty() ? "one that did not record its sources" : "rockdem 0.0.9, sources 000000000000";
    EXPECT_NE(
        err.find("n300-seed1-tension holds a finished run made by another build of rockdem (" +
                 named + ", this is rockdem " + build_identity()),
        std::string::npos)
        << err;
    EXPECT_EQ(read_text_if_any(result.string()), numbers);  // kept
  }
  std::ofstream(ran) << text;
  ASSERT_EQ(run_cli(study, &err, &printed), 0) << err;
  EXPECT_NE(printed.find("(1 run, 1 reused)"), std::string::npos) << printed;
}

// An envelope of another build is not continued either: refused with why,
// and --force replaces it.
TEST(Cli, AnEnvelopeOfAnotherBuildIsRefusedByName) {
  const std::string cfg = write_config("envelope_build.toml", kTinyTension);
  const fs::path out = temp_dir("envelope_build_out");
  const std::string envelope = "envelope " + cfg + " --confining 0 --quiet --out " + out.string();
  ASSERT_EQ(run_cli(envelope), 0);
  const fs::path config = out / "config.toml";
  std::string text = read_text_if_any(config.string());
  const std::size_t line = text.find(made_by_line());
  ASSERT_NE(line, std::string::npos) << text;
  std::ofstream(config) << text.replace(line, made_by_line().size(),
                                        "# made by rockdem 0.0.9, sources 000000000000\n");
  std::string err;
  EXPECT_EQ(WEXITSTATUS(run_cli(envelope, &err)), 2);  // refused
  EXPECT_NE(err.find("holds results made by another build of rockdem (rockdem 0.0.9, sources "
                     "000000000000, this is rockdem " +
                     build_identity()),
            std::string::npos)
      << err;
  ASSERT_EQ(run_cli(envelope + " --force", &err), 0) << err;
  EXPECT_NE(read_text_if_any(config.string()).find(made_by_line()), std::string::npos);
}

TEST(Cli, ForceRunsAStudyAgainAsFreshDoes) {
  // run and envelope replace their results with --force, studies and the
  // validation with --fresh: `study ... --force` was refused as "not
  // expected".
  const std::string study = one_run_study("study_force").command;
  ASSERT_EQ(run_cli(study), 0);
  std::string err, out;
  ASSERT_EQ(run_cli(study, &err, &out), 0) << err;
  EXPECT_NE(out.find("(1 run, 1 reused)"), std::string::npos) << out;
  for (const char* again : {" --force", " --fresh"}) {
    ASSERT_EQ(run_cli(study + again, &err, &out), 0) << again << ": " << err;
    EXPECT_NE(out.find("(1 run, 0 reused)"), std::string::npos) << again << ": " << out;
  }
}

TEST(Cli, AStudyReusesTheRunsOfAnEarlierBuildWhoseConfigLacksALaterKey) {
  const auto [study, out] = one_run_study("study_upgrade");
  ASSERT_EQ(run_cli(study), 0);
  // config.toml as a build before [analysis] wrote it.
  const fs::path ran = out / "n300-seed1-tension" / "config.toml";
  std::ifstream in(ran);
  std::string text{std::istreambuf_iterator<char>(in), {}}, kept;
  in.close();
  std::istringstream lines(text);
  bool analysis = false;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] == '[') analysis = line == "[analysis]";
    if (!analysis) kept += line + "\n";
  }
  ASSERT_NE(kept, text);
  std::ofstream(ran) << kept;
  std::string err, printed;
  ASSERT_EQ(run_cli(study, &err, &printed), 0) << err;  // it said "another configuration"
  EXPECT_NE(printed.find("(1 run, 1 reused"), std::string::npos) << printed;
}

TEST(Cli, AStudysRunStoppedBeforeItsPeakIsCalledALowerBoundAndStaysOneWhenReused) {
  const std::string cfg = write_config("study_peak.toml", kTinyTension);
  const fs::path out = temp_dir("study_peak_out");
  const std::string study = "study resolution " + cfg +
                            " --counts 300 --seeds 1 --tests tension --quiet --out " + out.string();
  for (const char* steps : {"30", "30", ""}) {  // stopped, reused, a new run to its peak
    std::string err, printed;
    const std::string limit =
        *steps ? std::string(" --set test.max_steps=") + steps : " --fresh";  // another config
    ASSERT_EQ(run_cli(study + limit, &err, &printed), 0) << err;
    std::ifstream csv(out / "resolution.csv");
    std::string header, row;
    std::getline(csv, header);
    std::getline(csv, row);
    EXPECT_EQ(header.substr(header.rfind(',')), ",peak_passed");
    EXPECT_EQ(row.substr(row.rfind(',')), *steps ? ",0" : ",1") << row;
    EXPECT_EQ(printed.find("(not a peak: still rising, a lower bound)") != std::string::npos,
              *steps != '\0')
        << printed;
  }
}

TEST(Config, AnUnknownSectionFromSetNamesTheSetArgument) {
  Config c = Config::parse("[material]\ndensity = 2000.0\n", "rock.toml", {"foo.bar=1"});
  read_material_config(c);
  try {
    c.reject_unknown();
    ADD_FAILURE() << "an unknown section passed";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--set foo.bar"), std::string::npos) << m;
    EXPECT_EQ(m.find("rock.toml"), std::string::npos) << m;  // the file is not to blame
  }
}

TEST(Cli, ThreadCountsOutsideTheDocumentedRangeAreRefused) {
  // The same range as engine.threads, [0, 1024], for every command that runs.
  const std::string cfg = write_config("threads.toml", kTinyTension);
  for (const char* command : {"run", "envelope", "calibrate", "pack"})
    for (const char* n : {"-3", "5000"}) {
      const std::string out = temp_dir(std::string("threads_out_") + command + n);
      std::string err;
      EXPECT_NE(
          run_cli(std::string(command) + " " + cfg + " --threads " + n + " --out " + out, &err), 0)
          << command << " --threads " << n;
      EXPECT_NE(err.find("--threads"), std::string::npos) << command << ": " << err;
      EXPECT_FALSE(fs::exists(out)) << command;
    }
}

TEST(Cli, ConcurrentCountsOutsideTheDocumentedRangeAreRefused) {
  // --concurrent of envelope and validate: [0, 1024], 0 the default (one per
  // thread). validate --report-only starts no run even if the check is lost.
  const std::string cfg = write_config("concurrent.toml", kTinyTension);
  for (const bool envelope : {true, false})
    for (const char* n : {"-2", "5000"}) {
      const std::string out = temp_dir(std::string("concurrent_out_") + n);
      const std::string command =
          envelope ? "envelope " + cfg + " --confining 0,5 --out " + out
                   : "validate --report-only --out " + out + " --report " + out + ".md";
      std::string err;
      EXPECT_NE(run_cli(command + " --concurrent " + n, &err), 0)
          << command << " --concurrent " << n;
      EXPECT_NE(err.find("--concurrent"), std::string::npos) << command << ": " << err;
      EXPECT_FALSE(fs::exists(out)) << command;
    }
}

// `command --out DIR` fails, says `says` and leaves no DIR behind.
void expect_refused(const std::string& command, const std::string& says, const char* dir) {
  const std::string out = temp_dir(dir);
  std::string err;
  EXPECT_NE(run_cli(command + " --out " + out, &err), 0) << command;
  EXPECT_NE(err.find(says), std::string::npos) << command << ": " << err;
  EXPECT_FALSE(fs::exists(out)) << command;
}

TEST(Cli, AConfiningStressThatWouldCrushTheSpecimenIsRefusedAsAUnitsSlip) {
  // 5e6 given to --confining (which is in MPa) is 5 TPa: far above E_eq, it
  // used to start an envelope that no specimen survives. The config key (in
  // Pa) and calibrate's targets are held to the same bound.
  const std::string cfg = write_config("crush.toml", kTinyTension);
  const std::string targets = write_config(
      "crush_targets.toml", "[calibrate]\nbase = \"" + fs::path(cfg).filename().string() +
                                "\"\nhoek_brown_m = 20\nconfining = [10e6, 5e12]\n");
  const struct {
    std::string command, says;
  } cases[] = {
      {"run " + cfg + " --set test.type=triaxial --set test.confining_stress=5e12",
       "is not below material.young_eq"},
      {"envelope " + cfg + " --confining 0,5e6", "--confining is in MPa"},
      {"calibrate " + targets, "not below the target young_modulus"},
  };
  for (const auto& c : cases) expect_refused(c.command, c.says, "crush_out");
}

TEST(Cli, ATriaxialTestOnACylinderIsRefusedBeforeItsPackingIsMade) {
  // Only the test refused it, once the packing had been made (13 s at
  // 10 000 spheres); an envelope then ran its uniaxial point and failed all
  // the others, run --tests its other tests, and a calibration with an
  // envelope target would have failed at its envelope step, after the search.
  const std::string cache = temp_dir("cyl_cache");
  ASSERT_EQ(setenv("ROCKDEM_CACHE", cache.c_str(), 1), 0);
  const std::string cyl = write_config(
      "cyl.toml", "[specimen]\nshape = \"cylinder\"\ncount = 200000\n[output]\nplots = false\n");
  const std::string targets = write_config(
      "cyl_targets.toml", "[calibrate]\nbase = \"" + fs::path(cyl).filename().string() +
                              "\"\nhoek_brown_m = 20\nconfining = [10e6]\n");
  expect_refused("run " + cyl + " --set test.type=triaxial",
                 "--set test.type: the triaxial test needs a prism specimen", "cyl_out");
  expect_refused("envelope " + cyl + " --confining 0,5",
                 "its points above 0 MPa are triaxial tests, and the triaxial test needs a prism",
                 "cyl_out");
  // run --tests ran its tension and UCS tests first.
  expect_refused("run " + cyl + " --tests tension,ucs,triaxial",
                 "--tests triaxial: --set test.type: the triaxial test needs a prism", "cyl_out");
  expect_refused("calibrate " + targets, "the envelope target's points are triaxial tests",
                 "cyl_out");
  EXPECT_FALSE(fs::exists(cache));  // no packing was made
  // A packing file's shape is known once it is read: refused then, before
  // any point runs, and the results directory it made goes.
  const std::string small = write_config(
      "cyl_small.toml",
      "[specimen]\nshape = \"cylinder\"\ncount = 300\nwidth = 0.0155\nheight = 0.031\n");
  const std::string packing = temp_dir("cyl_packing.txt");
  ASSERT_EQ(run_cli("pack " + small + " --quiet --out " + packing), 0);
  const std::string from_file =
      write_config("cyl_file.toml", "[specimen]\npacking = \"" + packing + "\"\ngamma_int = 1.3\n");
  expect_refused("envelope " + from_file + " --confining 0,5",
                 "its points above 0 MPa are triaxial tests", "cyl_out");
  ASSERT_EQ(unsetenv("ROCKDEM_CACHE"), 0);
}

TEST(Cli, CalibrationTargetsInGPaOrMPaAreRefusedByName) {
  // young_modulus = 40 (GPa meant) ran a search for a rock of E = 40 Pa
  // (its first guess E_eq 0.0 GPa); tensile_strength = 4.5 one whose bonds
  // hold 3.6 Pa.
  const std::string cfg = write_config("si.toml", kTinyTension);
  const std::string base = "[calibrate]\nbase = \"" + fs::path(cfg).filename().string() + "\"\n";
  const struct {
    std::string key, says;
  } cases[] = {
      {"young_modulus = 40", "young_modulus = 40 Pa is below 1e+06 Pa"},
      {"tensile_strength = 4.5", "(4.5 MPa is 4.5e+06)"},
      {"compressive_strength = 45", "[calibrate] compressive_strength"},
      // Swapped: refused once the first guess was printed, without the values.
      {"tensile_strength = 45e6\ncompressive_strength = 4.5e6",
       "compressive_strength = 4.5e+06 Pa is not above tensile_strength = 4.5e+07 Pa"},
  };
  for (const auto& c : cases)
    expect_refused("calibrate " + write_config("si_targets.toml", base + c.key + "\n"), c.says,
                   "si_out");
}

TEST(Cli, ACalibrationOnAPackingFileOfFewSpheresWarnsOfTheResolution) {
  // Only a generated specimen's count was held to the resolution found
  // converged: 300 spheres read from a file were calibrated without a word.
  const std::string made = write_config("cal_file_made.toml", kTinyTension);  // count = 300
  const std::string packing = temp_dir("cal_file_packing.txt");
  ASSERT_EQ(run_cli("pack " + made + " --quiet --force --out " + packing), 0);
  const std::string base = write_config(
      "cal_file_base.toml", "[specimen]\npacking = \"" + packing + "\"\n[output]\nplots = false\n");
  const std::string targets =
      write_config("cal_file_targets.toml",
                   "[calibrate]\nbase = \"" + fs::path(base).filename().string() +
                       "\"\nyoung_modulus = 40e9\npoisson_ratio = 0.2\ntensile_strength = 4.5e6\n"
                       "compressive_strength = 45e6\nmax_simulations = 2\n");
  std::string err, printed;
  const std::string out = temp_dir("cal_file_out");
  EXPECT_EQ(run_cli("calibrate " + targets + " --out " + out, &err, &printed), 4 << 8) << err;
  EXPECT_NE(printed.find("warning: calibrated on 300 spheres: below 10000 spheres"),
            std::string::npos)
      << printed << err;
  // The report names the specimen by its spheres too.
  EXPECT_NE(read_text_if_any((fs::path(out) / "calibration.json").string())
                .find("the 300 spheres of " + packing),
            std::string::npos);
}

// A calibration run again reuses its finished simulations, but not those
// another build made: it runs them again, and now says so (it did so
// silently, and a rerun took as long as the first for no reason given).
TEST(Cli, ACalibrationSaysItRunsAgainTheSimulationsOfAnotherBuild) {
  const std::string base = write_config(
      "cal_build_base.toml",
      "[specimen]\ncount = 300\nwidth = 0.0155\nheight = 0.031\n[output]\nplots = false\n");
  const std::string targets =
      write_config("cal_build_targets.toml",
                   "[calibrate]\nbase = \"" + fs::path(base).filename().string() +
                       "\"\nyoung_modulus = 40e9\npoisson_ratio = 0.2\ntensile_strength = 4.5e6\n"
                       "compressive_strength = 45e6\nmax_simulations = 2\n");
  const std::string out = temp_dir("cal_build_out");
  const std::string args = "calibrate " + targets + " --out " + out;
  std::string err, printed;
  ASSERT_EQ(run_cli(args, &err, &printed), 4 << 8) << err;  // 2 simulations: not converged
  EXPECT_NE(printed.find("(2 run, 0 reused)"), std::string::npos) << printed;
  ASSERT_EQ(run_cli(args, &err, &printed), 4 << 8) << err;
  EXPECT_NE(printed.find("(0 run, 2 reused)"), std::string::npos) << printed;
  EXPECT_EQ(err.find("another build"), std::string::npos) << err;
  // One simulation's config as another build writes it.
  std::size_t changed = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    const fs::path config = entry.path() / "config.toml";
    std::string text = read_text_if_any(config.string());
    const std::size_t line = text.find(made_by_line());
    if (changed > 0 || !fs::exists(entry.path() / "result.txt") || line == std::string::npos)
      continue;
    std::ofstream(config) << text.replace(line, made_by_line().size(),
                                          "# made by rockdem 0.0.9, sources 000000000000\n");
    ++changed;
  }
  ASSERT_EQ(changed, 1u);
  ASSERT_EQ(run_cli(args, &err, &printed), 4 << 8) << err;
  EXPECT_NE(printed.find("(1 run, 1 reused)"), std::string::npos) << printed;
  EXPECT_NE(err.find(" holds simulations of this search made by another build of rockdem "
                     "(rockdem 0.0.9, sources 000000000000, this is rockdem " +
                     build_identity() + "): they are run again"),
            std::string::npos)
      << err;
}

TEST(Cli, SetChangesACalibrationTargetAndNamesABadOne) {
  // --set calibrate.poisson_ratio=0.7 went to the base config, where it was
  // silently ignored: the search ran for the file's targets.
  const std::string cfg = write_config("set_targets_base.toml", kTinyTension);
  const std::string targets = write_config(
      "set_targets.toml", "[calibrate]\nbase = \"" + fs::path(cfg).filename().string() + "\"\n");
  const struct {
    std::string set, says;
  } cases[] = {
      {"calibrate.poisson_ratio=0.7", "--set calibrate.poisson_ratio = 0.7: must be in (0, 0.5)"},
      {"calibrate.young_modulus=40", "young_modulus = 40 Pa is below 1e+06 Pa"},
      {"calibrate.poisson=0.2", "--set calibrate.poisson: unknown key"},
      {"specimen.count=-5", "--set specimen.count = -5"},  // the base config's, as before
      // Found before the specimen is made, not by the first simulation.
      {"specimen.cuont=300", "--set specimen.cuont: unknown key"},
  };
  for (const auto& c : cases)
    expect_refused("calibrate " + targets + " --set " + c.set, c.says, "set_targets_out");
}

TEST(Cli, ListsWithARepeatedOrUnknownItemAreRefusedBeforeAnythingRuns) {
  // A repeated count, seed, width or test ran the same run twice, the second
  // removing the first's directory ("--force: removed 6 files ... of the
  // earlier run"); an unknown test in run --tests failed only once the tests
  // before it had run; an empty study --tests made a study of no runs.
  const std::string cfg = write_config("lists.toml", kTinyTension);
  const std::string targets = write_config(
      "lists_targets.toml", "[calibrate]\nbase = \"" + fs::path(cfg).filename().string() +
                                "\"\nhoek_brown_m = 20\nconfining = [10e6, 10e6]\n");
  const std::string study = "study resolution " + cfg + " --counts ";
  const struct {
    std::string command, says;
  } cases[] = {
      {study + "300,300 --seeds 1", "--counts '300,300': 300 is given twice"},
      {study + "300 --seeds 2,1,2", "--seeds '2,1,2': seed 2 is given twice"},
      {study + "300 --seeds 1 --tests ucs,tension,ucs", "ucs is given twice"},
      {study + "300 --seeds 1 --tests ''", "give at least one of tension"},
      {study + "2.5 --seeds 1", "'2.5' is not a whole number"},
      {"study size " + cfg + " --widths 0.0155,0.0155000001 --seeds 1", "w15.5mm is given twice"},
      {"run " + cfg + " --tests tension,ucss", "'ucss' is not tension, ucs or triaxial"},
      {"run " + cfg + " --tests tension,tension", "tension is given twice"},
      {"calibrate " + targets, "1e+07 Pa is given twice"},
  };
  for (const auto& c : cases) expect_refused(c.command, c.says, "lists_out");
  std::string err;  // bench writes no directory
  EXPECT_NE(run_cli("bench --steps 1 --repeat 1 --threads 1,2,1", &err), 0);
  EXPECT_NE(err.find("--threads '1,2,1': 1 is given twice"), std::string::npos) << err;
}

TEST(Cli, AFileThatCannotBeWrittenIsRefusedWithTheSystemsReason) {
  // "cannot create the lock file '.../.rockdem.lock'" for a results
  // directory that could not be made, and no reason for any of them.
  const std::string cfg = write_config("unwritable.toml", kTinyTension);
  const std::string file = temp_dir("a_file");
  std::ofstream(file) << "x";
  const struct {
    std::string args, says;
  } cases[] = {
      {"run " + cfg + " --out " + file + "/sub",
       "cannot create the results directory '" + file + "/sub': Not a directory"},
      {"run " + cfg + " --set specimen.packing=" + temp_dir("missing.txt"),
       "cannot open packing file '" + temp_dir("missing.txt") + "': No such file or directory"},
  };
  for (const auto& c : cases) {
    std::string err;
    EXPECT_EQ(run_cli(c.args, &err), 2 << 8) << c.args;
    EXPECT_NE(err.find(c.says), std::string::npos) << c.args << ": " << err;
  }
}

TEST(Cli, ASpecimenLargerThanTheProcessMayTakeIsRefusedBeforeItIsMade) {
  // Under ulimit -v the machine's memory was the measure: a 400 000-sphere
  // packing was made (minutes), then bonding it ran out of address space in
  // a parallel loop, and std::bad_alloc there aborted the process.
  const std::string cfg = write_config("oom.toml", kTinyTension);
  const std::string log = temp_dir("oom.log");
  const std::string cmd = "ulimit -v 300000 && " + std::string(ROCKDEM_BINARY) + " run " + cfg +
                          " --set specimen.count=400000 --quiet --out " + temp_dir("oom_out") +
                          " >/dev/null 2>" + log;
  const auto started = std::chrono::steady_clock::now();
  EXPECT_EQ(std::system(cmd.c_str()), 2 << 8);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(10));  // no packing
  const std::string err = read_text_if_any(log);
  EXPECT_NE(err.find("400000 spheres need about 1.2 GB (some 3000 bytes each) and this process "
                     "may use (ulimit -v) 0.3 GB of memory"),
            std::string::npos)
      << err;
}

TEST(Cli, ARunUnderAnAddressSpaceLimitWritesItsReportAndReturns) {
  // NumPy's OpenBLAS reserved buffers for a thread per core: under ulimit -v
  // NumPy's import failed in the report script, which then hung, and the
  // finished run never returned.
  const std::string cfg = write_config("vm_report.toml", kTinyTension);
  const std::string out = temp_dir("vm_report_out"), log = temp_dir("vm_report.log");
  const std::string cmd = "ulimit -v 150000 && timeout 120 " + std::string(ROCKDEM_BINARY) +
                          " run " + cfg + " --quiet --out " + out + " >/dev/null 2>" + log;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_text_if_any(log);
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.html"));
  EXPECT_EQ(read_text_if_any(log).find("were not made"), std::string::npos)
      << read_text_if_any(log);
}

TEST(Cli, ARunWithFiguresUnderAnAddressSpaceLimitReturnsWithItsReport) {
  // NumPy's BLAS maps 128 MB at its first call (matplotlib's transforms
  // make one) and, where ulimit -v leaves no room, tries again for ever:
  // the figure script hung, and the finished run never returned.
  const std::string cfg =
      write_config("vm_figures.toml",
                   "[specimen]\ncount = 300\nwidth = 0.0155\nheight = 0.031\ngamma_int = 1.3\n"
                   "[test]\ntype = \"tension\"\n");  // plots by default
  const std::string out = temp_dir("vm_figures_out"), log = temp_dir("vm_figures.log");
  // (150 MB: too little for the figures with OpenBLAS, 128 MB more, or with the
  // reference BLAS, whose NumPy takes 50 MB; with 200 MB the reference BLAS draws them.)
  const std::string cmd = "ulimit -v 150000 && timeout 120 " + std::string(ROCKDEM_BINARY) +
                          " run " + cfg + " --quiet --out " + out + " >/dev/null 2>" + log;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_text_if_any(log);
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.html"));
  const std::string err = read_text_if_any(log);
  EXPECT_TRUE(err.find("not all the figures were drawn: ulimit -v leaves this process") !=
                  std::string::npos ||
              err.find("not all the figures were drawn: NumPy could not be loaded") !=
                  std::string::npos)
      << err;
  EXPECT_NE(err.find("report.html is written with those that were"), std::string::npos) << err;
  // rockdem plot says the same, and fails: the figures were asked for.
  EXPECT_EQ(std::system(("ulimit -v 150000 && timeout 120 " + std::string(ROCKDEM_BINARY) +
                         " plot " + out + " >" + log + " 2>&1")
                            .c_str()),
            2 << 8);
  const std::string said = read_text_if_any(log);
  EXPECT_NE(said.find("report.html, without the figures that were not drawn"), std::string::npos)
      << said;
}

// Resident anonymous memory of process pid, in bytes (/proc/PID/status).
double resident_anonymous_bytes(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("RssAnon:", 0) == 0) return 1024.0 * std::stod(line.substr(8));
  return -1.0;
}

TEST(Cli, TheFiguresStartWithTheFreedMemoryOfTheRunHandedBack) {
  // glibc keeps freed pages for the next allocation. In a memory cgroup
  // they were not there for the figures' Python (about 100 MB), and the
  // kernel ended rockdem: an envelope under mpirun was lost. A heap with
  // holes: 40 MB of 1 KB blocks, every 64th kept.
  std::vector<char*> blocks(40000, nullptr);
  for (char*& b : blocks) {
    b = static_cast<char*>(std::malloc(1024));
    std::fill(b, b + 1024, 'x');
  }
  for (std::size_t k = 0; k < blocks.size(); ++k)
    if (k % 64 != 0) std::free(std::exchange(blocks[k], nullptr));
  const std::string dir = temp_dir("trim_out"), seen = (fs::path(dir) / "seen").string();
  fs::create_directories(dir);
  // The script reads this process's memory: its parent is the shell of std::system.
  const std::string script = (fs::path(dir) / "script.py").string();
  std::ofstream(script) << "import os, sys\n"
                           "sh = os.getppid()\n"
                           "us = [l.split()[1] for l in open(f'/proc/{sh}/status') if "
                           "l.startswith('PPid')][0]\n"
                           "anon = [l.split()[1] for l in open(f'/proc/{us}/status') if "
                           "l.startswith('RssAnon')][0]\n"
                           "open(sys.argv[-1] + '/seen', 'w').write(anon)\n";
  const double before = resident_anonymous_bytes("self");
  setenv("ROCKDEM_PLOT_SCRIPT", script.c_str(), 1);
  const int rc = app::plot_results(dir, true);
  unsetenv("ROCKDEM_PLOT_SCRIPT");
  for (char* b : blocks) std::free(b);
  ASSERT_EQ(rc, 0);
  const double at_the_script = 1024.0 * std::stod(read_text_if_any(seen));
  EXPECT_LT(at_the_script, before - 30e6) << before / 1e6 << " MB before";
}

TEST(Cli, InACgroupWithoutRoomForTheFiguresTheReportIsWrittenWithoutThem) {
  // The figures' Python, started in a memory cgroup without room for it,
  // thrashed on the code pages of every process there for minutes (an
  // envelope under mpirun never ended), or made the kernel end one.
  const std::string cfg = write_config("cgroup_figures.toml",
                                       "[specimen]\ncount = 300\nwidth = 0.0155\nheight = "
                                       "0.031\ngamma_int = 1.3\n[test]\ntype = \"tension\"\n"
                                       "[output]\nplots = false\n");
  const std::string out = temp_dir("cgroup_figures_out");
  ASSERT_EQ(std::system((std::string(ROCKDEM_BINARY) + " run " + cfg + " --quiet --out " + out +
                         " >/dev/null 2>&1")
                            .c_str()),
            0);
  testing::internal::CaptureStderr();
  const int rc = app::plot_results(out, true, 50e6);
  const std::string said = testing::internal::GetCapturedStderr();
  EXPECT_EQ(rc, app::kFiguresNotAllDrawn);
  EXPECT_NE(said.find("not all the figures were drawn: this job's memory cgroup has 50 MB left and "
                      "the figures need about 80 MB"),
            std::string::npos)
      << said;
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.html"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "stress_strain.png"));
  // With the room, or no limit, they are drawn.
  EXPECT_EQ(app::plot_results(out, true, 500e6), 0);
  EXPECT_TRUE(fs::exists(fs::path(out) / "stress_strain.png"));
}

TEST(CliDeathTest, AnExceptionLeavingAParallelLoopEndsAsAFailedCommandThatSaysWhy) {
  // std::bad_alloc in a loop over the particles (memory beyond the
  // estimate) reached std::terminate: "terminate called after throwing an
  // instance of 'std::bad_alloc'", a core dump and exit code 134.
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // this process has threads
  const auto throw_in_parallel_loop = [](auto failure) {
    app::end_uncaught_exceptions_as_errors();
    parallel_max(64, [&](std::size_t) -> double { throw failure; });
  };
  EXPECT_EXIT(throw_in_parallel_loop(std::bad_alloc()), testing::ExitedWithCode(2),
              "rockdem: error: out of memory: this .* GB; use fewer spheres");
  EXPECT_EXIT(throw_in_parallel_loop(std::runtime_error("a disk full")), testing::ExitedWithCode(2),
              "rockdem: error: a disk full");
}

// A packing file of nx x ny x nz spheres of 0.5 mm on a 1 mm grid, quick to
// write at any size (a generated one of 10^5 spheres takes minutes).
fs::path grid_packing(const std::string& name, int nx, int ny, int nz) {
  const fs::path file = fs::path(temp_dir(name)) / "grid.txt";
  fs::create_directories(file.parent_path());
  std::ofstream f(file);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) f << i * 1e-3 << ' ' << j * 1e-3 << ' ' << k * 1e-3 << " 5e-4\n";
  return file;
}

TEST(Cli, ARunsPeakOfMemoryGrowsWithItsSpheresByNoMoreThanTheEstimate) {
  // The memory check's estimate per sphere against what runs take. At the
  // end of a run its checkpoint's state (the whole model) was held up to
  // four times over, and the cracks twice: 3.7 KB a sphere here (8 KB in a
  // UCS) where the check counted 2 000 B, and a specimen it let through ran
  // out of memory at the very end. Each run says its peak in summary.json.
  const auto peak_of = [](std::size_t spheres) {
    const std::string name = fmt::format("peak_memory_{}", spheres);
    const std::string cfg = write_config(
        name + ".toml", fmt::format("[specimen]\ncount = {}\nwidth = 0.0155\nheight = 0.031\n"
                                    "[test]\ntype = \"tension\"\n[output]\nplots = false\n",
                                    spheres));
    const std::string out = temp_dir(name);
    EXPECT_EQ(run_cli("run " + cfg + " --quiet --force --threads 1 --out " + out), 0);
    const std::string summary = read_text_if_any((fs::path(out) / "summary.json").string());
    const std::string key = "\"process_peak_memory_bytes\": ";
    const auto at = summary.find(key);
    EXPECT_NE(at, std::string::npos) << summary;
    return at == std::string::npos ? 0.0 : std::strtod(summary.c_str() + at + key.size(), nullptr);
  };
  const double small = peak_of(1000), large = peak_of(4000);
  EXPECT_GT(small, 1e6);  // a resident peak, in bytes
  EXPECT_GT(large, small);
  EXPECT_LT((large - small) / 3000.0, kRunBytesPerSphere);
}

TEST(Cli, AnEnvelopeRunsNoMoreTestsAtOnceThanTheMemoryHolds) {
  // Each test at once holds its own specimen; only one test's was checked,
  // so that two at once could run out of memory together.
  const fs::path file = grid_packing("memory_envelope", 40, 40, 25);  // 40 000 spheres
  const std::string cfg = write_config("memory_envelope.toml", kTinyTension);
  const std::string out = temp_dir("memory_envelope_out"), log = temp_dir("memory_envelope.log");
  // 0.12 GB a test of the 0.16 GB the limit leaves: one at a time.
  const std::string cmd = "ulimit -v 200000 && " + std::string(ROCKDEM_BINARY) + " envelope " +
                          cfg + " --confining 5,10 --concurrent 2 --threads 2 --set " +
                          "specimen.packing=" + file.string() + " --set test.max_steps=20" +
                          " --quiet --force --out " + out + " >/dev/null 2>" + log;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_text_if_any(log);
  EXPECT_NE(read_text_if_any(log).find(fmt::format(
                "2 runs of 40000 spheres at once need about 0.2 GB and this process may use "
                "(ulimit -v) 0.2 GB of memory, {:.0f} MB of it for the stacks of 4 threads: 1 at "
                "a time",
                4 * thread_stack_bytes() / 1e6)),
            std::string::npos)
      << read_text_if_any(log);
  // One at a time, each on both threads.
  for (const char* point : {"sigma3_5MPa", "sigma3_10MPa"})
    EXPECT_NE(
        read_text_if_any((fs::path(out) / point / "summary.json").string()).find("\"threads\": 2,"),
        std::string::npos)
        << point;
}

TEST(Cli, ACalibrationRunsNoMoreTestsAtOnceThanTheMemoryHolds) {
  // calibrate ran its tension and UCS tests (and its triaxial points) at
  // once, whatever their specimens: only an envelope said how large its
  // were. Under ulimit -v two runs of 30 000 spheres then fitted in 0.2 GB
  // alone, and libgomp, left no room for a thread, ended the process.
  const fs::path file = grid_packing("memory_calibrate", 40, 30, 25);  // 30 000 spheres
  const fs::path dir = temp_dir("memory_calibrate_cfg");
  fs::create_directories(dir);
  std::ofstream(dir / "base.toml") << "[specimen]\nwidth = 0.0155\nheight = 0.031\n"
                                      "[test]\nmax_steps = 20\n[output]\nplots = false\n";
  std::ofstream(dir / "targets.toml") << "[calibrate]\nbase = \"base.toml\"\nmax_simulations = 2\n";
  const std::string log = temp_dir("memory_calibrate.log");
  const std::string cmd = "ulimit -v 200000 && " + std::string(ROCKDEM_BINARY) + " calibrate " +
                          (dir / "targets.toml").string() + " --without-envelope --threads 2 " +
                          "--set specimen.packing=" + file.string() + " --out " +
                          temp_dir("memory_calibrate_out") + " >/dev/null 2>" + log;
  // 20 steps give the search nothing to read: it stops (2), not libgomp (1).
  EXPECT_EQ(std::system(cmd.c_str()), 2 << 8) << read_text_if_any(log);
  const std::string err = read_text_if_any(log);
  EXPECT_NE(err.find("2 runs of 30000 spheres at once need about 0.2 GB and this process may use "
                     "(ulimit -v) 0.2 GB of memory, "),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("no gauge reading"), std::string::npos) << err;
  EXPECT_EQ(err.find("libgomp"), std::string::npos) << err;
}

TEST(Cli, UnderATightUlimitVASmallRunRunsAndWritesItsReport) {
  // The memory check counted two stacks per thread for a single run, as
  // for runs at once: under ulimit -v 40000 a 300-sphere run on 2 threads
  // (21 MB of address space) was refused, and NumPy, which report.html
  // does not need, failed the report script's import.
  const std::string cfg = write_config("tight_vm.toml", kTinyTension);
  const std::string out = temp_dir("tight_vm_out"), log = temp_dir("tight_vm.log");
  const std::string cmd = "ulimit -v 40000 && timeout 120 " + std::string(ROCKDEM_BINARY) +
                          " run " + cfg + " --threads 2 --quiet --out " + out + " >/dev/null 2>" +
                          log;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_text_if_any(log);
  EXPECT_TRUE(fs::exists(fs::path(out) / "summary.json"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.html")) << read_text_if_any(log);
}

TEST(Cli, UnderUlimitVTheThreadsShareOneHeap) {
  // glibc gives each thread a heap of its own, 64 MB of address space
  // reserved (128 MB while it is made): a 2-thread run of 300 spheres, 8 MB
  // resident, took 152 MB of ulimit -v, and two runs at once with their
  // pools left none for libgomp's next thread.
  const std::string cfg = write_config("one_heap.toml", kTinyTension);
  const std::string out = temp_dir("one_heap_out"), log = temp_dir("one_heap.log");
  const std::string cmd = "ulimit -v 1000000 && " + std::string(ROCKDEM_BINARY) + " run " + cfg +
                          " --threads 2 --quiet --force --out " + out + " >/dev/null 2>" + log;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text_if_any(log);
  const std::string summary = read_text_if_any((fs::path(out) / "summary.json").string());
  const std::string key = "\"process_peak_address_space_bytes\": ";
  const auto at = summary.find(key);
  ASSERT_NE(at, std::string::npos) << summary;
  const double peak = std::strtod(summary.c_str() + at + key.size(), nullptr);
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(peak, 64e6) << "a second heap";  // 21 MB with one heap
  EXPECT_NE(summary.find("\"threads\": 2,"), std::string::npos);
}

TEST(Cli, APackingFileLargerThanTheProcessMayTakeIsRefusedBeforeItIsBonded) {
  // Only a generated specimen was measured against the memory: a packing
  // file of as many spheres went on to bonding, past the limit.
  const fs::path file = grid_packing("oom_file", 60, 60, 56);  // 201 600 spheres
  const std::string cfg = write_config("oom_file.toml", kTinyTension);
  const std::string log = temp_dir("oom_file.log");
  const std::string cmd = "ulimit -v 300000 && " + std::string(ROCKDEM_BINARY) + " run " + cfg +
                          " --set specimen.packing=" + file.string() +
                          " --threads 2 --quiet --out " + temp_dir("oom_file_out") +
                          " >/dev/null 2>" + log;
  EXPECT_EQ(std::system(cmd.c_str()), 2 << 8);
  const std::string err = read_text_if_any(log);
  EXPECT_NE(
      err.find(fmt::format("201600 spheres need about 0.6 GB (some 3000 bytes each) and this "
                           "process may use (ulimit -v) 0.3 GB of memory, {:.0f} MB of it for "
                           "the stacks of 2 threads: use a packing file of fewer spheres "
                           "(specimen.packing)",
                           2 * thread_stack_bytes() / 1e6)),
      std::string::npos)
      << err;
}

TEST(Cli, PackNeverReplacesAFileUnasked) {
  // `rockdem pack --out FILE` overwrote whatever FILE was, a packing a
  // user's runs were made on included.
  const std::string cfg = write_config("pack_small.toml", kTinyTension);
  const fs::path file = fs::path(temp_dir("pack_out")) / "mine.txt";
  fs::create_directories(file.parent_path());
  {
    std::ofstream f(file);
    f << "0 0 0 0.001\n";
  }
  std::string err;
  EXPECT_NE(run_cli("pack " + cfg + " --quiet --out " + file.string(), &err), 0);
  EXPECT_NE(err.find("not overwritten without --force"), std::string::npos) << err;
  EXPECT_EQ(read_text_if_any(file.string()), "0 0 0 0.001\n");
  ASSERT_EQ(run_cli("pack " + cfg + " --quiet --force --out " + file.string(), &err), 0) << err;
  EXPECT_EQ(read_packing(file.string()).size(), 300u);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  // A directory, or a directory that is not there, is said before any work.
  EXPECT_NE(run_cli("pack " + cfg + " --quiet --out " + file.parent_path().string(), &err), 0);
  EXPECT_NE(err.find("is a directory"), std::string::npos) << err;
  EXPECT_NE(
      run_cli("pack " + cfg + " --quiet --out " + (file.parent_path() / "no/p.txt").string(), &err),
      0);
  EXPECT_NE(err.find("no directory"), std::string::npos) << err;
}

TEST(Cli, PackOfAConfigThatReadsAPackingFileSaysItMakesANewOne) {
  // It made a packing from count and seed and said nothing of the file the
  // config's runs read (with --out that file and --force, it replaced it).
  const std::string cfg = write_config("pack_file.toml", kTinyTension);
  const std::string file = temp_dir("pack_file_in.txt"), out = temp_dir("pack_file_out.txt");
  ASSERT_EQ(run_cli("pack " + cfg + " --quiet --force --out " + file), 0);
  std::string err;
  EXPECT_EQ(
      run_cli("pack " + cfg + " --set specimen.packing=" + file + " --quiet --force --out " + out,
              &err),
      0)
      << err;
  EXPECT_NE(err.find("specimen.packing = '" + file + "' is not used: pack makes a new packing"),
            std::string::npos)
      << err;
}

TEST(Config, ChangedEntriesNameWhatDiffersButWhatIsIgnored) {
  const Config a = [] {
    Config c = Config::parse("[material]\ndensity = 2000.0\n[output]\nplots = true\n", "a");
    c.number("material", "density", 0, Range::any());
    c.number("material", "young_eq", 68e9, Range::any());
    c.flag("output", "plots", true);
    return c;
  }();
  EXPECT_EQ(a.resolved_entries(),
            (std::vector<std::string>{"material.density = 2000", "material.young_eq = 68000000000",
                                      "output.plots = true"}));
  const std::vector<std::string> same = a.resolved_entries();
  EXPECT_TRUE(changed_entries(same, same, {}).empty());
  const std::vector<std::string> other{"material.density = 2500", "output.plots = false",
                                       "engine.threads = 2"};
  EXPECT_EQ(
      changed_entries(same, other, {"output."}),
      (std::vector<std::string>{"engine.threads: (not set) -> 2", "material.density: 2000 -> 2500",
                                "material.young_eq: 68000000000 -> (not set)"}));
  EXPECT_EQ(changed_entries(same, other, {"output.", "engine.threads", "material."}),
            std::vector<std::string>{});
}

TEST(Cli, ATestStoppedBeforeItsStressFellSaysItsPeakIsALowerBound) {
  // A UCS cut at 0.02 % strain, long before its peak: its largest stress
  // used to be printed and written as the peak like any other.
  const std::string cfg = write_config("rising.toml", kTinyTension);
  const std::string out = temp_dir("rising_out");
  std::string said;
  ASSERT_EQ(run_cli("run " + cfg + " --quiet --set test.type=ucs --set test.max_strain=0.0002 " +
                        "--out " + out,
                    nullptr, &said),
            0);
  EXPECT_NE(said.find("not a peak: the stress had not fallen"), std::string::npos) << said;
  EXPECT_NE(said.find("maximum axial strain reached"), std::string::npos) << said;
  const std::string summary = read_text_if_any((fs::path(out) / "summary.json").string());
  EXPECT_NE(summary.find("\"peak_passed\": false"), std::string::npos) << summary;
  EXPECT_NE(read_text_if_any((fs::path(out) / "report.html").string()).find("not a peak"),
            std::string::npos);
  // The same test to its stop rule passes its peak.
  const std::string whole = temp_dir("rising_whole");
  ASSERT_EQ(run_cli("run " + cfg + " --quiet --set test.type=ucs --out " + whole, nullptr, &said),
            0);
  EXPECT_EQ(said.find("not a peak"), std::string::npos) << said;
  EXPECT_NE(
      read_text_if_any((fs::path(whole) / "summary.json").string()).find("\"peak_passed\": true"),
      std::string::npos);
}

TEST(Cli, ConfigTomlRecordsTheThreadsUsed) {
  const std::string cfg = write_config("threads_used.toml", kTinyTension);
  for (const char* n : {"1", "2"}) {
    const std::string out = temp_dir(std::string("threads_used_") + n);
    ASSERT_EQ(run_cli("run " + cfg + " --threads " + n + " --out " + out + " --quiet"), 0);
    std::ifstream in(fs::path(out) / "config.toml");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find(std::string("run with ") + n + " OpenMP thread"), std::string::npos)
        << text.str();
  }
}

TEST(Cli, EachKindOfWarningIsPrintedOnceForManyTests) {
  // gamma_int beyond the radius-ratio limit warns in every test of the
  // specimen; two tests in one command say it once (summary.json, each).
  const std::string cfg = write_config("warn_once.toml", kTinyTension);
  const std::string out = temp_dir("warn_once_out");
  std::string err;
  ASSERT_EQ(run_cli("run " + cfg + " --tests tension,ucs --set specimen.gamma_int=1.6 --out " +
                        out + " --quiet",
                    &err),
            0)
      << err;
  std::size_t count = 0;
  for (std::size_t at = err.find("exceeds"); at != std::string::npos;
       at = err.find("exceeds", at + 1))
    ++count;
  EXPECT_EQ(count, 1u) << err;
}

TEST(Cli, ForceLeavesOnlyTheNewRunsFilesAndKeepsTheUsers) {
  const std::string cfg = write_config("force.toml", kTinyTension);
  const std::string out = temp_dir("force_out");
  ASSERT_EQ(run_cli("run " + cfg + " --out " + out + " --quiet --set output.vtk_strain=1e-5"), 0);
  ASSERT_TRUE(fs::exists(fs::path(out) / "vtk"));
  std::ofstream(fs::path(out) / "stress_strain.png") << "an old figure";
  std::ofstream(fs::path(out) / "notes.txt") << "the user's own";
  std::string err;
  ASSERT_EQ(
      run_cli("run " + cfg + " --out " + out + " --quiet --force --set output.plots=false", &err),
      0);
  EXPECT_FALSE(fs::exists(fs::path(out) / "vtk"));  // not the new run's
  EXPECT_FALSE(fs::exists(fs::path(out) / "stress_strain.png"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.html"));  // written without figures too
  EXPECT_TRUE(fs::exists(fs::path(out) / "notes.txt"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "summary.json"));
  EXPECT_NE(err.find("removed"), std::string::npos) << err;  // said so
  EXPECT_FALSE(fs::exists(fs::path(out) / ".rockdem.lock"));
}

TEST(Cli, ASecondRunIntoABusyDirectoryIsRefused) {
  const std::string cfg =
      write_config("busy.toml",
                   "[specimen]\ncount = 800\nwidth = 0.0215\nheight = 0.043\ngamma_int = 1.4\n"
                   "[test]\ntype = \"ucs\"\n");
  const std::string out = temp_dir("busy_out");
  const pid_t pid = fork();
  if (pid == 0) {
    freopen("/dev/null", "w", stderr);
    freopen("/dev/null", "w", stdout);
    execl(ROCKDEM_BINARY, ROCKDEM_BINARY, "run", cfg.c_str(), "--out", out.c_str(), "--quiet",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int k = 0; k < 600 && !fs::exists(fs::path(out) / "config.toml"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::string err;
  const int second = run_cli("run " + cfg + " --out " + out + " --quiet --force", &err);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);  // the first run is not disturbed
  if (second == 0) GTEST_SKIP() << "the first run finished before the second started";
  EXPECT_NE(err.find("in use by another rockdem run"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(fs::path(out) / "summary.json"));
}

TEST(Cli, APackingThatCannotBeCachedIsSaidSo) {
  // A cache directory that could not be made (here under a file) or
  // written was skipped without a word: every run made its packing again.
  const std::string file = temp_dir("cache_is_a_file");
  std::ofstream(file) << "x";
  const std::string cfg = write_config("uncached.toml", kTinyTension);
  const std::string log = temp_dir("uncached.log");
  const std::string cmd = "ROCKDEM_CACHE=" + file + "/rockdem " + std::string(ROCKDEM_BINARY) +
                          " run " + cfg + " --quiet --out " + temp_dir("uncached_out") +
                          " >/dev/null 2>" + log;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_text_if_any(log);
  EXPECT_NE(read_text_if_any(log).find("rockdem: warning: the packing is not cached (cannot make " +
                                       file + "/rockdem: "),
            std::string::npos)
      << read_text_if_any(log);
}

TEST(Cli, TheCacheCommandSaysWhatTheCacheHoldsAndRemovesWhatThisBuildNeverReads) {
  const fs::path dir = temp_dir("cache_command");
  fs::create_directories(dir);
  PackingOptions o;
  const std::string own = packing_cache_name(o);
  std::string other = own;
  other.replace(other.find(source_digest()), source_digest().size(), "0123456789ab");
  std::ofstream(dir / own) << std::string(2000, 'x');
  std::ofstream(dir / other) << std::string(3'000'000, 'x');
  const auto cache = [&](const std::string& args, std::string* out) {
    const std::string printed = temp_dir("cache_command.out");
    const std::string cmd = "ROCKDEM_CACHE=" + dir.string() + " " + std::string(ROCKDEM_BINARY) +
                            " cache " + args + " >" + printed + " 2>&1";
    const int rc = std::system(cmd.c_str());
    *out = read_text_if_any(printed);
    return rc;
  };
  std::string out;
  ASSERT_EQ(cache("--list", &out), 0) << out;
  EXPECT_NE(out.find("packing cache: " + dir.string() + "\n"), std::string::npos) << out;
  EXPECT_NE(out.find("this build's (" + build_identity() + "): 1 packing, 0.0 MB"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("other builds': 1 packing, 3.0 MB"), std::string::npos) << out;
  EXPECT_NE(out.find(other), std::string::npos) << out;  // --list names each file
  EXPECT_TRUE(fs::exists(dir / other));                  // and removes nothing
  ASSERT_EQ(cache("--prune", &out), 0) << out;
  EXPECT_NE(out.find("removed 1 file, 3.0 MB"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / other));
  EXPECT_TRUE(fs::exists(dir / own));
  EXPECT_EQ(cache("--older-than 3", &out), 2 << 8) << out;  // only with --prune
  EXPECT_NE(out.find("--older-than is of --prune"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / own));
  fs::remove_all(dir);
}

TEST(Cli, ACountBesideAPackingFileThatItDoesNotChangeIsWarnedOf) {
  // --set specimen.count=500 beside a packing file ran the file's spheres
  // and said nothing: a resolution study by hand gave the same specimen.
  const std::string cfg = write_config("count_file.toml", kTinyTension);  // count = 300
  const std::string packing = temp_dir("count_file_packing.txt");
  ASSERT_EQ(run_cli("pack " + cfg + " --quiet --force --out " + packing), 0);
  const auto run = [&](const std::string& set, const char* dir) {
    const std::string out = temp_dir(dir);
    std::string err;
    EXPECT_EQ(
        run_cli("run " + cfg + " --set specimen.packing=" + packing + set + " --quiet --out " + out,
                &err),
        0)
        << err;
    return std::pair{err, read_text_if_any((fs::path(out) / "summary.json").string())};
  };
  const auto [err, summary] = run(" --set specimen.count=500", "count_file_500");
  const std::string says =
      "specimen.count = 500 is not used: the specimen is the 300 spheres of its packing file";
  EXPECT_NE(err.find("rockdem: warning: " + says), std::string::npos) << err;
  EXPECT_NE(summary.find(says), std::string::npos) << summary;  // among its warnings
  // The config's own count of 300 is the file's: nothing to say.
  const auto [err_300, summary_300] = run("", "count_file_300");
  EXPECT_EQ((err_300 + summary_300).find("is not used"), std::string::npos) << err_300;
}

TEST(Cli, ARunRefusedBeforeItStartsLeavesNoResultsDirectory) {
  const std::string packing = temp_dir("overlapping.txt");
  std::ofstream(packing) << "0 0 0 0.001\n0.0005 0 0 0.001\n0.003 0 0 0.001\n";
  const std::string cfg = write_config("overlapping.toml", kTinyTension);
  const std::string out = temp_dir("overlapping_out");
  std::string err;
  EXPECT_NE(run_cli("run " + cfg + " --set specimen.packing=" + packing + " --out " + out, &err),
            0);
  EXPECT_NE(err.find("overlap"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out)) << "a refused run left " << out;
  // So a corrected rerun into the same directory is not refused as "already holds results".
  EXPECT_EQ(run_cli("run " + cfg + " --out " + out + " --quiet"), 0);
}

// --force replaces the earlier results only once the new test starts: a
// run refused before (here a packing of overlapping spheres, and one that
// is no packing) left the directory emptied of the results the user had.
TEST(Cli, ForceKeepsTheEarlierResultsOfARunRefusedBeforeItStarts) {
  const std::string overlapping = temp_dir("force_overlapping.txt");
  std::ofstream(overlapping) << "0 0 0 0.001\n0.0005 0 0 0.001\n0.003 0 0 0.001\n";
  const std::string garbage = temp_dir("force_garbage.txt");
  std::ofstream(garbage) << "not a packing\n";
  const auto text_of = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::vector<std::string> kept{"series.csv", "cracks.csv", "summary.json", "config.toml",
                                      "packing.txt"};
  const auto snapshot = [&](const std::string& dir, const std::vector<std::string>& names) {
    std::vector<std::string> texts;
    for (const std::string& f : names) texts.push_back(text_of(fs::path(dir) / f));
    return texts;
  };
  // Which of the files differ (their texts would fill the screen).
  const auto changed = [](const std::vector<std::string>& names,
                          const std::vector<std::string>& was, const std::vector<std::string>& is) {
    std::string list;
    for (std::size_t k = 0; k < names.size(); ++k)
      if (was[k] != is[k]) list += names[k] + " ";
    return list;
  };

  const std::string cfg = write_config("force_kept.toml", kTinyTension);
  const std::string out = temp_dir("force_kept_out");
  ASSERT_EQ(run_cli("run " + cfg + " --out " + out + " --quiet"), 0);
  const std::vector<std::string> before = snapshot(out, kept);
  for (const std::string& bad : {overlapping, garbage}) {
    std::string err;
    EXPECT_NE(run_cli("run " + cfg + " --set specimen.packing=" + bad + " --out " + out +
                          " --quiet --force",
                      &err),
              0);
    EXPECT_EQ(err.find("removed"), std::string::npos) << err;
    EXPECT_EQ(changed(kept, before, snapshot(out, kept)), "") << "refused with " << bad;
  }

  const std::vector<std::string> envelope_files{"envelope.csv", "fit.json", "config.toml",
                                                "packing.txt"};
  const std::string env = temp_dir("force_kept_env");
  ASSERT_EQ(
      run_cli("envelope " + cfg + " --set test.max_steps=20 --confining 0,5 --quiet --out " + env),
      0);
  const std::vector<std::string> envelope_before = snapshot(env, envelope_files);
  std::string err;
  EXPECT_NE(run_cli("envelope " + cfg + " --set specimen.packing=" + garbage +
                        " --confining 0,5 --quiet --force --out " + env,
                    &err),
            0);
  EXPECT_EQ(err.find("removed"), std::string::npos) << err;
  EXPECT_EQ(changed(envelope_files, envelope_before, snapshot(env, envelope_files)), "");
  EXPECT_TRUE(fs::exists(fs::path(env) / "sigma3_0MPa"));
}

TEST(Cli, RunWritesResultsAndNeverOverwritesThemSilently) {
  const std::string cfg = write_config("tiny.toml", kTinyTension);
  const std::string out = temp_dir("tiny_out");
  ASSERT_EQ(run_cli("run " + cfg + " --out " + out + " --quiet"), 0);
  for (const char* f : {"series.csv", "cracks.csv", "summary.json", "config.toml", "packing.txt"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const auto stamp = fs::last_write_time(fs::path(out) / "summary.json");
  std::string err;
  EXPECT_NE(run_cli("run " + cfg + " --out " + out + " --quiet", &err), 0);
  EXPECT_NE(err.find("--force"), std::string::npos) << err;
  EXPECT_EQ(fs::last_write_time(fs::path(out) / "summary.json"), stamp);
  EXPECT_EQ(run_cli("run " + cfg + " --out " + out + " --quiet --force"), 0);
}

TEST(Cli, PlotDrawsTheFiguresOfARunAndRefusesOtherDirectories) {
  const std::string cfg = write_config("plot.toml", kTinyTension);
  const std::string out = temp_dir("plot_out");
  ASSERT_EQ(run_cli("run " + cfg + " --out " + out + " --quiet"), 0);
  ASSERT_EQ(run_cli("plot " + out), 0);
  for (const char* f : {"stress_strain.png", "cracks.png", "crack_map.png"}) {
    const fs::path png = fs::path(out) / f;
    ASSERT_TRUE(fs::exists(png)) << f;
    std::ifstream in(png, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << f;
    EXPECT_GT(fs::file_size(png), 5000u) << f;
  }
  const std::string empty = temp_dir("not_a_run");
  fs::create_directories(empty);
  std::string err;
  EXPECT_NE(run_cli("plot " + empty, &err), 0);
  EXPECT_NE(err.find("not a rockdem results directory"), std::string::npos) << err;
}

TEST(Cli, EnvelopeWritesItsFitsAndPlotDrawsThem) {
  const std::string cfg = write_config(
      "env.toml", "[specimen]\ncount = 200\nwidth = 0.0136\nheight = 0.027\ngamma_int = 1.3\n");
  const std::string out = temp_dir("env_out");
  ASSERT_EQ(run_cli("envelope " + cfg + " --confining 0,5 --quiet --out " + out), 0);
  std::ifstream csv(fs::path(out) / "envelope.csv");
  std::string header, line;
  std::getline(csv, header);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 2);
  std::ifstream fit(fs::path(out) / "fit.json");
  const std::string json((std::istreambuf_iterator<char>(fit)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"hoek_brown\""), std::string::npos);
  ASSERT_EQ(run_cli("plot " + out), 0);  // envelope.csv has a text column (dir)
  EXPECT_GT(fs::file_size(fs::path(out) / "envelope.png"), 5000u);
}

// --seeds: the envelope on the specimens of several packing seeds. The
// config's own seed keeps the one-specimen envelope's names, so that more
// seeds add to such an envelope instead of running it again; the others'
// points and packings are named by their seed.
TEST(Cli, AnEnvelopeOnSeveralSpecimensAddsToTheOneOfTheConfigsSeed) {
  const std::string cfg = write_config("env_seeds.toml", kTinyEnvelope);
  const std::string out = temp_dir("env_seeds_out");
  const std::string args = "envelope " + cfg + " --confining 0,5 --quiet --out " + out;
  ASSERT_EQ(run_cli(args), 0);
  const auto rows = [&] {
    std::ifstream csv(fs::path(out) / "envelope.csv");
    std::vector<std::vector<std::string>> table;
    for (std::string line; std::getline(csv, line);) table.push_back(test::csv_cells(line));
    return table;
  };
  const auto one = rows();
  ASSERT_EQ(one.size(), 3u);
  EXPECT_EQ(one[0].back(), "seed");
  EXPECT_EQ(one[1].back(), "1");

  std::string said;
  ASSERT_EQ(run_cli(args + " --seeds 1,2", nullptr, &said), 0);
  EXPECT_NE(said.find("2 of 4 points finished, running the rest"), std::string::npos) << said;
  const auto two = rows();
  ASSERT_EQ(two.size(), 5u);
  for (std::size_t k = 1; k <= 2; ++k) EXPECT_EQ(two[k], one[k]);  // seed 1's, kept
  EXPECT_EQ(two[3][13], "sigma3_0MPa_seed2");
  EXPECT_EQ(two[4].back(), "2");
  EXPECT_NE(two[3][1], two[1][1]);  // another specimen, another UCS peak
  // Seed 2's point ran on seed 2's packing, and its config says so.
  const std::string packing1 = read_text_if_any((fs::path(out) / "packing.txt").string());
  const std::string packing2 = read_text_if_any((fs::path(out) / "packing_seed2.txt").string());
  EXPECT_FALSE(packing2.empty());
  EXPECT_NE(packing2, packing1);
  EXPECT_NE(read_text_if_any((fs::path(out) / "sigma3_5MPa_seed2" / "config.toml").string())
                .find("seed = 2"),
            std::string::npos);
  const std::string fit = read_text_if_any((fs::path(out) / "fit.json").string());
  const std::size_t specimens = fit.find("\"specimens\": {");
  ASSERT_NE(specimens, std::string::npos) << fit;
  EXPECT_NE(fit.find("\"count\": 2", specimens), std::string::npos) << fit;
  EXPECT_NE(said.find("the peaks of the 2 specimens (seeds 1,2)"), std::string::npos) << said;

  std::string err;
  EXPECT_NE(run_cli(args + " --seeds 2,2", &err), 0);
  EXPECT_NE(err.find("2 is given twice"), std::string::npos) << err;
  const std::string packed = temp_dir("env_seeds_packing.txt");
  std::ofstream(packed) << packing1;
  EXPECT_NE(run_cli(args + " --force --seeds 1,2 --set specimen.packing=" + packed, &err), 0);
  EXPECT_NE(err.find("remove specimen.packing, or leave --seeds out"), std::string::npos) << err;
}

// The text of the JSON object or value at "key": in summary.json, the
// same key at one level only.
std::string json_part(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return "(no " + key + ")";
  std::size_t i = json.find(':', at) + 1, depth = 0;
  while (i < json.size() && json[i] == ' ') ++i;
  const std::size_t from = i;
  for (bool quoted = false; i < json.size(); ++i) {
    const char c = json[i];
    if (quoted) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        quoted = false;
    } else if (c == '"') {
      quoted = true;
    } else if (c == '{' || c == '[') {
      ++depth;
    } else if (c == '}' || c == ']') {
      if (depth == 0) break;
      if (--depth == 0) return json.substr(from, i + 1 - from);
    } else if (c == ',' && depth == 0) {
      break;
    }
  }
  return json.substr(from, i - from);
}

TEST(Cli, AnEnvelopePointsSummaryGivesItsSpecimenAndLoadingAsTheSameRunDoes) {
  // A point's summary.json said "loading": "constant" of an adaptive run,
  // and a porosity and an interior N of 0: its specimen and loading were
  // copied field by field, and some fields were left out.
  const std::string cfg =
      write_config("env_summary.toml",
                   "[specimen]\ncount = 300\nwidth = 0.0155\nheight = 0.031\ngamma_int = 1.3\n"
                   "[output]\nplots = false\n");
  const std::string env = temp_dir("env_summary_out"), run = temp_dir("env_summary_run");
  ASSERT_EQ(run_cli("envelope " + cfg + " --confining 5 --quiet --out " + env), 0);
  ASSERT_EQ(
      run_cli("run " + cfg +
              " --set test.type=triaxial --set test.confining_stress=5e6 --quiet --out " + run),
      0);
  const std::string point =
      read_text_if_any((fs::path(env) / "sigma3_5MPa" / "summary.json").string());
  const std::string alone = read_text_if_any((fs::path(run) / "summary.json").string());
  EXPECT_EQ(json_part(point, "specimen"), json_part(alone, "specimen"));
  EXPECT_NE(json_part(alone, "porosity"), "0");
  EXPECT_EQ(json_part(point, "results"), json_part(alone, "results"));
  for (const char* key : {"loading", "strain_rate", "rate_factor_range", "quasi_static_strain_rate",
                          "rate_at_peak_over_quasi_static"})
    EXPECT_EQ(json_part(point, key), json_part(alone, key)) << key;
  EXPECT_EQ(json_part(alone, "loading"), "\"adaptive\"");
}

TEST(Cli, ARunAndAnEnvelopeLoadedFasterThanQuasiStaticSaySoOnce) {
  // test.strain_rate = 100 on the granite (500 x its quasi-static rate)
  // gave a UCS of 469 MPa for 234 and a gauge E of 35 688 GPa, unremarked.
  const std::string cfg = write_config("too_fast.toml", kTinyTension);
  const std::string fast = " --set test.loading=constant --set test.strain_per_transit=4e-5";
  const std::string out = temp_dir("too_fast_out"), env = temp_dir("too_fast_env");
  std::string said;
  ASSERT_EQ(run_cli("run " + cfg + fast + " --quiet --out " + out, &said), 0) << said;
  EXPECT_NE(said.find("is 20 x the test's quasi-static rate"), std::string::npos) << said;
  EXPECT_NE(read_text_if_any((fs::path(out) / "summary.json").string()).find("dynamic strength"),
            std::string::npos);
  ASSERT_EQ(run_cli("envelope " + cfg + fast + " --confining 0,5 --quiet --out " + env, &said), 0)
      << said;
  const std::size_t first = said.find("dynamic strength");  // of a compression test: 10 x
  ASSERT_NE(first, std::string::npos) << said;
  EXPECT_NE(said.find("is 10 x the test's quasi-static rate"), std::string::npos) << said;
  EXPECT_EQ(said.find("dynamic strength", first + 1), std::string::npos) << said;  // once
  for (const char* point : {"sigma3_0MPa", "sigma3_5MPa"})
    EXPECT_NE(read_text_if_any((fs::path(env) / point / "summary.json").string())
                  .find("dynamic strength"),
              std::string::npos)
        << point;
  // The same config at its default rate says nothing of it.
  ASSERT_EQ(run_cli("run " + cfg + " --quiet --force --out " + out, &said), 0) << said;
  EXPECT_EQ(said.find("quasi-static rate"), std::string::npos) << said;
}

TEST(Cli, AnEnvelopeRunAgainReusesAPointWhoseThresholdWasNotFound) {
  // point.txt holds "ci_stress nan" when sigma_ci was not found; it was read
  // with `in >> double`, which stopped there, so such a point ran again at
  // every rerun of the envelope.
  const std::string cfg = write_config("env_again.toml", kTinyEnvelope);
  const std::string out = temp_dir("env_again_out");
  const std::string args = "envelope " + cfg + " --confining 0,5 --quiet --out " + out;
  ASSERT_EQ(run_cli(args), 0);
  const fs::path point = fs::path(out) / "sigma3_0MPa" / "point.txt";
  std::string text = read_text_if_any(point.string());
  const std::size_t at = text.find("ci_stress ");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, text.find('\n', at) - at, "ci_stress nan");
  std::ofstream(point) << text;
  std::string said;
  ASSERT_EQ(run_cli(args, nullptr, &said), 0);
  EXPECT_NE(said.find("2 of 2 points finished, nothing to run"), std::string::npos) << said;
  std::ifstream csv(fs::path(out) / "envelope.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_NE(first.find(",nan,"), std::string::npos) << first;  // the kept point's
}

// An envelope whose peaks fall with confinement (too coarse or too few
// specimens): fit.json says the fits are none and why, instead of phi =
// 90 deg and c = -3.8e17 MPa, and the plot and report.html show that.
TEST(Cli, AnEnvelopeThatIsNoneIsReportedAsNone) {
  const std::vector<StrengthPoint> falling{{0.0, 331.9e6}, {5e6, 255.5e6}};
  const std::string out = temp_dir("env_none");
  fs::create_directories(out);
  {
    std::ofstream csv(fs::path(out) / "envelope.csv");
    csv << "confining_stress,peak_axial_stress,dir\n0,331900000,sigma3_0MPa\n"
           "5000000,255500000,sigma3_5MPa\n";
  }
  const EnvelopeFits fits{fit_hoek_brown(falling), true, fit_mohr_coulomb(falling), {}, {}, {}, {}};
  write_envelope_fit_json((fs::path(out) / "fit.json").string(), fits);
  std::ifstream fit(fs::path(out) / "fit.json");
  const std::string json((std::istreambuf_iterator<char>(fit)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"friction_angle_deg\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"cohesion\": null"), std::string::npos) << json;
  EXPECT_EQ(json.find("\"valid\": true"), std::string::npos) << json;  // neither fit
  EXPECT_NE(json.find("\"problem\": \"no failure envelope"), std::string::npos) << json;
  ASSERT_EQ(run_cli("plot " + out), 0);
  EXPECT_GT(fs::file_size(fs::path(out) / "envelope.png"), 5000u);
  std::ifstream page(fs::path(out) / "report.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("no failure envelope: the peak sigma1 changes by -15.3 per unit"),
            std::string::npos);
  EXPECT_NE(html.find("(the peak deviator falls as sigma3 rises)"), std::string::npos);
}

// What studies and calibrations compare and read back to reuse a run.
TEST(ResultFiles, ConfigsCompareWithoutCommentsAndNumbersReadBackNanToo) {
  EXPECT_EQ(without_comment_lines("# run with 2 OpenMP thread(s)\n[a]\nx = 1\n"),
            without_comment_lines("# run with 1 OpenMP thread(s)\n[a]\nx = 1\n"));
  EXPECT_NE(without_comment_lines("[a]\nx = 1\n"), without_comment_lines("[a]\nx = 2\n"));
  const std::vector<double> v = numbers_in(
      fmt::format("{:.17g} {} {} {}\n", 0.1, std::numeric_limits<double>::quiet_NaN(), 12, -3e-7));
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0], 0.1);  // to the bit, as written with 17 digits
  EXPECT_TRUE(std::isnan(v[1]));
  EXPECT_EQ(v[2], 12.0);
  EXPECT_EQ(v[3], -3e-7);
  EXPECT_EQ(numbers_in("1 2 x 3").size(), 2u);  // up to the first that is not a number
  EXPECT_TRUE(numbers_in("").empty());
}

}  // namespace
}  // namespace rockdem
