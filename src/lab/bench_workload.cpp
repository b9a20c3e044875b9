#include "lab/bench_workload.hpp"

#include <chrono>

#include "core/units.hpp"
#include "lab/ucs_test.hpp"

namespace rockdem {

Material table2_gamma15_material() {
  Material m;
  m.density = 2640.0;
  m.young_eq = 68.0e9;
  m.kn_over_ks = 2.5;
  m.tensile_strength = 7.0e6;
  m.cohesion = 10.0 * m.tensile_strength;
  m.friction_angle = m.residual_friction_angle = deg_to_rad(25.0);
  return m;
}

BenchWorkload::BenchWorkload() = default;
BenchWorkload::~BenchWorkload() = default;
BenchWorkload::BenchWorkload(BenchWorkload&&) noexcept = default;

BenchWorkload make_bench_workload(const Packing& packing) {
  BenchWorkload w;
  w.specimen =
      make_specimen(packing, table2_gamma15_material(), EngineOptions{}, BondingChoice{1.5, 0.0});
  w.test = std::make_unique<UcsTest>(packing.shape, UcsOptions{0.5, 0.0});
  w.test->setup(*w.specimen.sim);
  return w;
}

Packing tile_packing(const Packing& p, int nx, int ny, int nz) {
  Packing out;
  const SpecimenShape& s = p.shape;
  out.shape = SpecimenShape::prism(s.wx * nx, s.wy * ny, s.height * nz);
  out.pos.reserve(p.size() * nx * ny * nz);
  out.radius.reserve(out.pos.capacity());
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        for (std::size_t i = 0; i < p.size(); ++i) {
          out.pos.push_back(p.pos[i] + Vec3{x * s.wx, y * s.wy, z * s.height});
          out.radius.push_back(p.radius[i]);
        }
  return out;
}

StepTiming time_steps(Simulation& sim, std::uint64_t steps, std::uint64_t warmup) {
  for (std::uint64_t k = 0; k < warmup; ++k) sim.step();
  const StageTimes before = sim.stage_times();
  sim.set_stage_timing(true);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < steps; ++k) sim.step();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sim.set_stage_timing(false);
  StepTiming t;
  const StageTimes& after = sim.stage_times();
  t.stages = {after.neighbors - before.neighbors, after.interactions - before.interactions,
              after.walls - before.walls, after.integrate - before.integrate,
              after.events - before.events};
  t.interactions = sim.interactions().size() - sim.interactions().count(InteractionKind::kNone);
  t.seconds_per_step = secs / static_cast<double>(steps);
  t.ns_per_interaction = t.interactions ? 1e9 * t.seconds_per_step / t.interactions : 0.0;
  return t;
}

}  // namespace rockdem
