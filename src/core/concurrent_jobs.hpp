// Independent jobs (whole lab tests) run side by side on a few threads:
// each worker takes the next job when it is free. The first exception stops
// the handing out of jobs and is rethrown once every worker has stopped.
// (The jobs themselves decide their OpenMP threads: set_thread_count() is
// per calling thread.)
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rockdem {

template <class Job>
void run_concurrently(std::size_t count, int workers, Job job) {
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next++;
      if (k >= count) return;
      try {
        job(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!failure) failure = std::current_exception();
        next = count;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers > 0 ? workers : 1));
  for (int t = 0; t < std::max(workers, 1); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace rockdem
