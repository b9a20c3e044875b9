// The fixed workload every speed figure of rockdem is measured on
// (bench/RESULTS.md): a packing (10 000 spheres by default), bonded at
// gamma_int = 1.5 with the paper's Table 2 row for that range (E_eq 68 GPa,
// kn/ks 2.5, t 7 MPa, c = 10 t, phi 25 deg), set up for uniaxial compression
// between frictional platens, stepped from the bonded state.
#pragma once

#include <cstdint>
#include <memory>

#include "engine/simulation.hpp"
#include "geometry/packing.hpp"
#include "lab/specimen.hpp"

namespace rockdem {

Material table2_gamma15_material();

struct BenchWorkload {
  Specimen specimen;
  std::unique_ptr<class UcsTest> test;
  ~BenchWorkload();
  BenchWorkload();
  BenchWorkload(BenchWorkload&&) noexcept;
};

BenchWorkload make_bench_workload(const Packing& packing);

// nx * ny * nz copies of a packing side by side (for the scaling figures:
// the seams are not dense, which does not matter for the cost per bond).
Packing tile_packing(const Packing& p, int nx, int ny, int nz);

struct StepTiming {
  double seconds_per_step = 0.0;
  double ns_per_interaction = 0.0;  // wall time per step / interacting slots
  std::size_t interactions = 0;
  StageTimes stages;  // summed over the timed steps
};

// Runs `warmup` steps, then times `steps` steps.
StepTiming time_steps(Simulation& sim, std::uint64_t steps, std::uint64_t warmup = 50);

}  // namespace rockdem
