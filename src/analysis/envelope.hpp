// A failure envelope: one lab test per confining stress (sigma3 = 0 is the
// UCS test between the config's platens, sigma3 > 0 the triaxial test), run
// side by side where cores allow, then fitted.
#pragma once

#include <functional>
#include <vector>

#include "analysis/curve_analysis.hpp"
#include "analysis/envelope_fits.hpp"
#include "lab/lab_job.hpp"

namespace rockdem {

struct EnvelopePoint {
  double sigma3 = 0.0;
  LabJobResult run;
  CurveAnalysis analysis;
};

struct EnvelopeResult {
  std::vector<EnvelopePoint> points;  // in the order of the confinements asked for
  HoekBrown hoek_brown;
  MohrCoulomb mohr_coulomb;
  BilinearEnvelope bilinear;
};

struct EnvelopeOptions {
  int concurrent = 0;               // tests run at once; 0 = as many as cores
  double hoek_brown_sigma_c = 0.0;  // > 0: fit m and s for this sigma_c (else s = 1)
};

// Runs the series; `done` is called (one at a time) as each point finishes,
// `progress` with (points finished, points) as they do.
EnvelopeResult run_envelope(const Packing& packing, const LabJob& base,
                            const std::vector<double>& confinements, const EnvelopeOptions& options,
                            const std::function<void(const EnvelopePoint&)>& done = {});

// The fits of a finished series (peak sigma1 against sigma3).
void fit_envelope(EnvelopeResult& r, double hoek_brown_sigma_c = 0.0);

}  // namespace rockdem
