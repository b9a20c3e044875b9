#include "lab/triaxial_test.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"
#include "physics/wall_law.hpp"

namespace rockdem {

TriaxialTest::TriaxialTest(const SpecimenShape& shape, const TriaxialOptions& options)
    : shape_(shape), options_(options), rate_(options.strain_rate) {
  require_triaxial_shape(shape);
  if (!(options.confining_stress >= 0.0))
    throw Error(
        fmt::format("triaxial: confining_stress = {} must be >= 0", options.confining_stress));
}

void TriaxialTest::setup(Simulation& sim) {
  const ParticleStore& p = sim.particles();
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi{-lo.x, -lo.y, -lo.z};
  double rmean = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p.pos[i][a] - p.radius[i]);
      hi[a] = std::max(hi[a], p.pos[i][a] + p.radius[i]);
    }
    rmean += p.radius[i];
  }
  rmean /= static_cast<double>(p.size());
  first_wall_ = sim.walls().size();
  for (int a = 0; a < 3; ++a) {
    for (int side : {+1, -1}) {
      Wall w;
      w.axis = a;
      w.side = side;
      w.position = side > 0 ? lo[a] : hi[a];
      w.friction = 0.0;
      sim.walls().push_back(w);
    }
    initial_[a] = hi[a] - lo[a];
  }
  sim.invalidate_neighbors();
  // Servo: a speed limit of a few times the axial loading speed (dilatant
  // specimens widen faster than they shorten near the peak), and the
  // stiffness of one contact while a wall touches nothing.
  if (rate_ <= 0.0)
    rate_ = quasi_static_strain_rate(sim.material(), initial_[2], options_.strain_per_transit);
  axial_speed_ = 0.5 * rate_ * initial_[2];
  ServoSettings servo;
  servo.gain = options_.servo_gain;
  servo.max_speed = 100.0 * axial_speed_;
  servo.fallback_stiffness = wall_law(sim.material(), rmean, 0.0).kn;
  servo_.fill(WallServo(servo));
  axial_stage_ = options_.confining_stress <= 0.0;
  if (axial_stage_) control(sim);
}

double TriaxialTest::extent(const Simulation& sim, int axis) const {
  const auto& w = sim.walls();
  const std::size_t low = first_wall_ + 2 * static_cast<std::size_t>(axis);
  return w[low + 1].position - w[low].position;
}

double TriaxialTest::area(const Simulation& sim, int axis) const {
  return extent(sim, (axis + 1) % 3) * extent(sim, (axis + 2) % 3);
}

double TriaxialTest::wall_stress(const Simulation& sim, int k) const {
  return sim.walls()[first_wall_ + k].normal_force / area(sim, k / 2);
}

void TriaxialTest::control(Simulation& sim) {
  const double dt = sim.time_step();
  const double s3 = options_.confining_stress;
  auto& walls = sim.walls();
  if (!axial_stage_) {
    bool all_close = true;
    for (int k = 0; k < 6; ++k) {
      servo_[k].control(walls[first_wall_ + k], area(sim, k / 2), s3, dt);
      all_close =
          all_close && std::abs(wall_stress(sim, k) - s3) <= options_.isotropic_tolerance * s3;
    }
    settled_steps_ = all_close ? settled_steps_ + 1 : 0;
    if (settled_steps_ < 200) return;
    // Isotropic stage done: start the axial loading from here.
    axial_stage_ = true;
    double v = 1.0;
    for (int a = 0; a < 3; ++a) v *= extent(sim, a) / initial_[a];
    iso_volumetric_ = 1.0 - v;
  }
  if (extent0_[2] == 0.0) {
    for (int a = 0; a < 3; ++a) extent0_[a] = extent(sim, a);
    const double bottom = walls[first_wall_ + 4].position, height = extent0_[2];
    gauge_ = BandGauge(sim.particles(), bottom + 0.25 * height, bottom + 0.75 * height);
  }
  for (int k = 0; k < 4; ++k) servo_[k].control(walls[first_wall_ + k], area(sim, k / 2), s3, dt);
  walls[first_wall_ + 4].velocity = +factor_ * axial_speed_;
  walls[first_wall_ + 5].velocity = -factor_ * axial_speed_;
}

void TriaxialTest::save(ArchiveWriter& a) const {
  a.put(rate_);
  a.put(servo_);
  a.put(extent0_);
  a.put(initial_);
  a.put(axial_stage_);
  a.put(settled_steps_);
  a.put(iso_volumetric_);
  a.put(axial_speed_);
  a.put(factor_);
  a.put(first_wall_);
  gauge_.save(a);
}

void TriaxialTest::load(ArchiveReader& a) {
  a.get(rate_);
  a.get(servo_);
  a.get(extent0_);
  a.get(initial_);
  a.get(axial_stage_);
  a.get(settled_steps_);
  a.get(iso_volumetric_);
  a.get(axial_speed_);
  a.get(factor_);
  a.get(first_wall_);
  gauge_.load(a);
}

double TriaxialTest::axial_strain(const Simulation& sim) const {
  return extent0_[2] > 0.0 ? 1.0 - extent(sim, 2) / extent0_[2] : 0.0;
}

double TriaxialTest::axial_stress(const Simulation& sim) const {
  return 0.5 * (wall_stress(sim, 4) + wall_stress(sim, 5));
}

double TriaxialTest::lateral_stress(const Simulation& sim) const {
  return 0.25 *
         (wall_stress(sim, 0) + wall_stress(sim, 1) + wall_stress(sim, 2) + wall_stress(sim, 3));
}

void TriaxialTest::strains(const Simulation& sim, double& lateral, double& volumetric,
                           double& gauge_axial) const {
  double exx, eyy, ezz;
  gauge_.strains(sim, exx, eyy, ezz);
  gauge_axial = gauge_.size() > 0 ? -ezz : std::numeric_limits<double>::quiet_NaN();
  const double ex = 1.0 - extent(sim, 0) / extent0_[0];
  const double ey = 1.0 - extent(sim, 1) / extent0_[1];
  lateral = 0.5 * (ex + ey);
  volumetric = axial_strain(sim) + ex + ey;
}

}  // namespace rockdem
