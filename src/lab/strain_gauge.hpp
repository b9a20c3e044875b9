// Strain from the particles themselves (UCS and tension, which have no
// lateral walls): the best-fit homogeneous strain of a band of particles,
// i.e. for each axis the least-squares slope of the displacement against
// the reference position. Along z it is a laboratory extensometer on the
// middle of the specimen: it does not see the platen contacts and the
// damaged end layers that the platens' approach includes. Exact for a homogeneous deformation and
// an average over thousands of particles otherwise, so it is smooth where the extent of a few
// surface particles would be noisy. Particles that have lost every bond and contact (fragments
// drifting off after failure) no longer belong to the specimen and are left out.
#pragma once

#include <cstdint>
#include <vector>

#include "core/serialize.hpp"
#include "engine/simulation.hpp"

namespace rockdem {

class BandGauge {
 public:
  BandGauge() = default;
  // The particles whose centre lies in z_lo <= z <= z_hi now; positions now
  // are the reference.
  BandGauge(const ParticleStore& p, double z_lo, double z_hi);

  // Best-fit strains along x, y and z (extension positive) since construction.
  void strains(const Simulation& sim, double& exx, double& eyy, double& ezz) const;
  std::size_t size() const { return members_.size(); }
  void save(ArchiveWriter& a) const {
    a.put(members_);
    a.put(reference_);
  }
  void load(ArchiveReader& a) {
    a.get(members_);
    a.get(reference_);
  }

 private:
  std::vector<std::uint32_t> members_;
  std::vector<Vec3> reference_;
};

}  // namespace rockdem
