// run_concurrently: every job runs once, and a failure is not lost.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/concurrent_jobs.hpp"

namespace rockdem {
namespace {

TEST(ConcurrentJobs, EveryJobRunsExactlyOnce) {
  std::vector<std::atomic<int>> runs(50);
  run_concurrently(runs.size(), 3, [&](std::size_t k) { ++runs[k]; });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
}

TEST(ConcurrentJobs, TheFirstFailureIsRethrownAfterTheWorkersStop) {
  std::atomic<int> started{0};
  EXPECT_THROW(run_concurrently(1000, 2,
                                [&](std::size_t k) {
                                  ++started;
                                  if (k == 3) throw std::runtime_error("job 3 failed");
                                  std::this_thread::sleep_for(std::chrono::milliseconds(1));
                                }),
               std::runtime_error);
  EXPECT_LT(started.load(), 1000);  // no new job is handed out after the failure
}

}  // namespace
}  // namespace rockdem
