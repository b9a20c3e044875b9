#include "io/packing_cache.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>

#include <fmt/format.h>

#include "core/checksum.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/build_identity.hpp"
#include "io/memory_limit.hpp"
#include "io/packing_file.hpp"

namespace rockdem {

namespace fs = std::filesystem;

std::string packing_cache_dir() {
  if (const char* d = std::getenv("ROCKDEM_CACHE")) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME")) return (fs::path(x) / "rockdem").string();
  if (const char* h = std::getenv("HOME")) return (fs::path(h) / ".cache" / "rockdem").string();
  return "";
}

namespace {
// What marks this build's packings in their names: its version and source
// digest, between the shape and the count.
std::string this_build_tag() {
  return fmt::format("-{}-{}-n", ROCKDEM_VERSION, source_digest());
}
}  // namespace

std::string packing_cache_name(const PackingOptions& o) {
  // The build's source digest in the name: a packing is made again by a
  // build whose code may make another one (the generator, the compaction's
  // engine), so that a seed gives the same packing on any machine whatever
  // its cache holds (v2: a checksum of the spheres in the file).
  return fmt::format("packing-v2-{}{}{}-r{:g}-{:g}x{:g}x{:g}-seed{}-p{:g}-f{}.txt",
                     o.shape.is_cylinder() ? "cyl" : "prism", this_build_tag(), o.count,
                     o.radius_ratio, o.shape.wx, o.shape.wy, o.shape.height, o.seed, o.pressure,
                     o.floater_contacts);
}

std::vector<CacheEntry> packing_cache_entries(const std::string& dir) {
  std::vector<CacheEntry> out;
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return out;
  const auto now = fs::file_time_type::clock::now();
  const std::string tag = this_build_tag();
  // Incremented with an error code: a directory that cannot be read on is
  // a shorter list, never a run that fails after making its packing.
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& f = *it;
    const std::string name = f.path().filename().string();
    const bool unfinished = name.ends_with(".tmp");
    std::error_code file_ec;  // this file's, apart from the listing's
    if (!name.starts_with("packing-v") || !(unfinished || name.ends_with(".txt")) ||
        !f.is_regular_file(file_ec))
      continue;
    CacheEntry e;
    e.name = name;
    e.bytes = f.file_size(file_ec);
    if (file_ec) e.bytes = 0;
    const auto written = f.last_write_time(file_ec);
    e.days_unused = file_ec ? 0.0 : std::chrono::duration<double>(now - written).count() / 86400.0;
    e.unfinished = unfinished;
    e.this_build =
        !unfinished && name.starts_with("packing-v2-") && name.find(tag) != std::string::npos;
    out.push_back(e);
  }
  std::sort(out.begin(), out.end(),
            [](const CacheEntry& a, const CacheEntry& b) { return a.name < b.name; });
  return out;
}

CachePruned prune_packing_cache(const std::string& dir, double days, bool this_build_too) {
  // An unfinished file younger than this may still be being written (a
  // million spheres take seconds).
  constexpr double kUnfinishedDays = 1.0 / 24.0;
  CachePruned pruned;
  for (const CacheEntry& e : packing_cache_entries(dir)) {
    const bool remove = e.unfinished   ? e.days_unused >= kUnfinishedDays
                        : e.this_build ? this_build_too
                                       : this_build_too || e.days_unused >= days;
    std::error_code ec;
    if (remove && fs::remove(fs::path(dir) / e.name, ec)) {
      ++pruned.files;
      pruned.bytes += e.bytes;
    }
  }
  return pruned;
}

namespace {
// What may be taken: 80 % of the limit, the rest for the process itself.
constexpr double kUsableFraction = 0.8;

// A size as a user reads it: "1.2 GB", "0.3 GB", below 0.1 GB "12 MB".
std::string size_text(double bytes) {
  return bytes >= 0.1e9 ? fmt::format("{:.1f} GB", bytes / 1e9)
                        : fmt::format("{:.0f} MB", bytes / 1e6);
}

// What runs may take of a limit, and what the limit is, said as "this
// process may use (ulimit -v) 0.2 GB of memory". Under ulimit -v the
// threads' stacks count too, reserved if never touched: `stacks` of them.
struct Usable {
  double bytes = 0.0;
  std::string limit;
};
Usable usable_of(const MemoryLimit& limit, int stacks) {
  Usable u{kUsableFraction * limit.bytes,
           fmt::format("{} {} of memory", limit.what, size_text(limit.bytes))};
  if (limit.address_space) {
    const double reserved = stacks * thread_stack_bytes();
    u.bytes = std::max(0.0, u.bytes - reserved);
    u.limit +=
        fmt::format(", {:.0f} MB of it for the stacks of {} threads", reserved / 1e6, stacks);
  }
  return u;
}
}  // namespace

void check_memory_for(std::size_t spheres, const MemoryLimit& limit, std::string_view remedy) {
  // The run's own threads (its OpenMP team, the calling thread included).
  const Usable usable = usable_of(limit, std::max(1, thread_count()));
  const double need = kRunBytesPerSphere * static_cast<double>(spheres);
  if (limit.bytes > 0.0 && need > usable.bytes)
    throw Error(
        fmt::format("{} spheres need about {} (some {:.0f} bytes each) and {}: {} "
                    "or a larger machine",
                    spheres, size_text(need), kRunBytesPerSphere, usable.limit, remedy));
}

RunsInMemory runs_that_fit_in_memory(std::size_t spheres, int wanted, const MemoryLimit& limit) {
  // The main thread's OpenMP pool and those of the job farm's workers, which
  // share out the threads asked for: two stacks per thread at most.
  const Usable usable = usable_of(limit, 2 * std::max(1, thread_count()));
  const double one = kRunBytesPerSphere * static_cast<double>(spheres);
  RunsInMemory r{std::max(wanted, 1), ""};
  if (limit.bytes <= 0.0 || one <= 0.0) return r;
  const double fit = std::max(1.0, std::floor(usable.bytes / one));
  if (fit >= r.runs) return r;
  r.runs = static_cast<int>(fit);
  r.note = fmt::format("{} runs of {} spheres at once need about {} and {}: {} at a time", wanted,
                       spheres, size_text(wanted * one), usable.limit, r.runs);
  return r;
}

namespace {
constexpr std::string_view kChecksumTag = "checksum of the spheres: ";

// Of the numbers themselves: written with 17 digits they read back exactly.
std::uint64_t spheres_checksum(const Packing& p) {
  const auto bytes = [](const auto& v) {
    return std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof v[0]);
  };
  return fnv1a(bytes(p.radius), fnv1a(bytes(p.pos)));
}

// The checksum a cache file's comment records, 0 when it has none.
std::uint64_t recorded_checksum(const fs::path& file) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line) && !line.empty() && line[0] == '#';)
    if (const auto at = line.find(kChecksumTag); at != std::string::npos)
      return std::strtoull(line.c_str() + at + kChecksumTag.size(), nullptr, 16);
  return 0;
}
}  // namespace

Packing obtain_packing(const SpecimenConfig& s, const PackingProgress& progress) {
  if (s.packing_file.empty()) check_memory_for(s.packing.count);
  if (!s.packing_file.empty()) {
    // A file keeps its spheres, not its order (engine speed; the results
    // directory's packing.txt is written in the new order).
    Packing p = read_packing(s.packing_file);
    // Its spheres take little; bonding and running them take the rest.
    check_memory_for(p.size(), memory_limit(),
                     "use a packing file of fewer spheres (specimen.packing)");
    sort_along_space_filling_curve(p);
    return p;
  }
  const std::string dir = packing_cache_dir();
  const fs::path cached = dir.empty() ? fs::path() : fs::path(dir) / packing_cache_name(s.packing);
  std::error_code ec;
  if (!dir.empty() && fs::exists(cached, ec)) {
    // A cache entry is used only when its spheres are the ones written
    // (a given seed gives the same packing); a damaged one is made again.
    Packing p;
    try {
      p = read_packing(cached.string());
    } catch (const Error&) {  // unreadable: made again below
    }
    if (p.size() == s.packing.count && recorded_checksum(cached) == spheres_checksum(p)) {
      require_settled(p);  // an entry made before the generator checked: its error
      // Its time is when it was last used: what a prune goes by.
      fs::last_write_time(cached, fs::file_time_type::clock::now(), ec);
      return p;
    }
    std::fprintf(stderr, "rockdem: warning: the cached packing %s is damaged; making it again\n",
                 cached.string().c_str());
  }
  PackingOptions o = s.packing;
  o.progress = progress;
  Packing p = generate_packing(o);
  if (!dir.empty()) {
    // No cache entry is no error (the packing itself is fine), but the next
    // run would spend the packing's time again without knowing why.
    std::string failed;
    fs::create_directories(dir, ec);
    if (ec) {
      failed = fmt::format("cannot make {}: {}", dir, ec.message());
    } else {
      // Written under a temporary name and renamed: two runs sharing the
      // cache never read a half-written file.
      const std::string tmp = cached.string() + fmt::format(".{}.tmp", ::getpid());
      try {
        write_packing(tmp, p,
                      fmt::format("generated by rockdem {} seed {}\n{}{:016x}", build_identity(),
                                  o.seed, kChecksumTag, spheres_checksum(p)));
        fs::rename(tmp, cached, ec);
        if (ec) failed = fmt::format("cannot rename {}: {}", tmp, ec.message());
      } catch (const Error& e) {
        failed = e.what();
      }
      if (!failed.empty()) fs::remove(tmp, ec);
    }
    if (!failed.empty())
      std::fprintf(stderr,
                   "rockdem: warning: the packing is not cached (%s): the next run makes it "
                   "again; ROCKDEM_CACHE names another cache directory (\"\" for none)\n",
                   failed.c_str());
    // A new packing is when the cache grows: what this build never reads
    // goes once it has lain unused for a month.
    if (const CachePruned gone = prune_packing_cache(dir, kCacheKeepDays); gone.files > 0)
      std::fprintf(stderr,
                   "rockdem: removed from the packing cache %s %d file(s), %.1f MB, of other "
                   "builds unused for %.0f days (rockdem cache says what it holds)\n",
                   dir.c_str(), gone.files, static_cast<double>(gone.bytes) / 1e6, kCacheKeepDays);
  }
  return p;
}

}  // namespace rockdem
