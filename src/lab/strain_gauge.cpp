#include "lab/strain_gauge.hpp"

namespace rockdem {

BandGauge::BandGauge(const ParticleStore& p, double z_lo, double z_hi) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.pos[i].z < z_lo || p.pos[i].z > z_hi) continue;
    members_.push_back(static_cast<std::uint32_t>(i));
    reference_.push_back(p.pos[i]);
  }
}

void BandGauge::strains(const Simulation& sim, double& exx, double& eyy, double& ezz) const {
  exx = eyy = ezz = 0.0;
  const ParticleStore& p = sim.particles();
  const InteractionStore& pairs = sim.interactions();
  std::vector<std::uint8_t> attached(p.size(), 0);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (pairs.kind[k] != InteractionKind::kNone) attached[pairs.i[k]] = attached[pairs.j[k]] = 1;
  // Means of the reference positions over the attached members, then the
  // slopes of u against x0 (the mean displacement drops out).
  Vec3 mean{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < members_.size(); ++k)
    if (attached[members_[k]]) {
      mean += reference_[k];
      ++n;
    }
  if (n < 2) return;
  mean *= 1.0 / static_cast<double>(n);
  double sx = 0.0, sy = 0.0, sz = 0.0, sxx = 0.0, syy = 0.0, szz = 0.0;
  for (std::size_t k = 0; k < members_.size(); ++k) {
    if (!attached[members_[k]]) continue;
    const Vec3 u = p.pos[members_[k]] - reference_[k];
    const Vec3 d = reference_[k] - mean;
    sx += d.x * u.x;
    sy += d.y * u.y;
    sz += d.z * u.z;
    sxx += d.x * d.x;
    syy += d.y * d.y;
    szz += d.z * d.z;
  }
  if (sxx > 0.0) exx = sx / sxx;
  if (syy > 0.0) eyy = sy / syy;
  if (szz > 0.0) ezz = sz / szz;
}

}  // namespace rockdem
