// OpenMP helpers whose results do not depend on the number of threads.
//
// Floating-point sums depend on the order of the additions. A reduction
// clause splits the range by thread count, so its result changes when the
// thread count does. deterministic_sum() splits the range into blocks of a
// fixed size instead, sums each block in order (in parallel over blocks) and
// then sums the block results in order: the same additions in the same order
// for 1 or 64 threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace rockdem {

// The most OpenMP threads (and concurrent jobs) a command or config may ask
// for: --threads, --concurrent, engine.threads, rockdem.set_threads().
inline constexpr int kMaxThreads = 1024;

inline int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// Inside a parallel region: the number of threads of the team, and this
// thread's number in it.
inline std::size_t team_size() {
#ifdef _OPENMP
  return static_cast<std::size_t>(omp_get_num_threads());
#else
  return 1;
#endif
}
inline std::size_t team_member() {
#ifdef _OPENMP
  return static_cast<std::size_t>(omp_get_thread_num());
#else
  return 0;
#endif
}

// The processors this process may run on (its affinity mask).
inline int processor_count() {
#ifdef _OPENMP
  return std::max(1, omp_get_num_procs());
#else
  return 1;
#endif
}

inline void set_thread_count(int n) {
#ifdef _OPENMP
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

inline constexpr std::size_t kReductionBlock = 2048;

// Sum of term(i) for i in [0, n), bit-identical for any thread count.
// T must support T{} and +=.
// A single block (n <= kReductionBlock: a platen's few hundred contacts) is
// summed by the calling thread: a team would leave all but one member idle
// and cost a fork and a join each step. Same additions, same bits.
template <class T, class Term>
T deterministic_sum(std::size_t n, Term term) {
  const std::size_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  auto block_sum = [&](std::size_t b) {
    T s{};
    const std::size_t end = std::min(n, (b + 1) * kReductionBlock);
    for (std::size_t i = b * kReductionBlock; i < end; ++i) s += term(i);
    return s;
  };
  T total{};
  if (blocks <= 1) {
    if (blocks == 1) total += block_sum(0);
    return total;
  }
  std::vector<T> partial(blocks, T{});
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) partial[b] = block_sum(b);
  for (const T& s : partial) total += s;
  return total;
}

// Maximum of value(i) for i in [0, n) (exact, so order does not matter).
template <class Value>
double parallel_max(std::size_t n, Value value, double init = 0.0) {
  double m = init;
#pragma omp parallel for schedule(static) reduction(max : m)
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, value(i));
  return m;
}

}  // namespace rockdem
