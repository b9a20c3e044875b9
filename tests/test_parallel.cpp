// The deterministic sum: the same additions in the same order whatever the
// thread count, for one block (summed by the caller) and for many.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/parallel.hpp"
#include "core/random.hpp"

namespace rockdem {
namespace {

// The sum deterministic_sum promises: blocks of kReductionBlock in order,
// then the block sums in order.
double blocked_sum(const std::vector<double>& x) {
  double total = 0.0;
  for (std::size_t b = 0; b < x.size(); b += kReductionBlock) {
    double s = 0.0;
    for (std::size_t i = b; i < std::min(x.size(), b + kReductionBlock); ++i) s += x[i];
    total += s;
  }
  return total;
}

TEST(DeterministicSum, OneBlockOrManyGiveTheBlockedSumsBitsForAnyThreadCount) {
  Random rng(9);
  const int saved = thread_count();
  // Terms of mixed signs and sizes, so that the order of the additions shows.
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{700}, kReductionBlock,
                        kReductionBlock + 1, 5 * kReductionBlock + 13}) {
    std::vector<double> x(n);
    for (double& v : x) v = (rng.uniform() - 0.5) * std::pow(10.0, 8.0 * rng.uniform());
    const double expected = blocked_sum(x);
    for (int threads : {1, 2, 3}) {
      set_thread_count(threads);
      const double got = deterministic_sum<double>(n, [&](std::size_t i) { return x[i]; });
      EXPECT_EQ(got, expected) << n << " terms, " << threads << " threads";
    }
  }
  set_thread_count(saved);
  // A sum of nothing is +0, as T{} is.
  EXPECT_FALSE(std::signbit(deterministic_sum<double>(0, [](std::size_t) { return -0.0; })));
}

}  // namespace
}  // namespace rockdem
