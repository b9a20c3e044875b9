// `rockdem bench`: the fixed speed workload (lab/bench_workload.hpp) with 1
// and 2 threads in turn, medians over repeats, stage fractions and memory.
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/memory_limit.hpp"
#include "io/packing_cache.hpp"
#include "lab/bench_workload.hpp"

namespace rockdem::app {

namespace {

struct BenchArgs {
  std::size_t count = 10000;
  std::string tile = "1,1,1";
  std::uint64_t steps = 2000;
  int repeat = 5;
  std::string threads = "1,2";
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int bench(const BenchArgs& a) {
  const std::vector<int> tile = positive_comma_separated<int>(a.tile, "tile");
  if (tile.size() != 3) throw Error("--tile needs three integers, e.g. 2,2,2");
  const std::vector<int> threads = positive_comma_separated<int>(a.threads, "threads");
  require_distinct(threads, a.threads, "threads");  // each count is timed against the first
  SpecimenConfig sc;
  sc.packing.count = a.count;
  const double f = std::cbrt(static_cast<double>(a.count) / 10000.0);
  sc.packing.shape = SpecimenShape::prism(0.05 * f, 0.05 * f, 0.10 * f);
  const Packing base = obtain_packing(sc);
  const Packing packing = tile_packing(base, tile[0], tile[1], tile[2]);
  fmt::print(
      "rockdem bench: {} spheres ({} x {} x {} tiles of {}), gamma_int 1.5, Table 2 row, "
      "UCS from the bonded state, {} steps x {} repeats\n",
      packing.size(), tile[0], tile[1], tile[2], base.size(), a.steps, a.repeat);
  const int saved = thread_count();
  // The thread counts take turns, repeat by repeat, so that the host's slow
  // and fast phases fall on all of them alike, and the speed-up is the
  // median of the ratios of runs made back to back.
  struct Runs {
    std::vector<double> per_step, ns;
    StepTiming last;
  };
  std::vector<Runs> runs(threads.size());
  for (int r = 0; r < a.repeat; ++r) {
    for (std::size_t k = 0; k < threads.size(); ++k) {
      set_thread_count(threads[k]);
      BenchWorkload w = make_bench_workload(packing);
      Runs& run = runs[k];
      run.last = time_steps(*w.specimen.sim, a.steps);
      run.per_step.push_back(run.last.seconds_per_step);
      run.ns.push_back(run.last.ns_per_interaction);
      if (r == 0 && k == 0) {
        const auto& pairs = w.specimen.sim->interactions();
        fmt::print(
            "  interactions {} (N = {:.2f}); held by the simulation {:.0f} B per particle "
            "(interaction arrays {:.0f})\n",
            run.last.interactions, w.specimen.coordination,
            static_cast<double>(w.specimen.sim->memory_bytes()) / packing.size(),
            static_cast<double>(pairs.bytes()) / packing.size());
      }
    }
  }
  for (std::size_t k = 0; k < threads.size(); ++k) {
    const int t = threads[k];
    const Runs& run = runs[k];
    const double s = median(run.per_step);
    const StageTimes& st = run.last.stages;
    const double tot = st.total();
    fmt::print(
        "  {} thread{}: {:.3f} ms/step, {:.0f} steps/s, {:.2f} ns per interaction per step "
        "(median of {}; min {:.2f}, max {:.2f})\n",
        t, t > 1 ? "s" : " ", 1e3 * s, 1.0 / s, median(run.ns), a.repeat,
        *std::min_element(run.ns.begin(), run.ns.end()),
        *std::max_element(run.ns.begin(), run.ns.end()));
    fmt::print(
        "     stages: interactions {:.0f} %, integrate {:.0f} %, walls {:.0f} %, "
        "neighbours {:.0f} %, cracks {:.0f} %\n",
        100 * st.interactions / tot, 100 * st.integrate / tot, 100 * st.walls / tot,
        100 * st.neighbors / tot, 100 * st.events / tot);
  }
  if (threads.size() >= 2) {
    std::vector<double> ratios;
    ratios.reserve(static_cast<std::size_t>(a.repeat));
    for (int r = 0; r < a.repeat; ++r)
      ratios.push_back(runs.front().per_step[r] / runs.back().per_step[r]);
    fmt::print(
        "  speed-up {} -> {} threads: {:.2f} (median of {} runs back to back; min {:.2f}, max "
        "{:.2f})\n",
        threads.front(), threads.back(), median(ratios), a.repeat,
        *std::min_element(ratios.begin(), ratios.end()),
        *std::max_element(ratios.begin(), ratios.end()));
  }
  fmt::print("  peak memory {:.0f} B per particle ({:.1f} MB)\n",
             peak_resident_bytes() / packing.size(), peak_resident_bytes() / 1e6);
  set_thread_count(saved);
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd =
      app.add_subcommand("bench", "Time the fixed workload (10 000 spheres, gamma 1.5)");
  cmd->add_option("--count", a->count, "Spheres of the base packing")->capture_default_str();
  cmd->add_option("--tile", a->tile, "Copies of the packing along x,y,z")->capture_default_str();
  cmd->add_option("--steps", a->steps, "Steps timed per run")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40))
      ->capture_default_str();
  cmd->add_option("--repeat", a->repeat,
                  "Runs per thread count, the counts in turn (median reported)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Thread counts to time")->capture_default_str();
  cmd->callback([a] { command_exit_code() = bench(*a); });
}

}  // namespace rockdem::app
