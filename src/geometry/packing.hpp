// Dense random sphere packings (the paper's specimen: ~10 000 spheres, radii
// uniform with Rmax/Rmin = 2, as dense as possible, Section 2.2 and 3).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "core/vec3.hpp"
#include "geometry/specimen_shape.hpp"

namespace rockdem {

struct Packing {
  std::vector<Vec3> pos;
  std::vector<double> radius;
  SpecimenShape shape;

  std::size_t size() const { return radius.size(); }
};

using PackingProgress = std::function<void(const std::string& what, std::uint64_t steps)>;

struct PackingOptions {
  std::size_t count = 10000;
  double radius_ratio = 2.0;  // Rmax / Rmin, radii uniform in between
  SpecimenShape shape;
  std::uint64_t seed = 1;
  // Confining pressure of the final frictionless assembly, relative to the
  // contact modulus. It sets the mean overlap (about 3 p/E of the radius).
  double pressure = 1.0e-4;
  // Floater elimination (Potyondy & Cundall 2004): spheres touching fewer
  // neighbours than this are enlarged until they do; 0 turns it off.
  int floater_contacts = 3;
  std::uint64_t max_steps = 400000;
  // The compaction keeps its spheres along a space-filling curve of their
  // starting places (faster); false keeps them in their random order. The
  // packing is the same bit for bit (a test holds it to that).
  bool store_along_curve = true;
  // The contact loop runs over SIMD packs of particles, a row per lane
  // (faster); false runs it one particle's row after another. The packing is
  // the same bit for bit (a test holds it to that).
  bool contact_packs = true;
  // Called now and then with what is being done (the phase and how far it
  // is, e.g. "settling at the target pressure: radius growth 0.4 % per 5000
  // steps, done below 0.1 %") and the steps so far.
  PackingProgress progress;
};

struct PackingReport {
  std::size_t count = 0;
  double rmin = 0.0, rmax = 0.0;
  double porosity = 0.0;      // measured away from the boundary
  double mean_overlap = 0.0;  // over touching pairs, relative to Rmin
  double max_overlap = 0.0;   // relative to Rmin
  double coordination = 0.0;  // N at gamma_int = 1
  std::uint64_t steps = 0;    // compaction steps
};

// Frictionless compaction by radius growth between fixed walls: random
// non-overlapping positions at low density, then all radii grow together
// while a damped frictionless dynamics (FIRE) relaxes the overlaps, the
// growth rate steered so that the assembly settles at the target pressure.
// Frictionless spheres jam at random close packing, the densest random
// state. Floaters are then eliminated as in Potyondy & Cundall (2004).
// Deterministic for a seed and independent of the thread count. Particles
// come out in space-filling-curve order.
Packing generate_packing(const PackingOptions& options, std::uint64_t* steps = nullptr);

// Puts the spheres in the order of a space-filling curve (Morton), so that
// neighbours, and so bonded pairs, are near in memory: the engine's speed,
// and its scaling over threads, depend on it. Generated packings come in
// this order; a packing read from a file is put in it too.
void sort_along_space_filling_curve(Packing& p);

// Porosity inside the shape shrunk by `margin` on every side: the fraction of
// the points of a regular lattice (`resolution` points along the shortest
// side of that region) that lie in no sphere.
double interior_porosity(const Packing& p, double margin, int resolution = 60);

struct OverlapStats {
  double mean = 0.0, max = 0.0;  // relative to Rmin
  std::size_t touching = 0;      // pairs with D <= Ra + Rb
};
OverlapStats overlap_stats(const Packing& p);

// The largest overlap a packing generate_packing returns may have, in Rmin;
// also the default of specimen.max_overlap, so a specimen takes every
// generated packing.
// A settled packing's overlaps are about 3 p/E on average and below 1 % of
// Rmin at the default pressure (0.75 % at most on the 10 000-sphere
// specimen); a few spheres grown against the walls by the floater
// elimination do not settle (10 in a 5 x 5 x 10 mm prism: 18 %).
inline constexpr double kMaxSettledOverlap = 0.05;

// Throws an Error naming the count and the prism when the packing's
// largest overlap exceeds kMaxSettledOverlap Rmin.
void require_settled(const Packing& p);

PackingReport describe_packing(const Packing& p, std::uint64_t steps = 0);

// Particles at rest with the packing's positions and radii and density rho.
ParticleStore to_particles(const Packing& p, double rho);

}  // namespace rockdem
