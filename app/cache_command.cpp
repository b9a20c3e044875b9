// `rockdem cache [--list] [--prune [--older-than DAYS]] [--clear]`: what the
// packing cache holds, and removing what this build never reads.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "io/build_identity.hpp"
#include "io/packing_cache.hpp"

namespace rockdem::app {

namespace {

struct CacheArgs {
  bool list = false;
  bool prune = false;
  bool clear = false;
  double older_than_days = 0.0;
};

std::string megabytes(std::uintmax_t bytes) {
  return fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1e6);
}

std::string files(std::size_t n, const char* what) {
  return fmt::format("{} {}{}", n, what, n == 1 ? "" : "s");
}

// "unused for 0.2-20 days", over the entries given.
std::string unused_range(const std::vector<CacheEntry>& es) {
  double lo = es.front().days_unused, hi = lo;
  for (const CacheEntry& e : es) {
    lo = std::min(lo, e.days_unused);
    hi = std::max(hi, e.days_unused);
  }
  return fmt::format("unused for {:.1f}-{:.1f} days", lo, hi);
}

std::uintmax_t total_bytes(const std::vector<CacheEntry>& es) {
  std::uintmax_t b = 0;
  for (const CacheEntry& e : es) b += e.bytes;
  return b;
}

void print_holdings(const std::string& dir, bool list) {
  const std::vector<CacheEntry> all = packing_cache_entries(dir);
  std::vector<CacheEntry> own, others, unfinished;
  for (const CacheEntry& e : all)
    (e.unfinished ? unfinished : e.this_build ? own : others).push_back(e);
  fmt::print("packing cache: {}{}\n", dir, all.empty() ? " (empty)" : "");
  fmt::print("  this build's ({}): {}, {}\n", build_identity(), files(own.size(), "packing"),
             megabytes(total_bytes(own)));
  if (!others.empty())
    fmt::print(
        "  other builds': {}, {}, {}: this build never reads them (`rockdem cache --prune` "
        "removes them; a packing this build makes removes those unused for {:.0f} days)\n",
        files(others.size(), "packing"), megabytes(total_bytes(others)), unused_range(others),
        kCacheKeepDays);
  if (!unfinished.empty())
    fmt::print("  unfinished: {}, {} (left by runs that ended while writing them)\n",
               files(unfinished.size(), "file"), megabytes(total_bytes(unfinished)));
  if (list)
    for (const CacheEntry& e : all)
      fmt::print("  {:<12} {:>9}  unused {:6.1f} days  {}\n",
                 e.unfinished   ? "unfinished"
                 : e.this_build ? "this build"
                                : "other build",
                 megabytes(e.bytes), e.days_unused, e.name);
}

int cache(const CacheArgs& a) {
  if (a.prune && a.clear)
    throw Error(
        "--prune and --clear: give one (--clear removes all that --prune does, and this "
        "build's packings too)");
  if (a.older_than_days > 0.0 && !a.prune)
    throw Error("--older-than is of --prune: give --prune --older-than DAYS");
  const std::string dir = packing_cache_dir();
  if (dir.empty()) {
    fmt::print("no packing cache: ROCKDEM_CACHE is empty, every run makes its packing\n");
    return 0;
  }
  if (a.prune || a.clear) {
    const CachePruned gone = prune_packing_cache(dir, a.older_than_days, a.clear);
    const std::string packings =
        a.clear ? "every packing"
        : a.older_than_days > 0.0
            ? fmt::format("the packings of other builds unused for {:g} days", a.older_than_days)
            : "the packings of other builds";
    fmt::print("removed {}, {}: {}, and the unfinished files older than an hour\n",
               files(static_cast<std::size_t>(gone.files), "file"), megabytes(gone.bytes),
               packings);
  }
  print_holdings(dir, a.list);
  return 0;
}

}  // namespace

void add_cache_command(CLI::App& app) {
  auto a = std::make_shared<CacheArgs>();
  CLI::App* cmd = app.add_subcommand(
      "cache", "What the packing cache ($ROCKDEM_CACHE, ~/.cache/rockdem) holds; --prune");
  cmd->add_flag("--list", a->list, "Each file: whose, its size, how long unused");
  cmd->add_flag("--prune", a->prune,
                "Remove the packings of other builds (this build never reads them)");
  cmd->add_option("--older-than", a->older_than_days,
                  "With --prune: only those unused for at least DAYS")
      ->type_name("DAYS")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--clear", a->clear, "Remove every packing, this build's too");
  cmd->callback([a] { command_exit_code() = cache(*a); });
}

}  // namespace rockdem::app
