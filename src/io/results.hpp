// A run's results directory: series.csv, cracks.csv, summary.json (and the
// resolved config). A run never overwrites earlier results silently.
#pragma once

#include <string>
#include <vector>

#include "analysis/curve_analysis.hpp"
#include "analysis/envelope_fits.hpp"
#include "lab/lab_run.hpp"

namespace rockdem {

// Creates dir; if it already holds files, refuses unless force is set (then
// the files rockdem writes are replaced, nothing else is touched).
void prepare_results_dir(const std::string& dir, bool force);

void write_series_csv(const std::string& path, const std::vector<Measurement>& series);
void write_cracks_csv(const std::string& path, const std::vector<CrackRecord>& cracks);

// What summary.json says about the specimen.
struct SpecimenSummary {
  std::size_t particles = 0, bonds = 0;
  double gamma = 1.0, coordination = 0.0, porosity = 0.0, rmin = 0.0, rmax = 0.0;
  std::string shape;
  std::vector<std::string> warnings;
};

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
};
void write_envelope_fit_json(const std::string& path, const EnvelopeFits& fits);

// Writes text to path via a temporary file and a rename, so that a crash
// never leaves a half-written file under the final name.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace rockdem
