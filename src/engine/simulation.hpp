// The simulation: particles, interactions, walls, and one step() that reads
// as the list of its stages (as YADE's engine list does).
#pragma once

#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "engine/crack.hpp"
#include "engine/interactions.hpp"
#include "engine/neighbor_update.hpp"
#include "engine/pair_forces.hpp"
#include "engine/walls.hpp"
#include "physics/material.hpp"

namespace rockdem {

// Wall time spent in each stage of step(), when timing is on.
struct StageTimes {
  double neighbors = 0, interactions = 0, walls = 0, integrate = 0, events = 0;
  double total() const { return neighbors + interactions + walls + integrate + events; }
};

struct EngineOptions {
  double damping = 0.4;           // Cundall local damping coefficient lambda
  double time_step = 0.0;         // [s]; 0 = choose automatically
  double time_step_safety = 0.5;  // times the P-wave estimate
  double skin_factor = 0.2;       // Verlet skin as a fraction of Rmin
  // Slots above which the interaction arrays outgrow the last-level cache
  // (~250 000 slots): the slot forces then go straight into the particle
  // sums and the slots' particles are prefetched (engine/pair_forces.cpp).
  // Below, the per-slot outputs are stored and gathered, which scales
  // better on 2 threads there. Results are the same bit for bit.
  std::size_t direct_sums_above = 250000;
};

class Simulation {
 public:
  Simulation(ParticleStore particles, const Material& material, const EngineOptions& options = {});

  // Bonds every pair within gamma (Ra + Rb); before the first step only.
  std::size_t bond(double gamma);

  // One explicit time step.
  void step();

  ParticleStore& particles() { return particles_; }
  const ParticleStore& particles() const { return particles_; }
  InteractionStore& interactions() { return pairs_; }
  const InteractionStore& interactions() const { return pairs_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const Material& material() const { return material_; }
  const EngineOptions& options() const { return options_; }

  // The time step, chosen on first use (after bonds and walls are set up).
  double time_step();
  void set_time_step(double dt) {
    dt_ = dt;
    dt_checked_ = false;
  }
  // The same without the stability check: for measuring where a specimen
  // becomes unstable (tests/test_time_step.cpp), never for a run.
  void set_time_step_unchecked(double dt) {
    dt_ = dt;
    dt_checked_ = true;
  }

  std::uint64_t step_count() const { return step_; }
  double time() const { return time_; }

  // Every bond broken since the last forget_cracks(), in the order they
  // broke: all of them for an owner that never forgets.
  const std::vector<CrackEvent>& cracks() const { return cracks_; }
  // An owner that keeps the cracks itself (a lab run, with each one's axial
  // strain) lets them go here, so that they are not held twice: at the end
  // of a UCS three in four bonds have broken. The counts stay.
  void forget_cracks() { cracks_.clear(); }
  std::size_t tensile_cracks() const { return tensile_cracks_; }
  std::size_t shear_cracks() const { return shear_cracks_; }
  std::size_t crack_count() const { return tensile_cracks_ + shear_cracks_; }
  std::size_t initial_bonds() const { return initial_bonds_; }

  // The unbalanced-force ratio (engine/energy.hpp) after the last step. The
  // step does not keep the slot forces it needs unless asked before it:
  // keep_slot_forces() makes the next step keep them (a square root and
  // 8 bytes per slot); unbalanced_force_ratio() throws if the last step
  // did not.
  void keep_slot_forces() { keep_slot_forces_ = true; }
  double unbalanced_force_ratio() const;

  // Bytes held for the particles, their interactions and the neighbour
  // state (the figure "memory per particle" counts).
  std::size_t memory_bytes() const;

  // Per-stage wall time of the steps run while timing is on.
  void set_stage_timing(bool on) { timing_ = on; }
  const StageTimes& stage_times() const { return times_; }

  // The whole dynamic state (particles, interactions with their history,
  // walls, neighbour lists, clock, cracks), bit for bit. load() expects a
  // Simulation built from the same configuration.
  void save(class ArchiveWriter& a) const;
  void load(class ArchiveReader& a);

  // Forces a neighbour rebuild at the next step (after moving things by hand).
  void invalidate_neighbors() { neighbors_.invalidate(); }
  std::uint64_t neighbor_rebuilds() const { return neighbors_.rebuild_count(); }

 private:
  void update_neighbors();
  void record_events();

  ParticleStore particles_;
  Material material_;
  LawConstants law_;
  EngineOptions options_;
  InteractionStore pairs_;
  std::vector<Wall> walls_;
  NeighborUpdate neighbors_;

  double dt_ = 0.0;
  bool dt_checked_ = false;  // a given time step is checked against the bonds once
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  std::size_t initial_bonds_ = 0;

  bool timing_ = false;
  StageTimes times_;

  bool keep_slot_forces_ = false;
  std::uint64_t slot_forces_step_ = 0;  // the step count after the step that kept them
  std::vector<double> slot_force_norm_;

  std::vector<SlotEvent> events_;  // scratch, this step's events
  InteractionStageScratch stage_scratch_;
  std::vector<CrackEvent> cracks_;
  std::size_t tensile_cracks_ = 0, shear_cracks_ = 0;
};

}  // namespace rockdem
