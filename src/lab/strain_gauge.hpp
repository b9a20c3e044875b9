// Lateral strain from the particles themselves (UCS and tension, which have
// no lateral walls): the best-fit homogeneous strain of a band of particles,
// i.e. for each lateral axis the least-squares slope of the displacement
// against the reference position. Exact for a homogeneous deformation and an
// average over thousands of particles otherwise, so it is smooth where the
// extent of a few surface particles would be noisy.
#pragma once

#include <cstdint>
#include <vector>

#include "core/particles.hpp"

namespace rockdem {

class BandGauge {
 public:
  BandGauge() = default;
  // The particles whose centre lies in z_lo <= z <= z_hi now; positions now
  // are the reference.
  BandGauge(const ParticleStore& p, double z_lo, double z_hi);

  // Best-fit strains along x and y (extension positive) since construction.
  void strains(const ParticleStore& p, double& exx, double& eyy) const;
  std::size_t size() const { return members_.size(); }

 private:
  std::vector<std::uint32_t> members_;
  std::vector<Vec3> reference_;
  Vec3 mean_{};
  double sxx_ = 0.0, syy_ = 0.0;  // sum of squared deviations of the reference positions
};

}  // namespace rockdem
