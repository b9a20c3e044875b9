#include "engine/integrator.hpp"

#include "core/simd.hpp"

namespace rockdem {

namespace {

// One component (T = double) or a pack of components (T = Pack) of
// velocity v, spin w and position x, kicked by force f and torque t with
// dt/m and dt/I (0 for a velocity-driven particle), then drifted.
template <class T>
ROCKDEM_INLINE void kick_drift(T& v, T& w, T& x, const T& f, const T& t, const T& dt_m,
                               const T& dt_i, double dt, double damping) {
  v = v + dt_m * damp(f, v, 0.5 * dt_m, damping);
  w = w + dt_i * damp(t, w, 0.5 * dt_i, damping);
  x = x + dt * v;
}

}  // namespace

// The velocity, spin and position arrays are read as flat arrays of
// doubles, three per particle: the x, y and z of a particle get the same
// operations, so a pack of 8 consecutive doubles is 8 components of 3
// particles, loaded and stored whole. (Gathering each component of 8
// particles lane by lane took 15 gathers and 9 scatters a pack.) The
// arithmetic is the per-particle one, so the bits are.
void integrate_leapfrog(ParticleStore& p, double dt, double damping) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays read as flat arrays");
  const std::size_t n = p.size();
  double* arrays[5] = {&p.vel.data()->x, &p.angvel.data()->x, &p.pos.data()->x, &p.force.data()->x,
                       &p.torque.data()->x};
  constexpr std::size_t W = kPackWidth;
  const std::size_t blocks = n / W;  // W particles, 3 packs of components
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t q = b * W;
    const Pack free = gather([&](std::size_t l) { return p.driven(q + l) ? 0.0 : 1.0; });
    alignas(64) double dt_m[W], dt_i[W];
    (free * (dt / Pack(&p.mass[q], stdx::element_aligned))).copy_to(dt_m, stdx::vector_aligned);
    (free * (dt / Pack(&p.inertia[q], stdx::element_aligned))).copy_to(dt_i, stdx::vector_aligned);
    for (std::size_t s = 0; s < 3; ++s) {
      const std::size_t e = 3 * q + W * s;  // the first component of this pack
      const Pack m([&](auto l) { return dt_m[(l + W * s) / 3]; });
      const Pack i([&](auto l) { return dt_i[(l + W * s) / 3]; });
      auto load = [&](int arr) { return Pack(arrays[arr] + e, stdx::element_aligned); };
      Pack v = load(0), w = load(1), x = load(2);
      kick_drift(v, w, x, load(3), load(4), m, i, dt, damping);
      v.copy_to(arrays[0] + e, stdx::element_aligned);
      w.copy_to(arrays[1] + e, stdx::element_aligned);
      x.copy_to(arrays[2] + e, stdx::element_aligned);
    }
  }
  for (std::size_t q = blocks * W; q < n; ++q) {  // the last particles, one at a time
    const double free = p.driven(q) ? 0.0 : 1.0;
    const double dt_m = free * (dt / p.mass[q]), dt_i = free * (dt / p.inertia[q]);
    for (std::size_t e = 3 * q; e < 3 * q + 3; ++e)
      kick_drift(arrays[0][e], arrays[1][e], arrays[2][e], arrays[3][e], arrays[4][e], dt_m, dt_i,
                 dt, damping);
  }
}

void move_walls(std::vector<Wall>& walls, double dt) {
  for (Wall& w : walls) w.position += dt * w.velocity;
}

}  // namespace rockdem
