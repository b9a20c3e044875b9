#include "io/packing_cache.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>

#include <fmt/format.h>

#include "core/checksum.hpp"
#include "core/error.hpp"
#include "io/packing_file.hpp"

namespace rockdem {

namespace fs = std::filesystem;

std::string packing_cache_dir() {
  if (const char* d = std::getenv("ROCKDEM_CACHE")) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME")) return (fs::path(x) / "rockdem").string();
  if (const char* h = std::getenv("HOME")) return (fs::path(h) / ".cache" / "rockdem").string();
  return "";
}

std::string packing_cache_name(const PackingOptions& o) {
  // Bump the version when the generator changes what it produces (v2: a
  // checksum of the spheres in the file).
  return fmt::format("packing-v2-{}-{}-n{}-r{:g}-{:g}x{:g}x{:g}-seed{}-p{:g}-f{}.txt",
                     o.shape.is_cylinder() ? "cyl" : "prism", ROCKDEM_VERSION, o.count,
                     o.radius_ratio, o.shape.wx, o.shape.wy, o.shape.height, o.seed, o.pressure,
                     o.floater_contacts);
}

namespace {
// Bytes a run holds per sphere at most, packing generation included (the
// process peak of bench/RESULTS.md at 10^4 spheres, the largest per sphere).
constexpr double kBytesPerSphere = 2000.0;

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

// The address space this process may take (ulimit -v), 0 when unlimited. A
// run past it ended in std::bad_alloc, which inside a parallel loop aborts.
double address_space_limit_bytes() {
  rlimit r{};
  if (::getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return 0.0;
  return static_cast<double>(r.rlim_cur);
}
}  // namespace

void check_memory_for(std::size_t spheres, double available_bytes) {
  const char* what = "this machine has";
  if (available_bytes <= 0.0) {
    available_bytes = physical_memory_bytes();
    const double limit = address_space_limit_bytes();
    if (limit > 0.0 && (available_bytes <= 0.0 || limit < available_bytes)) {
      available_bytes = limit;
      what = "this process may use (ulimit -v)";
    }
  }
  const double need = kBytesPerSphere * static_cast<double>(spheres);
  if (available_bytes > 0.0 && need > 0.8 * available_bytes)
    throw Error(
        fmt::format("{} spheres need about {:.1f} GB (some {:.0f} bytes each) and {} {:.1f} GB "
                    "of memory: use fewer spheres (specimen.count) or a larger machine",
                    spheres, need / 1e9, kBytesPerSphere, what, available_bytes / 1e9));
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
      return p;
    }
    std::fprintf(stderr, "rockdem: warning: the cached packing %s is damaged; making it again\n",
                 cached.string().c_str());
  }
  PackingOptions o = s.packing;
  o.progress = progress;
  Packing p = generate_packing(o);
  if (!dir.empty()) {
    fs::create_directories(dir, ec);
    if (!ec) {
      // Written under a temporary name and renamed: two runs sharing the
      // cache never read a half-written file.
      const std::string tmp = cached.string() + fmt::format(".{}.tmp", ::getpid());
      try {
        write_packing(tmp, p,
                      fmt::format("generated by rockdem {} seed {}\n{}{:016x}", ROCKDEM_VERSION,
                                  o.seed, kChecksumTag, spheres_checksum(p)));
        fs::rename(tmp, cached, ec);
      } catch (const Error&) {
        fs::remove(tmp, ec);  // no cache then; the packing itself is fine
      }
    }
  }
  return p;
}

}  // namespace rockdem
