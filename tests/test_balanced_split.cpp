// The split of a parallel loop by the shares' measured speeds
// (core/balanced_split.hpp).
#include <gtest/gtest.h>

#include "core/balanced_split.hpp"

namespace rockdem {
namespace {

TEST(BalancedSplit, StartsEvenAndCoversEveryItem) {
  BalancedSplit s;
  s.resize(3);
  EXPECT_EQ(s.boundary(0, 300), 0u);
  EXPECT_EQ(s.boundary(1, 300), 100u);
  EXPECT_EQ(s.boundary(2, 300), 200u);
  EXPECT_EQ(s.boundary(3, 300), 300u);
}

// Share 1's items cost three times share 0's: the fractions move to the
// split that gives equal times, 3/4 and 1/4.
TEST(BalancedSplit, ConvergesToEqualTimes) {
  BalancedSplit s;
  s.resize(2);
  for (int round = 0; round < 200; ++round) {
    s.record(0, 1.0 * s.fraction(0));
    s.record(1, 3.0 * s.fraction(1));
    s.update();
  }
  EXPECT_NEAR(s.fraction(0), 0.75, 1e-6);
  EXPECT_NEAR(s.fraction(1), 0.25, 1e-6);
  EXPECT_EQ(s.boundary(1, 1000), 750u);
}

// One slow round (a thread descheduled) moves the split a tenth of the way,
// and a share that was not timed leaves it as it was.
TEST(BalancedSplit, OneRoundMovesATenthAndAnUntimedShareNothing) {
  BalancedSplit s;
  s.resize(2);
  s.record(0, 1.0);
  s.record(1, 0.25);  // share 1 four times as fast: the target is 0.2 / 0.8
  s.update();
  EXPECT_NEAR(s.fraction(0), 0.5 + 0.1 * (0.2 - 0.5), 1e-12);
  const double before = s.fraction(0);
  s.record(0, 1.0);  // share 1 not timed
  s.update();
  EXPECT_EQ(s.fraction(0), before);
  s.resize(3);  // another count: even again
  EXPECT_NEAR(s.fraction(0), 1.0 / 3.0, 1e-15);
}

}  // namespace
}  // namespace rockdem
