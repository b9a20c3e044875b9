#include "analysis/envelope.hpp"

#include "core/error.hpp"

namespace rockdem {

void fit_envelope(EnvelopeResult& r, double hoek_brown_sigma_c) {
  std::vector<StrengthPoint> pts;
  std::vector<SpecimenPeak> peaks;
  for (const EnvelopePoint& p : r.points)
    if (p.analysis.valid) {
      pts.push_back({p.sigma3, p.sigma3 + p.analysis.peak_stress});
      peaks.push_back({p.seed, pts.back()});
    }
  r.hoek_brown = fit_hoek_brown(pts, hoek_brown_sigma_c);  // too few: no fit, said so
  r.mohr_coulomb = fit_mohr_coulomb(pts);
  r.bilinear = fit_bilinear(pts);
  r.scatter = envelope_scatter(peaks, hoek_brown_sigma_c);
}

LabJob envelope_point_job(const LabJob& base, double sigma3) {
  if (!(sigma3 >= 0.0)) throw Error("envelope: confining stresses must be >= 0");
  LabJob job = base;
  job.test = envelope_point_test(sigma3);
  if (sigma3 > 0.0) job.triaxial.confining_stress = sigma3;
  return job;
}

}  // namespace rockdem
