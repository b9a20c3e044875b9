#include "engine/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/serialize.hpp"
#include "engine/bonding.hpp"
#include "engine/energy.hpp"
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
  if (dt_ <= 0.0 || !dt_checked_) {
    if (neighbors_.due(particles_, walls_)) neighbors_.rebuild(particles_, pairs_, walls_);
    const double stable = largest_stable_time_step(particles_, pairs_, walls_, material_);
    if (dt_ > 0.0 && dt_ > stable)
      throw Error(fmt::format(
          "engine.time_step = {:.4g} s is above the stability limit of this specimen ({:.4g} s): "
          "the run would blow up; leave it out to have it chosen",
          dt_, stable));
    if (dt_ <= 0.0)
      dt_ = choose_time_step(particles_, pairs_, walls_, material_, options_.time_step_safety);
    dt_checked_ = true;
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
  timed(on, t.neighbors, [&] { update_neighbors(); });  // 1. contacts (Verlet skin)
  timed(on, t.interactions, [&] {
    double* norms = nullptr;
    if (keep_slot_forces_) {
      slot_force_norm_.resize(pairs_.size());
      norms = slot_force_norm_.data();
    }
    interaction_stage(particles_, pairs_, law_, dt, events_, stage_scratch_,
                      options_.direct_sums_above, norms);
  });  // 2-3. bond law, per-particle sums
  timed(on, t.walls,
        [&] { apply_wall_forces(particles_, walls_, material_, dt); });  // 4. platens, walls
  timed(on, t.integrate, [&] {                                           // 5. damping + leapfrog
    integrate_leapfrog(particles_, dt, options_.damping);
    move_walls(walls_, dt);
  });
  timed(on, t.events, [&] { record_events(); });  // 6. cracks
  ++step_;
  time_ += dt;
  if (keep_slot_forces_) slot_forces_step_ = step_;
  keep_slot_forces_ = false;
}

double Simulation::unbalanced_force_ratio() const {
  if (step_ == 0 || slot_forces_step_ != step_)
    throw Error("the unbalanced-force ratio needs keep_slot_forces() before the last step");
  return rockdem::unbalanced_force_ratio(particles_, pairs_, slot_force_norm_);
}

namespace {

// A wall's state, one list for save and load (they cannot drift apart).
template <class Archive, class W>
void wall_fields(Archive& a, W& w) {
  a.field(w.axis);
  a.field(w.side);
  a.field(w.position);
  a.field(w.velocity);
  a.field(w.friction);
  a.field(w.normal_force);
  a.field(w.stiffness);
  a.field(w.touching);
  a.field(w.candidates);
  a.field(w.shear_force);
  a.field(w.reference_position);
}

}  // namespace

void Simulation::save(ArchiveWriter& a) const {
  particles_.save(a);
  pairs_.save(a);
  neighbors_.save(a);
  a.put(static_cast<std::uint64_t>(walls_.size()));
  for (const Wall& w : walls_) wall_fields(a, w);
  a.put(dt_);
  a.put(step_);
  a.put(time_);
  a.put(initial_bonds_);
  a.put(cracks_);
  a.put(tensile_cracks_);
  a.put(shear_cracks_);
}

void Simulation::load(ArchiveReader& a) {
  particles_.load(a);
  pairs_.load(a);
  neighbors_.load(a);
  walls_.resize(a.get<std::uint64_t>());
  for (Wall& w : walls_) wall_fields(a, w);
  a.get(dt_);
  dt_checked_ = true;  // checked when the run began
  a.get(step_);
  a.get(time_);
  a.get(initial_bonds_);
  a.get(cracks_);
  a.get(tensile_cracks_);
  a.get(shear_cracks_);
}

std::size_t Simulation::memory_bytes() const {
  const ParticleStore& p = particles_;
  std::size_t b = pairs_.bytes() + neighbors_.bytes();
  for (const auto* v : {&p.pos, &p.vel, &p.angvel, &p.force, &p.torque})
    b += v->capacity() * sizeof(Vec3);
  for (const auto* v : {&p.radius, &p.mass, &p.inertia}) b += v->capacity() * sizeof(double);
  b += p.flags.capacity();
  b += slot_force_norm_.capacity() * sizeof(double);
  b += stage_scratch_.bytes();
  for (const Wall& w : walls_)
    b += w.candidates.capacity() * 4 + w.shear_force.capacity() * sizeof(Vec3);
  return b;
}

void Simulation::update_neighbors() {
  try {
    if (neighbors_.due(particles_, walls_)) neighbors_.rebuild(particles_, pairs_, walls_);
  } catch (const NonFiniteState& e) {
    throw NonFiniteState(fmt::format("at step {}: {}", step_, e.what()));
  }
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
