// A run's results directory: series.csv, cracks.csv, summary.json (and the
// resolved config). A run never overwrites earlier results silently.
#pragma once

#include <array>
#include <functional>
#include <iosfwd>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "analysis/curve_analysis.hpp"
#include "analysis/envelope_fits.hpp"
#include "analysis/specimen_scatter.hpp"
#include "io/json.hpp"
#include "lab/lab_job.hpp"
#include "lab/lab_run.hpp"

namespace rockdem {

// The first line of a run's config.toml (an envelope's says so of itself).
inline constexpr const char* kRunConfigHeader = "# resolved configuration of this run\n";

// The command that starts the run in dir again from its config.toml, for a
// run that stopped before its first checkpoint.
std::string start_again_command(const std::string& dir);

// Creates dir; refuses it when it is no directory, is not writable, or
// already holds files and force is not set (a run that stopped before its
// first checkpoint, its config.toml and packing.txt alone, is said so).
// Removes nothing: a run checks its directory before it starts and removes
// the earlier results only once its test starts (remove_earlier_results),
// so that a run refused before (a bad packing, an impossible specimen)
// leaves them as they were.
void check_results_dir(const std::string& dir, bool force);

// Removes the files and folders an earlier run wrote in dir, so that none
// of them is taken for the new run's; nothing else is touched. Returns how
// many were removed.
std::size_t remove_earlier_results(const std::string& dir);

// check_results_dir, then remove_earlier_results (when force is set).
std::size_t prepare_results_dir(const std::string& dir, bool force);

// The lock file of a results directory (not a result).
inline constexpr const char* kResultsLockName = ".rockdem.lock";

// An exclusive lock on a results directory for the life of the object (an
// advisory lock on DIR/.rockdem.lock, released by the system if the process
// dies): a second run into the same directory is refused with a message
// saying so, before it writes anything. A directory the lock made that
// holds nothing when it is released goes with it: a command refused before
// it wrote anything (a bad packing file, an impossible specimen) leaves no
// empty results directory behind.
class ResultsLock {
 public:
  explicit ResultsLock(const std::string& dir);
  ~ResultsLock();
  ResultsLock(const ResultsLock&) = delete;
  ResultsLock& operator=(const ResultsLock&) = delete;

 private:
  int fd_ = -1;
  std::string path_, dir_;
  bool made_dir_ = false;
};

// series.csv's columns, in order (Measurement's fields; unbalanced is
// unbalanced_force_ratio): what a record handed to the analysis may name.
inline constexpr std::array kSeriesColumns = {"step",
                                              "time",
                                              "axial_strain",
                                              "lateral_strain",
                                              "volumetric_strain",
                                              "axial_stress",
                                              "lateral_stress",
                                              "tensile_cracks",
                                              "shear_cracks",
                                              "kinetic_energy",
                                              "unbalanced_force_ratio",
                                              "rate_factor",
                                              "gauge_axial_strain"};

void write_series_csv(const std::string& path, const std::vector<Measurement>& series);
void write_cracks_csv(const std::string& path, const std::vector<CrackRecord>& cracks);

// What summary.json says about the specimen.
struct SpecimenSummary {
  std::size_t particles = 0, bonds = 0;
  double gamma = 1.0, coordination = 0.0, porosity = 0.0, rmin = 0.0, rmax = 0.0;
  double interior_coordination = 0.0;  // N deeper than 2 (Rmax + Rmin) in; 0: no such particle
  // The interior's bonds under a uniform strain (lab/specimen.hpp); NaN: too few.
  double affine_young_modulus = std::numeric_limits<double>::quiet_NaN();
  double affine_poisson_ratio = std::numeric_limits<double>::quiet_NaN();
  std::string shape;
  std::vector<std::string> warnings;
};

// The specimen of a run as summary.json gives it: the run's numbers and
// warnings, the packing's porosity and shape (a run and an envelope's point
// write the same).
SpecimenSummary specimen_summary(const LabJobResult& run, const Packing& packing);

// What the curve analysis read, as the fields of summary.json's "results"
// (all but the run's crack totals) into the object w has open; NaN ("not
// found") is null; no sigma_ci, sigma_cd when !options.compression (the
// tension test's). curve_analysis_json: the same fields as one object (the
// Python module's analyse() of any record).
void write_elastic_fit(JsonWriter& w, const ElasticFit& fit);  // null when fit.points == 0
void write_curve_analysis(JsonWriter& w, const CurveAnalysis& analysis,
                          const CurveAnalysisOptions& options);
std::string curve_analysis_json(const CurveAnalysis& analysis, const CurveAnalysisOptions& options);

void write_summary_json(const std::string& path, const std::string& test,
                        const SpecimenSummary& specimen, const LabResult& result,
                        const CurveAnalysis& analysis, const CurveAnalysisOptions& analysis_options,
                        const std::string& resolved_config_json, int threads);

// An envelope directory's fit.json (what `rockdem plot` draws): the fits and,
// if reference_name is not empty, a reference Hoek-Brown criterion.
struct EnvelopeFits {
  HoekBrown hoek_brown;
  bool s_fixed = true;  // s = 1 was imposed, sigma_c and m fitted
  MohrCoulomb mohr_coulomb;
  BilinearEnvelope bilinear;
  HoekBrown reference;
  std::string reference_name;
  // Of an envelope on several specimens (written when it has 2 or more):
  // each one's fits and the peaks' spread at each confinement.
  EnvelopeScatter scatter;
};
void write_envelope_fit_json(const std::string& path, const EnvelopeFits& fits);

// Writes text to path via a temporary file and a rename, so that a crash
// never leaves a half-written file under the final name.
void write_file_atomically(const std::string& path, const std::string& text);
// The same with the file's bytes written to the stream by `write`: a large
// file (a checkpoint, the run's whole model) goes out as it is made instead
// of being held whole first.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);
// A whole text file; empty when it cannot be read (a run not made yet).
std::string read_text_if_any(const std::string& path);
// Whether the run in results directory dir ran the config `resolved` (its
// config.toml, by ran_same_config; false when it has none) and was made by
// this build (its made-by line, io/build_identity.hpp): whether a finished
// run there may be reused.
bool ran_config_in(const std::string& dir, const std::string& resolved);
// Why not, as the end of "DIR holds a finished run ...": "of another
// configuration (its config.toml differs from WHOSE)" or "made by another
// build of rockdem (...)"; "" when it may be reused.
std::string why_not_reused(const std::string& dir, const std::string& resolved,
                           const std::string& whose);
// The numbers of a text, in order, up to the first that is not one ("nan"
// and "inf" included, which fmt writes and an istream does not read back):
// the result.txt files that studies and calibrations keep beside a run.
std::vector<double> numbers_in(const std::string& text);
// The `key value` lines of such a file (an envelope's point.txt, validate's
// result.txt), read by token so that a "nan" (a threshold not found) is NaN
// and the values after it are read too; empty when there is no file.
std::map<std::string, double> key_values_in(const std::string& text);

}  // namespace rockdem
