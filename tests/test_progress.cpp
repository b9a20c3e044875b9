// The progress line's figures a user reads.
#include <gtest/gtest.h>

#include "app/progress.hpp"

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

}  // namespace
}  // namespace rockdem::app
