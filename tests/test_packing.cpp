// Specimens: dense packings, packing files, bonds by interaction range.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "engine/bonding.hpp"
#include "geometry/cell_grid.hpp"
#include "geometry/space_filling_curve.hpp"
#include "helpers.hpp"
#include "io/build_identity.hpp"
#include "io/memory_limit.hpp"
#include "io/packing_cache.hpp"
#include "io/packing_file.hpp"
#include "lab/specimen.hpp"

namespace rockdem {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("rockdem_test_" + name)).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

PackingOptions small_options(std::uint64_t seed) {
  PackingOptions o;
  o.count = 800;
  o.seed = seed;
  o.shape = SpecimenShape::prism(0.023, 0.023, 0.046);
  return o;
}

TEST(Packing, SameSeedGivesAByteIdenticalFileAndAnotherSeedAnotherOne) {
  const std::string a = temp_path("seed_a.txt"), b = temp_path("seed_b.txt"),
                    c = temp_path("seed_c.txt");
  write_packing(a, generate_packing(small_options(11)));
  write_packing(b, generate_packing(small_options(11)));
  write_packing(c, generate_packing(small_options(12)));
  EXPECT_EQ(slurp(a), slurp(b));
  EXPECT_NE(slurp(a), slurp(c));
}

// Every sphere of a at the place and with the radius of b's, bit for bit.
void expect_same_packing(const Packing& a, const Packing& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.pos[i], b.pos[i]) << i;
    ASSERT_EQ(a.radius[i], b.radius[i]) << i;
  }
}

TEST(Packing, ThreadCountDoesNotChangeThePacking) {
  const int saved = thread_count();
  set_thread_count(1);
  const Packing one = generate_packing(small_options(5));
  set_thread_count(2);
  const Packing two = generate_packing(small_options(5));
  set_thread_count(saved);
  expect_same_packing(one, two);
}

// The compaction stores its spheres along a space-filling curve but sums in
// their original order: the packing is the one of the original storage.
TEST(Packing, TheCompactionsStorageOrderDoesNotChangeThePacking) {
  PackingOptions o = small_options(7);
  const Packing along = generate_packing(o);
  o.store_along_curve = false;
  const Packing plain = generate_packing(o);
  expect_same_packing(along, plain);
}

// The contact loop over packs of particles (a row per lane) sums each
// particle's contacts in its row's order, as the loop over rows does.
TEST(Packing, TheVectorContactLoopGivesTheRowByRowPacking) {
  PackingOptions o = small_options(11);
  const Packing packs = generate_packing(o);
  o.contact_packs = false;
  const Packing rows = generate_packing(o);
  expect_same_packing(packs, rows);
}

TEST(Packing, RadiiAreUniformBetweenRminAndTwiceRmin) {
  const Packing& p = test::small_packing(2000);
  const PackingReport r = describe_packing(p);
  EXPECT_NEAR(r.rmax / r.rmin, 2.0, 0.05);
  // Uniform in radius: the mean sits halfway (floater growth moves it a little).
  double mean = 0.0;
  for (double x : p.radius) mean += x;
  mean /= p.size();
  EXPECT_NEAR(mean / r.rmin, 1.5, 0.05);
  // Every sphere inside the prism.
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_GT(p.shape.clearance(p.pos[i]), p.radius[i] * (1.0 - 0.02));
}

TEST(Packing, AFewSpheresThatCannotBePlacedAtTheStartingDensityArePlacedAtALowerOne) {
  // 100 spheres in the paper's 50 x 50 x 100 mm prism: at the starting solid
  // fraction (0.25) the walls keep the large ones' centres in a box a third
  // the size, and random placement used to give up ("could not place the
  // spheres at the starting density") where 80 or 150 spheres succeed.
  PackingOptions o;
  o.count = 100;
  o.seed = 1;
  o.shape = SpecimenShape::prism(0.05, 0.05, 0.1);
  const Packing p = generate_packing(o);
  const PackingReport r = describe_packing(p);
  ASSERT_EQ(r.count, 100u);
  EXPECT_LE(r.max_overlap, 0.01);
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_GT(p.shape.clearance(p.pos[i]), p.radius[i] * (1.0 - 0.02)) << i;
  // Still a function of the seed alone.
  const Packing again = generate_packing(o);
  EXPECT_EQ(again.pos.size(), p.pos.size());
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(again.pos[i], p.pos[i]) << i;
}

TEST(Packing, APackingThatDidNotSettleIsRefusedByName) {
  // Two spheres overlapping by 6 % of the smaller radius are refused, by 4 %
  // they pass.
  Packing p;
  p.shape = SpecimenShape::prism(0.01, 0.01, 0.02);
  p.radius = {0.001, 0.002};
  p.pos = {{0.005, 0.005, 0.005}, {0.005, 0.005, 0.005 + 0.003 - 0.00006}};
  try {
    require_settled(p);
    FAIL() << "a 6 % overlap passed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("2 spheres did not settle"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("6.0 % of Rmin"), std::string::npos) << e.what();
  }
  p.pos[1].z = 0.005 + 0.003 - 0.00004;
  EXPECT_NO_THROW(require_settled(p));
  // The case that found it: `rockdem bench --count 10` packs 10 spheres in a
  // 5 x 5 x 10 mm prism, where floater growth leaves 18 % overlaps; the
  // generator now says so instead of a specimen calling it "not a packing".
  PackingOptions o;
  o.count = 10;
  o.shape = SpecimenShape::prism(0.005, 0.005, 0.01);
  EXPECT_THROW(generate_packing(o), Error);
}

// The paper's specimen: 10 000 spheres, Rmax/Rmin = 2, prism 1:1:2.
const Packing& paper_specimen() {
  return test::small_packing(10000);
}

TEST(Packing, TenThousandSphereSpecimenIsDenseWithSmallOverlapsAndThePapersCoordination) {
  const Packing& p = paper_specimen();
  const PackingReport r = describe_packing(p);
  ASSERT_EQ(r.count, 10000u);
  EXPECT_LE(r.porosity, 0.37);     // measured 2 Rmax away from the walls
  EXPECT_LE(r.max_overlap, 0.01);  // relative to Rmin
  const ParticleStore ps = to_particles(p, 2640);
  // Table 2: gamma_int = 1, 1.25, 1.5 -> N = 6.1, 10.0, 13.8, within 10 %.
  EXPECT_NEAR(coordination_for_gamma(ps, 1.0), 6.1, 0.61);
  EXPECT_NEAR(coordination_for_gamma(ps, 1.25), 10.0, 1.0);
  EXPECT_NEAR(coordination_for_gamma(ps, 1.5), 13.8, 1.38);
}

TEST(Packing, GammaForARequestedCoordinationGivesIt) {
  const ParticleStore ps = to_particles(paper_specimen(), 2640);
  for (double target : {10.0, 13.0, 13.8}) {
    const GammaChoice g = gamma_for_coordination(ps, target);
    EXPECT_NEAR(g.coordination, target, 0.1);
    // And bonding at that gamma really gives it.
    EXPECT_NEAR(coordination_for_gamma(ps, g.gamma), target, 0.1);
    EXPECT_GT(g.gamma, 1.0);
  }
  EXPECT_THROW(gamma_for_coordination(ps, 2.0), Error);   // below what gamma = 1 gives
  EXPECT_THROW(gamma_for_coordination(ps, 80.0), Error);  // beyond gamma_max
}

std::vector<char> interior_of(const Packing& p) {
  const PackingReport r = describe_packing(p);
  return interior_particles(p.shape, p.pos, r.rmin, r.rmax);
}

TEST(Packing, GammaForAnInteriorCoordinationHoldsTheInteriorsN) {
  const Packing& p = paper_specimen();
  const ParticleStore ps = to_particles(p, 2640);
  // Counting every particle is the plain search, to the bit.
  const std::vector<char> all(p.size(), 1);
  for (double target : {10.0, 13.0, 13.37, 13.8}) {
    const GammaChoice plain = gamma_for_coordination(ps, target);
    const GammaChoice counted = gamma_for_coordination(ps, target, all);
    EXPECT_EQ(counted.gamma, plain.gamma) << target;
    EXPECT_EQ(counted.coordination, plain.coordination) << target;
    EXPECT_EQ(coordination_for_gamma(ps, plain.gamma, all),
              coordination_for_gamma(ps, plain.gamma));
  }
  // Counting the interior: bonding at the gamma found gives the interior
  // that N (to one bond end), and the whole specimen fewer: its surface
  // particles lack their outer neighbours.
  const std::vector<char> inside = interior_of(p);
  const auto n_inside = static_cast<double>(std::count(inside.begin(), inside.end(), 1));
  ASSERT_GT(n_inside, 0.1 * p.size());
  ASSERT_LT(n_inside, 0.8 * p.size());
  for (double target : {13.0, 14.0}) {
    const GammaChoice g = gamma_for_coordination(ps, target, inside);
    // One pair adds two ends: the nearest count is at most one end away.
    EXPECT_LE(std::abs(coordination_for_gamma(ps, g.gamma, inside) - target) * n_inside,
              1.0 + 1e-9);
    EXPECT_EQ(coordination_for_gamma(ps, g.gamma, inside), g.coordination);
    EXPECT_LT(coordination_for_gamma(ps, g.gamma), target - 0.5);
  }
  // N = 13 over all gives the interior more (14.1 measured).
  EXPECT_GT(coordination_for_gamma(ps, gamma_for_coordination(ps, 13.0).gamma, inside), 13.5);
  EXPECT_THROW(gamma_for_coordination(ps, 2.0, inside), Error);   // below what gamma = 1 gives
  EXPECT_THROW(gamma_for_coordination(ps, 80.0, inside), Error);  // beyond gamma_max
  EXPECT_THROW(gamma_for_coordination(ps, 13.0, std::vector<char>(p.size(), 0)), Error);
}

TEST(Packing, AnInteriorNNeedsTheSameGammaInASmallerSpecimenAndAnNOverAllDoesNot) {
  // The same spheres (test::small_packing keeps the grain size) in a
  // specimen of an eighth of the volume: a larger share near the surface.
  const Packing &big = paper_specimen(), &small = test::small_packing(1250);
  const ParticleStore pb = to_particles(big, 2640), psm = to_particles(small, 2640);
  const double interior_big = gamma_for_coordination(pb, 14.0, interior_of(big)).gamma;
  const double interior_small = gamma_for_coordination(psm, 14.0, interior_of(small)).gamma;
  EXPECT_NEAR(interior_small / interior_big, 1.0, 0.01);
  const double all_big = gamma_for_coordination(pb, 13.0).gamma;
  const double all_small = gamma_for_coordination(psm, 13.0).gamma;
  EXPECT_GT(all_small / all_big, 1.02);  // the smaller specimen's interior is bonded more
}

TEST(Packing, AnInteriorNOnASpecimenWithoutAnInteriorIsRefused) {
  BondingChoice b;
  b.coordination = 13.0;
  b.coordination_of = CoordinationOf::kInterior;
  const std::string e = [&] {
    try {
      make_specimen(test::small_packing(200), Material{}, EngineOptions{}, b);
    } catch (const Error& x) {
      return std::string(x.what());
    }
    return std::string("accepted");
  }();
  EXPECT_NE(e.find("lie deeper than 2 (Rmax + Rmin)"), std::string::npos) << e;
  // The paper's N over all particles is still made, and says what is inside.
  b.coordination_of = CoordinationOf::kAllParticles;
  const Specimen s = make_specimen(test::small_packing(1250), Material{}, EngineOptions{}, b);
  EXPECT_NEAR(s.coordination, 13.0, 0.01);
  EXPECT_GT(s.interior_count, 10u);
  EXPECT_GT(s.interior_coordination, 14.0);
  b.coordination_of = CoordinationOf::kInterior;
  const Specimen inner = make_specimen(test::small_packing(1250), Material{}, EngineOptions{}, b);
  EXPECT_LE(std::abs(inner.interior_coordination - 13.0) * inner.interior_count, 1.0 + 1e-9);
  EXPECT_LT(inner.coordination, 12.0);
}

TEST(Packing, GammaLimitOfTheRadiusRatio) {
  EXPECT_DOUBLE_EQ(gamma_limit(1.0, 2.0), 1.5);  // the paper's Rmax/Rmin = 2 -> 1.5
  EXPECT_DOUBLE_EQ(gamma_limit(1.0, 1.0), 2.0);
}

TEST(Packing, SpaceFillingOrderPutsNeighboursNearInMemory) {
  const Packing& p = test::small_packing(2000);
  auto mean_index_distance = [](const Packing& q) {
    const PairList pairs = find_pairs(q.pos, q.radius, 1.5, 0.0);
    double s = 0.0;
    for (const auto& [a, b] : pairs) s += static_cast<double>(b - a);
    return s / static_cast<double>(pairs.size());
  };
  // Shuffle deterministically, then restore the curve order.
  Packing shuffled = p;
  for (std::size_t i = 0; i < shuffled.size(); ++i) {
    const std::size_t j = (i * 7919) % shuffled.size();
    std::swap(shuffled.pos[i], shuffled.pos[j]);
    std::swap(shuffled.radius[i], shuffled.radius[j]);
  }
  Packing sorted = shuffled;
  sort_along_space_filling_curve(sorted);
  EXPECT_LT(mean_index_distance(sorted), 0.2 * mean_index_distance(shuffled));
  EXPECT_LT(mean_index_distance(p), 0.2 * mean_index_distance(shuffled));
  // A packing read from a file is put in the curve's order too.
  const std::string path = temp_path("shuffled.txt");
  write_packing(path, shuffled, "");
  SpecimenConfig s;
  s.packing_file = path;
  const Packing read = obtain_packing(s, {});
  ASSERT_EQ(read.size(), p.size());
  EXPECT_LT(mean_index_distance(read), 0.2 * mean_index_distance(shuffled));
}

TEST(Packing, ADamagedCacheEntryIsMadeAgainNotUsed) {
  const fs::path cache = fs::temp_directory_path() / "rockdem_test_damaged_cache";
  fs::remove_all(cache);
  setenv("ROCKDEM_CACHE", cache.c_str(), 1);
  SpecimenConfig s;
  s.packing.count = 300;
  s.packing.shape = SpecimenShape::prism(0.0155, 0.0155, 0.031);
  const Packing made = obtain_packing(s, {});
  const fs::path entry = cache / packing_cache_name(s.packing);
  ASSERT_TRUE(fs::exists(entry));
  // Named for the build's sources: another build's packing is never taken.
  EXPECT_NE(entry.filename().string().find(source_digest()), std::string::npos);
  // One digit of one coordinate changed: still a valid packing file of the
  // right count, but not the packing this seed gives.
  std::stringstream text;
  text << std::ifstream(entry).rdbuf();
  std::string damaged = text.str();
  const std::size_t line = damaged.find('\n', damaged.find("# shape")) + 1;
  const std::size_t at = damaged.find(' ', line) - 3;  // a last digit of the first x
  damaged[at] = damaged[at] == '1' ? '2' : '1';
  std::ofstream(entry) << damaged;
  ASSERT_EQ(read_packing(entry.string()).size(), made.size());
  const Packing again = obtain_packing(s, {});
  unsetenv("ROCKDEM_CACHE");
  ASSERT_EQ(again.size(), made.size());
  EXPECT_EQ(again.pos, made.pos);  // made again, the same as the first time
  EXPECT_EQ(again.radius, made.radius);
  std::stringstream rewritten;
  rewritten << std::ifstream(entry).rdbuf();
  EXPECT_EQ(rewritten.str(), text.str());  // and the cache entry repaired
  fs::remove_all(cache);
}

// A cache directory with one file of each kind, each `days` old.
struct CacheFixture {
  fs::path dir;
  std::string own, other_old, other_recent, old_format, unfinished_old, unfinished_new, not_ours;
  explicit CacheFixture(const char* name) : dir(fs::temp_directory_path() / name) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    PackingOptions o;
    o.count = 123;
    own = packing_cache_name(o);  // this build's
    // Another build: the same name with another source digest.
    other_old = own;
    other_old.replace(other_old.find(source_digest()), source_digest().size(), "0123456789ab");
    other_recent = other_old;
    other_recent.replace(other_recent.find("-n123-"), 6, "-n456-");
    old_format = "packing-v2-prism-0.1.0-n300-r2-0.05x0.05x0.1-seed1-p1e+06-f4.txt";  // no digest
    unfinished_old = own + ".4242.tmp";
    unfinished_new = own + ".4343.tmp";
    not_ours = "notes.txt";
    put(own, 100, 1000);
    put(other_old, 40, 2000);
    put(other_recent, 10, 3000);
    put(old_format, 31, 4000);
    put(unfinished_old, 2.0 / 24, 500);
    put(unfinished_new, 0.5 / 24, 600);
    put(not_ours, 100, 10);
  }
  void put(const std::string& name, double days, std::size_t bytes) const {
    std::ofstream(dir / name) << std::string(bytes, 'x');
    const auto age = std::chrono::duration_cast<fs::file_time_type::duration>(
        std::chrono::duration<double>(days * 86400.0));
    fs::last_write_time(dir / name, fs::file_time_type::clock::now() - age);
  }
  bool has(const std::string& name) const { return fs::exists(dir / name); }
  ~CacheFixture() { fs::remove_all(dir); }
};

TEST(PackingCache, ListsWhoseEachPackingIsAndHowLongItLayUnused) {
  const CacheFixture f("rockdem_test_cache_list");
  const std::vector<CacheEntry> es = packing_cache_entries(f.dir.string());
  ASSERT_EQ(es.size(), 6u);  // notes.txt is not the cache's
  const auto of = [&](const std::string& name) {
    const auto it =
        std::find_if(es.begin(), es.end(), [&](const CacheEntry& e) { return e.name == name; });
    EXPECT_NE(it, es.end()) << name;
    return it == es.end() ? CacheEntry{} : *it;
  };
  EXPECT_TRUE(of(f.own).this_build);
  EXPECT_FALSE(of(f.other_old).this_build);
  EXPECT_FALSE(of(f.old_format).this_build);
  EXPECT_TRUE(of(f.unfinished_old).unfinished);
  EXPECT_FALSE(of(f.unfinished_old).this_build);
  EXPECT_EQ(of(f.other_recent).bytes, 3000u);
  EXPECT_NEAR(of(f.other_old).days_unused, 40.0, 0.01);
  EXPECT_NEAR(of(f.unfinished_new).days_unused, 0.5 / 24, 0.01);
}

TEST(PackingCache, APruneRemovesWhatThisBuildNeverReads) {
  const CacheFixture f("rockdem_test_cache_prune");
  // Unused for 30 days: the other builds' packings of 40 and 31 days, and
  // the unfinished file of two hours; not the one of half an hour (it may
  // be being written), not this build's of 100 days, not another file.
  CachePruned gone = prune_packing_cache(f.dir.string(), 30.0);
  EXPECT_EQ(gone.files, 3);
  EXPECT_EQ(gone.bytes, 2000u + 4000u + 500u);
  EXPECT_FALSE(f.has(f.other_old));
  EXPECT_FALSE(f.has(f.old_format));
  EXPECT_FALSE(f.has(f.unfinished_old));
  EXPECT_TRUE(f.has(f.other_recent));
  EXPECT_TRUE(f.has(f.unfinished_new));
  EXPECT_TRUE(f.has(f.own));
  EXPECT_TRUE(f.has(f.not_ours));
  // At any age: the other build's of 10 days too.
  gone = prune_packing_cache(f.dir.string(), 0.0);
  EXPECT_EQ(gone.files, 1);
  EXPECT_FALSE(f.has(f.other_recent));
  EXPECT_TRUE(f.has(f.own));
  // This build's too: only the file that is not the cache's and the one
  // that may be being written are left.
  gone = prune_packing_cache(f.dir.string(), 0.0, true);
  EXPECT_EQ(gone.files, 1);
  EXPECT_FALSE(f.has(f.own));
  EXPECT_TRUE(f.has(f.unfinished_new));
  EXPECT_TRUE(f.has(f.not_ours));
}

TEST(PackingCache, ANewPackingRemovesOtherBuildsUnusedForAMonthAndAReadMarksItsOwnUsed) {
  // A cache grew by a set of packings per build, none ever removed (283
  // files, 49.5 MB, on this machine, none of them the build's own after a
  // rebuild).
  const CacheFixture f("rockdem_test_cache_auto");
  setenv("ROCKDEM_CACHE", f.dir.c_str(), 1);
  SpecimenConfig s;
  s.packing.count = 300;
  s.packing.shape = SpecimenShape::prism(0.0155, 0.0155, 0.031);
  const Packing made = obtain_packing(s, {});
  const fs::path entry = f.dir / packing_cache_name(s.packing);
  ASSERT_TRUE(fs::exists(entry));
  EXPECT_FALSE(f.has(f.other_old));    // 40 days
  EXPECT_FALSE(f.has(f.old_format));   // 31 days
  EXPECT_TRUE(f.has(f.other_recent));  // 10 days
  EXPECT_TRUE(f.has(f.own));           // this build's, whatever its age
  // Read back six weeks later, it is marked used again.
  const auto six_weeks =
      std::chrono::duration_cast<fs::file_time_type::duration>(std::chrono::hours(24 * 42));
  fs::last_write_time(entry, fs::file_time_type::clock::now() - six_weeks);
  const Packing again = obtain_packing(s, {});
  unsetenv("ROCKDEM_CACHE");
  EXPECT_EQ(again.pos, made.pos);
  const auto unused = fs::file_time_type::clock::now() - fs::last_write_time(entry);
  EXPECT_LT(unused, std::chrono::minutes(5));
}

const MemoryLimit kMachineOf24GB{24e9, "this machine has"};
const MemoryLimit kMachineOf16GB{16e9, "this machine has"};

TEST(Packing, ASpecimenTooLargeForTheMachineIsRefusedBeforeAllocating) {
  EXPECT_NO_THROW(check_memory_for(10000, kMachineOf24GB));
  try {
    check_memory_for(100000000, kMachineOf24GB);  // the largest count the config allows
    ADD_FAILURE() << "10^8 spheres in 24 GB accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("300.0 GB"), std::string::npos) << m;  // what it needs
    EXPECT_NE(m.find("24.0 GB"), std::string::npos) << m;   // what there is
  }
  // And through obtain_packing, on this machine, at once (if it is smaller
  // than the 300 GB such a specimen needs).
  const double memory =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (memory < 240e9) {
    SpecimenConfig s;
    s.packing.count = 100000000;
    EXPECT_THROW(obtain_packing(s, {}), Error);
  }
}

TEST(Packing, RunsAtOnceAreAsManyAsTheMemoryHolds) {
  // An envelope ran a test per core at once, each with its own specimen,
  // whatever the memory: each run was checked alone.
  EXPECT_EQ(runs_that_fit_in_memory(10000, 2, kMachineOf16GB).runs, 2);
  EXPECT_TRUE(runs_that_fit_in_memory(10000, 2, kMachineOf16GB).note.empty());
  const RunsInMemory some = runs_that_fit_in_memory(1000000, 8, kMachineOf16GB);  // 3 GB each
  EXPECT_EQ(some.runs, 4);  // 12 GB of the 12.8 that may be taken
  EXPECT_EQ(some.note,
            "8 runs of 1000000 spheres at once need about 24.0 GB and this machine has 16.0 GB "
            "of memory: 4 at a time");
  // One that does not fit alone is still one (check_memory_for refuses it).
  EXPECT_EQ(runs_that_fit_in_memory(10000000, 4, kMachineOf16GB).runs, 1);
}

TEST(Packing, UnderUlimitVTheThreadsStacksAreCountedAgainstTheLimit) {
  // ulimit -v counts each thread's stack, reserved if never touched; two
  // runs that fitted the rest of the limit left libgomp no room for a
  // thread, and it ended the process ("Thread creation failed", exit 1).
  const int saved = thread_count();
  set_thread_count(1);
  const MemoryLimit ulimit_v{0.25e9, "this process may use (ulimit -v)", true};
  MemoryLimit same_of_a_machine = ulimit_v;
  same_of_a_machine.address_space = false;
  // Two runs of 33 300 spheres need 199.8 MB of the 200 that may be taken.
  EXPECT_EQ(runs_that_fit_in_memory(33300, 2, same_of_a_machine).runs, 2);
  const RunsInMemory fit = runs_that_fit_in_memory(33300, 2, ulimit_v);
  EXPECT_EQ(fit.runs, 1);
  EXPECT_EQ(fit.note, fmt::format("2 runs of 33300 spheres at once need about 0.2 GB and this "
                                  "process may use (ulimit -v) 0.2 GB of memory, {:.0f} MB of it "
                                  "for the stacks of 2 threads: 1 at a time",
                                  2 * thread_stack_bytes() / 1e6));
  EXPECT_NO_THROW(check_memory_for(66600, same_of_a_machine));
  EXPECT_THROW(check_memory_for(66600, ulimit_v), Error);
  set_thread_count(saved);
}

// A fake /sys/fs/cgroup: limit files where the test puts them.
void write_limit(const fs::path& file, const std::string& value) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << value << "\n";
}

TEST(MemoryLimit, ACgroupLimitIsTheLeastOnTheGroupsPathInEitherVersion) {
  const fs::path root = temp_path("cgroup");
  fs::remove_all(root);
  // cgroup v1 (this machine's kind): the job's parent has the limit, the job
  // none (v1 writes 2^63 rounded to a page for "none").
  write_limit(root / "memory/memory.limit_in_bytes", "9223372036854771712");
  write_limit(root / "memory/slurm/memory.limit_in_bytes", "8000000000");
  write_limit(root / "memory/slurm/job_7/memory.limit_in_bytes", "9223372036854771712");
  const std::string v1 = "5:cpu,cpuacct:/slurm/job_7\n4:memory:/slurm/job_7\n0::/\n";
  EXPECT_EQ(cgroup_memory_limit_bytes(v1, root), 8e9);
  // A limit on the group itself, tighter than its parent's, wins.
  write_limit(root / "memory/slurm/job_7/memory.limit_in_bytes", "2000000000");
  EXPECT_EQ(cgroup_memory_limit_bytes(v1, root), 2e9);
  // A container sees its own group at the mount's root: a path that is not
  // under the mount is read there.
  EXPECT_EQ(cgroup_memory_limit_bytes("4:memory:/docker/abc\n", root), 0.0);
  write_limit(root / "memory/memory.limit_in_bytes", "3000000000");
  EXPECT_EQ(cgroup_memory_limit_bytes("4:memory:/docker/abc\n", root), 3e9);

  // cgroup v2, at the root (a unified host) or under unified/ (a hybrid one).
  const fs::path v2 = temp_path("cgroup2");
  fs::remove_all(v2);
  write_limit(v2 / "user.slice/memory.max", "max");
  write_limit(v2 / "user.slice/run.scope/memory.max", "max");
  EXPECT_EQ(cgroup_memory_limit_bytes("0::/user.slice/run.scope\n", v2), 0.0);
  write_limit(v2 / "user.slice/memory.max", "4000000000");
  EXPECT_EQ(cgroup_memory_limit_bytes("0::/user.slice/run.scope\n", v2), 4e9);
  write_limit(v2 / "unified/user.slice/run.scope/memory.max", "1500000000");
  EXPECT_EQ(cgroup_memory_limit_bytes("0::/user.slice/run.scope\n", v2), 1.5e9);
  // No cgroup file to read, or text that is not /proc/self/cgroup: no limit.
  EXPECT_EQ(cgroup_memory_limit_bytes("", root), 0.0);
  EXPECT_EQ(cgroup_memory_limit_bytes("garbage\n4:memory\n", root), 0.0);
  fs::remove_all(root);
  fs::remove_all(v2);
}

TEST(MemoryLimit, WhatACgroupHasLeftIsTheLeastOfEachLimitLessItsAnonymousMemory) {
  // What the figures' Python may take beside the run, in a job's cgroup.
  const fs::path root = temp_path("cgroup_left");
  fs::remove_all(root);
  write_limit(root / "memory/memory.limit_in_bytes", "9223372036854771712");  // none
  write_limit(root / "memory/slurm/memory.limit_in_bytes", "8000000000");
  write_limit(root / "memory/slurm/memory.stat", "cache 5000000000\ntotal_rss 7000000000");
  write_limit(root / "memory/slurm/job_7/memory.limit_in_bytes", "2000000000");
  write_limit(root / "memory/slurm/job_7/memory.stat",
              "cache 900000000\nrss 1\ntotal_cache 900000000\ntotal_rss 1500000000");
  const std::string v1 = "5:cpu,cpuacct:/slurm/job_7\n4:memory:/slurm/job_7\n0::/\n";
  // The job's 0.5 GB, not the parent's 1 GB, nor what page cache would leave.
  EXPECT_EQ(cgroup_memory_left_bytes(v1, root), 5e8);
  write_limit(root / "memory/slurm/memory.stat", "total_rss 7800000000");
  EXPECT_EQ(cgroup_memory_left_bytes(v1, root), 2e8);  // the parent's is less
  write_limit(root / "memory/slurm/memory.stat", "total_rss 9000000000");
  EXPECT_EQ(cgroup_memory_left_bytes(v1, root), 0.0);  // over: none
  // cgroup v2's names; no limit anywhere on the path: negative.
  const fs::path v2 = temp_path("cgroup2_left");
  fs::remove_all(v2);
  write_limit(v2 / "job/memory.max", "max");
  write_limit(v2 / "job/memory.stat", "anon 100000000\nfile 900000000");
  EXPECT_LT(cgroup_memory_left_bytes("0::/job\n", v2), 0.0);
  write_limit(v2 / "job/memory.max", "300000000");
  EXPECT_EQ(cgroup_memory_left_bytes("0::/job\n", v2), 2e8);
  EXPECT_LT(cgroup_memory_left_bytes("", v2), 0.0);
  fs::remove_all(root);
  fs::remove_all(v2);
}

TEST(MemoryLimit, ThisProcessesLimitIsTheMachinesOrLess) {
  const double machine =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  const MemoryLimit m = memory_limit();
  EXPECT_GT(m.bytes, 0.0);
  EXPECT_LE(m.bytes, machine);
  EXPECT_FALSE(m.what.empty());
}

TEST(PackingFile, RoundTripIsExact) {
  const Packing& p = test::small_packing(800);
  const std::string path = temp_path("roundtrip.txt");
  write_packing(path, p, "seed 1\nsecond line");
  const Packing q = read_packing(path);
  ASSERT_EQ(q.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(q.pos[i], p.pos[i]);
    EXPECT_EQ(q.radius[i], p.radius[i]);
  }
  EXPECT_EQ(q.shape.wx, p.shape.wx);
  EXPECT_EQ(q.shape.height, p.shape.height);
}

TEST(PackingFile, ReadsAYadeTextExtFileWithCommentsAndNoShape) {
  const std::string path = temp_path("yade.txt");
  {
    std::ofstream f(path);
    f << "#format x_y_z_r\n\n  # another comment\n"
      << "0.001 0.002 0.003 0.001\n"
      << "\t0.004   0.002 0.003 0.0015\n";
  }
  const Packing q = read_packing(path);
  ASSERT_EQ(q.size(), 2u);
  // Shape = bounding box of the spheres, moved to the origin.
  EXPECT_NEAR(q.shape.wx, 0.004 + 0.0015 - 0.0, 1e-15);
  EXPECT_NEAR(q.shape.wy, 0.003, 1e-15);
  EXPECT_NEAR(q.pos[0].x, 0.001, 1e-15);
  EXPECT_NEAR(q.pos[0].y, 0.0015, 1e-15);
}

std::string write_text(const std::string& name, const std::string& content) {
  const std::string path = temp_path(name);
  std::ofstream(path) << content;
  return path;
}

void expect_read_error(const std::string& content, const std::string& fragment) {
  const std::string path = temp_path("bad.txt");
  {
    std::ofstream f(path);
    f << content;
  }
  try {
    read_packing(path);
    ADD_FAILURE() << "no error for: " << content;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(PackingFile, BadLinesAreRefusedWithFileAndLine) {
  expect_read_error("0 0 0 0.001\n0 0 0.001\n", ":2: expected 4 numbers");
  expect_read_error("0 0 0 0.001\n0 0 0 0.001 7\n", ":2: expected 4 numbers");
  expect_read_error("0 0 abc 0.001\n", ":1: 'abc' is not a number");
  expect_read_error("0 0 0 -0.001\n", ":1: radius -0.001 must be positive");
  expect_read_error("0 0 0 0\n", ":1: radius 0 must be positive");
  expect_read_error("0 nan 0 0.001\n", ":1: non-finite value");
  expect_read_error("# nothing\n", "holds no spheres");
}

TEST(PackingFile, AStraySphereFarFromTheBulkIsRefusedByLine) {
  const Packing& p = test::small_packing(800);
  const std::string path = temp_path("stray.txt");
  {
    std::ofstream f(path);
    f.precision(17);
    f << "# a packing with one stray sphere\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 x = i == 500 ? Vec3{100.0, 0.01, 0.02} : p.pos[i];
      f << x.x << ' ' << x.y << ' ' << x.z << ' ' << p.radius[i] << '\n';
    }
  }
  try {
    read_packing(path);
    ADD_FAILURE() << "a stray sphere 100 m away was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("line 502"), std::string::npos) << m;  // the comment is line 1
    EXPECT_NE(m.find("outside the bulk"), std::string::npos) << m;
  }
  // The same packing without it reads (no false alarm on a real specimen).
  const std::string clean = temp_path("clean.txt");
  write_packing(clean, p, "");
  EXPECT_EQ(read_packing(clean).size(), p.size());
}

TEST(PackingFile, SpheresFillingLittleOfTheirBoxAreNoPacking) {
  // Two spheres a kilometre apart (too few for the outlier test): refused
  // with the figure, where sampling the specimen's porosity used to hang.
  expect_read_error("0.001 0.004 1003 0.001\n0.004 0.002 0.003 0.0015\n",
                    "fill 7.38e-05 % of their bounding box");
  // A row of touching spheres, one sphere, and a real packing read.
  EXPECT_EQ(read_packing(write_text("row.txt", "0 0 0 1\n2 0 0 1\n4 0 0 1\n")).size(), 3u);
  EXPECT_EQ(read_packing(write_text("one.txt", "0 0 0 1\n")).size(), 1u);
  const Packing& p = test::small_packing(800);
  const std::string path = temp_path("dense.txt");
  write_packing(path, p, "");
  EXPECT_EQ(read_packing(path).size(), p.size());
}

TEST(PackingFile, AShapeHeaderThatDisagreesWithTheSpheresIsRefused) {
  const Packing& p = test::small_packing(800);
  Packing wrong = p;
  wrong.shape.height *= 2.0;  // the header claims twice the height
  const std::string path = temp_path("wrong_shape.txt");
  write_packing(path, wrong, "");
  try {
    read_packing(path);
    ADD_FAILURE() << "a header of twice the height was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("header says " + wrong.shape.describe()), std::string::npos) << m;
    EXPECT_NE(m.find("the spheres span"), std::string::npos) << m;  // both sizes named
  }
}

}  // namespace
}  // namespace rockdem
