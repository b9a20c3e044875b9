#include "engine/affine_elasticity.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/linear_solve.hpp"

namespace rockdem {

namespace {

// The tensor indices of the Voigt components xx, yy, zz, yz, xz, xy.
constexpr int kRow[6] = {0, 1, 2, 1, 0, 0}, kCol[6] = {0, 1, 2, 2, 2, 1};

// The symmetric strain of Voigt component c set to 1 (engineering shear).
void unit_strain(int c, double e[3][3]) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) e[a][b] = 0.0;
  const int r = kRow[c], s = kCol[c];
  e[r][s] = e[s][r] = r == s ? 1.0 : 0.5;
}

}  // namespace

std::vector<AffineBond> affine_bonds(const ParticleStore& p, const InteractionStore& pairs,
                                     const Material& m,
                                     const std::function<bool(const Vec3&)>& in_region) {
  const LawConstants law(m);
  std::vector<AffineBond> bonds;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (pairs.kind[k] != InteractionKind::kBond) continue;
    const std::uint32_t a = pairs.i[k], b = pairs.j[k];
    if (!in_region(0.5 * (p.pos[a] + p.pos[b]))) continue;
    const Vec3 dx = p.pos[b] - p.pos[a];
    const double d = norm(dx);
    const double ra = p.radius[a], rb = p.radius[b];
    const PairLaw pl = law.pair(ra, rb);
    // The translation's arm (physics/pair_kinematics.hpp): YADE's scale
    // (Ra + Rb)/D on the relative displacement D (eps n).
    const double arm = m.contact_point_arms ? d : ra + rb;
    bonds.push_back({(1.0 / d) * dx, d, arm, pl.kn, pl.ks});
  }
  return bonds;
}

AffineElasticity affine_elasticity(const std::vector<AffineBond>& bonds, double volume) {
  if (!(volume > 0.0)) throw Error(fmt::format("affine elasticity: volume {} must be > 0", volume));
  if (bonds.empty()) throw Error("affine elasticity: no bond in the region");
  double sum_arm = 0.0, sum_d = 0.0;  // sum(kn s D), sum(kn D^2)
  for (const AffineBond& bd : bonds) {
    sum_arm += bd.kn * bd.arm * bd.d;
    sum_d += bd.kn * bd.d * bd.d;
  }
  AffineElasticity out;
  out.bonds = bonds.size();
  out.beta = sum_arm / sum_d;
  // Column c of the stiffness: the stress of the unit strain c.
  for (int c = 0; c < 6; ++c) {
    double e[3][3];
    unit_strain(c, e);
    double sigma[3][3] = {};
    for (const AffineBond& bd : bonds) {
      const Vec3 en{e[0][0] * bd.n.x + e[0][1] * bd.n.y + e[0][2] * bd.n.z,
                    e[1][0] * bd.n.x + e[1][1] * bd.n.y + e[1][2] * bd.n.z,
                    e[2][0] * bd.n.x + e[2][1] * bd.n.y + e[2][2] * bd.n.z};
      const double stretch = dot(bd.n, en);  // n.eps.n
      const Vec3 f = (bd.kn * bd.d * stretch) * bd.n + (bd.ks * bd.arm) * (en - stretch * bd.n);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) sigma[a][b] += f[a] * bd.d * bd.n[b];  // Love-Weber
    }
    for (int r = 0; r < 6; ++r)  // the symmetric part
      out.stiffness[r][c] = 0.5 * (sigma[kRow[r]][kCol[r]] + sigma[kCol[r]][kRow[r]]) / volume;
  }
  // A uniaxial stress along z: C eps = (0, 0, 1, 0, 0, 0).
  std::vector<double> A(36);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) A[r * 6 + c] = out.stiffness[r][c];
  const std::vector<double> eps = solve_linear(A, {0, 0, 1, 0, 0, 0}, "affine elasticity");
  out.young_modulus = 1.0 / eps[2];
  out.poisson_ratio = -0.5 * (eps[0] + eps[1]) / eps[2];
  return out;
}

double isotropic_affine_poisson_ratio(double kn_over_ks, double beta) {
  const double x = beta / kn_over_ks;  // beta ks/kn
  return (1.0 - x) / (4.0 + x);
}

double kn_over_ks_for_affine_poisson_ratio(double nu, double beta) {
  if (!(nu > -1.0)) throw Error(fmt::format("nu = {} must be above -1", nu));
  if (nu >= 0.25) return std::numeric_limits<double>::infinity();
  const double x = (1.0 - 4.0 * nu) / (1.0 + nu);  // beta ks/kn
  return beta / x;
}

}  // namespace rockdem
