// A specimen ready for the lab: particles of a packing, bonded by
// interaction range (chosen directly, or found for a coordination number).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "geometry/packing.hpp"

namespace rockdem {

struct BondingChoice {
  double gamma = 1.0;         // interaction range gamma_int
  double coordination = 0.0;  // when > 0, gamma is chosen to give this N instead
  // Largest overlap of two spheres the specimen may have, as a fraction of
  // the smaller radius: more means the packing is not a packing.
  double max_overlap = 0.05;
};

struct Specimen {
  std::unique_ptr<Simulation> sim;
  SpecimenShape shape;
  double gamma = 1.0;
  double coordination = 0.0;  // N = 2 bonds / particles
  std::size_t bonds = 0;
  double rmin = 0.0, rmax = 0.0;
  std::vector<std::string> warnings;
};

Specimen make_specimen(const Packing& packing, const Material& material,
                       const EngineOptions& engine, const BondingChoice& bonding);

}  // namespace rockdem
