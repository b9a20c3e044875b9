// The packing a config asks for: read from its file, or generated. A
// generated packing is a pure function of its options (fixed seed), so it
// is kept in a cache directory and read back next time instead of spending
// half a minute making it again.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "io/job_config.hpp"
#include "io/memory_limit.hpp"

namespace rockdem {

// $ROCKDEM_CACHE, else $XDG_CACHE_HOME/rockdem, else ~/.cache/rockdem; "" disables.
std::string packing_cache_dir();

// The file name a generated packing is cached under.
std::string packing_cache_name(const PackingOptions& o);

// One file of the packing cache, as `rockdem cache` lists it. A build reads
// only its own packings (their names carry its source digest): after a
// rebuild the others are never read again by it, and the cache would grow
// by a set of packings per build.
struct CacheEntry {
  std::string name;
  std::uintmax_t bytes = 0;
  double days_unused = 0.0;  // since it was last made or read
  bool this_build = false;   // made by this build: the only ones it reads
  bool unfinished = false;   // half-written, left by a run that ended while writing it
};
// The cache's own files in dir (packing-v*), by name; other files are not
// the cache's and are never listed or removed.
std::vector<CacheEntry> packing_cache_entries(const std::string& dir);

// How long another build's packing is kept unused before a new packing made
// by this build removes it (obtain_packing; `rockdem cache --prune` removes
// them at any age).
inline constexpr double kCacheKeepDays = 30.0;

// What a prune removed.
struct CachePruned {
  int files = 0;
  std::uintmax_t bytes = 0;
};
// Removes from dir the packings of other builds unused for at least `days`
// (0: all of them), the unfinished files older than an hour, and with
// `this_build_too` this build's packings as well. A file that cannot be
// removed is left (another process may own it).
CachePruned prune_packing_cache(const std::string& dir, double days, bool this_build_too = false);

// The most memory a run holds per sphere, its packing's generation
// included: a granite UCS run to its end takes 2.5-2.9 KB a sphere from
// 10 000 to 40 000 spheres, the process itself included, and grows by
// 2.1 KB a sphere up to 20 000 and 3.1 KB from 20 000 to 40 000
// (docs/cluster.md, "Memory").
inline constexpr double kRunBytesPerSphere = 3000.0;

// Refuses, before anything is allocated, a specimen of `spheres` that would
// not fit in memory (by default memory_limit(): the machine's, ulimit -v's
// or the cgroup's, whichever is least; under ulimit -v less the threads'
// stacks), naming both and the remedy.
void check_memory_for(std::size_t spheres, const MemoryLimit& limit = memory_limit(),
                      std::string_view remedy = "use fewer spheres (specimen.count)");

// How many runs of `spheres` each fit in memory at once (by default in
// memory_limit(), as check_memory_for): `wanted`, or fewer and a note that
// says so, at least one (a single run that does not fit is
// check_memory_for's to refuse).
struct RunsInMemory {
  int runs = 1;
  std::string note;  // empty when all that were wanted fit
};
RunsInMemory runs_that_fit_in_memory(std::size_t spheres, int wanted,
                                     const MemoryLimit& limit = memory_limit());

Packing obtain_packing(const SpecimenConfig& s, const PackingProgress& progress = {});

}  // namespace rockdem
