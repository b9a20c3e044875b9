#include "geometry/packing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>

#include <fmt/format.h>

#include "core/adaptive_threads.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "core/simd.hpp"
#include "core/units.hpp"
#include "geometry/cell_grid.hpp"
#include "geometry/space_filling_curve.hpp"

namespace rockdem {

namespace {

constexpr double kDenseFraction = 0.64;  // solid fraction of random close packing (estimate)
constexpr double kStartFraction = 0.25;  // random placement density
constexpr double kMaxGrowth = 1.0e-4;    // largest relative radius growth per step

void validate(const PackingOptions& o) {
  if (o.count == 0) throw Error("packing: count must be at least 1");
  if (!(o.radius_ratio >= 1.0))
    throw Error(fmt::format("packing: radius_ratio = {} must be >= 1", o.radius_ratio));
  if (!(o.shape.wx > 0 && o.shape.wy > 0 && o.shape.height > 0))
    throw Error("packing: the specimen dimensions must be positive");
  if (!(o.pressure > 0.0 && o.pressure < 1e-2))
    throw Error(fmt::format("packing: pressure = {} must be in (0, 0.01)", o.pressure));
}

// Neighbour lists of the compaction: pairs closer than the skin, stored
// both ways in compressed rows, rebuilt when the sum of the largest
// displacement and the radius growth could have closed the skin. Each row
// lists its neighbours in the order of their original numbers (`original`),
// the order in which a particle's contact forces are summed: which pairs
// beyond contact are listed, and when the lists are rebuilt, then change no
// bit of the packing (a pair apart adds nothing).
//
// The vector contact loop reads the same rows kPackWidth particles at a
// time: pack p's rows side by side (entry k of lane l at
// pack_list[pack_offset[p] + k * kPackWidth + l], lane l the row of
// particle p * kPackWidth + l), each padded to the pack's longest row with
// `pad`, the number of a sphere far away that touches nothing.
struct NeighborRows {
  std::vector<std::uint32_t> offset, list;
  std::vector<std::uint32_t> pack_offset, pack_list;
  std::vector<Vec3> reference;

  void build(std::span<const Vec3> pos, std::span<const double> r, double skin,
             const std::vector<std::uint32_t>& original, std::uint32_t pad) {
    const PairList pairs = find_pairs(pos, r, 1.0, skin);
    offset.assign(pos.size() + 1, 0);
    for (const auto& [a, b] : pairs) {
      ++offset[a + 1];
      ++offset[b + 1];
    }
    for (std::size_t i = 0; i < pos.size(); ++i) offset[i + 1] += offset[i];
    list.resize(offset.back());
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (const auto& [a, b] : pairs) {
      list[fill[a]++] = b;
      list[fill[b]++] = a;
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < pos.size(); ++i)
      std::sort(list.begin() + offset[i], list.begin() + offset[i + 1],
                [&](std::uint32_t x, std::uint32_t y) { return original[x] < original[y]; });
    reference.assign(pos.begin(), pos.end());
    build_packs(pad);
  }

  void build_packs(std::uint32_t pad) {
    const std::size_t packs = (offset.size() - 1) / kPackWidth;
    pack_offset.assign(packs + 1, 0);
    for (std::size_t p = 0; p < packs; ++p) {
      std::uint32_t longest = 0;
      for (std::size_t l = 0; l < kPackWidth; ++l) {
        const std::size_t i = p * kPackWidth + l;
        longest = std::max(longest, offset[i + 1] - offset[i]);
      }
      pack_offset[p + 1] = pack_offset[p] + longest * static_cast<std::uint32_t>(kPackWidth);
    }
    pack_list.assign(pack_offset.back(), pad);
    for (std::size_t p = 0; p < packs; ++p)
      for (std::size_t l = 0; l < kPackWidth; ++l) {
        const std::size_t i = p * kPackWidth + l;
        for (std::uint32_t k = 0; k < offset[i + 1] - offset[i]; ++k)
          pack_list[pack_offset[p] + k * kPackWidth + l] = list[offset[i] + k];
      }
  }
};

// Contact force of the walls on a sphere at x with radius r (E = 1).
Vec3 wall_force(const SpecimenShape& shape, const Vec3& x, double r, double& virial) {
  Vec3 f{};
  const double kn = 2.0 * r;
  auto plane = [&](int axis, double overlap, double sign) {
    if (overlap > 0.0) {
      f[axis] += sign * kn * overlap;
      virial += kn * overlap * (r - overlap);
    }
  };
  plane(2, r - x.z, +1.0);
  plane(2, r - (shape.height - x.z), -1.0);
  if (shape.is_cylinder()) {
    const double rc = 0.5 * shape.wx;
    const double dx = x.x - rc, dy = x.y - rc;
    const double rho = std::sqrt(dx * dx + dy * dy);
    const double overlap = rho + r - rc;
    if (overlap > 0.0 && rho > 0.0) {
      f.x -= kn * overlap * dx / rho;
      f.y -= kn * overlap * dy / rho;
      virial += kn * overlap * (r - overlap);
    }
  } else {
    plane(0, r - x.x, +1.0);
    plane(0, r - (shape.wx - x.x), -1.0);
    plane(1, r - x.y, +1.0);
    plane(1, r - (shape.wy - x.y), -1.0);
  }
  return f;
}

// The contact of a sphere with a neighbour (d from the neighbour to it,
// radii ri and rj, E = 1) added to its force f and its totals when they
// touch. T is double, or a SIMD pack with a particle per lane: one formula
// for the loop over rows and the loop over packs, so both give the same bits.
template <class T>
ROCKDEM_INLINE void add_contact(const Vec3T<T>& d, const T& ri, const T& rj, Vec3T<T>& f, T& virial,
                                T& contact, T& contacts) {
  using std::sqrt;
  const T reach = ri + rj;
  const T d2 = norm2(d);
  const auto touch = d2 < reach * reach;
  if (!any_of(touch)) return;
  const T dist = sqrt(d2);
  const T kn = 2.0 * ri * rj / reach;  // Eq. 2 with E = 1
  const T fn = kn * (reach - dist);
  const T s = fn / dist;
  where(touch, f.x) = f.x + s * d.x;
  where(touch, f.y) = f.y + s * d.y;
  where(touch, f.z) = f.z + s * d.z;
  where(touch, virial) = virial + 0.5 * fn * dist;  // each pair is seen from both sides
  where(touch, contact) = contact + 0.5 * fn;
  where(touch, contacts) = contacts + 0.5;
}

struct StepTotals {
  double virial = 0.0;     // sum of F . D over contacts (pairs counted once) and walls
  double resultant = 0.0;  // sum of |F_net|
  double contact = 0.0;    // sum of |F| over contacts seen from each particle
  double contacts = 0.0;
  StepTotals& operator+=(const StepTotals& o) {
    virial += o.virial;
    resultant += o.resultant;
    contact += o.contact;
    contacts += o.contacts;
    return *this;
  }
};

// Random sequential addition: each sphere at a random spot where it
// overlaps neither the boundary nor an earlier sphere. At the low starting
// density (solid fraction 0.25) a free spot is found in a few tries. Empty
// when a sphere finds none in 100 000 tries (a few hundred spheres or fewer:
// the boundary keeps the large ones' centres in a much smaller box).
std::vector<Vec3> place_without_overlap(const SpecimenShape& shape, const std::vector<double>& u,
                                        double s, Random& rng) {
  const std::size_t n = u.size();
  const double umax = *std::max_element(u.begin(), u.end());
  const double h = 2.0 * umax * s;
  const int nx = std::max(1, static_cast<int>(shape.wx / h)),
            ny = std::max(1, static_cast<int>(shape.wy / h)),
            nz = std::max(1, static_cast<int>(shape.height / h));
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx) * ny * nz);
  auto cell_index = [&](const Vec3& x, int& cx, int& cy, int& cz) {
    cx = std::clamp(static_cast<int>(x.x / shape.wx * nx), 0, nx - 1);
    cy = std::clamp(static_cast<int>(x.y / shape.wy * ny), 0, ny - 1);
    cz = std::clamp(static_cast<int>(x.z / shape.height * nz), 0, nz - 1);
  };
  std::vector<Vec3> pos(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = s * u[i];
    Vec3 x{};
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000) return {};
      x = {rng.uniform(r, shape.wx - r), rng.uniform(r, shape.wy - r),
           rng.uniform(r, shape.height - r)};
      if (shape.lateral_clearance(x) < r) continue;
      int cx, cy, cz;
      cell_index(x, cx, cy, cz);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int a = cx + dx, b = cy + dy, c = cz + dz;
            if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
            for (std::uint32_t j : cells[(static_cast<std::size_t>(c) * ny + b) * nx + a]) {
              const double reach = r + s * u[j];
              if (norm2(x - pos[j]) < reach * reach) {
                free = false;
                break;
              }
            }
          }
      if (free) break;
    }
    pos[i] = x;
    int cx, cy, cz;
    cell_index(x, cx, cy, cz);
    cells[(static_cast<std::size_t>(cz) * ny + cy) * nx + cx].push_back(
        static_cast<std::uint32_t>(i));
  }
  return pos;
}

// FIRE, the fast inertial relaxation engine (Bitzek et al. 2006): damped
// dynamics that steer the velocity toward the force and drop it whenever the
// assembly starts climbing in energy. It relaxes a jammed packing several
// times faster than local damping does. A step is: the sums below over all
// particles (deterministic), then `decide`, then `move` on every particle.
struct Fire {
  struct Sums {
    double fv = 0, vv = 0, ff = 0;  // F.v, v.v, F.F
    Sums& operator+=(const Sums& o) {
      fv += o.fv;
      vv += o.vv;
      ff += o.ff;
      return *this;
    }
  };
  static Sums of(const Vec3& force, const Vec3& vel) {
    return Sums{dot(force, vel), norm2(vel), norm2(force)};
  }

  double dt, dt_max, alpha = 0.1;
  int downhill = 0;
  double keep = 1.0, mix = 0.0;  // this step's velocity mixing
  Fire(double dt0, double dtmax) : dt(dt0), dt_max(dtmax) {}

  void decide(const Sums& s) {
    mix = 0.0;
    keep = 1.0;
    if (s.fv > 0.0) {
      keep = 1.0 - alpha;
      mix = s.ff > 0.0 ? alpha * std::sqrt(s.vv / s.ff) : 0.0;
      if (++downhill > 5) {
        dt = std::min(1.1 * dt, dt_max);
        alpha *= 0.99;
      }
    } else {
      keep = 0.0;
      dt *= 0.5;
      alpha = 0.1;
      downhill = 0;
    }
  }
  void move(Vec3& pos, Vec3& vel, const Vec3& force, double inv_mass) const {
    vel = keep * vel + mix * force;
    vel += (dt * inv_mass) * force;
    pos += dt * vel;
  }
};

// The compaction state and its dynamics: frictionless spheres in units
// E = 1, rho = 1 between the specimen's walls. Only the final statics
// matter, so every particle gets the mass of the smallest one (the large
// ones then relax as fast as the small ones).
//
// The spheres are placed at random, so in their original order neighbours
// lie anywhere in memory. They are stored along a space-filling curve of
// their starting places instead (neighbours near in memory: 5 % faster on 2
// threads at 10 000 spheres, nothing measurable on 1), while every sum runs
// in the original order: the packing is the same, bit for bit, as in the
// original order. The interface speaks original numbers.
class Compactor {
 public:
  Compactor(const SpecimenShape& shape, const std::vector<Vec3>& pos, const std::vector<double>& r,
            double rmin_final, bool along_curve, bool contact_packs)
      : shape_(shape),
        original_(along_curve ? morton_order(pos) : std::vector<std::uint32_t>(pos.size())),
        slot_(pos.size()),
        n_(pos.size()),
        packs_(contact_packs ? n_ / kPackWidth : 0),
        pos_(n_ + 1, kFar),  // the last: the rows' padding
        vel_(n_),
        force_(n_),
        r_(n_ + 1, 0.0),
        sums_(n_),
        inv_mass_(1.0 / (4.0 / 3.0 * kPi * rmin_final * rmin_final * rmin_final)),
        skin_(0.2 * rmin_final),
        fire_(0.2 * rmin_final, 0.5 * rmin_final) {  // about half the critical step
    if (!along_curve) std::iota(original_.begin(), original_.end(), 0u);
    for (std::size_t k = 0; k < pos.size(); ++k) {
      slot_[original_[k]] = static_cast<std::uint32_t>(k);
      pos_[k] = pos[original_[k]];
      r_[k] = r[original_[k]];
    }
    build_rows();
  }

  // One step: neighbour check, contact forces, FIRE update, in one
  // parallel region (five regions, one per loop, each forked and joined a
  // team). The sums run over blocks of the original order as
  // deterministic_sum's do (core/parallel.hpp).
  StepTotals step() {
    const std::size_t n = n_;
    // A gap may have closed by two displacements plus the growth of two radii.
    if (2.0 * std::sqrt(moved2_) + 2.0 * grown_since_build_ > skin_) {
      build_rows();
      grown_since_build_ = 0.0;
    }
    const std::size_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
    block_totals_.assign(blocks, StepTotals{});
    block_fire_.assign(blocks, Fire::Sums{});
    StepTotals tot;
    moved2_ = 0.0;
#pragma omp parallel
    step_on_team(blocks, tot);
    ++steps_;
    threads_.step_done();
    return tot;
  }

  // GCC 12 reports a false -Wmaybe-uninitialized inside its own
  // _mm512_sqrt_pd (the undefined pass-through of the masked builtin) once
  // contact_forces_pack is compiled (from here to its end).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  // The step's work for each member of the team.
  void step_on_team(std::size_t blocks, StepTotals& tot) {
    const std::size_t n = n_, packs = packs_;
#pragma omp for schedule(static) nowait
    for (std::size_t p = 0; p < packs; ++p) contact_forces_pack(p);
#pragma omp for schedule(static)
    for (std::size_t i = packs * kPackWidth; i < n; ++i) {
      StepTotals t;
      Vec3 f{};
      contact_forces(i, f, t);
      finish_particle(i, f, t);
    }
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      StepTotals t;
      Fire::Sums fire;
      for (std::size_t i = b * kReductionBlock; i < std::min(n, (b + 1) * kReductionBlock); ++i) {
        const std::uint32_t k = slot_[i];
        // A random line, often the other core's: asked for 16 particles ahead.
        if (i + 16 < n) __builtin_prefetch(&sums_[slot_[i + 16]]);
        t += sums_[k].totals;
        fire += sums_[k].fire;
      }
      block_totals_[b] = t;
      block_fire_[b] = fire;
    }
#pragma omp single
    tot = sum_blocks_and_decide();
    double moved2 = 0.0;
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      fire_.move(pos_[i], vel_[i], force_[i], inv_mass_);
      moved2 = std::max(moved2, norm2(pos_[i] - rows_.reference[i]));
    }
#pragma omp critical(rockdem_compaction_moved)
    moved2_ = std::max(moved2_, moved2);  // a maximum: the same in any order
  }

  // The blocks' sums in order; FIRE's decision from its own.
  StepTotals sum_blocks_and_decide() {
    StepTotals tot;
    Fire::Sums fire;
    for (std::size_t b = 0; b < block_totals_.size(); ++b) {
      tot += block_totals_[b];
      fire += block_fire_[b];
    }
    fire_.decide(fire);
    return tot;
  }

  double pressure(const StepTotals& t) const {
    return t.virial / (3.0 * shape_.volume());
  }

  // Stored particle i's force and totals, from its contact forces f and t:
  // the walls' added, then the resultant.
  ROCKDEM_INLINE void finish_particle(std::size_t i, Vec3 f, StepTotals t) {
    f += wall_force(shape_, pos_[i], r_[i], t.virial);
    force_[i] = f;
    t.resultant = norm(f);
    // Lines the other core read in the last step's sums: taken for writing
    // ahead. Field by field: a struct built on the stack and copied whole
    // made the loads wait on its narrower stores (23 s against 15 s on 1
    // thread for the packing).
    if (i + 8 < n_) __builtin_prefetch(&sums_[i + 8], 1);
    ParticleSums& s = sums_[i];
    s.totals.virial = t.virial;
    s.totals.resultant = t.resultant;
    s.totals.contact = t.contact;
    s.totals.contacts = t.contacts;
    const Fire::Sums fire = Fire::of(f, vel_[i]);
    s.fire.fv = fire.fv;
    s.fire.vv = fire.vv;
    s.fire.ff = fire.ff;
  }

  // The contact forces on the kPackWidth stored particles of pack p, one per
  // lane, each lane running through its own row in the row's order with
  // add_contact, so every lane's sums are contact_forces' (below), bit for
  // bit. About twice as
  // fast as one row after another, whose contact test is a branch taken at
  // random and whose square root and divisions form one chain.
  void contact_forces_pack(std::size_t p) {
    const std::size_t i0 = p * kPackWidth;
    const Vec3T<Pack> xi{gather([&](std::size_t l) { return pos_[i0 + l].x; }),
                         gather([&](std::size_t l) { return pos_[i0 + l].y; }),
                         gather([&](std::size_t l) { return pos_[i0 + l].z; })};
    const Pack ri(&r_[i0], stdx::element_aligned);
    Vec3T<Pack> f{Pack(0.0), Pack(0.0), Pack(0.0)};
    Pack virial(0.0), contact(0.0), contacts(0.0);
    for (std::uint32_t e = rows_.pack_offset[p]; e < rows_.pack_offset[p + 1]; e += kPackWidth) {
      const std::uint32_t* j = &rows_.pack_list[e];
      add_contact<Pack>(xi - gather3(pos_.data(), j), ri, gather1(r_.data(), j), f, virial, contact,
                        contacts);
    }
    for (std::size_t l = 0; l < kPackWidth; ++l) {
      StepTotals t;
      t.virial = virial[l];
      t.contact = contact[l];
      t.contacts = contacts[l];
      finish_particle(i0 + l, {f.x[l], f.y[l], f.z[l]}, t);
    }
  }
#pragma GCC diagnostic pop

  // The contact forces on stored particle i, added to f and t in the order
  // of its row. (SIMD packs of the row, with the sums taken lane by lane,
  // gave the same bits and were 10 % slower on 3 000 spheres.)
  void contact_forces(std::size_t i, Vec3& f, StepTotals& t) const {
    for (std::uint32_t e = rows_.offset[i]; e < rows_.offset[i + 1]; ++e) {
      const std::uint32_t j = rows_.list[e];
      add_contact<double>(pos_[i] - pos_[j], r_[i], r_[j], f, t.virial, t.contact, t.contacts);
    }
  }

  // Scales every radius by factor (the padding's 0 stays 0).
  void scale_radii(double factor) {
    double rmax = 0.0;
    for (double& x : r_) {
      x *= factor;
      rmax = std::max(rmax, x);
    }
    grown_since_build_ += std::max(0.0, (factor - 1.0) / factor * rmax);
  }
  // Sets the radius of original particle i (floater elimination).
  void set_radius(std::size_t i, double r) {
    const std::uint32_t k = slot_[i];
    grown_since_build_ += std::max(0.0, r - r_[k]);
    r_[k] = r;
  }

  // How many spheres each sphere touches, in the original order.
  std::vector<int> touching() const {
    std::vector<int> stored(n_, 0);
    for (const auto& [a, b] : find_pairs(stored_pos(), stored_radius(), 1.0, 0.0)) {
      ++stored[a];
      ++stored[b];
    }
    return in_original_order(std::span<const int>(stored));
  }

  // Positions and radii in the original order.
  std::vector<Vec3> pos() const {
    return in_original_order(stored_pos());
  }
  std::vector<double> radius() const {
    return in_original_order(stored_radius());
  }
  std::uint64_t steps() const {
    return steps_;
  }

 private:
  // The stored spheres without the rows' padding.
  std::span<const Vec3> stored_pos() const {
    return {pos_.data(), n_};
  }
  std::span<const double> stored_radius() const {
    return {r_.data(), n_};
  }
  void build_rows() {
    rows_.build(stored_pos(), stored_radius(), skin_, original_, static_cast<std::uint32_t>(n_));
  }

  // A place no sphere comes near (the padding's; d2 stays finite).
  static constexpr Vec3 kFar{1e100, 1e100, 1e100};

  template <class T>
  std::vector<T> in_original_order(std::span<const T> stored) const {
    std::vector<T> out(stored.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = stored[slot_[i]];
    return out;
  }

  SpecimenShape shape_;
  std::vector<std::uint32_t> original_, slot_;  // stored k holds original_[k]; i is at slot_[i]
  std::size_t n_;                               // spheres; pos_ and r_ hold one more, the padding
  std::size_t packs_;                           // the contact loop's packs (the rest row by row)
  std::vector<Vec3> pos_, vel_, force_;
  std::vector<double> r_;
  // This step's sums of each stored particle, one cache line each: the
  // block sums read them in the original order, a random order across the
  // threads' shares (three lines a particle, totals, force and velocity, made
  // 2 threads slower than 1 once the contact loop was vectorised).
  struct alignas(64) ParticleSums {
    StepTotals totals;
    Fire::Sums fire;
  };
  std::vector<ParticleSums> sums_;
  std::vector<StepTotals> block_totals_;
  std::vector<Fire::Sums> block_fire_;
  double moved2_ = 0.0;  // the largest squared displacement since the lists were built
  double inv_mass_, skin_;
  Fire fire_;
  NeighborRows rows_;
  double grown_since_build_ = 0.0;
  std::uint64_t steps_ = 0;
  // A small packing's steps are a few microseconds: two threads spend them
  // at barriers (800 spheres: 10.9 s on 2 threads, 5.0 s on 1), and a busy
  // machine makes it worse. The packing is the same for any count.
  AdaptiveThreads threads_{thread_count()};
};

// The radii grow at a rate steered by the pressure error (a servo on the
// radii, like PFC's radius expansion): fast while loose, slowing to a crawl
// as the jammed assembly reaches the target. Done when the pressure is on
// target and the slow densification of the jammed assembly has nearly
// stopped (under 0.1 % radius growth in 5000 steps).
void compact_to_pressure(Compactor& c, const PackingOptions& o, double s_dense, double s) {
  std::uint64_t steady = 0;
  double s_checkpoint = s, growth = 1.0;
  for (std::uint64_t step = 0;; ++step) {
    if (c.steps() >= o.max_steps)
      throw Error(fmt::format("packing: did not settle in {} steps", o.max_steps));
    const StepTotals tot = c.step();
    const double error = 1.0 - c.pressure(tot) / o.pressure;
    const double factor = 1.0 + kMaxGrowth * std::clamp(error, -1.0, 1.0);
    c.scale_radii(factor);
    s *= factor;
    if (step % 100 == 0) {
      steady = std::abs(error) < 0.05 ? steady + 1 : 0;
      if (step % 5000 == 0) {
        growth = s / s_checkpoint - 1.0;
        s_checkpoint = s;
        if (steady >= 50 && growth < 1e-3) return;
      }
    }
    // Two phases, said as they are: the radii grow towards the dense
    // estimate (a fraction), then the jammed assembly settles (no fraction
    // is known; the growth rate that ends it is).
    if (o.progress && step % 1000 == 0) {
      if (s < 0.98 * s_dense && steady == 0)
        o.progress(fmt::format("growing the spheres: {:.0f} %", 100 * std::min(1.0, s / s_dense)),
                   c.steps());
      else
        o.progress(fmt::format("settling at the target pressure: radius growth {:.2f} % per "
                               "5000 steps, done below 0.10 %",
                               100 * growth),
                   c.steps());
    }
  }
}

// Floater elimination, step 4 of Potyondy & Cundall's (2004) bonded-particle
// genesis: a sphere touching fewer than `needed` neighbours would be a loose
// grain of the rock, so it grows (1 % per round, never beyond rmax) while
// the assembly relaxes and the pressure servo keeps the pressure at target,
// until it touches enough. Returns the number of floaters left.
std::size_t eliminate_floaters(Compactor& c, const PackingOptions& o, int needed, double rmax) {
  std::size_t floaters = 0;
  for (int round = 0; round < 100; ++round) {
    const std::vector<double> r = c.radius();
    const std::vector<int> touching = c.touching();
    floaters = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (touching[i] >= needed || r[i] >= rmax) continue;
      c.set_radius(i, std::min(1.005 * r[i], rmax));
      ++floaters;
    }
    if (floaters == 0) break;
    if (o.progress)
      o.progress(fmt::format("floaters: {} spheres touch fewer than {} neighbours (round {}, "
                             "at most 100)",
                             floaters, needed, round + 1),
                 c.steps());
    for (int k = 0; k < 200; ++k) {
      const StepTotals tot = c.step();
      const double error = 1.0 - c.pressure(tot) / o.pressure;
      c.scale_radii(1.0 + 0.1 * kMaxGrowth * std::clamp(error, -1.0, 1.0));
    }
  }
  return floaters;
}

}  // namespace

Packing generate_packing(const PackingOptions& o, std::uint64_t* steps_out) {
  validate(o);
  const SpecimenShape& shape = o.shape;
  const std::size_t n = o.count;
  Random rng(o.seed);

  // Radii in units of Rmin first, then one common scale s = Rmin.
  std::vector<double> u(n);
  double sum_u3 = 0.0;
  for (double& x : u) {
    x = 1.0 + (o.radius_ratio - 1.0) * rng.uniform();
    sum_u3 += x * x * x;
  }
  const double s_dense = std::cbrt(kDenseFraction * shape.volume() / (4.0 / 3.0 * kPi * sum_u3));
  if (2.0 * o.radius_ratio * s_dense > std::min({shape.wx, shape.wy, shape.height}))
    throw Error(
        fmt::format("packing: {} spheres do not fit across the {} (largest diameter {:g} m)", n,
                    shape.describe(), 2.0 * o.radius_ratio * s_dense));

  // Placed at the starting density, or, where that fails, at a lower one
  // (a fifth lower each time): the compaction grows the radii from wherever
  // they start. Only few-sphere specimens ever need it, and a packing placed
  // at the first try is the one it always was.
  double s = s_dense * std::cbrt(kStartFraction / kDenseFraction);
  std::vector<Vec3> placed = place_without_overlap(shape, u, s, rng);
  for (int retry = 0; placed.empty(); ++retry) {
    if (retry == 10)
      throw Error(fmt::format(
          "packing: {} spheres with Rmax/Rmin {} could not be placed apart in the {}, even at a "
          "solid fraction of {:.3f}: too few spheres for the specimen (use more, or a smaller "
          "radius_ratio)",
          n, o.radius_ratio, shape.describe(), kDenseFraction * std::pow(s / s_dense, 3.0)));
    s *= std::cbrt(0.8);
    placed = place_without_overlap(shape, u, s, rng);
  }
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = s * u[i];
  Compactor c(shape, placed, r, s_dense, o.store_along_curve, o.contact_packs);
  compact_to_pressure(c, o, s_dense, s);
  if (o.floater_contacts > 0) {
    const std::vector<double> radii = c.radius();
    const double rmin_now = *std::min_element(radii.begin(), radii.end());
    eliminate_floaters(c, o, o.floater_contacts, o.radius_ratio * rmin_now);
  }
  if (o.progress) o.progress("done", c.steps());
  if (steps_out) *steps_out = c.steps();

  Packing out;
  out.shape = shape;
  out.pos = c.pos();
  out.radius = c.radius();
  sort_along_space_filling_curve(out);
  require_settled(out);
  return out;
}

void sort_along_space_filling_curve(Packing& p) {
  const std::vector<std::uint32_t> order = morton_order(p.pos);
  Packing sorted;
  sorted.shape = p.shape;
  sorted.pos.resize(p.size());
  sorted.radius.resize(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    sorted.pos[k] = p.pos[order[k]];
    sorted.radius[k] = p.radius[order[k]];
  }
  p = std::move(sorted);
}

double interior_porosity(const Packing& p, double margin, int resolution) {
  const SpecimenShape& sh = p.shape;
  const Vec3 lo{margin, margin, margin};
  const Vec3 hi{sh.wx - margin, sh.wy - margin, sh.height - margin};
  const double shortest = std::min({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  if (!(shortest > 0.0)) throw Error("interior_porosity: the margin leaves no interior");
  // Samples spaced a resolution-th of the shortest side, at most 16
  // resolution^3 of them (a slender box is sampled more coarsely).
  double h = shortest / resolution;
  const double cap = 16.0 * std::pow(resolution, 3.0);
  const double wanted = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z) / (h * h * h);
  if (wanted > cap) h *= std::cbrt(wanted / cap);
  const int nx = static_cast<int>((hi.x - lo.x) / h), ny = static_cast<int>((hi.y - lo.y) / h),
            nz = static_cast<int>((hi.z - lo.z) / h);
  CellGrid grid;
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  grid.build(p.pos, 2.0 * rmax);

  struct Count {
    double inside = 0, total = 0;
    Count& operator+=(const Count& o) {
      inside += o.inside;
      total += o.total;
      return *this;
    }
  };
  const std::size_t columns = static_cast<std::size_t>(nx) * ny;
  const Count c = deterministic_sum<Count>(columns, [&](std::size_t col) {
    Count k;
    const int ix = static_cast<int>(col % nx), iy = static_cast<int>(col / nx);
    for (int iz = 0; iz < nz; ++iz) {
      const Vec3 x{lo.x + (ix + 0.5) * h, lo.y + (iy + 0.5) * h, lo.z + (iz + 0.5) * h};
      if (sh.is_cylinder() && sh.lateral_clearance(x) < margin) continue;
      bool in = false;
      grid.for_each_near(x, [&](std::uint32_t j) {
        if (!in && norm2(x - p.pos[j]) <= p.radius[j] * p.radius[j]) in = true;
      });
      k.total += 1;
      if (in) k.inside += 1;
    }
    return k;
  });
  return c.total > 0 ? 1.0 - c.inside / c.total : 0.0;
}

OverlapStats overlap_stats(const Packing& p) {
  OverlapStats st;
  if (p.size() == 0) return st;
  const double rmin = *std::min_element(p.radius.begin(), p.radius.end());
  const PairList touching = find_pairs(p.pos, p.radius, 1.0, 0.0);
  double sum = 0.0;
  for (const auto& [a, b] : touching) {
    const double ov = (p.radius[a] + p.radius[b] - norm(p.pos[b] - p.pos[a])) / rmin;
    sum += ov;
    st.max = std::max(st.max, ov);
  }
  st.touching = touching.size();
  st.mean = touching.empty() ? 0.0 : sum / static_cast<double>(touching.size());
  return st;
}

void require_settled(const Packing& p) {
  const double max = overlap_stats(p).max;
  if (max > kMaxSettledOverlap)
    throw Error(fmt::format(
        "packing: {} spheres did not settle in the {}: they overlap by up to {:.1f} % of Rmin "
        "(a settled packing stays below 1 %, a specimen refuses more than {:g} %): too few "
        "spheres for a packing (use more)",
        p.size(), p.shape.describe(), 100.0 * max, 100.0 * kMaxSettledOverlap));
}

PackingReport describe_packing(const Packing& p, std::uint64_t steps) {
  PackingReport rep;
  rep.count = p.size();
  if (p.size() == 0) return rep;
  rep.rmin = *std::min_element(p.radius.begin(), p.radius.end());
  rep.rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const OverlapStats ov = overlap_stats(p);
  rep.mean_overlap = ov.mean;
  rep.max_overlap = ov.max;
  rep.coordination = 2.0 * static_cast<double>(ov.touching) / static_cast<double>(p.size());
  const double margin = 2.0 * rep.rmax;
  const double shortest = std::min({p.shape.wx, p.shape.wy, p.shape.height});
  rep.porosity = shortest > 4.0 * margin ? interior_porosity(p, margin) : interior_porosity(p, 0.0);
  rep.steps = steps;
  return rep;
}

}  // namespace rockdem

namespace rockdem {

ParticleStore to_particles(const Packing& p, double rho) {
  ParticleStore ps;
  ps.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) ps.add(p.pos[i], p.radius[i], rho);
  return ps;
}

}  // namespace rockdem
