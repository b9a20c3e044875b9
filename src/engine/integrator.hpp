// Time integration: leapfrog (velocity Verlet in kick-drift form) for
// translation and rotation of spheres, with Cundall's local non-viscous
// damping.
#pragma once

#include <vector>

#include "core/particles.hpp"
#include "core/simd.hpp"
#include "engine/walls.hpp"

namespace rockdem {

// Cundall's local damping on one degree of freedom (Potyondy & Cundall
// 2004): F <- F - lambda sign(v) |F|, i.e. F (1 - lambda sign(F v)), with v
// the velocity estimated at the current time, v(n-1/2) + dt/2 F/m, as
// YADE's NewtonIntegrator::cundallDamp2nd. T is double or a SIMD pack.
template <class T>
ROCKDEM_INLINE T damp(const T& f, const T& v_half, const T& dt_over_2m, double lambda) {
  const T fv = f * (v_half + dt_over_2m * f);
  T sign(0.0);
  where(fv > 0.0, sign) = T(1.0);
  where(fv < 0.0, sign) = T(-1.0);
  return f - lambda * sign * f;
}

// v(n+1/2) = v(n-1/2) + dt F(n)/m ;  x(n+1) = x(n) + dt v(n+1/2), and the
// same for the spin. Velocity-driven particles keep their velocities and
// only move.
void integrate_leapfrog(ParticleStore& p, double dt, double damping);

// Moves each wall by its velocity.
void move_walls(std::vector<Wall>& walls, double dt);

}  // namespace rockdem
