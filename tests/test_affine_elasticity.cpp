// The elasticity of a bond network under a uniform strain: closed forms on
// hand-made networks, then the elastic nu a UCS test measures.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/curve_analysis.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "engine/affine_elasticity.hpp"
#include "helpers.hpp"
#include "lab/lab_job.hpp"
#include "lab/specimen.hpp"

namespace rockdem {
namespace {

// Particle 0 at the origin bonded to one particle at distance d along each
// of `dirs` (radii r): a network whose bond directions are chosen exactly.
struct Star {
  ParticleStore p;
  InteractionStore pairs;
};

Star star(const std::vector<Vec3>& dirs, double r, double d) {
  Star s;
  s.p.add({0, 0, 0}, r, 2640);
  PairState bond;
  bond.kind = InteractionKind::kBond;
  bond.d_eq = d;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    s.p.add(d * dirs[k], r, 2640);
    s.pairs.push(0, static_cast<std::uint32_t>(k + 1), bond);
  }
  return s;
}

const auto anywhere = [](const Vec3&) { return true; };

TEST(AffineElasticity, ACubicLatticeHasItsSpringsModuliAndNoPoissonEffect) {
  // Six bonds along +-x, +-y, +-z of length a: a simple cubic lattice's
  // three bonds per cell a^3. Uniaxial stress along z stretches the z bonds
  // only: E = kn a^2 / a^3 and nu = 0; a shear yz turns the y and z bonds,
  // each by the arm s of its translation: C44 = ks s a / (2 a^3).
  const double r = 1e-3, a = 2.6e-3;  // a gap: gamma_int 1.3
  const Star s = star({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, r, a);
  Material m = test::test_material();
  const double kn = normal_stiffness(m.young_eq, r, r), ks = kn / m.kn_over_ks;
  for (const bool contact_point_arms : {false, true}) {
    m.contact_point_arms = contact_point_arms;
    const double arm = contact_point_arms ? a : 2 * r;  // YADE's: the translation times (Ra + Rb)/D
    const AffineElasticity e = affine_elasticity(s.p, s.pairs, m, 2 * a * a * a, anywhere);
    EXPECT_EQ(e.bonds, 6u);
    EXPECT_NEAR(e.young_modulus / (kn / a), 1.0, 1e-12);
    EXPECT_NEAR(e.poisson_ratio, 0.0, 1e-12);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(e.stiffness[c][c] / (kn / a), 1.0, 1e-12);
      EXPECT_NEAR(e.stiffness[3 + c][3 + c] / (ks * arm * a / (2 * a * a * a)), 1.0, 1e-12);
      EXPECT_NEAR(e.stiffness[c][(c + 1) % 3], 0.0, 1e-9 * kn / a);
    }
    EXPECT_NEAR(e.beta, arm / a, 1e-12);
  }
}

TEST(AffineElasticity, IsotropicBondsGiveTheClosedFormNuAndE) {
  // Bond directions spread evenly over the sphere (a Fibonacci lattice of
  // 20 000 points): nu = (A - B)/(4A + B), E = mu (3 lambda + 2 mu)/(lambda
  // + mu) with lambda = (A - B)/15, mu = (2A + 3B)/30, A = sum kn D^2 / V,
  // B = sum ks s D / V (engine/affine_elasticity.hpp).
  std::vector<Vec3> dirs;
  const int n = 20000;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n, rho = std::sqrt(1.0 - z * z);
    dirs.push_back({rho * std::cos(golden * k), rho * std::sin(golden * k), z});
  }
  const double r = 1e-3, d = 2.9e-3, volume = 1e-6;
  const Star s = star(dirs, r, d);
  for (const double ratio : {1.0, 2.5, 10.0, 1000.0}) {
    Material m = test::test_material();
    m.kn_over_ks = ratio;
    const AffineElasticity e = affine_elasticity(s.p, s.pairs, m, volume, anywhere);
    const double kn = normal_stiffness(m.young_eq, r, r), ks = kn / ratio;
    const double A = n * kn * d * d / volume, B = n * ks * (2 * r) * d / volume;
    const double lambda = (A - B) / 15, mu = (2 * A + 3 * B) / 30;
    EXPECT_NEAR(e.beta, 2 * r / d, 1e-12);
    EXPECT_NEAR(e.poisson_ratio, (A - B) / (4 * A + B), 1e-4) << "kn/ks " << ratio;
    EXPECT_NEAR(e.poisson_ratio, isotropic_affine_poisson_ratio(ratio, e.beta), 1e-4);
    EXPECT_NEAR(e.young_modulus / (mu * (3 * lambda + 2 * mu) / (lambda + mu)), 1.0, 1e-4);
    EXPECT_LT(e.poisson_ratio, 0.25);
    // The inverse gives back kn/ks.
    EXPECT_NEAR(
        kn_over_ks_for_affine_poisson_ratio(isotropic_affine_poisson_ratio(ratio, e.beta), e.beta) /
            ratio,
        1.0, 1e-9);
  }
  // The usual bonded-sphere estimate is beta = 1: (1 - ks/kn)/(4 + ks/kn).
  EXPECT_DOUBLE_EQ(isotropic_affine_poisson_ratio(2.5, 1.0), 0.6 / 4.4);
  EXPECT_TRUE(std::isinf(kn_over_ks_for_affine_poisson_ratio(0.25, 0.87)));
  EXPECT_THROW(kn_over_ks_for_affine_poisson_ratio(-1.0, 0.87), Error);
}

TEST(AffineElasticity, ABondFreeRegionIsRefusedByName) {
  const Star s = star({{1, 0, 0}}, 1e-3, 2e-3);
  const Material m = test::test_material();
  const auto nowhere = [](const Vec3&) { return false; };
  EXPECT_THROW(affine_elasticity(s.p, s.pairs, m, 1e-6, nowhere), Error);
  EXPECT_THROW(affine_elasticity(s.p, s.pairs, m, 0.0, anywhere), Error);
}

TEST(AffineElasticity, IsTheElasticNuTheGaugeOfAUcsTestReads) {
  // Bonds that cannot break, loaded to 0.05 % strain: the gauge on the
  // middle half reads the bonded rock's nu, which is the affine estimate of
  // its interior bonds (here 0.0232 / 0.0231, 0.1477 / 0.1477 and 0.2366 /
  // 0.2355; on rockdem's 2 000- to 10 000-sphere granite specimens within
  // 0.007, docs/elasticity.md). Without YADE's (Ra + Rb)/D on the
  // translation (beta = 1) the estimate would be 0 at kn/ks 1 and 0.136 at
  // 2.5.
  LabJob job;
  job.material.young_eq = 68e9;
  job.material.tensile_strength = 1e12;
  job.material.cohesion = 1e13;
  job.bonding.gamma = 1.45;
  job.test = "ucs";
  job.lab.max_strain = 5e-4;
  const Packing& packing = test::small_packing(2000);
  for (const double ratio : {1.0, 2.5, 20.0}) {
    job.material.kn_over_ks = ratio;
    const LabJobResult r = run_lab_job(packing, job);
    const CurveAnalysis a = analyse_curve(r.result.series, CurveAnalysisOptions{});
    ASSERT_TRUE(a.valid && std::isfinite(a.gauge_poisson_ratio));
    ASSERT_TRUE(r.result.cracks.empty());
    ASSERT_TRUE(std::isfinite(r.affine_poisson_ratio));
    EXPECT_NEAR(a.gauge_poisson_ratio, r.affine_poisson_ratio, 0.004) << "kn/ks " << ratio;
    // The interior's bonds are near isotropic: the formula of their beta.
    const Specimen s = make_specimen(packing, job.material, job.engine, job.bonding);
    const auto e = interior_affine_elasticity(s, job.material);
    ASSERT_TRUE(e.has_value());
    EXPECT_DOUBLE_EQ(e->poisson_ratio, r.affine_poisson_ratio);
    EXPECT_NEAR(e->poisson_ratio, isotropic_affine_poisson_ratio(ratio, e->beta), 0.002);
    EXPECT_LT(e->beta, 0.95);  // gapped bonds: (Ra + Rb)/D < 1
    if (ratio == 1.0) {
      EXPECT_GT(a.gauge_poisson_ratio, 0.02);
    }
  }
}

TEST(AffineElasticity, ASpecimenWithoutAnInteriorHasNone) {
  // 200 spheres: no bond lies 2 (Rmax + Rmin) deep in enough number.
  const Packing& packing = test::small_packing(200);
  BondingChoice bonding;
  bonding.gamma = 1.45;
  const Material m = test::test_material();
  const Specimen s = make_specimen(packing, m, EngineOptions{}, bonding);
  EXPECT_FALSE(interior_affine_elasticity(s, m).has_value());
}

}  // namespace
}  // namespace rockdem
