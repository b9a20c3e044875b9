#include "engine/integrator.hpp"

namespace rockdem {

void integrate_leapfrog(ParticleStore& p, double dt, double damping) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n; ++q) {
    if (p.flags[q] & kVelocityDriven) {
      p.pos[q] += dt * p.vel[q];
      continue;
    }
    const double inv_m = 1.0 / p.mass[q];
    const double inv_i = 1.0 / p.inertia[q];
    Vec3& v = p.vel[q];
    Vec3& w = p.angvel[q];
    for (int a = 0; a < 3; ++a) {
      const double f = damp(p.force[q][a], v[a], 0.5 * dt * inv_m, damping);
      v[a] += dt * inv_m * f;
      const double t = damp(p.torque[q][a], w[a], 0.5 * dt * inv_i, damping);
      w[a] += dt * inv_i * t;
    }
    p.pos[q] += dt * v;
  }
}

void move_walls(std::vector<Wall>& walls, double dt) {
  for (Wall& w : walls) w.position += dt * w.velocity;
}

}  // namespace rockdem
