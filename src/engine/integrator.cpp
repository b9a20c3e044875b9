#include "engine/integrator.hpp"

#include "core/simd.hpp"

namespace rockdem {

namespace {

// One particle (T = double) or a pack of particles starting at q (T = Pack);
// `free` is 0 for velocity-driven particles, whose velocities stay while
// their positions still drift.
template <class T, class Load, class Store>
ROCKDEM_INLINE void leapfrog(double dt, double damping, const T& free, const T& mass,
                             const T& inertia, Load load, Store store) {
  const T dt_m = free * (dt / mass);
  const T dt_i = free * (dt / inertia);
  for (int a = 0; a < 3; ++a) {
    T v = load(0, a), w = load(1, a), x = load(2, a);
    const T f = load(3, a), t = load(4, a);
    v = v + dt_m * damp(f, v, 0.5 * dt_m, damping);
    w = w + dt_i * damp(t, w, 0.5 * dt_i, damping);
    x = x + dt * v;
    store(0, a, v);
    store(1, a, w);
    store(2, a, x);
  }
}

}  // namespace

void integrate_leapfrog(ParticleStore& p, double dt, double damping) {
  const std::size_t n = p.size();
  double* arrays[5] = {&p.vel.data()->x, &p.angvel.data()->x, &p.pos.data()->x, &p.force.data()->x,
                       &p.torque.data()->x};
  const std::size_t packs = n / kPackWidth;
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < packs; ++b) {
    const std::size_t q = b * kPackWidth;
    const Pack free = gather([&](std::size_t l) { return p.driven(q + l) ? 0.0 : 1.0; });
    leapfrog<Pack>(
        dt, damping, free, Pack(&p.mass[q], stdx::element_aligned),
        Pack(&p.inertia[q], stdx::element_aligned),
        [&](int arr, int a) {
          return gather([&](std::size_t l) { return arrays[arr][3 * (q + l) + a]; });
        },
        [&](int arr, int a, const Pack& v) {
          for (std::size_t l = 0; l < kPackWidth; ++l) arrays[arr][3 * (q + l) + a] = v[l];
        });
  }
  for (std::size_t q = packs * kPackWidth; q < n; ++q) {
    leapfrog<double>(
        dt, damping, p.driven(q) ? 0.0 : 1.0, p.mass[q], p.inertia[q],
        [&](int arr, int a) { return arrays[arr][3 * q + a]; },
        [&](int arr, int a, double v) { arrays[arr][3 * q + a] = v; });
  }
}

void move_walls(std::vector<Wall>& walls, double dt) {
  for (Wall& w : walls) w.position += dt * w.velocity;
}

}  // namespace rockdem
