// Direct tension (paper Section 3.1, Fig. 4a): the particles of the two end
// zones move apart rigidly at constant speed, the free length between them
// starting with the matching linear velocity field; bonds within a zone
// cannot break (the paper's recovery zone), so failure happens in the free
// length.
#pragma once

#include <cstdint>
#include <vector>

#include "lab/lab_test.hpp"
#include "lab/strain_gauge.hpp"

namespace rockdem {

struct TensionOptions {
  double zone_fraction = 0.1;  // length of each end zone / specimen height
  double strain_rate = 0.0;    // over the free length [1/s]; 0 = quasi-static default
  double strain_per_transit = kTensionStrainPerTransit;  // the quasi-static default
};

class TensionTest final : public LabTest {
 public:
  TensionTest(const SpecimenShape& shape, const TensionOptions& options);

  std::string name() const override { return "tension"; }
  void setup(Simulation& sim) override;
  void control(Simulation& sim) override;
  double axial_strain(const Simulation& sim) const override;
  double axial_stress(const Simulation& sim) const override;
  double lateral_stress(const Simulation&) const override { return 0.0; }
  void strains(const Simulation& sim, double& lateral, double& volumetric,
               double& gauge_axial) const override;
  double strain_rate() const override { return rate_; }
  double quasi_static_rate(const Material& m) const override {
    return quasi_static_strain_rate(m, shape_.height, kTensionStrainPerTransit);
  }
  double transit_time(const Material& m) const override {
    return p_wave_transit_time(m, shape_.height);
  }
  void set_rate_factor(Simulation& sim, double factor) override;
  void save(ArchiveWriter& a) const override;
  void load(ArchiveReader& a) override;

  double free_length() const { return free_length_; }
  const std::vector<std::uint32_t>& top_zone() const { return top_; }
  const std::vector<std::uint32_t>& bottom_zone() const { return bottom_; }

 private:
  SpecimenShape shape_;
  TensionOptions options_;
  double rate_;
  double free_length_;
  double speed_ = 0.0;       // of each zone at the base rate [m/s]
  double factor_ = 1.0;      // on it (set_rate_factor)
  double separation_ = 0.0;  // how far the zones have moved apart [m]
  std::vector<std::uint32_t> top_, bottom_;
  BandGauge gauge_;
};

}  // namespace rockdem
