#include "engine/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/pair_kinematics.hpp"
#include "physics/wall_law.hpp"

namespace rockdem {

double pwave_time_step(const ParticleStore& p, const Material& m) {
  double rmin = std::numeric_limits<double>::max();
  for (double r : p.radius) rmin = std::min(rmin, r);
  return rmin * std::sqrt(m.density / m.young_eq);
}

double stability_time_step(const ParticleStore& p, const InteractionStore& pairs,
                           const std::vector<Wall>& walls, const Material& m) {
  const std::size_t n = p.size();
  std::vector<double> k_trans(n, 0.0), k_rot(n, 0.0);
  const LawConstants law(m);
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const std::uint32_t a = pairs.i[s], b = pairs.j[s];
    const double ra = p.radius[a], rb = p.radius[b];
    const PairLaw pl = law.pair(ra, rb);
    const double k = std::max(pl.kn, pl.ks);
    k_trans[a] += k;
    k_trans[b] += k;
    // Arms from each centre to the contact point (middle of the gap).
    const double d = norm(p.pos[b] - p.pos[a]);
    const double la = contact_arm_a(d, ra, rb), lb = d - la;
    k_rot[a] += pl.ks * la * la;
    k_rot[b] += pl.ks * lb * lb;
  }
  for (const Wall& w : walls) {
    for (std::uint32_t q : w.candidates) {
      const WallLaw wl = wall_law(m, p.radius[q], w.friction);
      k_trans[q] += std::max(wl.kn, wl.ks);
      k_rot[q] += wl.ks * p.radius[q] * p.radius[q];
    }
  }
  double dt = std::numeric_limits<double>::max();
  for (std::size_t q = 0; q < n; ++q) {
    if (k_trans[q] > 0.0) dt = std::min(dt, std::sqrt(p.mass[q] / k_trans[q]));
    if (k_rot[q] > 0.0) dt = std::min(dt, std::sqrt(p.inertia[q] / k_rot[q]));
  }
  return dt;
}

double largest_stable_time_step(const ParticleStore& p, const InteractionStore& pairs,
                                const std::vector<Wall>& walls, const Material& m) {
  return kStableMultiple * stability_time_step(p, pairs, walls, m);
}

double choose_time_step(const ParticleStore& p, const InteractionStore& pairs,
                        const std::vector<Wall>& walls, const Material& m, double safety) {
  return std::min(safety * pwave_time_step(p, m), largest_stable_time_step(p, pairs, walls, m));
}

}  // namespace rockdem
