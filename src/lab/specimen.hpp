// A specimen ready for the lab: particles of a packing, bonded by
// interaction range (chosen directly, or found for a coordination number).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/affine_elasticity.hpp"
#include "engine/simulation.hpp"
#include "geometry/packing.hpp"

namespace rockdem {

// Which particles the coordination number N is counted over when gamma_int
// is chosen for it. The paper's N is over all of them. Particles near the
// surface lack the neighbours outside and have fewer bonds (about 10.4
// against 14 at N = 13), so holding that N while the spheres get smaller
// (fewer of them near the surface) gives the interior fewer bonds: 14.9 at
// 2 500 spheres, 14.2 at 10 000, 13.7 at 40 000 in the 50 mm granite prism
// (docs/resolution.md). Counting the interior only holds the interior's N.
enum class CoordinationOf { kAllParticles, kInterior };

struct BondingChoice {
  double gamma = 1.0;         // interaction range gamma_int
  double coordination = 0.0;  // when > 0, gamma is chosen to give this N instead
  CoordinationOf coordination_of = CoordinationOf::kAllParticles;
  // Largest overlap of two spheres the specimen may have, as a fraction of
  // the smaller radius: more means the packing is not a packing. By
  // default the limit a generated packing is held to (geometry/packing.hpp).
  double max_overlap = kMaxSettledOverlap;
};

struct Specimen {
  std::unique_ptr<Simulation> sim;
  SpecimenShape shape;
  double gamma = 1.0;
  double coordination = 0.0;  // N = 2 bonds / particles
  // N of the interior particles (interior_particles(), none: 0).
  double interior_coordination = 0.0;
  std::size_t interior_count = 0;
  std::size_t bonds = 0;
  double rmin = 0.0, rmax = 0.0;
  std::vector<std::string> warnings;
};

// The depth of the interior, 2 (Rmax + Rmin): the reach of a bond between
// two of the largest spheres at the paper's largest gamma_int (1 +
// Rmin/Rmax). Below it none of a particle's possible bond partners is cut
// away by the surface.
inline double interior_depth(double rmin, double rmax) {
  return 2.0 * (rmax + rmin);
}

// Flags the particles whose centre lies deeper than interior_depth() below
// the specimen's surface.
std::vector<char> interior_particles(const SpecimenShape& shape, const std::vector<Vec3>& pos,
                                     double rmin, double rmax);

// Fewest interior particles an interior N is held over; require_interior
// throws Error, naming the counts, when a specimen has fewer.
inline constexpr std::size_t kMinInteriorParticles = 10;
void require_interior(std::size_t interior, std::size_t spheres, double rmin, double rmax);

// The elasticity of the specimen's bonds under a uniform strain
// (engine/affine_elasticity.hpp) in its interior: the bonds whose midpoint
// lies deeper than 2 (Rmax + Rmin) below the surface, over the volume that
// deep, as the bulk of the rock; nullopt when fewer than 100 bonds lie
// that deep.
std::optional<AffineElasticity> interior_affine_elasticity(const Specimen& s,
                                                           const Material& material);

Specimen make_specimen(const Packing& packing, const Material& material,
                       const EngineOptions& engine, const BondingChoice& bonding);

}  // namespace rockdem
