// Triaxial compression in a true-triaxial cell (paper Section 3.4, Fig. 4b):
// six rigid frictionless walls. An isotropic stage brings all six to the
// confining stress by servo control; then the two axial walls approach at
// constant speed while the four lateral walls hold sigma3 by servo.
// Strains are counted from the start of the axial stage; the gauge on the
// middle half (strain_gauge.hpp) reads eps1 away from the axial walls'
// contacts, set on the particles there at that moment.
#pragma once

#include <array>
#include <string>

#include "core/error.hpp"
#include "lab/lab_test.hpp"
#include "lab/servo.hpp"
#include "lab/strain_gauge.hpp"

namespace rockdem {

struct TriaxialOptions {
  double confining_stress = 5.0e6;  // sigma3 [Pa]
  double strain_rate = 0.0;         // axial [1/s]; 0 = quasi-static default
  double strain_per_transit = kCompressionStrainPerTransit;  // the quasi-static default
  double servo_gain = 0.5;
  double isotropic_tolerance = 0.01;  // relative error of every wall to end the isotropic stage
};

// Refuses a specimen of a shape the triaxial test cannot run on, saying why
// after `context` (what asked for the test): it holds sigma3 with four flat
// lateral walls, so it needs a prism. (Inline: the config reader checks it,
// and links without the lab.)
inline void require_triaxial_shape(const SpecimenShape& shape, const std::string& context = "") {
  if (shape.is_cylinder())
    throw Error(context +
                "the triaxial test needs a prism specimen: it holds sigma3 with four flat "
                "lateral walls, which a cylinder does not fit (specimen.shape = \"prism\"; a "
                "cylinder takes the tension and ucs tests)");
}

class TriaxialTest final : public LabTest {
 public:
  TriaxialTest(const SpecimenShape& shape, const TriaxialOptions& options);

  std::string name() const override { return "triaxial"; }
  void setup(Simulation& sim) override;
  void control(Simulation& sim) override;
  double axial_strain(const Simulation& sim) const override;
  double axial_stress(const Simulation& sim) const override;
  double lateral_stress(const Simulation& sim) const override;
  void strains(const Simulation& sim, double& lateral, double& volumetric,
               double& gauge_axial) const override;
  bool loading() const override { return axial_stage_; }
  double strain_rate() const override { return rate_; }
  double quasi_static_rate(const Material& m) const override {
    return quasi_static_strain_rate(m, initial_[2], kCompressionStrainPerTransit);
  }
  double transit_time(const Material& m) const override {
    return p_wave_transit_time(m, initial_[2]);
  }
  void set_rate_factor(Simulation&, double factor) override { factor_ = factor; }
  void save(ArchiveWriter& a) const override;
  void load(ArchiveReader& a) override;

  // Stress on wall k (0..5 = x-, x+, y-, y+, z-, z+) [Pa].
  double wall_stress(const Simulation& sim, int k) const;
  // Strain of the isotropic stage (volumetric, compression positive).
  double isotropic_volumetric_strain() const { return iso_volumetric_; }

 private:
  double extent(const Simulation& sim, int axis) const;
  double area(const Simulation& sim, int axis) const;

  SpecimenShape shape_;
  TriaxialOptions options_;
  double rate_;
  std::array<WallServo, 6> servo_;
  std::array<double, 3> extent0_{};  // at the start of the axial stage
  std::array<double, 3> initial_{};  // at setup
  bool axial_stage_ = false;
  int settled_steps_ = 0;
  double iso_volumetric_ = 0.0;
  double axial_speed_ = 0.0;  // of each platen at the base rate
  double factor_ = 1.0;       // on it (set_rate_factor)
  std::size_t first_wall_ = 0;
  BandGauge gauge_;  // the middle half, from the start of the axial stage
};

}  // namespace rockdem
