#include "engine/energy.hpp"

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace rockdem {

double kinetic_energy(const ParticleStore& p) {
  return deterministic_sum<double>(p.size(), [&](std::size_t q) {
    if (p.driven(q)) return 0.0;
    return 0.5 * (p.mass[q] * norm2(p.vel[q]) + p.inertia[q] * norm2(p.angvel[q]));
  });
}

double kinetic_energy_leapfrog(const ParticleStore& before, const ParticleStore& after) {
  return deterministic_sum<double>(after.size(), [&](std::size_t q) {
    if (after.driven(q)) return 0.0;
    return 0.5 * (after.mass[q] * dot(before.vel[q], after.vel[q]) +
                  after.inertia[q] * dot(before.angvel[q], after.angvel[q]));
  });
}

double elastic_energy(std::span<const Vec3> pos, std::span<const double> radius,
                      const InteractionStore& pairs, const Material& m) {
  const LawConstants law(m);
  return deterministic_sum<double>(pairs.size(), [&](std::size_t k) {
    const PairState s = pairs.state(k);
    if (s.kind == InteractionKind::kNone) return 0.0;
    const std::uint32_t a = pairs.i[k], b = pairs.j[k];
    const PairLaw pl = law.pair(radius[a], radius[b]);
    const double un = s.d_eq - norm(pos[b] - pos[a]);
    return 0.5 * pl.kn * un * un + 0.5 * norm2(s.shear_force) / pl.ks;
  });
}

double unbalanced_force_ratio(const ParticleStore& p, const InteractionStore& pairs,
                              std::span<const double> slot_force_norm) {
  if (slot_force_norm.size() != pairs.size())
    throw Error("unbalanced_force_ratio: one force norm per slot expected");
  struct Acc {
    double sum = 0.0;
    double count = 0.0;
    Acc& operator+=(const Acc& o) {
      sum += o.sum;
      count += o.count;
      return *this;
    }
  };
  const Acc resultant = deterministic_sum<Acc>(p.size(), [&](std::size_t q) {
    return p.driven(q) ? Acc{} : Acc{norm(p.force[q]), 1.0};
  });
  const Acc contact = deterministic_sum<Acc>(pairs.size(), [&](std::size_t k) {
    return pairs.kind[k] == InteractionKind::kNone ? Acc{} : Acc{slot_force_norm[k], 1.0};
  });
  if (resultant.count == 0.0 || contact.count == 0.0 || contact.sum == 0.0) return 0.0;
  return (resultant.sum / resultant.count) / (contact.sum / contact.count);
}

}  // namespace rockdem
