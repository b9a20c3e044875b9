#include "engine/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include "core/error.hpp"
#include "engine/bonding.hpp"
#include "engine/integrator.hpp"
#include "engine/time_step.hpp"
#include "engine/wall_forces.hpp"

namespace rockdem {

Simulation::Simulation(ParticleStore particles, const Material& material,
                       const EngineOptions& options)
    : particles_(std::move(particles)), material_(material), law_(material), options_(options) {
  if (particles_.empty()) throw Error("the specimen has no particles");
  const double rmin = *std::min_element(particles_.radius.begin(), particles_.radius.end());
  neighbors_.set_skin(options_.skin_factor * rmin);
  if (options_.time_step > 0.0) dt_ = options_.time_step;
}

std::size_t Simulation::bond(double gamma) {
  if (step_ != 0) throw Error("bonds are created before the first step");
  initial_bonds_ = create_bonds(particles_, pairs_, gamma);
  neighbors_.invalidate();
  return initial_bonds_;
}

double Simulation::time_step() {
  if (dt_ <= 0.0) {
    if (neighbors_.due(particles_, walls_)) neighbors_.rebuild(particles_, pairs_, walls_);
    dt_ = choose_time_step(particles_, pairs_, walls_, material_, options_.time_step_safety);
  }
  return dt_;
}

namespace {
// Runs stage(); adds its wall time to *slot when timing.
template <class Stage>
void timed(bool on, double& slot, Stage stage) {
  if (!on) return stage();
  const auto t0 = std::chrono::steady_clock::now();
  stage();
  slot += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

void Simulation::step() {
  const double dt = time_step();
  StageTimes& t = times_;
  const bool on = timing_;
  timed(on, t.neighbors, [&] { update_neighbors(); });                         // 1. contacts (Verlet skin)
  timed(on, t.interactions, [&] { interaction_stage(particles_, pairs_, law_, dt, events_, options_.interleave_above); });  // 2-3. bond law, per-particle sums
  timed(on, t.walls, [&] { apply_wall_forces(particles_, walls_, material_, dt); });  // 4. platens, walls
  timed(on, t.integrate, [&] {                                                  // 5. damping + leapfrog
    integrate_leapfrog(particles_, dt, options_.damping);
    move_walls(walls_, dt);
  });
  timed(on, t.events, [&] { record_events(); });                               // 6. cracks
  ++step_;
  time_ += dt;
}

std::size_t Simulation::memory_bytes() const {
  const ParticleStore& p = particles_;
  std::size_t b = pairs_.bytes() + neighbors_.bytes();
  for (const auto* v : {&p.pos, &p.vel, &p.angvel, &p.force, &p.torque}) b += v->capacity() * sizeof(Vec3);
  for (const auto* v : {&p.radius, &p.mass, &p.inertia}) b += v->capacity() * sizeof(double);
  b += p.flags.capacity();
  for (const Wall& w : walls_) b += w.candidates.capacity() * 4 + w.shear_force.capacity() * sizeof(Vec3);
  return b;
}

void Simulation::update_neighbors() {
  if (neighbors_.due(particles_, walls_)) neighbors_.rebuild(particles_, pairs_, walls_);
}

void Simulation::record_events() {
  for (const SlotEvent& e : events_) {
    if (e.event != PairEvent::kTensileCrack && e.event != PairEvent::kShearCrack) continue;
    const std::uint32_t a = pairs_.i[e.slot], b = pairs_.j[e.slot];
    const CrackType type =
        e.event == PairEvent::kTensileCrack ? CrackType::kTensile : CrackType::kShear;
    cracks_.push_back({step_, a, b, type, e.point, e.normal,
                       std::min(particles_.radius[a], particles_.radius[b])});
    (type == CrackType::kTensile ? tensile_cracks_ : shear_cracks_)++;
  }
  events_.clear();
}

}  // namespace rockdem
