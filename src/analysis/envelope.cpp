#include "analysis/envelope.hpp"

#include <mutex>

#include "core/concurrent_jobs.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"

namespace rockdem {

void fit_envelope(EnvelopeResult& r, double hoek_brown_sigma_c) {
  std::vector<StrengthPoint> pts;
  for (const EnvelopePoint& p : r.points)
    if (p.analysis.valid) pts.push_back({p.sigma3, p.sigma3 + p.analysis.peak_stress});
  if (pts.size() >= 2) {
    r.hoek_brown = fit_hoek_brown(pts, hoek_brown_sigma_c);
    r.mohr_coulomb = fit_mohr_coulomb(pts);
  }
  r.bilinear = fit_bilinear(pts);
}

EnvelopeResult run_envelope(const Packing& packing, const LabJob& base,
                            const std::vector<double>& confinements, const EnvelopeOptions& o,
                            const std::function<void(const EnvelopePoint&)>& done) {
  if (confinements.empty()) throw Error("envelope: no confining stress given");
  for (double s3 : confinements)
    if (!(s3 >= 0.0)) throw Error("envelope: confining stresses must be >= 0");
  EnvelopeResult res;
  res.points.resize(confinements.size());
  const int cores = thread_count();
  const int concurrent = std::max(1, std::min<int>(o.concurrent > 0 ? o.concurrent : cores,
                                                   static_cast<int>(confinements.size())));
  // Cores shared out: each test gets its part (results do not depend on it).
  const int threads_each = std::max(1, cores / concurrent);
  std::mutex report;
  run_concurrently(confinements.size(), concurrent, [&](std::size_t k) {
    set_thread_count(threads_each);
    LabJob job = base;
    EnvelopePoint& p = res.points[k];
    p.sigma3 = confinements[k];
    if (p.sigma3 > 0.0) {
      job.test = "triaxial";
      job.triaxial.confining_stress = p.sigma3;
    } else {
      job.test = "ucs";
    }
    p.run = run_lab_job(packing, job);
    p.analysis = analyse_curve(p.run.result.series);
    std::lock_guard<std::mutex> lock(report);
    if (done) done(p);
  });
  fit_envelope(res, o.hoek_brown_sigma_c);
  return res;
}

}  // namespace rockdem
