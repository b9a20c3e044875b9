// The wall stage: each wall's candidates against the wall law, forces added
// to the particles, totals recorded on the wall.
#pragma once

#include <vector>

#include "core/particles.hpp"
#include "engine/walls.hpp"
#include "physics/material.hpp"

namespace rockdem {

// Adds wall contact forces and torques to p.force / p.torque. Walls are
// handled one after the other in index order and a particle appears at most
// once per wall, so the additions have a fixed order.
void apply_wall_forces(ParticleStore& p, std::vector<Wall>& walls, const Material& m, double dt);

}  // namespace rockdem
