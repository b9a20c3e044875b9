// The progress line's figures a user reads.
#include <gtest/gtest.h>

#include <vector>

#include "app/progress.hpp"
#include "helpers.hpp"
#include "lab/lab_job.hpp"

namespace rockdem::app {
namespace {

TEST(Progress, DurationsAreRoundedBeforeTheyAreSplit) {
  EXPECT_EQ(ProgressLine::duration(0.2), "0s");
  EXPECT_EQ(ProgressLine::duration(59.4), "59s");
  EXPECT_EQ(ProgressLine::duration(59.6), "1m00s");                  // not "60s"
  EXPECT_EQ(ProgressLine::duration(179.7), "3m00s");                 // not "2m60s"
  EXPECT_EQ(ProgressLine::duration(3599.6), "1h00m");                // not "59m60s"
  EXPECT_EQ(ProgressLine::duration(6 * 3600 + 59.8 * 60), "7h00m");  // not "6h60m"
  EXPECT_EQ(ProgressLine::duration(2 * 3600 + 5 * 60 + 10), "2h05m");
}

// A UCS that ends at 50 % after its peak, far below the 2 % strain limit:
// no percent before the peak (it used to count against the strain limit,
// showing 9 % for a run about to end), a bound that falls as the strain
// grows, and past the peak the part of the drop done.
TEST(Progress, NoFalsePercentBeforeThePeakAndTheDropAfterIt) {
  LabJob job;
  job.bonding.gamma = 1.3;
  job.test = "ucs";
  std::vector<Progress> seen;
  run_lab_job(test::small_packing(300), job, [&](const Progress& p) { seen.push_back(p); });
  ASSERT_FALSE(seen.empty());
  const Progress& last = seen.back();
  EXPECT_TRUE(last.past_peak);
  EXPECT_EQ(last.fraction, 1.0);
  EXPECT_EQ(last.eta_seconds, 0.0);
  EXPECT_LT(last.axial_strain, 0.5 * job.lab.max_strain);  // ended well before the strain limit
  for (std::size_t k = 0; k + 1 < seen.size(); ++k) {
    const Progress& p = seen[k];
    EXPECT_GE(p.eta_max_seconds, 0.0);
    if (!p.past_peak) {
      EXPECT_LT(p.fraction, 0.0) << "a percent before the peak";
      EXPECT_LT(p.eta_seconds, 0.0);
    } else {
      EXPECT_GE(p.fraction, 0.0);
      EXPECT_LE(p.fraction, 1.0);
      EXPECT_LE(p.eta_seconds, p.eta_max_seconds);
    }
  }
}

}  // namespace
}  // namespace rockdem::app
