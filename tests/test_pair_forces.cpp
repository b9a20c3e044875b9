// The interaction stage against the scalar law: the vector pass finishes
// the common cases itself (intact bonds within their limits, closed
// contacts that do not slide, neighbours apart) and must give exactly the
// bits the scalar law gives, for every kind of slot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "core/parallel.hpp"
#include "core/random.hpp"
#include "core/simd.hpp"
#include "engine/pair_forces.hpp"
#include "helpers.hpp"

namespace rockdem {
namespace {

// n Vec3s, no two components alike.
std::vector<Vec3> distinct_vec3s(std::size_t n) {
  std::vector<Vec3> array(n);
  for (std::size_t k = 0; k < n; ++k)
    array[k] = {1.0 + static_cast<double>(k), -0.5 * static_cast<double>(k), 1e-3 * (k * k)};
  return array;
}

// Whether lane l of a gathered pack holds array[index[l]], exactly.
::testing::AssertionResult lanes_hold(const Vec3T<Pack>& got, const std::vector<Vec3>& array,
                                      const std::uint32_t* index) {
  for (std::size_t l = 0; l < kPackWidth; ++l) {
    const Vec3& want = array[index[l]];
    if (got.x[l] != want.x || got.y[l] != want.y || got.z[l] != want.z)
      return ::testing::AssertionFailure() << "lane " << l << " (element " << index[l] << ")";
  }
  return ::testing::AssertionSuccess();
}

TEST(Simd, TheSortedGatherGivesEachLaneItsElement) {
  // Ascending indices, close together (the two loads and permutes) and far
  // apart or at the array's end (the lane-by-lane gather): every lane must
  // hold exactly its element.
  constexpr std::size_t n = 40;
  const std::vector<Vec3> array = distinct_vec3s(n);
  Random rng(7);
  int windowed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::uint32_t index[kPackWidth];
    const auto span = static_cast<std::uint32_t>(rng.uniform(0.0, 9.0));
    const auto first = static_cast<std::uint32_t>(rng.uniform(0.0, n - span - 0.001));
    for (std::size_t l = 0; l < kPackWidth; ++l)
      index[l] = first + static_cast<std::uint32_t>(rng.uniform(0.0, span + 0.999));
    std::sort(index, index + kPackWidth);
    windowed += index[kPackWidth - 1] - index[0] <= 4 && index[0] + 6 <= n;
    const Vec3T<Pack> got = gather3_sorted(array.data(), n, index);
    ASSERT_TRUE(lanes_hold(got, array, index)) << "trial " << trial;
  }
  EXPECT_GT(windowed, 500) << "the close-together case is exercised";
  EXPECT_LT(windowed, 1800) << "and the fallback";
}

TEST(Simd, TheGatherByRowsGivesEachLaneItsElement) {
  // Any indices, repeated or not, the array's first and last element among
  // them: every lane must hold exactly its element. The array is exactly n
  // long, as the particle arrays may be: the last element's row is loaded
  // with its fourth double masked off, which reads nothing past the end.
  constexpr std::size_t n = 23;
  const std::vector<Vec3> array = distinct_vec3s(n);
  Random rng(11);
  bool saw_last = false;
  for (int trial = 0; trial < 500; ++trial) {
    std::uint32_t index[kPackWidth];
    for (std::size_t l = 0; l < kPackWidth; ++l)
      index[l] = static_cast<std::uint32_t>(rng.uniform(0.0, n - 0.001));
    if (trial == 0) index[0] = 0, index[kPackWidth - 1] = n - 1;
    const Vec3T<Pack> got = gather3_rows(array.data(), index);
    saw_last |= std::find(index, index + kPackWidth, n - 1) != index + kPackWidth;
    ASSERT_TRUE(lanes_hold(got, array, index)) << "trial " << trial;
  }
  EXPECT_TRUE(saw_last);
}

TEST(Simd, TheTransposeStoresEachLaneInItsRow) {
  // Eight packs of distinct values: row l must hold lane l of packs 0..7,
  // in that order, and nothing else of the rows may be written.
  Pack column[8];
  for (int k = 0; k < 8; ++k)
    column[k] = Pack([&](auto lane) { return 100.0 * k + static_cast<double>(lane) + 0.25; });
  alignas(64) double rows[8 * 8 + 8];
  std::fill(std::begin(rows), std::end(rows), -1.0);
  store_transposed(column, rows);
  for (std::size_t l = 0; l < kPackWidth; ++l)
    for (int k = 0; k < 8; ++k)
      ASSERT_EQ(rows[8 * l + k], 100.0 * k + static_cast<double>(l) + 0.25)
          << "row " << l << ", column " << k;
  for (int e = 64; e < 72; ++e) EXPECT_EQ(rows[e], -1.0) << "past the last row";
}

// Spheres on a jittered cubic lattice with random velocities and spins;
// every pair closer than 1.3 (Ra + Rb) a slot, of a random kind and state:
// bonds stretched or sheared past their limits or not, contacts closed,
// opening, sliding or not, neighbours apart or touching.
struct Scene {
  ParticleStore p;
  InteractionStore s;
};

Scene random_scene(std::uint64_t seed, const Material& m) {
  Random rng(seed);
  Scene sc;
  const int n = 9;
  const double h = 2.0e-3;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        const Vec3 c{x * h + rng.uniform(-0.1, 0.1) * h, y * h + rng.uniform(-0.1, 0.1) * h,
                     z * h + rng.uniform(-0.1, 0.1) * h};
        sc.p.add(c, rng.uniform(0.5, 1.0) * 1.1e-3, 2640);
      }
  for (std::size_t k = 0; k < sc.p.size(); ++k) {
    const double v = 0.05;
    sc.p.vel[k] = {rng.uniform(-v, v), rng.uniform(-v, v), rng.uniform(-v, v)};
    sc.p.angvel[k] =
        (1.0 / sc.p.radius[k]) * Vec3{rng.uniform(-v, v), rng.uniform(-v, v), rng.uniform(-v, v)};
  }
  const LawConstants law(m);
  for (std::uint32_t a = 0; a < sc.p.size(); ++a)
    for (std::uint32_t b = a + 1; b < sc.p.size(); ++b) {
      const double ra = sc.p.radius[a], rb = sc.p.radius[b];
      const double d = norm(sc.p.pos[b] - sc.p.pos[a]);
      if (d > 1.3 * (ra + rb)) continue;
      const PairLaw pl = law.pair(ra, rb);
      PairState st;
      const double pick = rng.uniform(0.0, 1.0);
      // Normal displacements of a few times the elastic limit either way,
      // shear forces up to twice the largest the pair could hold.
      const double un = rng.uniform(-2.0, 2.0) * pl.fn_max / pl.kn;
      const double fs = rng.uniform(0.0, 2.0) * (pl.cohesion + std::abs(un) * pl.kn);
      const Vec3 c = cross(sc.p.pos[b] - sc.p.pos[a], Vec3{0.3, -0.7, 0.2});
      const Vec3 t = (1.0 / norm(c)) * c;  // a direction in the tangent plane
      if (pick < 0.45) {
        st.kind = InteractionKind::kBond;
        st.d_eq = d + un;
        st.shear_force = fs * t;
        st.unbreakable = rng.uniform(0.0, 1.0) < 0.05;
      } else if (pick < 0.75) {
        st.kind = InteractionKind::kContact;
        st.d_eq = d + un;
        st.shear_force = (fs * 0.5) * t;
      }  // else a neighbour (kNone): apart or touching depending on d
      sc.s.push(a, b, st);
    }
  sc.s.build_adjacency(sc.p.size());
  return sc;
}

// One step of the law for every slot by the scalar functions of
// physics/*.hpp alone, summed per particle in the documented order (the
// slots where it is j, then those where it is i).
void scalar_reference(ParticleStore& p, InteractionStore& s, const LawConstants& law, double dt) {
  const std::size_t n = s.size();
  std::vector<Vec3> f(n), m(n);
  std::vector<double> arm_i(n), arm_j(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t a = s.i[k], b = s.j[k];
    const double ra = p.radius[a], rb = p.radius[b];
    const PairKinematics kin =
        pair_kinematics<double>(p.pos[a], p.pos[b], ra, rb, p.vel[a], p.vel[b], p.angvel[a],
                                p.angvel[b], dt, law.contact_point_arms);
    PairState st = s.state(k);
    if (st.kind == InteractionKind::kNone) {
      if (kin.distance > ra + rb) continue;  // zero force, state kept
      st = PairState{};
      st.kind = InteractionKind::kContact;
      st.d_eq = kin.distance;
    }
    const PairLaw pl = law.pair(ra, rb);
    // The engine carries the shear force by the series of
    // carry_shear_force_small when the turn is small, exactly otherwise.
    const Vec3 trial = small_turn<double>(kin.previous_normal, kin.normal, kin.twist)
                           ? carry_shear_force_small<double>(st.shear_force, kin.previous_normal,
                                                             kin.normal, kin.twist) -
                                 (pl.kn * law.inv_kn_ks) * kin.shear_increment
                           : trial_shear_force(pl, st, kin);
    double fn = 0.0;
    apply_limits(pl, st, st.d_eq - kin.distance, trial, fn);
    s.set_state(k, st);
    f[k] = fn * kin.normal + st.shear_force;
    m[k] = cross(kin.normal, f[k]);
    arm_i[k] = 0.5 * (kin.distance + ra - rb);
    arm_j[k] = kin.distance - arm_i[k];
  }
  for (std::size_t q = 0; q < p.size(); ++q) {
    Vec3 force{0.0, 0.0, 0.0}, torque{0.0, 0.0, 0.0};
    for (std::uint32_t e = s.j_offset[q]; e < s.j_offset[q + 1]; ++e) {
      force += f[s.j_slot[e]];
      torque -= arm_j[s.j_slot[e]] * m[s.j_slot[e]];
    }
    for (std::uint32_t k = s.i_begin[q]; k < s.i_begin[q + 1]; ++k) {
      force -= f[k];
      torque -= arm_i[k] * m[k];
    }
    p.force[q] = force;
    p.torque[q] = torque;
  }
}

bool same_bits(const std::vector<Vec3>& x, const std::vector<Vec3>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(Vec3)) == 0;
}

Material softening_material() {
  Material m = test::test_material();
  m.softening = 1.5;  // the vector pass then leaves every bond to the scalar law
  return m;
}

TEST(PairForces, TheVectorPassGivesTheScalarLawsBitsOnEveryKindOfSlot) {
  for (const Material& m : {test::test_material(), softening_material()})
    for (const bool direct : {false, true}) {
      for (const std::uint64_t seed : {1u, 2u, 3u}) {
        Scene engine = random_scene(seed, m), reference = random_scene(seed, m);
        // Every kind and outcome is there, or the test proves little.
        ASSERT_GT(engine.s.count(InteractionKind::kBond), 300u);
        ASSERT_GT(engine.s.count(InteractionKind::kContact), 200u);
        ASSERT_GT(engine.s.count(InteractionKind::kNone), 200u);
        const LawConstants law(m);
        const double dt = 1e-7;
        const std::vector<InteractionKind> before = engine.s.kind;
        std::vector<SlotEvent> events;
        InteractionStageScratch work;
        interaction_stage(engine.p, engine.s, law, dt, events, work, direct ? 0 : SIZE_MAX,
                          nullptr);
        scalar_reference(reference.p, reference.s, law, dt);

        EXPECT_TRUE(same_bits(engine.p.force, reference.p.force))
            << seed << " direct " << direct << " zeta " << m.softening;
        EXPECT_TRUE(same_bits(engine.p.torque, reference.p.torque)) << seed << " direct " << direct;
        std::size_t cracks = 0, lost = 0, made = 0;
        for (const SlotEvent& e : events) {
          cracks += e.event == PairEvent::kTensileCrack || e.event == PairEvent::kShearCrack;
          lost += e.event == PairEvent::kContactLost;
        }
        for (std::size_t k = 0; k < engine.s.size(); ++k) {
          const PairState x = engine.s.state(k), y = reference.s.state(k);
          ASSERT_EQ(x.kind, y.kind) << "slot " << k;
          EXPECT_EQ(x.d_eq, y.d_eq) << "slot " << k;
          EXPECT_EQ(x.max_opening, y.max_opening) << "slot " << k;
          EXPECT_EQ(std::memcmp(&x.shear_force, &y.shear_force, sizeof(Vec3)), 0) << "slot " << k;
          made += before[k] == InteractionKind::kNone && x.kind == InteractionKind::kContact;
        }
        // The branches the vector pass must leave to the scalar law happened.
        EXPECT_GT(cracks, 20u);
        EXPECT_GT(lost, 20u);
        EXPECT_GT(made, 10u);
      }
    }
}

// The stage splits its slots and its sums over the threads by the time
// each share took before (core/balanced_split.hpp): a split far from even
// gives the bits of one thread.
TEST(PairForces, AnUnevenSplitOverTheThreadsGivesTheBitsOfOneThread) {
  const Material m = test::test_material();
  const LawConstants law(m);
  const int saved = thread_count();
  for (const bool direct : {false, true}) {
    Scene one = random_scene(4, m), two = random_scene(4, m);
    std::vector<SlotEvent> events_one, events_two;
    InteractionStageScratch work_one, work_two;
    // Share 0 timed as 20 times slower for its slots, share 1 for its sums.
    work_two.compute_split.resize(2);
    work_two.sum_split.resize(2);
    for (int round = 0; round < 40; ++round) {
      work_two.compute_split.record(0, 1.0);
      work_two.compute_split.record(1, 0.05);
      work_two.compute_split.update();
      work_two.sum_split.record(0, 0.05);
      work_two.sum_split.record(1, 1.0);
      work_two.sum_split.update();
    }
    ASSERT_LT(work_two.compute_split.fraction(0), 0.3);  // near its floor
    ASSERT_GT(work_two.sum_split.fraction(0), 0.7);
    set_thread_count(1);
    interaction_stage(one.p, one.s, law, 1e-7, events_one, work_one, direct ? 0 : SIZE_MAX,
                      nullptr);
    set_thread_count(2);
    interaction_stage(two.p, two.s, law, 1e-7, events_two, work_two, direct ? 0 : SIZE_MAX,
                      nullptr);
    set_thread_count(saved);
    EXPECT_TRUE(same_bits(one.p.force, two.p.force)) << "direct " << direct;
    EXPECT_TRUE(same_bits(one.p.torque, two.p.torque)) << "direct " << direct;
    ASSERT_EQ(events_one.size(), events_two.size());
    for (std::size_t e = 0; e < events_one.size(); ++e) {
      EXPECT_EQ(events_one[e].slot, events_two[e].slot);
      EXPECT_EQ(events_one[e].event, events_two[e].event);
    }
  }
}

}  // namespace
}  // namespace rockdem
