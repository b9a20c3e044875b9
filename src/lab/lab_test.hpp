// What the three virtual laboratory tests share: the record of one sample of
// the run, the options every test has, and the interface the run loop
// drives (lab_run.hpp). Conventions of the records:
//  - compression tests (UCS, triaxial): compression positive, as in rock
//    mechanics: sigma1 = axial stress, eps1 = axial shortening,
//    eps3 = lateral strain (negative when the specimen bulges),
//    eps_v = eps1 + 2 eps3 (positive = contraction);
//  - direct tension: tension positive: sigma1 = tensile stress, eps1 =
//    elongation of the free length.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/serialize.hpp"
#include "engine/simulation.hpp"
#include "geometry/specimen_shape.hpp"
#include "lab/loading_rate.hpp"

namespace rockdem {

struct Measurement {
  std::uint64_t step = 0;
  double time = 0.0;          // [s]
  double axial_strain = 0.0;  // eps1
  // eps1 of the middle half by a gauge on its particles (NaN: none); the
  // platens' approach above includes the compliance of their contacts.
  double gauge_axial_strain = std::numeric_limits<double>::quiet_NaN();
  double lateral_strain = 0.0;  // eps3
  double volumetric_strain = 0.0;
  double axial_stress = 0.0;    // sigma1 [Pa], mean over the recording interval
  double lateral_stress = 0.0;  // sigma3 [Pa], mean over the recording interval
  std::size_t tensile_cracks = 0, shear_cracks = 0;
  double kinetic_energy = 0.0;  // [J]
  double unbalanced = 0.0;      // unbalanced-force ratio
  double rate_factor = 1.0;     // the loading rate over the test's base rate (loading_rate.hpp)
};

// The default loading rate: quasi-static means the specimen sees a tiny
// strain increment in the time a P wave needs to cross it (length L at
// speed sqrt(E_eq / rho)), so the default is a strain per transit, which
// keeps runs equally quasi-static whatever the specimen's size.
// The specimen's extent along the loading axis z: its lowest and highest
// sphere surfaces (a packing read from a file need not start at z = 0).
struct AxialExtent {
  double lo, hi;
};
inline AxialExtent axial_extent(const ParticleStore& p) {
  AxialExtent e{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.lo = std::min(e.lo, p.pos[i].z - p.radius[i]);
    e.hi = std::max(e.hi, p.pos[i].z + p.radius[i]);
  }
  return e;
}

// The slowest and the fastest rate_factor of a record ({1, 1} for none).
struct RateFactorRange {
  double slowest = 1.0, fastest = 1.0;
};
inline RateFactorRange rate_factor_range(const std::vector<Measurement>& series) {
  if (series.empty()) return {};
  RateFactorRange r{series.front().rate_factor, series.front().rate_factor};
  for (const Measurement& m : series) {
    r.slowest = std::min(r.slowest, m.rate_factor);
    r.fastest = std::max(r.fastest, m.rate_factor);
  }
  return r;
}

inline constexpr double kTensionStrainPerTransit = 2.0e-6;
inline constexpr double kCompressionStrainPerTransit = 4.0e-6;
// The time a P wave needs to cross a length of the bonded material.
inline double p_wave_transit_time(const Material& m, double length) {
  return length / std::sqrt(m.young_eq / m.density);
}
inline double quasi_static_strain_rate(const Material& m, double length,
                                       double strain_per_transit) {
  return strain_per_transit * std::sqrt(m.young_eq / m.density) / length;
}

struct LabOptions {
  double strain_rate = 0.0;       // axial strain rate [1/s]; 0 = the test's default
  double stop_fraction = 0.5;     // stop once the stress has fallen to this fraction of the peak
  double max_strain = 0.02;       // stop at this axial strain whatever happens
  double record_strain = 2.0e-6;  // axial strain between two records
  std::uint64_t max_steps = 50000000;
  // Step with fewer OpenMP threads while they are faster (a busy machine):
  // core/adaptive_threads.hpp. The results are the same either way.
  bool adapt_threads = true;
  // Fast while no bond breaks, slow in crack bursts (lab/loading_rate.hpp).
  LoadingRateOptions loading_rate;
};

class LabTest {
 public:
  virtual ~LabTest() = default;
  virtual std::string name() const = 0;
  // Walls, zones, velocities; called once, before the first step.
  virtual void setup(Simulation& sim) = 0;
  // Controllers after each step (servo walls, stage changes).
  virtual void control(Simulation& sim) = 0;
  // Axial strain now (cheap: every crack is stamped with it).
  virtual double axial_strain(const Simulation& sim) const = 0;
  // Instantaneous axial and lateral stress (averaged by the run loop).
  virtual double axial_stress(const Simulation& sim) const = 0;
  virtual double lateral_stress(const Simulation& sim) const = 0;
  // Lateral and volumetric strain now (may cost a pass over the particles),
  // and the axial strain of the middle half of the specimen read by a gauge
  // on its particles, in axial_strain()'s sign (NaN: the test has none).
  virtual void strains(const Simulation& sim, double& lateral, double& volumetric,
                       double& gauge_axial) const = 0;
  // False while a preparation stage (isotropic compression) runs: no record,
  // no stop rule.
  virtual bool loading() const { return true; }
  // The base axial strain rate [1/s] (the quasi-static default or the
  // configured rate) and the factor on it the loading runs at now: the
  // adaptive loading rate sets it between records.
  virtual double strain_rate() const = 0;
  virtual void set_rate_factor(Simulation& sim, double factor) = 0;
  // The quasi-static default rate of this test on this specimen [1/s], its
  // default strain per P-wave transit (after setup()): what a configured
  // rate is measured against.
  virtual double quasi_static_rate(const Material& m) const = 0;
  // The time a P wave needs to cross the specimen along the loading axis
  // (after setup()).
  virtual double transit_time(const Material& m) const = 0;
  // The test's own state for checkpoints (after setup()).
  virtual void save(ArchiveWriter& a) const = 0;
  virtual void load(ArchiveReader& a) = 0;
};

}  // namespace rockdem
