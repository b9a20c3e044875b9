#include "engine/wall_forces.hpp"

#include "core/parallel.hpp"
#include "physics/wall_law.hpp"

namespace rockdem {

namespace {
struct WallTotals {
  double normal_force = 0.0;
  double stiffness = 0.0;
  int touching = 0;
  WallTotals& operator+=(const WallTotals& o) {
    normal_force += o.normal_force;
    stiffness += o.stiffness;
    touching += o.touching;
    return *this;
  }
};
}  // namespace

void apply_wall_forces(ParticleStore& p, std::vector<Wall>& walls, const Material& m, double dt) {
  for (Wall& w : walls) {
    const Vec3 n = w.normal();
    const std::size_t nc = w.candidates.size();
    // Per-candidate work in parallel (distinct particles), totals summed in
    // fixed blocks.
    const WallTotals totals = deterministic_sum<WallTotals>(nc, [&](std::size_t c) {
      const std::uint32_t q = w.candidates[c];
      const WallLaw law = wall_law(m, p.radius[q], w.friction);
      const WallContactResult r = apply_wall_law(law, p.pos[q], p.radius[q], w.distance(p.pos[q]),
                                                 n, p.vel[q], p.angvel[q], dt, w.shear_force[c]);
      WallTotals t;
      if (r.normal_force > 0.0) {
        p.force[q] += r.force;
        p.torque[q] += cross(r.contact_point - p.pos[q], r.force);
        t.normal_force = r.normal_force;
        t.stiffness = law.kn;
        t.touching = 1;
      }
      return t;
    });
    w.normal_force = totals.normal_force;
    w.stiffness = totals.stiffness;
    w.touching = totals.touching;
  }
}

}  // namespace rockdem
