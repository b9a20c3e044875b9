// A failure envelope: one lab test per confining stress (sigma3 = 0 is the
// UCS test between the config's platens, sigma3 > 0 the triaxial test) and
// per specimen (packing seed), each an independent job (the envelope
// command runs them side by side, on threads or MPI ranks), then fitted
// through all the peaks, and each specimen's alone for the scatter.
#pragma once

#include <cstdint>
#include <vector>

#include "analysis/curve_analysis.hpp"
#include "analysis/envelope_fits.hpp"
#include "analysis/specimen_scatter.hpp"
#include "lab/lab_job.hpp"

namespace rockdem {

struct EnvelopePoint {
  double sigma3 = 0.0;
  std::uint64_t seed = 0;  // of the specimen's packing
  LabJobResult run;
  CurveAnalysis analysis;
};

struct EnvelopeResult {
  std::vector<EnvelopePoint> points;  // in the order of the confinements asked for
  HoekBrown hoek_brown;
  MohrCoulomb mohr_coulomb;
  BilinearEnvelope bilinear;
  EnvelopeScatter scatter;  // between the specimens (one: no spread)
};

// The test of the point at sigma3: the base job's UCS at 0, its triaxial
// test at that confinement above; envelope_point_test names it.
LabJob envelope_point_job(const LabJob& base, double sigma3);
inline const char* envelope_point_test(double sigma3) {
  return sigma3 > 0.0 ? "triaxial" : "ucs";
}

// The fits of a finished series (peak sigma1 against sigma3), over the
// points whose analysis is valid (a point that failed has none): through
// all of them, and each seed's alone (scatter).
void fit_envelope(EnvelopeResult& r, double hoek_brown_sigma_c = 0.0);

}  // namespace rockdem
