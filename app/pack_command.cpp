// `rockdem pack [CONFIG.toml] [--set ...] --out FILE`: a dense packing
// written in the x y z r format, with the figures that say how good it is.
#include <chrono>
#include <filesystem>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/parallel.hpp"
#include "engine/bonding.hpp"
#include "geometry/packing.hpp"
#include "io/job_config.hpp"
#include "io/packing_file.hpp"

namespace rockdem::app {

namespace {

struct PackArgs {
  std::string config;
  std::vector<std::string> set;
  std::string out = "packing.txt";
  int threads = 0;
  bool quiet = false;
  bool force = false;
};

int pack(const PackArgs& a) {
  // Before any work: a packing already there is not replaced unasked.
  if (std::filesystem::is_directory(a.out))
    throw Error(fmt::format("--out '{}' is a directory: give a file name", a.out));
  if (std::filesystem::exists(a.out) && !a.force)
    throw Error(fmt::format("'{}' exists: it is not overwritten without --force", a.out));
  if (const auto dir = std::filesystem::path(a.out).parent_path();
      !dir.empty() && !std::filesystem::is_directory(dir))
    throw Error(fmt::format("--out '{}': no directory '{}' to write it in", a.out, dir.string()));
  if (a.threads > 0) set_thread_count(a.threads);
  Config cfg =
      a.config.empty() ? Config::parse("", "(defaults)", a.set) : Config::load(a.config, a.set);
  // A full run config is fine too: its other sections are read and unused.
  const SpecimenConfig sc =
      a.config.empty() ? read_specimen_config(cfg) : read_job_config(cfg).specimen;
  cfg.reject_unknown();
  if (!sc.packing_file.empty())  // a config whose runs read their spheres from a file
    fmt::print(stderr,
               "rockdem: warning: specimen.packing = '{}' is not used: pack makes a new packing "
               "from count, radius_ratio, seed and the shape of [specimen]\n",
               sc.packing_file);
  ProgressLine line("rockdem pack", a.quiet);
  PackingOptions o = sc.packing;
  o.progress = [&](const std::string& what, std::uint64_t steps) {
    line.show(fmt::format("{} ({} steps)", what, steps));
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t steps = 0;
  const Packing p = generate_packing(o, &steps);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  line.done();
  write_packing(a.out, p,
                fmt::format("rockdem pack: {} spheres, Rmax/Rmin {}, seed {}", o.count,
                            o.radius_ratio, o.seed));
  const PackingReport r = describe_packing(p, steps);
  const ParticleStore ps = to_particles(p, 1.0);
  fmt::print("{} spheres in a {}, Rmin {:.4g} m, Rmax {:.4g} m ({} steps, {:.1f} s)\n", r.count,
             p.shape.describe(), r.rmin, r.rmax, steps, secs);
  fmt::print("  porosity {:.4f} (away from the walls)\n", r.porosity);
  fmt::print("  overlap: mean {:.2e} Rmin, max {:.2e} Rmin\n", r.mean_overlap, r.max_overlap);
  fmt::print("  coordination N at gamma_int = 1: {:.2f};  1.25: {:.2f};  1.5: {:.2f}\n",
             r.coordination, coordination_for_gamma(ps, 1.25), coordination_for_gamma(ps, 1.5));
  fmt::print("  written to {}\n", a.out);
  return 0;
}

}  // namespace

void add_pack_command(CLI::App& app) {
  auto a = std::make_shared<PackArgs>();
  CLI::App* cmd =
      app.add_subcommand("pack", "Generate a dense sphere packing ([specimen] section)");
  cmd->add_option("config", a->config, "TOML config whose [specimen] section to use (optional)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", a->set, "Override: specimen.key=value (repeatable)");
  cmd->add_option("--out", a->out, "Packing file to write (x y z r)")->capture_default_str();
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: all)")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  cmd->add_flag("--force", a->force, "Replace the --out file if it exists");
  cmd->callback([a] { command_exit_code() = pack(*a); });
}

}  // namespace rockdem::app
