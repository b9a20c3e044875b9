// Google Benchmark suite on the fixed workload of bench/RESULTS.md:
// 10 000 spheres, gamma_int 1.5, Table 2 row, UCS from the bonded state.
//   build/rockdem_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <memory>

#include "core/parallel.hpp"
#include "io/packing_cache.hpp"
#include "lab/bench_workload.hpp"

namespace {

using namespace rockdem;

const Packing& packing() {
  static const Packing p = [] {
    SpecimenConfig sc;  // the default specimen: 10 000 spheres, 0.05 x 0.05 x 0.1 m
    return obtain_packing(sc);
  }();
  return p;
}

// One step of the workload; Arg = threads.
void BM_Step(benchmark::State& state) {
  const int saved = thread_count();
  set_thread_count(static_cast<int>(state.range(0)));
  BenchWorkload w = make_bench_workload(packing());
  Simulation& sim = *w.specimen.sim;
  for (int k = 0; k < 50; ++k) sim.step();
  for (auto _ : state) sim.step();
  const double interactions = static_cast<double>(sim.interactions().size() -
                                                  sim.interactions().count(InteractionKind::kNone));
  state.counters["interactions"] = interactions;
  state.counters["ns_per_interaction"] =
      benchmark::Counter(interactions * static_cast<double>(state.iterations()) / 1e9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  set_thread_count(saved);
}
BENCHMARK(BM_Step)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The neighbour rebuild alone (grid, merge, adjacency).
void BM_NeighborRebuild(benchmark::State& state) {
  BenchWorkload w = make_bench_workload(packing());
  Simulation& sim = *w.specimen.sim;
  sim.step();
  for (auto _ : state) {
    sim.invalidate_neighbors();
    sim.step();
  }
}
BENCHMARK(BM_NeighborRebuild)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
