#include "lab/specimen.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "engine/bonding.hpp"
#include "geometry/cell_grid.hpp"

namespace rockdem {

namespace {
constexpr double kMaxRadiusRatio = 50.0;
// Fewest interior bonds that make a bulk for the affine elasticity: a
// handful of directions is no isotropic rock (and can be singular).
constexpr std::size_t kMinAffineBonds = 100;
}  // namespace

Specimen make_specimen(const Packing& packing, const Material& material,
                       const EngineOptions& engine, const BondingChoice& bonding) {
  if (packing.size() == 0) throw Error("the specimen has no particles");
  Specimen s;
  s.shape = packing.shape;
  s.rmin = *std::min_element(packing.radius.begin(), packing.radius.end());
  s.rmax = *std::max_element(packing.radius.begin(), packing.radius.end());
  // The neighbour grid is sized by Rmax and the time step by Rmin: past
  // this ratio a step costs as if every sphere met every other.
  if (s.rmax > kMaxRadiusRatio * s.rmin)
    throw Error(fmt::format(
        "the spheres' radii range from {:.4g} to {:.4g} m (Rmax/Rmin = {:.3g}, at most {:g} "
        "here; rock models use 1.5-6): is a radius in other units?",
        s.rmin, s.rmax, s.rmax / s.rmin, kMaxRadiusRatio));
  // Lengths are in m. This model has no length scale of its own (no
  // gravity; rates per wave transit), so a specimen whose lengths were
  // given in mm (a packing file written so, or width = 50) gives the same
  // stresses and strains, and nothing would show the slip but its times.
  const double extent = std::max({s.shape.wx, s.shape.wy, s.shape.height});
  if (extent > kLargestLabSpecimen)
    s.warnings.push_back(fmt::format(
        "the specimen is {:.4g} x {:.4g} x {:.4g} m: lengths are in m (a packing file or a "
        "specimen size in mm makes it 1000 times as large: its stresses and strains come out "
        "the same, its times and rates in 1/s do not, and a test.strain_rate loads it 1000 "
        "times faster per wave transit)",
        s.shape.wx, s.shape.wy, s.shape.height));
  s.sim = std::make_unique<Simulation>(to_particles(packing, material.density), material, engine);
  for (const auto& [a, b] : find_pairs(packing.pos, packing.radius, 1.0, 0.0)) {
    const double ra = packing.radius[a], rb = packing.radius[b];
    const double overlap = ra + rb - norm(packing.pos[b] - packing.pos[a]);
    if (overlap > bonding.max_overlap * std::min(ra, rb))
      throw Error(fmt::format(
          "spheres {} and {} overlap by {:.3g} m, {:.1f} % of the smaller radius (more than "
          "specimen.max_overlap = {:g}): the packing is not a packing",
          a, b, overlap, 100 * overlap / std::min(ra, rb), bonding.max_overlap));
  }
  const ParticleStore& particles = s.sim->particles();
  const std::vector<char> interior = interior_particles(s.shape, particles.pos, s.rmin, s.rmax);
  s.interior_count = static_cast<std::size_t>(std::count(interior.begin(), interior.end(), 1));
  const bool by_interior = bonding.coordination_of == CoordinationOf::kInterior;
  if (bonding.coordination > 0.0 && by_interior)
    require_interior(s.interior_count, packing.size(), s.rmin, s.rmax);
  s.gamma = bonding.gamma;
  if (bonding.coordination > 0.0)
    s.gamma = by_interior ? gamma_for_coordination(particles, bonding.coordination, interior).gamma
                          : gamma_for_coordination(particles, bonding.coordination).gamma;
  if (s.gamma < 1.0) throw Error(fmt::format("gamma_int = {} must be >= 1", s.gamma));
  const double limit = gamma_limit(s.rmin, s.rmax);
  if (s.gamma > limit * (1.0 + 1e-9))
    s.warnings.push_back(fmt::format(
        "gamma_int = {:.4f} exceeds {:.4f}, the limit for this packing's radii (Rmax/Rmin = "
        "{:.3f} as made): spheres may lie "
        "between bonded pairs (paper Section 2.2)",
        s.gamma, limit, s.rmax / s.rmin));
  s.bonds = s.sim->bond(s.gamma);
  s.coordination = coordination_number(s.bonds, packing.size());
  if (s.interior_count > 0)
    s.interior_coordination = coordination_for_gamma(particles, s.gamma, interior);
  return s;
}

void require_interior(std::size_t interior, std::size_t spheres, double rmin, double rmax) {
  if (interior < kMinInteriorParticles)
    throw Error(fmt::format(
        "specimen.coordination_of = \"interior\": only {} of the {} spheres lie deeper than "
        "2 (Rmax + Rmin) = {:.3g} m below the surface (at least {} are needed); use more spheres "
        "or count N over all of them (\"all\")",
        interior, spheres, interior_depth(rmin, rmax), kMinInteriorParticles));
}

std::optional<AffineElasticity> interior_affine_elasticity(const Specimen& s,
                                                           const Material& material) {
  const double depth = interior_depth(s.rmin, s.rmax);
  const double volume = s.shape.volume_deeper_than(depth);
  if (volume <= 0.0) return std::nullopt;
  const ParticleStore& p = s.sim->particles();
  const auto deep = [&](const Vec3& x) { return s.shape.clearance(x) > depth; };
  const std::vector<AffineBond> bonds = affine_bonds(p, s.sim->interactions(), material, deep);
  if (bonds.size() < kMinAffineBonds) return std::nullopt;
  return affine_elasticity(bonds, volume);
}

std::vector<char> interior_particles(const SpecimenShape& shape, const std::vector<Vec3>& pos,
                                     double rmin, double rmax) {
  const double depth = interior_depth(rmin, rmax);
  std::vector<char> inside(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) inside[i] = shape.clearance(pos[i]) > depth ? 1 : 0;
  return inside;
}

}  // namespace rockdem
