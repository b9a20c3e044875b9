// How much memory this process may take: the machine's, or less when the
// address space is limited (ulimit -v) or the process sits in a memory
// cgroup with a limit (Slurm, Docker, systemd). A run past it ends in
// std::bad_alloc or the kernel's OOM killer, neither of which names the
// cause, so specimens are checked against it before they are made.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace rockdem {

// What a limit is, as MemoryLimit::what says it.
inline constexpr const char* kMachineMemory = "this machine has";
inline constexpr const char* kCgroupMemory =
    "this process's cgroup (a job or container limit) allows";
inline constexpr const char* kAddressSpaceLimit = "this process may use (ulimit -v)";

struct MemoryLimit {
  double bytes = 0.0;  // 0: not known
  std::string what;    // kMachineMemory, kCgroupMemory or kAddressSpaceLimit
  // The limit is of address space (ulimit -v): what the process reserves
  // counts, touched or not, such as each thread's stack.
  bool address_space = false;
};

// The smallest of the machine's memory, ulimit -v and the cgroup limit.
MemoryLimit memory_limit();

// The smallest of the machine's memory and the cgroup limit: what the
// processes on this machine share (ulimit -v is each process's own).
MemoryLimit shared_memory_limit();

// What a new thread reserves of the address space for its stack (glibc's
// default, from ulimit -s; std::thread and OpenMP's threads take it).
double thread_stack_bytes();

// Under ulimit -v, gives every thread glibc's one heap instead of a heap of
// its own: each reserves 64 MB of address space (128 MB while it is made)
// to use a few, and a second thread then took 116 MB of a limit that a
// 30 000-sphere run's 38 MB fitted four times over. Call before any thread
// starts; nothing without an address-space limit.
void share_one_heap_under_address_space_limit();

// The most memory this process has held so far (its resident peak), in
// bytes: what a run of its size needs.
double peak_resident_bytes();

// The most address space this process has held so far (VmPeak), in bytes:
// what it needs of ulimit -v (resident or only reserved, as threads'
// stacks); 0 when not known.
double peak_address_space_bytes();

// The smallest memory limit on the path of the process's memory cgroup,
// from the cgroup's own directory up to the hierarchy's root, in bytes (0:
// none). `proc_self_cgroup` is the text of /proc/self/cgroup; `cgroup_root`
// is where the hierarchies are mounted, /sys/fs/cgroup. Reads cgroup v1's
// memory controller (memory/…/memory.limit_in_bytes) and cgroup v2's
// unified tree (…/memory.max, at the root or, on a hybrid host, under
// unified/). A container sees only its own group, at the mount's root,
// which the walk up reaches.
double cgroup_memory_limit_bytes(std::string_view proc_self_cgroup,
                                 const std::filesystem::path& cgroup_root);

// The least memory left under a limit on the same path: at each level with
// a limit, the limit less the anonymous memory its processes hold
// (memory.stat's total_rss in v1, anon in v2). What a process started now
// (the figures' Python) may take: beyond it the kernel reclaims the
// processes' code pages, which they read again from disk (a cgroup near its
// limit thrashed for minutes), and then ends one. Negative: no limit.
double cgroup_memory_left_bytes(std::string_view proc_self_cgroup,
                                const std::filesystem::path& cgroup_root);
// The same for this process (/proc/self/cgroup, /sys/fs/cgroup).
double cgroup_memory_left_bytes();

}  // namespace rockdem
