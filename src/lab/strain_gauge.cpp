#include "lab/strain_gauge.hpp"

namespace rockdem {

BandGauge::BandGauge(const ParticleStore& p, double z_lo, double z_hi) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.pos[i].z < z_lo || p.pos[i].z > z_hi) continue;
    members_.push_back(static_cast<std::uint32_t>(i));
    reference_.push_back(p.pos[i]);
    mean_ += p.pos[i];
  }
  if (members_.empty()) return;
  mean_ *= 1.0 / static_cast<double>(members_.size());
  for (const Vec3& x : reference_) {
    sxx_ += (x.x - mean_.x) * (x.x - mean_.x);
    syy_ += (x.y - mean_.y) * (x.y - mean_.y);
  }
}

void BandGauge::strains(const ParticleStore& p, double& exx, double& eyy) const {
  exx = eyy = 0.0;
  if (members_.size() < 2 || sxx_ <= 0.0 || syy_ <= 0.0) return;
  // Slope of u against x0: sum (x0 - mean) u / sum (x0 - mean)^2 (the mean
  // displacement drops out because the deviations sum to zero).
  double sx = 0.0, sy = 0.0;
  for (std::size_t k = 0; k < members_.size(); ++k) {
    const Vec3 u = p.pos[members_[k]] - reference_[k];
    sx += (reference_[k].x - mean_.x) * u.x;
    sy += (reference_[k].y - mean_.y) * u.y;
  }
  exx = sx / sxx_;
  eyy = sy / syy_;
}

}  // namespace rockdem
