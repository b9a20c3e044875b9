#include "engine/pair_forces.hpp"

#include <algorithm>

#include "core/simd.hpp"
#include "physics/pair_kinematics.hpp"

namespace rockdem {

namespace {

// The force stage runs over blocks of slots. A first, vector pass evaluates
// the law for a SIMD pack of slots at a time (8 with AVX-512): kinematics,
// trial shear force (Eq. 5) and, for the common case of an intact bond
// that stays inside its limits, the final forces. The slots that need the
// branches of the law (contacts, neighbours, a limit reached, a large turn)
// are flagged and the second pass applies the scalar law to them alone.
// Both passes use the same formulas (physics/*.hpp, templated on the
// scalar type), and element-wise IEEE arithmetic gives the same bits in a
// pack and in a double.
constexpr std::size_t kBlock = 128;
static_assert(kBlock % kPackWidth == 0);

// What the vector pass leaves for the scalar one.
struct BlockScratch {
  alignas(64) double dist[kBlock];
  alignas(64) double nx[kBlock], ny[kBlock], nz[kBlock];
  alignas(64) double cx[kBlock], cy[kBlock], cz[kBlock];
  alignas(64) double fx[kBlock], fy[kBlock], fz[kBlock];  // trial shear force on j
  alignas(64) double kn[kBlock];
  alignas(64) bool small[kBlock];  // the series of carry_shear_force_small hold
  std::uint32_t todo[kBlock];      // slots (block offsets) left to the scalar law
  std::size_t todo_count = 0;
};

// The trial shear force (Eq. 5) from the kinematics; T = double or Pack.
template <class T>
ROCKDEM_INLINE Vec3T<T> trial_shear(const LawConstants& law, const PairKinematicsT<T>& kin,
                                    const T& kn, const Vec3T<T>& fs_old) {
  return carry_shear_force_small<T>(fs_old, kin.previous_normal, kin.normal, kin.twist) -
         (kn * law.inv_kn_ks) * kin.shear_increment;
}

void vector_pass(const ParticleStore& p, InteractionStore& s, const LawConstants& law, double dt,
                 std::size_t begin, std::size_t end, BlockScratch& out) {
  out.todo_count = 0;
  const std::uint32_t* ii = s.i.data();
  const std::uint32_t* jj = s.j.data();
  const double* rad = p.radius.data();
  constexpr auto aligned = stdx::element_aligned;
  // The common case can be finished here only for the brittle law: the
  // softening law keeps a history the scalar pass updates.
  const bool brittle = law.zeta <= 0.0;
  std::size_t k = begin;
  for (; k + kPackWidth <= end; k += kPackWidth) {
    const std::size_t q = k - begin;
    const std::uint32_t* a = ii + k;
    const std::uint32_t* b = jj + k;
    const Pack ra = gather1(rad, a);
    const Pack rb = gather1(rad, b);
    const Vec3T<Pack> fs_old{Pack(&s.shear_x[k], aligned), Pack(&s.shear_y[k], aligned),
                             Pack(&s.shear_z[k], aligned)};
    const PairKinematicsT<Pack> kin = pair_kinematics<Pack>(
        gather3(p.pos.data(), a), gather3(p.pos.data(), b), ra, rb, gather3(p.vel.data(), a),
        gather3(p.vel.data(), b), gather3(p.angvel.data(), a), gather3(p.angvel.data(), b), dt);
    const Pack kn = law.normal_stiffness(ra, rb);
    const Vec3T<Pack> fs = trial_shear<Pack>(law, kin, kn, fs_old);
    const auto small = small_turn<Pack>(kin.previous_normal, kin.normal, kin.twist);

    // An intact bond within its limits (Eqs. 1, 3, 6), or an unbreakable one.
    const Pack bond =
        gather([&](std::size_t l) { return s.kind[k + l] == InteractionKind::kBond ? 1.0 : 0.0; });
    const Pack fixed = gather([&](std::size_t l) { return s.unbreakable[k + l] ? 1.0 : 0.0; });
    const Pack un = Pack(&s.d_eq[k], aligned) - kin.distance;  // Eq. 8
    const Pack fn = kn * un;                                   // Eq. 1
    const Pack rmin = stdx::min(ra, rb);
    const Pack r2 = rmin * rmin;
    const Pack fs_max = fn * law.tan_b + law.c_pi * r2;  // Eq. 6
    const auto within =
        (fn >= -(law.t_pi * r2)) & (fs_max >= 0.0) & (norm2(fs) <= fs_max * fs_max);  // Eqs. 3, 6
    auto done = (bond == 1.0) & small & ((fixed == 1.0) | within);
    if (!brittle) done = decltype(done)(false);

    // Finished slots: forces and torques out, shear force kept.
    const Vec3T<Pack> f = fn * kin.normal + fs;
    const Vec3T<Pack> m = cross(kin.normal, f);
    const Pack la = 0.5 * (kin.distance + ra - rb);  // arm of a; b's is D - la
    Pack sx(&s.shear_x[k], aligned), sy(&s.shear_y[k], aligned), sz(&s.shear_z[k], aligned);
    where(done, sx) = fs.x;
    where(done, sy) = fs.y;
    where(done, sz) = fs.z;
    sx.copy_to(&s.shear_x[k], aligned);
    sy.copy_to(&s.shear_y[k], aligned);
    sz.copy_to(&s.shear_z[k], aligned);
    f.x.copy_to(&s.force_x[k], aligned);
    f.y.copy_to(&s.force_y[k], aligned);
    f.z.copy_to(&s.force_z[k], aligned);
    m.x.copy_to(&s.moment_x[k], aligned);
    m.y.copy_to(&s.moment_y[k], aligned);
    m.z.copy_to(&s.moment_z[k], aligned);
    la.copy_to(&s.arm_i[k], aligned);
    (kin.distance - la).copy_to(&s.arm_j[k], aligned);
    if (all_of(done)) continue;

    // The rest: kinematics for the scalar law.
    kin.distance.copy_to(out.dist + q, aligned);
    kin.normal.x.copy_to(out.nx + q, aligned);
    kin.normal.y.copy_to(out.ny + q, aligned);
    kin.normal.z.copy_to(out.nz + q, aligned);
    kin.contact_point.x.copy_to(out.cx + q, aligned);
    kin.contact_point.y.copy_to(out.cy + q, aligned);
    kin.contact_point.z.copy_to(out.cz + q, aligned);
    fs.x.copy_to(out.fx + q, aligned);
    fs.y.copy_to(out.fy + q, aligned);
    fs.z.copy_to(out.fz + q, aligned);
    kn.copy_to(out.kn + q, aligned);
    small.copy_to(out.small + q, aligned);
    for (std::size_t l = 0; l < kPackWidth; ++l)
      if (!done[l]) out.todo[out.todo_count++] = static_cast<std::uint32_t>(q + l);
  }
  // The tail of the last block, one slot at a time, all by the scalar law.
  for (; k < end; ++k) {
    const std::size_t q = k - begin;
    const std::uint32_t a = ii[k], b = jj[k];
    const PairKinematics kin = pair_kinematics<double>(p.pos[a], p.pos[b], rad[a], rad[b], p.vel[a],
                                                       p.vel[b], p.angvel[a], p.angvel[b], dt);
    const double kn = law.normal_stiffness(rad[a], rad[b]);
    const Vec3 fs = trial_shear<double>(law, kin, kn, s.shear_force(k));
    out.dist[q] = kin.distance;
    out.nx[q] = kin.normal.x;
    out.ny[q] = kin.normal.y;
    out.nz[q] = kin.normal.z;
    out.cx[q] = kin.contact_point.x;
    out.cy[q] = kin.contact_point.y;
    out.cz[q] = kin.contact_point.z;
    out.fx[q] = fs.x;
    out.fy[q] = fs.y;
    out.fz[q] = fs.z;
    out.kn[q] = kn;
    out.small[q] = small_turn<double>(kin.previous_normal, kin.normal, kin.twist);
    out.todo[out.todo_count++] = static_cast<std::uint32_t>(q);
  }
}

void scalar_pass(const ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                 double dt, std::size_t begin, const BlockScratch& in,
                 std::vector<SlotEvent>& events) {
  for (std::size_t t = 0; t < in.todo_count; ++t) {
    const std::size_t q = in.todo[t];
    const std::size_t k = begin + q;
    const std::uint32_t a = pairs.i[k], b = pairs.j[k];
    PairState s = pairs.state(k);
    const double ra = p.radius[a], rb = p.radius[b];
    const Vec3 c{in.cx[q], in.cy[q], in.cz[q]};
    if (s.kind == InteractionKind::kNone) {
      // A neighbour within the skin: does it touch yet? (gamma_int = 1
      // after the first step, Section 2.2.)
      if (in.dist[q] >= ra + rb) {
        pairs.set_output(k, {}, {}, 0.0, 0.0);
        continue;
      }
      s = PairState{};
      s.kind = InteractionKind::kContact;
      s.d_eq = ra + rb;
    }
    const Vec3 n{in.nx[q], in.ny[q], in.nz[q]};
    const PairLaw pl = law.pair(ra, rb, in.kn[q]);
    Vec3 fs{in.fx[q], in.fy[q], in.fz[q]};
    if (!in.small[q]) {  // a large turn in one step: the exact carry
      const PairKinematics kin = pair_kinematics<double>(p.pos[a], p.pos[b], ra, rb, p.vel[a],
                                                         p.vel[b], p.angvel[a], p.angvel[b], dt);
      fs = trial_shear_force(pl, s, kin);
    }
    double fn = 0.0;
    const PairEvent ev = apply_limits(pl, s, s.d_eq - in.dist[q], fs, fn);
    pairs.set_state(k, s);
    const Vec3 f = fn * n + s.shear_force;
    const Vec3 m = cross(n, f);
    const double la = 0.5 * (in.dist[q] + ra - rb);  // arm of a; b's is D - la
    pairs.set_output(k, f, m, la, in.dist[q] - la);
    if (ev != PairEvent::kNone) events.push_back({static_cast<std::uint32_t>(k), ev, n, c});
  }
}

// The slots of [begin, end) in blocks of kBlock (block boundaries fixed by
// the slot index, so the same slots take the same path for any thread count).
void compute_slots(const ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                   double dt, std::size_t begin, std::size_t end, BlockScratch& scratch,
                   std::vector<SlotEvent>& events) {
  for (std::size_t b = begin; b < end;) {
    const std::size_t stop = std::min(end, (b / kBlock + 1) * kBlock);
    vector_pass(p, pairs, law, dt, b, stop, scratch);
    scalar_pass(p, pairs, law, dt, b, scratch, events);
    b = stop;
  }
}

// force[q] and torque[q]: the sum over q's slots in slot order: first those
// where q is j (the force as written), then those where q is i (contiguous,
// the opposite force).
ROCKDEM_INLINE void gather(ParticleStore& p, const InteractionStore& s, std::size_t q) {
  double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
  for (std::uint32_t e = s.j_offset[q]; e < s.j_offset[q + 1]; ++e) {
    const std::uint32_t k = s.j_slot[e];
    fx += s.force_x[k];
    fy += s.force_y[k];
    fz += s.force_z[k];
    tx -= s.arm_j[k] * s.moment_x[k];
    ty -= s.arm_j[k] * s.moment_y[k];
    tz -= s.arm_j[k] * s.moment_z[k];
  }
  for (std::uint32_t k = s.i_begin[q]; k < s.i_begin[q + 1]; ++k) {
    fx -= s.force_x[k];
    fy -= s.force_y[k];
    fz -= s.force_z[k];
    tx -= s.arm_i[k] * s.moment_x[k];
    ty -= s.arm_i[k] * s.moment_y[k];
    tz -= s.arm_i[k] * s.moment_z[k];
  }
  p.force[q] = {fx, fy, fz};
  p.torque[q] = {tx, ty, tz};
}

// Particles per chunk when the gather is interleaved with the slots (see
// EngineOptions::interleave_above).
constexpr std::size_t kChunk = 512;

}  // namespace

void interaction_stage(ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                       double dt, std::vector<SlotEvent>& events, std::size_t interleave_above) {
  const std::size_t n = p.size();
  const std::size_t first_new = events.size();
#pragma omp parallel
  {
    std::vector<SlotEvent> local;
    BlockScratch scratch;
    if (pairs.size() <= interleave_above) {
      // All slots (balanced over threads by blocks of slots), then all particles.
      const std::size_t blocks = (pairs.size() + kBlock - 1) / kBlock;
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < blocks; ++b)
        compute_slots(p, pairs, law, dt, b * kBlock, std::min(pairs.size(), (b + 1) * kBlock),
                      scratch, local);
#pragma omp for schedule(static) nowait
      for (std::size_t q = 0; q < n; ++q) gather(p, pairs, q);
    } else {
      // Slot (i, j) has i < j and slots are sorted by i, so once the slots
      // of particles [0, c) are done, every particle below c has all of its
      // slots. Each thread takes a contiguous range of chunks, computes the
      // slots of a chunk and at once gathers its particles, except the few
      // with a slot that belongs to an earlier thread's range: those wait
      // for the barrier.
      const std::size_t chunks = (n + kChunk - 1) / kChunk;
      std::vector<std::uint32_t> deferred;
      std::size_t my_first = n;  // first particle of this thread's range
#pragma omp for schedule(static)
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t q0 = c * kChunk, q1 = std::min(n, q0 + kChunk);
        my_first = std::min(my_first, q0);
        compute_slots(p, pairs, law, dt, pairs.i_begin[q0], pairs.i_begin[q1], scratch, local);
        for (std::size_t q = q0; q < q1; ++q) {
          const bool waits = pairs.j_offset[q] < pairs.j_offset[q + 1] &&
                             pairs.i[pairs.j_slot[pairs.j_offset[q]]] < my_first;
          if (waits)
            deferred.push_back(static_cast<std::uint32_t>(q));
          else
            gather(p, pairs, q);
        }
      }  // implicit barrier: every slot is done
      for (std::uint32_t q : deferred) gather(p, pairs, q);
    }
    if (!local.empty()) {
#pragma omp critical(rockdem_pair_events)
      events.insert(events.end(), local.begin(), local.end());
    }
  }
  std::sort(events.begin() + static_cast<std::ptrdiff_t>(first_new), events.end(),
            [](const SlotEvent& x, const SlotEvent& y) { return x.slot < y.slot; });
}

}  // namespace rockdem
