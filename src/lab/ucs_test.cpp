#include "lab/ucs_test.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"

namespace rockdem {

UcsTest::UcsTest(const SpecimenShape& shape, const UcsOptions& options)
    : shape_(shape), options_(options), rate_(options.strain_rate) {
  if (!(options.platen_friction >= 0.0))
    throw Error(fmt::format("ucs: platen_friction = {} must be >= 0", options.platen_friction));
}

void UcsTest::setup(Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const auto [lo, hi] = axial_extent(p);
  height0_ = hi - lo;
  if (rate_ <= 0.0)
    rate_ = quasi_static_strain_rate(sim.material(), height0_, options_.strain_per_transit);
  Wall bottom;
  bottom.axis = 2;
  bottom.side = +1;
  bottom.position = lo;
  bottom.friction = options_.platen_friction;
  Wall top = bottom;
  top.side = -1;
  top.position = hi;
  bottom_ = sim.walls().size();
  sim.walls().push_back(bottom);
  top_ = sim.walls().size();
  sim.walls().push_back(top);
  set_rate_factor(sim, factor_);  // the platens' speeds
  sim.invalidate_neighbors();
  const double mid = 0.5 * (lo + hi);
  gauge_ = BandGauge(p, mid - 0.25 * height0_, mid + 0.25 * height0_);
}

void UcsTest::save(ArchiveWriter& a) const {
  a.put(rate_);
  a.put(factor_);
  a.put(height0_);
  a.put(bottom_);
  a.put(top_);
  gauge_.save(a);
}

void UcsTest::load(ArchiveReader& a) {
  a.get(rate_);
  a.get(factor_);
  a.get(height0_);
  a.get(bottom_);
  a.get(top_);
  gauge_.load(a);
}

void UcsTest::set_rate_factor(Simulation& sim, double factor) {
  factor_ = factor;
  if (height0_ <= 0.0) return;  // not set up yet: setup() uses it
  const double speed = 0.5 * factor * rate_ * height0_;
  sim.walls()[bottom_].velocity = +speed;
  sim.walls()[top_].velocity = -speed;
}

double UcsTest::axial_strain(const Simulation& sim) const {
  const auto& w = sim.walls();
  return 1.0 - (w[top_].position - w[bottom_].position) / height0_;
}

double UcsTest::axial_stress(const Simulation& sim) const {
  const auto& w = sim.walls();
  return 0.5 * (w[top_].normal_force + w[bottom_].normal_force) / shape_.cross_section();
}

void UcsTest::strains(const Simulation& sim, double& lateral, double& volumetric,
                      double& gauge_axial) const {
  double exx, eyy, ezz;
  gauge_.strains(sim, exx, eyy, ezz);
  lateral = -0.5 * (exx + eyy);  // compression positive: negative when bulging
  volumetric = axial_strain(sim) - exx - eyy;
  gauge_axial = -ezz;
}

}  // namespace rockdem
