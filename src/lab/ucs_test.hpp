// Uniaxial compression between two rigid platens (paper Section 3.2, Fig.
// 4b): the platens approach at constant speed, with Coulomb friction mu
// against the particles (0.5 in the paper from Fig. 7 on); no lateral walls.
#pragma once

#include "lab/lab_test.hpp"
#include "lab/strain_gauge.hpp"

namespace rockdem {

struct UcsOptions {
  double platen_friction = 0.5;
  double strain_rate = 0.0;                                  // [1/s]; 0 = quasi-static default
  double strain_per_transit = kCompressionStrainPerTransit;  // the quasi-static default
};

class UcsTest final : public LabTest {
 public:
  UcsTest(const SpecimenShape& shape, const UcsOptions& options);

  std::string name() const override { return "ucs"; }
  void setup(Simulation& sim) override;
  void control(Simulation&) override {}
  double axial_strain(const Simulation& sim) const override;
  double axial_stress(const Simulation& sim) const override;
  double lateral_stress(const Simulation&) const override { return 0.0; }
  void strains(const Simulation& sim, double& lateral, double& volumetric,
               double& gauge_axial) const override;
  double strain_rate() const override { return rate_; }
  double quasi_static_rate(const Material& m) const override {
    return quasi_static_strain_rate(m, height0_, kCompressionStrainPerTransit);
  }
  double transit_time(const Material& m) const override { return p_wave_transit_time(m, height0_); }
  void set_rate_factor(Simulation& sim, double factor) override;
  void save(ArchiveWriter& a) const override;
  void load(ArchiveReader& a) override;

 private:
  SpecimenShape shape_;
  UcsOptions options_;
  double rate_;
  double factor_ = 1.0;  // on rate_ (set_rate_factor)
  double height0_ = 0.0;
  std::size_t bottom_ = 0, top_ = 1;  // wall indices
  BandGauge gauge_;
};

}  // namespace rockdem
