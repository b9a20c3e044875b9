#include "engine/pair_forces.hpp"

#include <algorithm>

#include "physics/pair_kinematics.hpp"

namespace rockdem {

void compute_pair_forces(const ParticleStore& p, InteractionStore& pairs, const LawConstants& law,
                         double dt, std::vector<SlotEvent>& events) {
  const std::size_t n = pairs.size();
  const std::size_t first_new = events.size();
#pragma omp parallel
  {
    std::vector<SlotEvent> local;
#pragma omp for schedule(static) nowait
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t a = pairs.i[k], b = pairs.j[k];
      PairState& s = pairs.state[k];
      const double ra = p.radius[a], rb = p.radius[b];
      if (s.kind == InteractionKind::kNone) {
        // A neighbour within the skin: does it touch yet? (gamma_int = 1
        // after the first step, Section 2.2.)
        const double reach = ra + rb;
        if (norm2(p.pos[b] - p.pos[a]) >= reach * reach) {
          pairs.force[k] = {};
          continue;
        }
        s = PairState{};
        s.kind = InteractionKind::kContact;
        s.d_eq = reach;
      }
      const PairKinematics kin = pair_kinematics(p.pos[a], p.pos[b], ra, rb, p.vel[a], p.vel[b],
                                                 p.angvel[a], p.angvel[b], dt);
      double fn = 0.0;
      const PairEvent ev = apply_pair_law(law.pair(ra, rb), s, kin, fn);
      pairs.force[k] = fn * kin.normal + s.shear_force;
      pairs.point[k] = kin.contact_point;
      if (ev != PairEvent::kNone)
        local.push_back({static_cast<std::uint32_t>(k), ev, kin.normal, kin.contact_point});
    }
    if (!local.empty()) {
#pragma omp critical(rockdem_pair_events)
      events.insert(events.end(), local.begin(), local.end());
    }
  }
  std::sort(events.begin() + static_cast<std::ptrdiff_t>(first_new), events.end(),
            [](const SlotEvent& x, const SlotEvent& y) { return x.slot < y.slot; });
}

void gather_pair_forces(ParticleStore& p, const InteractionStore& pairs) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n; ++q) {
    Vec3 f{}, t{};
    const Vec3 x = p.pos[q];
    for (std::uint32_t e = pairs.offset[q]; e < pairs.offset[q + 1]; ++e) {
      const std::uint32_t entry = pairs.adjacency[e];
      const std::uint32_t k = entry & ~InteractionStore::kSlotIsJ;
      const Vec3 fk = (entry & InteractionStore::kSlotIsJ) ? pairs.force[k] : -pairs.force[k];
      f += fk;
      t += cross(pairs.point[k] - x, fk);
    }
    p.force[q] = f;
    p.torque[q] = t;
  }
}

}  // namespace rockdem
