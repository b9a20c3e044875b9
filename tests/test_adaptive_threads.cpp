// AdaptiveThreads on a clock the test drives: it keeps the thread count
// that steps fastest, comes back when the load changes, and costs little
// when the requested count is the fastest.
#include <gtest/gtest.h>

#include <utility>

#include "core/adaptive_threads.hpp"
#include "core/parallel.hpp"

namespace rockdem {
namespace {

// Steps a governor for `seconds` of fake time, a step taking
// step_time(threads) seconds; returns the fraction of steps run with fewer
// threads than asked for.
template <class StepTime>
double run_for(AdaptiveThreads& g, double& now, double seconds, StepTime step_time) {
  const std::uint64_t fewer0 = g.steps_with_fewer();
  std::uint64_t steps = 0;
  for (const double end = now + seconds; now < end; ++steps) {
    now += step_time(g.threads());
    g.step_done(now);
  }
  return static_cast<double>(g.steps_with_fewer() - fewer0) / static_cast<double>(steps);
}

// Steps a governor until `until` of fake time, as run_for; returns the time
// spent stepping on `count` threads.
template <class StepTime>
double seconds_on(int count, AdaptiveThreads& g, double& now, double until, StepTime step_time) {
  double on = 0.0;
  while (now < until) {
    const int n = g.threads();
    const double dt = step_time(n);
    now += dt;
    if (n == count) on += dt;
    g.step_done(now);
  }
  return on;
}

TEST(AdaptiveThreads, OneThreadWhenTwoAreSlowerAsOnABusyMachine) {
  const int before = thread_count();
  double now = 0.0;
  {
    AdaptiveThreads g(2);
    ASSERT_TRUE(g.active());
    // Two threads 3x slower than one (a team mate descheduled at barriers).
    const double fewer = run_for(g, now, 60.0, [](int n) { return n == 2 ? 3e-3 : 1e-3; });
    EXPECT_GT(fewer, 0.9);
    EXPECT_EQ(g.threads(), 1);
    EXPECT_EQ(thread_count(), 1);  // what the engine's next step uses
    // The machine becomes quiet: two threads 1.8x faster; within the
    // longest time between probes (40 s) the governor is back at two.
    run_for(g, now, 41.0, [](int n) { return n == 2 ? 0.55e-3 : 1e-3; });
    const double later = run_for(g, now, 60.0, [](int n) { return n == 2 ? 0.55e-3 : 1e-3; });
    EXPECT_LT(later, 0.05);  // probing with one thread: a few % of the steps
    EXPECT_EQ(g.threads(), 2);
  }
  EXPECT_EQ(thread_count(), before);  // the caller's count is given back
}

TEST(AdaptiveThreads, ACollapsedCountCostsLittleTimeWhileItIsProbed) {
  // Two threads 25x slower (the collapse of issue 21: 40 steps/s instead
  // of 1000): the time spent stepping on them, first round included, is a
  // few % of 200 s, and under 1 % after the first round.
  double now = 0.0;
  AdaptiveThreads g(2);
  const auto step_time = [](int n) { return n == 2 ? 25e-3 : 1e-3; };
  const double on_two = seconds_on(2, g, now, 1.0, step_time);
  const double on_two_later = seconds_on(2, g, now, 200.0, step_time);
  EXPECT_LT(on_two + on_two_later, 0.03 * 200.0);
  EXPECT_LT(on_two_later, 0.01 * 200.0);
  // The first second: the run's first look at the requested count, its two
  // untimed steps and one timed step (75 ms; a whole first window took
  // 0.3 s), and the confirmation's one step.
  EXPECT_LT(on_two, 0.11);
}

TEST(AdaptiveThreads, ALaterProbeOfACollapsedCountCostsOneStep) {
  // Its first step, switch included, already says it is clearly slower
  // than the round's one-thread yardstick: dropped then, not after the two
  // untimed steps and a timed look (three 25 ms steps a probe).
  double now = 0.0;
  AdaptiveThreads g(2);
  run_for(g, now, 1.0, [](int n) { return n == 2 ? 25e-3 : 1e-3; });  // the first round
  ASSERT_EQ(g.threads(), 1);
  int probes = 0, steps_on_two = 0;
  for (int last = 1; now < 200.0;) {  // the count of the step before
    const int n = g.threads();
    now += n == 2 ? 25e-3 : 1e-3;
    if (n == 2) {
      ++steps_on_two;
      if (last != 2) ++probes;
    }
    last = n;
    g.step_done(now);
  }
  EXPECT_GE(probes, 5);  // at 1, 2, 4, 8, 16, 32, 40 ... s after each other
  EXPECT_EQ(steps_on_two, probes);
}

TEST(AdaptiveThreads, OnAQuietMachineOneThreadIsProbedForAFirstLookOnly) {
  // Two threads 1.6x faster (this machine's quiet speed-up is 1.4-2.2):
  // each probe of one thread stops after its first look, 0.02 s from the
  // switch, instead of a whole 0.25 s window, so that the six probes of a
  // 60 s run (at 0, 1, 3, 7, 15 and 31 s) step on one thread for about
  // 0.13 s in all (1.5 s with whole windows).
  double now = 0.0;
  AdaptiveThreads g(2);
  const double on_one = seconds_on(1, g, now, 60.0, [](int n) { return n == 2 ? 0.625e-3 : 1e-3; });
  EXPECT_EQ(g.threads(), 2);
  EXPECT_GT(on_one, 0.0);  // it did look
  EXPECT_LT(on_one, 0.2);
}

TEST(AdaptiveThreads, ALuckyFirstWindowIsUndoneWithinASecond) {
  // Two threads look fast in the first window only (the other processes
  // of a busy machine were waiting then), and are 3x slower than one from
  // then on: the first choice is checked again after a second, as a new
  // one is, so the collapsed count runs for about 1.3 s, not 10.
  double now = 0.0;
  AdaptiveThreads g(2);
  const auto step_time = [&now](int n) { return n == 2 ? (now < 0.3 ? 0.5e-3 : 3e-3) : 1e-3; };
  seconds_on(2, g, now, 0.3, step_time);  // the lucky window
  const double on_two_after = seconds_on(2, g, now, 12.0, step_time);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_LT(on_two_after, 2.0);
}

TEST(AdaptiveThreads, AMomentsLoadDuringAProbeIsUndoneWithinASecond) {
  // Two threads 1.4x faster, but another process takes a core during the
  // first probe of the two-thread count: one thread is chosen, and dropped
  // again at the confirmation a second later.
  double now = 0.0;
  AdaptiveThreads g(2);
  std::uint64_t fewer_steps = 0;
  for (int k = 0; now < 30.0; ++k) {
    const bool loaded = now < 0.3;  // the first window only
    now += g.threads() == 2 ? (loaded ? 3e-3 : 0.7e-3) : 1e-3;
    if (g.threads() == 1) ++fewer_steps;
    g.step_done(now);
  }
  EXPECT_EQ(g.threads(), 2);
  // On one thread: the wrong choice for about a second, then the probe
  // windows (0.25 s each, at 1, 2, 4, 8 and 16 s); kept 10 s it would be
  // over 10 s.
  EXPECT_LT(static_cast<double>(fewer_steps) * 1e-3, 3.0);
}

TEST(AdaptiveThreads, OnATieOneThreadIsKeptAndForOneNothingIsDone) {
  // Two threads 5 % faster than one: within the timing noise, and not worth
  // a team's risk on a busy machine; one thread is kept. 15 % faster: two.
  for (const auto& [two, expected] : {std::pair{0.95e-3, 1}, std::pair{0.87e-3, 2}}) {
    double now = 0.0;
    AdaptiveThreads g(2);
    const double step_on_two = two;
    run_for(g, now, 60.0, [&](int n) { return n == 2 ? step_on_two : 1e-3; });
    EXPECT_EQ(g.threads(), expected) << "a step on two threads of " << two << " s";
  }
  AdaptiveThreads one(1);
  EXPECT_FALSE(one.active());
  EXPECT_EQ(one.threads(), 1);
}

TEST(AdaptiveThreads, MoreThreadsThanCoresTryTheCoreCount) {
  // 3 threads asked for on 2 cores: the third only waits at the barriers.
  // Its halves alone (1) missed the 2 that are fastest.
  double now = 0.0;
  AdaptiveThreads g(3, 2);
  run_for(g, now, 30.0, [](int n) { return n == 3 ? 1.6e-3 : n == 2 ? 0.55e-3 : 1e-3; });
  EXPECT_EQ(g.threads(), 2);
}

TEST(AdaptiveThreads, TriesTheHalvesOfALargerCount) {
  double now = 0.0;
  AdaptiveThreads g(8, 8);
  // 4 threads fastest (say, 4 free cores of 8).
  run_for(g, now, 30.0, [](int n) {
    return n == 8 ? 4e-3 : n == 4 ? 1e-3 : n == 2 ? 1.5e-3 : 2.5e-3;
  });
  EXPECT_EQ(g.threads(), 4);
}

}  // namespace
}  // namespace rockdem
