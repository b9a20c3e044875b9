#include "lab/tension_test.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

TensionTest::TensionTest(const SpecimenShape& shape, const TensionOptions& options)
    : shape_(shape),
      options_(options),
      rate_(options.strain_rate),
      free_length_(shape.height * (1.0 - 2.0 * options.zone_fraction)) {
  if (!(options.zone_fraction > 0.0 && options.zone_fraction < 0.4))
    throw Error(
        fmt::format("tension: zone_fraction = {} must be in (0, 0.4)", options.zone_fraction));
}

void TensionTest::setup(Simulation& sim) {
  ParticleStore& p = sim.particles();
  const double zone = options_.zone_fraction * shape_.height;
  if (rate_ <= 0.0)
    rate_ = quasi_static_strain_rate(sim.material(), shape_.height, options_.strain_per_transit);
  speed_ = 0.5 * rate_ * free_length_;
  // Heights from the specimen's bottom, the lowest sphere surface (a packing
  // read from a file need not start at z = 0).
  const double lo = axial_extent(p).lo;
  std::vector<std::uint8_t> in_zone(p.size(), 0);
  const double mid = 0.5 * shape_.height;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = p.pos[i].z - lo;
    if (z > zone && z < shape_.height - zone) {
      // The free length starts with the velocity field of the uniform strain
      // rate (YADE's UniaxialStrainer with setSpeeds), not at rest: no wave
      // from the ends at the first step.
      p.vel[i] = {0.0, 0.0, factor_ * speed_ * (z - mid) / (0.5 * free_length_)};
      continue;
    }
    const bool top = z >= shape_.height - zone;
    (top ? top_ : bottom_).push_back(static_cast<std::uint32_t>(i));
    p.flags[i] |= kVelocityDriven;  // at the zone speed: set_rate_factor below
    p.vel[i] = {};
    p.angvel[i] = {};
    in_zone[i] = 1;
  }
  if (top_.empty() || bottom_.empty()) throw Error("tension: an end zone holds no particle");
  set_rate_factor(sim, factor_);
  // The recovery zones: a bond with both ends in a zone cannot break (as a
  // zone material of high strength does in YADE, where a bond takes the
  // smaller strength of its two particles); a bond from a zone into the
  // free length can.
  InteractionStore& pairs = sim.interactions();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (pairs.kind[k] == InteractionKind::kBond && in_zone[pairs.i[k]] && in_zone[pairs.j[k]])
      pairs.unbreakable[k] = 1;
  // Lateral strain over the middle half of the free length.
  gauge_ = BandGauge(p, lo + mid - 0.25 * free_length_, lo + mid + 0.25 * free_length_);
}

void TensionTest::control(Simulation& sim) {
  // The zones move rigidly: their separation grows by 2 v dt a step.
  separation_ += 2.0 * factor_ * speed_ * sim.time_step();
}

void TensionTest::set_rate_factor(Simulation& sim, double factor) {
  factor_ = factor;
  ParticleStore& p = sim.particles();
  for (std::uint32_t i : top_) p.vel[i].z = factor_ * speed_;
  for (std::uint32_t i : bottom_) p.vel[i].z = -factor_ * speed_;
}

void TensionTest::save(ArchiveWriter& a) const {
  a.put(rate_);
  a.put(free_length_);
  a.put(speed_);
  a.put(factor_);
  a.put(separation_);
  a.put(top_);
  a.put(bottom_);
  gauge_.save(a);
}

void TensionTest::load(ArchiveReader& a) {
  a.get(rate_);
  a.get(free_length_);
  a.get(speed_);
  a.get(factor_);
  a.get(separation_);
  a.get(top_);
  a.get(bottom_);
  gauge_.load(a);
}

double TensionTest::axial_strain(const Simulation&) const {
  return separation_ / free_length_;
}

double TensionTest::axial_stress(const Simulation& sim) const {
  // The pull the specimen exerts back on each zone, averaged over the two.
  const ParticleStore& p = sim.particles();
  double top = 0.0, bottom = 0.0;
  for (std::uint32_t i : top_) top -= p.force[i].z;
  for (std::uint32_t i : bottom_) bottom += p.force[i].z;
  return 0.5 * (top + bottom) / shape_.cross_section();
}

void TensionTest::strains(const Simulation& sim, double& lateral, double& volumetric,
                          double& gauge_axial) const {
  double exx, eyy, ezz;
  gauge_.strains(sim, exx, eyy, ezz);
  lateral = 0.5 * (exx + eyy);  // tension positive: negative when the specimen necks
  volumetric = axial_strain(sim) + exx + eyy;
  gauge_axial = ezz;
}

}  // namespace rockdem
