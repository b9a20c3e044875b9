#include "analysis/specimen_scatter.hpp"

#include <algorithm>
#include <cmath>

namespace rockdem {

Spread spread_of(const std::vector<double>& values) {
  Spread s;
  s.n = values.size();
  if (s.n == 0) return s;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  return s;
}

EnvelopeScatter envelope_scatter(const std::vector<SpecimenPeak>& peaks,
                                 double hoek_brown_sigma_c) {
  EnvelopeScatter out;
  std::vector<std::uint64_t> seeds;
  std::vector<double> confinements;
  for (const SpecimenPeak& p : peaks) {
    if (std::find(seeds.begin(), seeds.end(), p.seed) == seeds.end()) seeds.push_back(p.seed);
    if (std::find(confinements.begin(), confinements.end(), p.point.sigma3) == confinements.end())
      confinements.push_back(p.point.sigma3);
  }
  std::vector<double> sc, m, s, c, phi;
  for (std::uint64_t seed : seeds) {
    std::vector<StrengthPoint> own;
    for (const SpecimenPeak& p : peaks)
      if (p.seed == seed) own.push_back(p.point);
    const SpecimenEnvelope e{seed, fit_hoek_brown(own, hoek_brown_sigma_c), fit_mohr_coulomb(own)};
    if (envelope_problem(e.hoek_brown).empty()) {
      sc.push_back(e.hoek_brown.sigma_c);
      m.push_back(e.hoek_brown.m);
      s.push_back(e.hoek_brown.s);
    }
    if (envelope_problem(e.mohr_coulomb).empty()) {
      c.push_back(e.mohr_coulomb.cohesion);
      phi.push_back(e.mohr_coulomb.friction_angle);
    }
    out.specimens.push_back(e);
  }
  out.hb_sigma_c = spread_of(sc);
  out.hb_m = spread_of(m);
  out.hb_s = spread_of(s);
  out.mc_cohesion = spread_of(c);
  out.mc_friction_angle = spread_of(phi);
  for (double s3 : confinements) {
    std::vector<double> s1;
    for (const SpecimenPeak& p : peaks)
      if (p.point.sigma3 == s3) s1.push_back(p.point.sigma1);
    out.peaks.push_back({s3, spread_of(s1)});
  }
  return out;
}

}  // namespace rockdem
