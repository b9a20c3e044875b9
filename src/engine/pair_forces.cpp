#include "engine/pair_forces.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#if defined(__AVX512VL__)
#include <immintrin.h>
#endif

#include "core/parallel.hpp"
#include "core/simd.hpp"
#include "physics/pair_kinematics.hpp"

namespace rockdem {

namespace {

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The force stage runs over blocks of slots. A first, vector pass evaluates
// the law for a SIMD pack of slots at a time (8 with AVX-512): kinematics,
// trial shear force (Eq. 5) and, for the common cases, the final forces:
// an intact bond inside its limits, a contact that stays closed and does
// not slide, a neighbour apart (after the peak most slots are broken
// bonds). The slots that need the branches of the law (a limit reached, a
// new contact, a contact opening, a large turn, the softening history) are
// flagged and the second pass applies the scalar law to them alone.
// Both passes use the same formulas (physics/*.hpp, templated on the
// scalar type), and element-wise IEEE arithmetic gives the same bits in a
// pack and in a double (tests/test_pair_forces.cpp).
constexpr std::size_t kBlock = 128;

// Above EngineOptions::direct_sums_above slots (default 250 000) the arrays
// no longer fit in the last-level cache. Then (1) the slot forces go
// straight into the particle sums instead of through memory, and (2) the
// particles j of the slots (in space-filling-curve order, not in memory
// order) would come from memory at random, so the vector pass asks for
// those of the slots kPrefetchSlots ahead. Below, every slot's output is
// stored and each particle summed after the barrier (no thread waits for
// another's slots), and prefetching only costs time. Same sums either way.
// (Measured in bench/RESULTS.md.)
constexpr std::size_t kPrefetchSlots = 64;
// And their slot state kStreamAhead slots ahead: with a dozen streams at
// once (the slot arrays, the particles i) the hardware prefetcher falls
// behind out of cache; asking for the lines evenly, pack by pack, saves
// 7 % of the step at 10^6 spheres (asked for as a burst per block it saved
// nothing; in cache it costs 1 %). Measured in bench/RESULTS.md.
constexpr std::size_t kStreamAhead = 256;
static_assert(kBlock % kPackWidth == 0);

// What the vector pass leaves for the scalar one, and what both leave for
// the sums (out of cache; in cache the vector pass writes its slots' rows
// itself): per slot of the block, the force F on j (i gets -F), m = n x F
// and the two arms (torques -arm_i m on i, -arm_j m on j; both arms lie
// along n because the contact point is on the line of centres).
struct BlockScratch {
  // The separations (physics/pair_kinematics.hpp) of the packs' slots.
  alignas(64) double dx[kBlock], dy[kBlock], dz[kBlock];
  alignas(64) double dvx[kBlock], dvy[kBlock], dvz[kBlock];
  alignas(64) double dpx[kBlock], dpy[kBlock], dpz[kBlock];  // d_prev: kept, not computed twice
  alignas(64) double inv_d[kBlock], inv_prev[kBlock];
  // The kinematics and trial shear force of every slot.
  alignas(64) double dist[kBlock];
  alignas(64) double nx[kBlock], ny[kBlock], nz[kBlock];
  alignas(64) double fx[kBlock], fy[kBlock], fz[kBlock];  // trial shear force on j
  alignas(64) double kn[kBlock];
  alignas(64) double ra[kBlock], rb[kBlock];  // radii of i and j (the packs' slots only)
  alignas(64) bool small[kBlock];             // the series of carry_shear_force_small hold
  std::uint32_t todo[kBlock];                 // slots (block offsets) left to the scalar law
  std::size_t todo_count = 0;
  // The outputs, column by column: out of cache every slot's, added to the
  // particles at once; in cache only the scalar law's (the vector pass
  // stores its slots' rows itself), copied to the step's stored outputs.
  alignas(64) double force_x[kBlock], force_y[kBlock], force_z[kBlock];
  alignas(64) double moment_x[kBlock], moment_y[kBlock], moment_z[kBlock];
  alignas(64) double arm_i[kBlock], arm_j[kBlock];

  void set_output(std::size_t q, const Vec3& f, const Vec3& m, double ai, double aj) {
    force_x[q] = f.x;
    force_y[q] = f.y;
    force_z[q] = f.z;
    moment_x[q] = m.x;
    moment_y[q] = m.y;
    moment_z[q] = m.z;
    arm_i[q] = ai;
    arm_j[q] = aj;
  }
};

// The trial shear force (Eq. 5) from the kinematics; T = double or Pack.
template <class T>
ROCKDEM_INLINE Vec3T<T> trial_shear(const LawConstants& law, const PairKinematicsT<T>& kin,
                                    const T& kn, const Vec3T<T>& fs_old) {
  return carry_shear_force_small<T>(fs_old, kin.previous_normal, kin.normal, kin.twist) -
         (kn * law.inv_kn_ks) * kin.shear_increment;
}

// Asks for both cache lines a particle's Vec3 may lie on: with 24-byte
// elements a quarter of them straddle two lines (measured: 7 % of the step
// at 10^6 spheres, bench/RESULTS.md).
ROCKDEM_INLINE void prefetch_vec3(const Vec3* v) {
  const char* first = reinterpret_cast<const char*>(v);
  __builtin_prefetch(first);
  __builtin_prefetch(first + sizeof(Vec3) - 1);
}

// The state of slot k: called once per pack of 8 slots, that is a new line
// of each double array every call (the narrower arrays repeat a line, which
// costs nothing). Written out, not as a loop: GCC 12 dropped such a loop of
// prefetches here (check the disassembly when changing this).
ROCKDEM_INLINE void prefetch_slot_state(const InteractionStore& s, std::size_t k) {
  __builtin_prefetch(s.d_eq.data() + k);
  __builtin_prefetch(s.shear_x.data() + k);
  __builtin_prefetch(s.shear_y.data() + k);
  __builtin_prefetch(s.shear_z.data() + k);
  __builtin_prefetch(s.i.data() + k);
  __builtin_prefetch(s.j.data() + k);
  __builtin_prefetch(s.max_opening.data() + k);
  __builtin_prefetch(s.kind.data() + k);
  __builtin_prefetch(s.unbreakable.data() + k);
}

// GCC 12 reports a false -Wmaybe-uninitialized inside its own
// _mm512_sqrt_pd (the undefined pass-through of the masked builtin) once
// the kinematics are inlined here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// The vector pass over a block runs in three loops over its packs: the
// separations (the square roots and divisions), then the rest of the
// kinematics and the trial shear force (Eq. 5), then the law's common
// cases. Each loop's body is short enough for the core to overlap the
// long-latency chain of several packs; in one loop (some 850 instructions
// a pack) each pack's chain of square roots and divisions held up the rest
// (bench/RESULTS.md).
template <bool kPrefetch>
ROCKDEM_INLINE void separation_packs(const ParticleStore& p, const InteractionStore& s, double dt,
                                     std::size_t begin, std::size_t end, BlockScratch& out) {
  const std::uint32_t* ii = s.i.data();
  const std::uint32_t* jj = s.j.data();
  const double* rad = p.radius.data();
  constexpr auto aligned = stdx::element_aligned;
  for (std::size_t k = begin; k < end; k += kPackWidth) {
    const std::size_t q = k - begin;
    const std::uint32_t* a = ii + k;
    const std::uint32_t* b = jj + k;
    if (kPrefetch && k + kPrefetchSlots + kPackWidth <= s.size()) {
      for (std::size_t l = 0; l < kPackWidth; ++l) {
        const std::uint32_t ahead = jj[k + kPrefetchSlots + l];
        prefetch_vec3(p.pos.data() + ahead);
        prefetch_vec3(p.vel.data() + ahead);
        prefetch_vec3(p.angvel.data() + ahead);
        __builtin_prefetch(rad + ahead);
        prefetch_vec3(p.force.data() + ahead);
        prefetch_vec3(p.torque.data() + ahead);
        __builtin_prefetch(s.first_source.data() + ahead);
      }
      if (k + kStreamAhead < s.size()) prefetch_slot_state(s, k + kStreamAhead);
    }
    const PairSeparationT<Pack> sep = pair_separation<Pack>(
        gather3_sorted(p.pos.data(), p.size(), a), gather3_rows(p.pos.data(), b),
        gather3_sorted(p.vel.data(), p.size(), a), gather3_rows(p.vel.data(), b), dt);
    sep.d.x.copy_to(out.dx + q, aligned);
    sep.d.y.copy_to(out.dy + q, aligned);
    sep.d.z.copy_to(out.dz + q, aligned);
    sep.dv.x.copy_to(out.dvx + q, aligned);
    sep.dv.y.copy_to(out.dvy + q, aligned);
    sep.dv.z.copy_to(out.dvz + q, aligned);
    sep.d_prev.x.copy_to(out.dpx + q, aligned);
    sep.d_prev.y.copy_to(out.dpy + q, aligned);
    sep.d_prev.z.copy_to(out.dpz + q, aligned);
    sep.distance.copy_to(out.dist + q, aligned);
    sep.inv_d.copy_to(out.inv_d + q, aligned);
    sep.inv_prev.copy_to(out.inv_prev + q, aligned);
  }
}

ROCKDEM_INLINE void kinematics_packs(const ParticleStore& p, const InteractionStore& s,
                                     const LawConstants& law, double dt, std::size_t begin,
                                     std::size_t end, BlockScratch& out) {
  const std::uint32_t* ii = s.i.data();
  const std::uint32_t* jj = s.j.data();
  const double* rad = p.radius.data();
  constexpr auto aligned = stdx::element_aligned;
  for (std::size_t k = begin; k < end; k += kPackWidth) {
    const std::size_t q = k - begin;
    const std::uint32_t* a = ii + k;
    const std::uint32_t* b = jj + k;
    const PairSeparationT<Pack> sep{
        {Pack(out.dx + q, aligned), Pack(out.dy + q, aligned), Pack(out.dz + q, aligned)},
        {Pack(out.dvx + q, aligned), Pack(out.dvy + q, aligned), Pack(out.dvz + q, aligned)},
        {Pack(out.dpx + q, aligned), Pack(out.dpy + q, aligned), Pack(out.dpz + q, aligned)},
        Pack(out.dist + q, aligned),
        Pack(out.inv_d + q, aligned),
        Pack(out.inv_prev + q, aligned)};
    const Pack ra = gather1(rad, a);
    const Pack rb = gather1(rad, b);
    const Vec3T<Pack> fs_old{Pack(&s.shear_x[k], aligned), Pack(&s.shear_y[k], aligned),
                             Pack(&s.shear_z[k], aligned)};
    const PairKinematicsT<Pack> kin =
        pair_kinematics<Pack>(sep, ra, rb, gather3_rows(p.angvel.data(), a),
                              gather3_rows(p.angvel.data(), b), dt, law.contact_point_arms);
    const Pack kn = law.normal_stiffness(ra, rb);
    const Vec3T<Pack> fs = trial_shear<Pack>(law, kin, kn, fs_old);
    ra.copy_to(out.ra + q, aligned);
    rb.copy_to(out.rb + q, aligned);
    kin.normal.x.copy_to(out.nx + q, aligned);
    kin.normal.y.copy_to(out.ny + q, aligned);
    kin.normal.z.copy_to(out.nz + q, aligned);
    fs.x.copy_to(out.fx + q, aligned);
    fs.y.copy_to(out.fy + q, aligned);
    fs.z.copy_to(out.fz + q, aligned);
    kn.copy_to(out.kn + q, aligned);
    small_turn<Pack>(kin.previous_normal, kin.normal, kin.twist).copy_to(out.small + q, aligned);
  }
}

// The common cases of the law for the packs of [begin, end), from the
// kinematics in the scratch: forces out and state kept where the slot is
// finished, the rest listed in out.todo for the scalar law. The outputs go
// to the scratch's columns, or (in cache, rows not null) straight to the
// step's stored outputs, a row a slot, with |F| when force_norm is asked;
// the rows of the slots left to the scalar law are provisional there, and
// store_todo writes them again.
ROCKDEM_INLINE void common_case_packs(InteractionStore& s, const LawConstants& law,
                                      std::size_t begin, std::size_t end, BlockScratch& out,
                                      SlotOutput* rows, double* force_norm) {
  constexpr auto aligned = stdx::element_aligned;
  // The common case can be finished here only for the brittle law: the
  // softening law keeps a history the scalar pass updates.
  const bool brittle = law.zeta <= 0.0;
  for (std::size_t k = begin; k < end; k += kPackWidth) {
    const std::size_t q = k - begin;
    const Pack ra(out.ra + q, aligned), rb(out.rb + q, aligned);
    const Pack distance(out.dist + q, aligned);
    const Vec3T<Pack> normal{Pack(out.nx + q, aligned), Pack(out.ny + q, aligned),
                             Pack(out.nz + q, aligned)};
    const Vec3T<Pack> fs{Pack(out.fx + q, aligned), Pack(out.fy + q, aligned),
                         Pack(out.fz + q, aligned)};
    const Pack kn(out.kn + q, aligned);
    const stdx::native_simd_mask<double> small(out.small + q, aligned);
    const Pack kind = bytes_to_pack(reinterpret_cast<const std::uint8_t*>(s.kind.data() + k));
    const Pack fixed = bytes_to_pack(s.unbreakable.data() + k);  // 0 or 1
    const Pack un = Pack(&s.d_eq[k], aligned) - distance;        // Eq. 8
    const Pack fn = kn * un;                                     // Eq. 1
    const Pack rmin = stdx::min(ra, rb);
    const Pack r2 = rmin * rmin;
    // An intact bond within its limits (Eqs. 1, 3, 6), or an unbreakable one.
    const Pack fs_max = fn * law.tan_b + law.c_pi * r2;  // Eq. 6
    const auto within =
        (fn >= -(law.t_pi * r2)) & (fs_max >= 0.0) & (norm2(fs) <= fs_max * fs_max);  // Eqs. 3, 6
    auto bond_done =
        (kind == static_cast<double>(InteractionKind::kBond)) & small & ((fixed == 1.0) | within);
    if (!brittle) bond_done = decltype(bond_done)(false);
    // A frictional contact that stays closed and does not slide (Eq. 7):
    // after the peak most slots are broken bonds, contacts or apart.
    const Pack fc_max = fn * law.tan_c;
    const auto contact_done = (kind == static_cast<double>(InteractionKind::kContact)) & small &
                              (un >= 0.0) & (fc_max >= 0.0) & (norm2(fs) <= fc_max * fc_max);
    // A neighbour that does not touch: no force, no state.
    const auto apart = (kind == static_cast<double>(InteractionKind::kNone)) & (distance > ra + rb);
    const auto holds = bond_done | contact_done;  // the trial shear force is the new one
    const auto done = holds | apart;

    // Finished slots: forces and torques out, shear force kept. These are
    // the scalar pass's formulas, so either pass gives the same bits.
    Vec3T<Pack> f = fn * normal + fs;
    Vec3T<Pack> m = cross(normal, f);
    Pack la = contact_arm_a(distance, ra, rb);  // b's is D - la
    Pack lb = distance - la;
    where(apart, f.x) = 0.0;
    where(apart, f.y) = 0.0;
    where(apart, f.z) = 0.0;
    where(apart, m.x) = 0.0;
    where(apart, m.y) = 0.0;
    where(apart, m.z) = 0.0;
    where(apart, la) = 0.0;
    where(apart, lb) = 0.0;
    stdx::where(holds, fs.x).copy_to(&s.shear_x[k], aligned);  // the others keep theirs
    stdx::where(holds, fs.y).copy_to(&s.shear_y[k], aligned);
    stdx::where(holds, fs.z).copy_to(&s.shear_z[k], aligned);
    if (rows != nullptr) {
      store_transposed({f.x, f.y, f.z, m.x, m.y, m.z, la, lb}, &rows[k].force_x);
      if (force_norm != nullptr) norm(f).copy_to(force_norm + k, stdx::element_aligned);
    } else {
      f.x.copy_to(out.force_x + q, aligned);
      f.y.copy_to(out.force_y + q, aligned);
      f.z.copy_to(out.force_z + q, aligned);
      m.x.copy_to(out.moment_x + q, aligned);
      m.y.copy_to(out.moment_y + q, aligned);
      m.z.copy_to(out.moment_z + q, aligned);
      la.copy_to(out.arm_i + q, aligned);
      lb.copy_to(out.arm_j + q, aligned);
    }
    if (all_of(done)) continue;
    for (std::size_t l = 0; l < kPackWidth; ++l)
      if (!done[l]) out.todo[out.todo_count++] = static_cast<std::uint32_t>(q + l);
  }
}

template <bool kPrefetch>
void vector_pass(const ParticleStore& p, InteractionStore& s, const LawConstants& law, double dt,
                 std::size_t begin, std::size_t end, BlockScratch& out, SlotOutput* rows,
                 double* force_norm) {
  out.todo_count = 0;
  const std::size_t packs_end = begin + (end - begin) / kPackWidth * kPackWidth;
  separation_packs<kPrefetch>(p, s, dt, begin, packs_end, out);
  kinematics_packs(p, s, law, dt, begin, packs_end, out);
  common_case_packs(s, law, begin, packs_end, out, rows, force_norm);
  const std::uint32_t* ii = s.i.data();
  const std::uint32_t* jj = s.j.data();
  const double* rad = p.radius.data();
  // The tail of the last block, one slot at a time, all by the scalar law.
  for (std::size_t k = packs_end; k < end; ++k) {
    const std::size_t q = k - begin;
    const std::uint32_t a = ii[k], b = jj[k];
    const PairKinematics kin =
        pair_kinematics<double>(p.pos[a], p.pos[b], rad[a], rad[b], p.vel[a], p.vel[b], p.angvel[a],
                                p.angvel[b], dt, law.contact_point_arms);
    const double kn = law.normal_stiffness(rad[a], rad[b]);
    const Vec3 fs = trial_shear<double>(law, kin, kn, s.shear_force(k));
    out.dist[q] = kin.distance;
    out.nx[q] = kin.normal.x;
    out.ny[q] = kin.normal.y;
    out.nz[q] = kin.normal.z;
    out.fx[q] = fs.x;
    out.fy[q] = fs.y;
    out.fz[q] = fs.z;
    out.kn[q] = kn;
    out.small[q] = small_turn<double>(kin.previous_normal, kin.normal, kin.twist);
    out.todo[out.todo_count++] = static_cast<std::uint32_t>(q);
  }
}

#pragma GCC diagnostic pop

void scalar_pass(const ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                 double dt, std::size_t begin, BlockScratch& in, std::vector<SlotEvent>& events) {
  for (std::size_t t = 0; t < in.todo_count; ++t) {
    const std::size_t q = in.todo[t];
    const std::size_t k = begin + q;
    const std::uint32_t a = pairs.i[k], b = pairs.j[k];
    PairState s = pairs.state(k);
    const double ra = p.radius[a], rb = p.radius[b];
    if (s.kind == InteractionKind::kNone) {
      // A neighbour within the skin: does it touch yet? (gamma_int = 1
      // after the first step, Section 2.2.) A new contact, also one where a
      // bond broke while its spheres overlap, starts at its current distance,
      // with zero force: no lock-in stress (Section 2.1; YADE's JCFpm sets
      // initD = penetrationDepth on a fresh interaction).
      if (in.dist[q] > ra + rb) {
        in.set_output(q, {}, {}, 0.0, 0.0);
        continue;
      }
      s = PairState{};
      s.kind = InteractionKind::kContact;
      s.d_eq = in.dist[q];
    }
    const Vec3 n{in.nx[q], in.ny[q], in.nz[q]};
    const PairLaw pl = law.pair(ra, rb, in.kn[q]);
    Vec3 fs{in.fx[q], in.fy[q], in.fz[q]};
    if (!in.small[q]) {  // a large turn in one step: the exact carry
      const PairKinematics kin =
          pair_kinematics<double>(p.pos[a], p.pos[b], ra, rb, p.vel[a], p.vel[b], p.angvel[a],
                                  p.angvel[b], dt, law.contact_point_arms);
      fs = trial_shear_force(pl, s, kin);
    }
    double fn = 0.0;
    const PairEvent ev = apply_limits(pl, s, s.d_eq - in.dist[q], fs, fn);
    pairs.set_state(k, s);
    const Vec3 f = fn * n + s.shear_force;
    const Vec3 m = cross(n, f);
    const double la = contact_arm_a(in.dist[q], ra, rb);  // b's is D - la
    in.set_output(q, f, m, la, in.dist[q] - la);
    if (ev != PairEvent::kNone)
      events.push_back({static_cast<std::uint32_t>(k), ev, n,
                        contact_point<double>(p.pos[a], n, in.dist[q], ra, rb)});
  }
}

// Contiguous particle ranges, each with about its split's fraction of the
// slots.
void split_by_slots(const InteractionStore& s, std::size_t n, const BalancedSplit& split,
                    std::vector<ThreadShare>& shares) {
  const std::size_t threads = split.shares();
  shares.assign(threads, {});
  const std::size_t slots = s.size();
  for (std::size_t t = 0; t < threads; ++t) {
    const auto from =
        std::lower_bound(s.i_begin.begin(), s.i_begin.begin() + n, split.boundary(t, slots));
    shares[t].first = t == 0 ? 0 : static_cast<std::size_t>(from - s.i_begin.begin());
    if (t > 0) shares[t - 1].end = shares[t].first;
  }
  shares.back().end = n;
}

// Out of cache, whether the thread of share t adds the slot forces straight
// into particle q as it goes: q is its own and no slot of q belongs to an
// earlier thread. Such slots come first in q's sum but are computed
// concurrently, so q is summed after the barrier from the kept outputs.
ROCKDEM_INLINE bool adds_directly(const InteractionStore& s, const ThreadShare& t, std::size_t q) {
  return q < t.end && s.first_source[q] >= t.first;
}

// The sum of the particle whose slots as i are being added: they are
// contiguous, so it is kept in registers from its first such slot to its
// last (it already holds the slots where the particle is j, which all come
// earlier).
struct RunningSum {
  std::size_t particle = SIZE_MAX;
  Vec3 force, torque;

  void flush(ParticleStore& p) const {
    if (particle == SIZE_MAX) return;
    p.force[particle] = force;
    p.torque[particle] = torque;
  }
};

// Adds the forces and torques of the block's slots to their particles, in
// slot order. A particle's sum is therefore: first its slots as j (their i
// is smaller, so they come earlier), then its slots as i, the same order
// for any thread count.
void add_block(ParticleStore& p, const InteractionStore& s, const ThreadShare& t, std::size_t begin,
               std::size_t end, const BlockScratch& in, RunningSum& run,
               std::vector<KeptSlot>& kept, std::uint32_t* kept_at, double* force_norm) {
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t q = k - begin;
    const std::uint32_t a = s.i[k], b = s.j[k];
    const Vec3 f{in.force_x[q], in.force_y[q], in.force_z[q]};
    const Vec3 m{in.moment_x[q], in.moment_y[q], in.moment_z[q]};
    const bool to_a = adds_directly(s, t, a), to_b = adds_directly(s, t, b);
    if (to_b) {
      p.force[b] += f;
      p.torque[b] -= in.arm_j[q] * m;
    }
    if (to_a) {
      if (run.particle != a) {
        run.flush(p);
        run = {a, p.force[a], p.torque[a]};
      }
      run.force -= f;
      run.torque -= in.arm_i[q] * m;
    }
    if (!(to_a && to_b)) {
      kept_at[k] = static_cast<std::uint32_t>(kept.size());
      kept.push_back({static_cast<std::uint32_t>(k), in.arm_i[q], in.arm_j[q], f, m});
    }
    if (force_norm != nullptr) force_norm[k] = norm(f);
  }
}

// In cache: the outputs of the slots the scalar law finished, to the step's
// stored outputs over the vector pass's provisional rows, and |F| of each.
void store_todo(std::size_t begin, const BlockScratch& in, SlotOutput* out, double* force_norm) {
  for (std::size_t t = 0; t < in.todo_count; ++t) {
    const std::size_t q = in.todo[t];
    out[begin + q] = {in.force_x[q],  in.force_y[q],  in.force_z[q], in.moment_x[q],
                      in.moment_y[q], in.moment_z[q], in.arm_i[q],   in.arm_j[q]};
    if (force_norm != nullptr)
      force_norm[begin + q] = norm(Vec3{in.force_x[q], in.force_y[q], in.force_z[q]});
  }
}

// force[q] and torque[q]: the sum over q's slots in the order add_block
// uses (the slots where q is j, then the contiguous ones where q is i), of
// the outputs output_of(k) returns, stored (in cache) or kept (out of cache).
template <class OutputOf>
ROCKDEM_INLINE void sum_slots(ParticleStore& p, const InteractionStore& s, std::size_t q,
                              OutputOf output_of) {
  Vec3 f{0.0, 0.0, 0.0}, torque{0.0, 0.0, 0.0};
  for (std::uint32_t e = s.j_offset[q]; e < s.j_offset[q + 1]; ++e) {
    const KeptSlot o = output_of(s.j_slot[e]);
    f += o.force;
    torque -= o.arm_j * o.moment;
  }
  for (std::uint32_t k = s.i_begin[q]; k < s.i_begin[q + 1]; ++k) {
    const KeptSlot o = output_of(k);
    f -= o.force;
    torque -= o.arm_i * o.moment;
  }
  p.force[q] = f;
  p.torque[q] = torque;
}

// sum_slots for the stored outputs (in cache), four lanes at a time: (Fx,
// Fy, Fz) and (mx, my, mz) each in one register, the fourth lane zero. Each
// lane does the scalar code's additions and products in its order, so the
// sums have the same bits.
ROCKDEM_INLINE void sum_stored_slots(ParticleStore& p, const InteractionStore& s, std::size_t q,
                                     const SlotOutput* out) {
#if defined(__AVX512VL__)
  __m256d f = _mm256_setzero_pd(), torque = _mm256_setzero_pd();
  for (std::uint32_t e = s.j_offset[q]; e < s.j_offset[q + 1]; ++e) {
    const SlotOutput& o = out[s.j_slot[e]];
    f = _mm256_add_pd(f, _mm256_maskz_load_pd(0x7, &o.force_x));
    torque = _mm256_sub_pd(
        torque, _mm256_mul_pd(_mm256_set1_pd(o.arm_j), _mm256_maskz_loadu_pd(0x7, &o.moment_x)));
  }
  for (std::uint32_t k = s.i_begin[q]; k < s.i_begin[q + 1]; ++k) {
    const SlotOutput& o = out[k];
    f = _mm256_sub_pd(f, _mm256_maskz_load_pd(0x7, &o.force_x));
    torque = _mm256_sub_pd(
        torque, _mm256_mul_pd(_mm256_set1_pd(o.arm_i), _mm256_maskz_loadu_pd(0x7, &o.moment_x)));
  }
  _mm256_mask_storeu_pd(&p.force[q].x, 0x7, f);
  _mm256_mask_storeu_pd(&p.torque[q].x, 0x7, torque);
#else
  sum_slots(p, s, q, [&](std::uint32_t k) {
    const SlotOutput& o = out[k];
    return KeptSlot{k,
                    o.arm_i,
                    o.arm_j,
                    {o.force_x, o.force_y, o.force_z},
                    {o.moment_x, o.moment_y, o.moment_z}};
  });
#endif
}

// The slots of share t in blocks of kBlock (block boundaries fixed by the
// slot index). Out of cache each block is computed and at once added to
// its particles while its outputs are in the L1 cache, so the slot forces
// never go to memory; in cache the outputs are written to the step's
// stored outputs (by the vector pass, a pack's eight rows transposed in
// registers, and by store_todo for the scalar law's slots) for the sums
// after the barrier.
void compute_share(ParticleStore& p, InteractionStore& pairs, const LawConstants& law, double dt,
                   InteractionStageScratch& work, std::size_t w, BlockScratch& scratch,
                   std::vector<SlotEvent>& events, double* force_norm) {
  const ThreadShare& t = work.shares[w];
  const bool direct = work.direct;
  std::size_t zeroed = t.first;  // the sums of [t.first, zeroed) are started
  auto start_sums_to = [&](std::size_t stop) {
    for (; zeroed < stop; ++zeroed) {
      p.force[zeroed] = {0.0, 0.0, 0.0};
      p.torque[zeroed] = {0.0, 0.0, 0.0};
    }
  };
  RunningSum run;
  const std::size_t end = pairs.i_begin[t.end];
  for (std::size_t b = pairs.i_begin[t.first]; b < end;) {
    const std::size_t stop = std::min(end, (b / kBlock + 1) * kBlock);
    if (direct) {
      const std::uint32_t reach = *std::max_element(pairs.j.begin() + b, pairs.j.begin() + stop);
      start_sums_to(std::min<std::size_t>(t.end, reach + 1));  // every particle the block adds to
      vector_pass<true>(p, pairs, law, dt, b, stop, scratch, nullptr, nullptr);  // into the scratch
      scalar_pass(p, pairs, law, dt, b, scratch, events);
      add_block(p, pairs, t, b, stop, scratch, run, work.kept[w], work.kept_at.data(), force_norm);
    } else {
      vector_pass<false>(p, pairs, law, dt, b, stop, scratch, work.outputs.data(), force_norm);
      scalar_pass(p, pairs, law, dt, b, scratch, events);
      store_todo(b, scratch, work.outputs.data(), force_norm);
    }
    b = stop;
  }
  if (direct) {
    run.flush(p);
    start_sums_to(t.end);  // particles without slots
  }
}

// The kept output of slot k: in the list of the share that owns its i.
const KeptSlot& kept_slot(const InteractionStore& s, const InteractionStageScratch& work,
                          std::uint32_t k) {
  const std::size_t a = s.i[k];
  std::size_t owner = 0;
  while (owner + 1 < work.shares.size() && work.shares[owner + 1].first <= a) ++owner;
  return work.kept[owner][work.kept_at[k]];
}

}  // namespace

std::size_t InteractionStageScratch::bytes() const {
  std::size_t b = kept_at.capacity() * sizeof(std::uint32_t);
  for (const auto& v : kept) b += v.capacity() * sizeof(KeptSlot);
  for (const auto& v : waiting) b += v.capacity() * sizeof(std::uint32_t);
  b += outputs.capacity() * sizeof(SlotOutput);
  return b;
}

void interaction_stage(ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                       double dt, std::vector<SlotEvent>& events, InteractionStageScratch& work,
                       std::size_t direct_sums_above, double* slot_force_norm) {
  const std::size_t first_new = events.size();
  // The shares are fixed by the thread count asked for; a smaller team
  // (OpenMP may give one) takes several each.
  std::vector<ThreadShare>& shares = work.shares;
  const auto threads = static_cast<std::size_t>(thread_count());
  work.compute_split.resize(threads);
  work.sum_split.resize(threads);
  split_by_slots(pairs, p.size(), work.compute_split, shares);
  work.direct = pairs.size() > direct_sums_above;
  work.kept.resize(shares.size());
  work.waiting.resize(shares.size());
  if (work.direct && work.kept_at.size() < pairs.size()) work.kept_at.resize(pairs.size());
  if (!work.direct && work.outputs.size() < pairs.size()) work.outputs.resize(pairs.size());
#pragma omp parallel
  {
    std::vector<SlotEvent> local;
    BlockScratch scratch;
    for (std::size_t w = team_member(); w < shares.size(); w += team_size()) {
      const double start = seconds_now();
      work.kept[w].clear();
      compute_share(p, pairs, law, dt, work, w, scratch, local, slot_force_norm);
      work.compute_split.record(w, seconds_now() - start);
      work.waiting[w].clear();
      if (work.direct)  // in cache every particle is summed after the barrier
        for (std::size_t q = shares[w].first; q < shares[w].end; ++q)
          if (!adds_directly(pairs, shares[w], q))
            work.waiting[w].push_back(static_cast<std::uint32_t>(q));
    }
#pragma omp barrier
    const std::size_t me = team_member(), team = team_size();
    if (work.direct) {
      // The waiting particles of every share, split evenly over the team.
      for (const std::vector<std::uint32_t>& list : work.waiting)
        for (std::size_t e = list.size() * me / team; e < list.size() * (me + 1) / team; ++e)
          sum_slots(p, pairs, list[e], [&](std::uint32_t k) { return kept_slot(pairs, work, k); });
    } else {
      const SlotOutput* out = work.outputs.data();
      for (std::size_t w = me; w < shares.size(); w += team) {
        const double start = seconds_now();
        const std::size_t last = work.sum_split.boundary(w + 1, p.size());
        for (std::size_t q = work.sum_split.boundary(w, p.size()); q < last; ++q)
          sum_stored_slots(p, pairs, q, out);
        work.sum_split.record(w, seconds_now() - start);
      }
    }
    if (!local.empty()) {
#pragma omp critical(rockdem_pair_events)
      events.insert(events.end(), local.begin(), local.end());
    }
  }
  std::sort(events.begin() + static_cast<std::ptrdiff_t>(first_new), events.end(),
            [](const SlotEvent& x, const SlotEvent& y) { return x.slot < y.slot; });
  work.compute_split.update();
  if (!work.direct) work.sum_split.update();
}

}  // namespace rockdem
