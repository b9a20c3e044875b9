// The packing a config asks for: read from its file, or generated. A
// generated packing is a pure function of its options (fixed seed), so it
// is kept in a cache directory and read back next time instead of spending
// half a minute making it again.
#pragma once

#include <functional>
#include <string>

#include "io/job_config.hpp"

namespace rockdem {

// $ROCKDEM_CACHE, else $XDG_CACHE_HOME/rockdem, else ~/.cache/rockdem; "" disables.
std::string packing_cache_dir();

// The file name a generated packing is cached under.
std::string packing_cache_name(const PackingOptions& o);

// Refuses, before anything is allocated, a specimen of `spheres` that would
// not fit in memory (available_bytes: the machine's when 0, or the process's
// address-space limit, ulimit -v, when that is less), naming both.
void check_memory_for(std::size_t spheres, double available_bytes = 0.0);

Packing obtain_packing(const SpecimenConfig& s, const PackingProgress& progress = {});

}  // namespace rockdem
