#include "io/memory_limit.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace rockdem {

namespace fs = std::filesystem;

namespace {

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

double address_space_limit_bytes() {
  rlimit r{};
  if (::getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return 0.0;
  return static_cast<double>(r.rlim_cur);
}

// A limit file's value in bytes, 0 for none: v2 writes "max", v1 a number
// near 2^63 when there is no limit.
double limit_in(const fs::path& file) {
  std::ifstream in(file);
  std::string word;
  if (!(in >> word) || word == "max") return 0.0;
  try {
    const double bytes = std::stod(word);
    return bytes > 0.0 && bytes < 0x1p60 ? bytes : 0.0;
  } catch (const std::exception&) {
    return 0.0;
  }
}

// A limit of 0 is none.
void keep_smaller(double& smallest, double bytes) {
  if (bytes > 0.0 && (smallest <= 0.0 || bytes < smallest)) smallest = bytes;
}

// The text of /proc/self/cgroup: which cgroup this process is in.
std::string proc_self_cgroup() {
  std::ifstream in("/proc/self/cgroup");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A number of a memory.stat file ("key value" lines); 0 when not there.
double stat_in(const fs::path& file, const std::string& key) {
  std::ifstream in(file);
  std::string name;
  double value = 0.0;
  while (in >> name >> value)
    if (name == key) return value;
  return 0.0;
}

// What a cgroup hierarchy's files are named: v1's memory controller or v2.
struct MemoryFiles {
  const char* limit;
  const char* anonymous;  // memory.stat's key of the anonymous memory held
};
constexpr MemoryFiles kV1{"memory.limit_in_bytes", "total_rss"};
constexpr MemoryFiles kV2{"memory.max", "anon"};

// Calls at(mount, group, files) for each memory hierarchy of the text of
// /proc/self/cgroup: hierarchy-id:controllers:path lines ("0::path" is v2's,
// at the root or, on a hybrid host, under unified/).
template <class At>
void each_memory_group(std::string_view proc_self_cgroup, const fs::path& cgroup_root, At at) {
  std::istringstream lines{std::string(proc_self_cgroup)};
  for (std::string line; std::getline(lines, line);) {
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const std::string group = line.substr(second + 1);
    if (controllers.empty()) {
      for (const fs::path& mount : {cgroup_root, cgroup_root / "unified"}) at(mount, group, kV2);
    } else {
      std::istringstream names(controllers);
      for (std::string name; std::getline(names, name, ',');)
        if (name == "memory") at(cgroup_root / "memory", group, kV1);
    }
  }
}

// Calls at(dir) for each level from mount/group up to mount (a level that
// is not there has no files, so no limit).
template <class At>
void each_level_up(const fs::path& mount, const std::string& group, At at) {
  fs::path level = fs::path(group).relative_path();  // "/a/b" -> "a/b"
  for (;;) {
    at(mount / level);
    if (level.empty()) return;
    level = level.parent_path();
  }
}

}  // namespace

double peak_address_space_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmPeak:", 0) == 0) return 1024.0 * std::strtod(line.c_str() + 7, nullptr);
  return 0.0;
}

double thread_stack_bytes() {
  pthread_attr_t attr;
  std::size_t bytes = 0;
  if (::pthread_getattr_default_np(&attr) == 0) {
    ::pthread_attr_getstacksize(&attr, &bytes);
    ::pthread_attr_destroy(&attr);
  }
  return bytes > 0 ? static_cast<double>(bytes) : 8.0 * 1024 * 1024;  // glibc's usual 8 MB
}

void share_one_heap_under_address_space_limit() {
  if (address_space_limit_bytes() > 0.0) ::mallopt(M_ARENA_MAX, 1);
}

double peak_resident_bytes() {
  rusage u{};
  return ::getrusage(RUSAGE_SELF, &u) == 0 ? 1024.0 * static_cast<double>(u.ru_maxrss) : 0.0;
}

double cgroup_memory_limit_bytes(std::string_view proc_self_cgroup, const fs::path& cgroup_root) {
  double smallest = 0.0;
  each_memory_group(proc_self_cgroup, cgroup_root,
                    [&](const fs::path& mount, const std::string& group, MemoryFiles files) {
                      each_level_up(mount, group, [&](const fs::path& dir) {
                        keep_smaller(smallest, limit_in(dir / files.limit));
                      });
                    });
  return smallest;
}

double cgroup_memory_left_bytes(std::string_view proc_self_cgroup, const fs::path& cgroup_root) {
  double least = -1.0;
  each_memory_group(proc_self_cgroup, cgroup_root,
                    [&](const fs::path& mount, const std::string& group, MemoryFiles files) {
                      each_level_up(mount, group, [&](const fs::path& dir) {
                        const double limit = limit_in(dir / files.limit);
                        if (limit <= 0.0) return;
                        const double left =
                            std::max(0.0, limit - stat_in(dir / "memory.stat", files.anonymous));
                        if (least < 0.0 || left < least) least = left;
                      });
                    });
  return least;
}

double cgroup_memory_left_bytes() {
  return cgroup_memory_left_bytes(proc_self_cgroup(), "/sys/fs/cgroup");
}

MemoryLimit shared_memory_limit() {
  MemoryLimit m{physical_memory_bytes(), kMachineMemory};
  const double before = m.bytes;
  keep_smaller(m.bytes, cgroup_memory_limit_bytes(proc_self_cgroup(), "/sys/fs/cgroup"));
  if (m.bytes != before) m.what = kCgroupMemory;
  return m;
}

MemoryLimit memory_limit() {
  MemoryLimit m = shared_memory_limit();
  const double before = m.bytes;
  keep_smaller(m.bytes, address_space_limit_bytes());
  if (m.bytes != before) {
    m.what = kAddressSpaceLimit;
    m.address_space = true;
  }
  return m;
}

}  // namespace rockdem
