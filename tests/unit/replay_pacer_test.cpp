// svc::BasicReplayPacer (services/common/include/jointflow/svc/replay_pacer.hpp), the pacing
// of jointflow-gateway, jointflow-replay and jointflow-imu-emulator, on a fake clock: every sleep
// is recorded, and a sleep moves the fake time to its end.
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "jointflow/svc/replay_pacer.hpp"

namespace {

using namespace std::chrono_literals;

struct FakeClock {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<FakeClock, duration>;
  static inline time_point t{};
  // What each sleep_until was asked for, as the time from "now" to its target.
  static inline std::vector<duration> sleeps;
  static time_point now() { return t; }
  static void sleep_until(time_point target) {
    sleeps.push_back(target - t);
    if (target > t) t = target;
  }
  static void reset() {
    t = time_point(1000s);  // anything but zero
    sleeps.clear();
  }
  static void advance(duration d) { t += d; }
};

using Pacer = jointflow::svc::BasicReplayPacer<FakeClock>;
const auto never = [] { return false; };


class ReplayPacer : public ::testing::Test {
 protected:
  void SetUp() override { FakeClock::reset(); }
  static FakeClock::duration since(FakeClock::time_point t0) { return FakeClock::now() - t0; }
};

TEST_F(ReplayPacer, SleepsOnlyWhileAheadOfTheSchedule) {
  const auto t0 = FakeClock::now();
  Pacer p(1.0);
  EXPECT_TRUE(p.wait_for(0.0, never));  // the first sample is due at once
  EXPECT_TRUE(FakeClock::sleeps.empty());
  EXPECT_TRUE(p.wait_for(0.010, never));
  ASSERT_EQ(FakeClock::sleeps.size(), 1u);
  EXPECT_EQ(FakeClock::sleeps[0], 10ms);
  EXPECT_EQ(since(t0), 10ms);
  // The caller's own work took 4 ms: only the 6 ms left are slept.
  FakeClock::advance(4ms);
  EXPECT_TRUE(p.wait_for(0.020, never));
  ASSERT_EQ(FakeClock::sleeps.size(), 2u);
  EXPECT_EQ(FakeClock::sleeps[1], 6ms);
  EXPECT_EQ(since(t0), 20ms);
}

TEST_F(ReplayPacer, NeverSleepsANegativeTime) {
  Pacer p(1.0);
  FakeClock::advance(50ms);
  EXPECT_TRUE(p.wait_for(0.010, never));  // 40 ms late
  EXPECT_TRUE(p.wait_for(0.050, never));  // due exactly now
  EXPECT_TRUE(FakeClock::sleeps.empty());
  for (double off = 0.0; off < 2.0; off += 0.0137) {
    FakeClock::advance(3ms);
    EXPECT_TRUE(p.wait_for(off, never));
  }
  for (const auto& d : FakeClock::sleeps) EXPECT_GT(d, FakeClock::duration::zero());
}

// After a stall the replay catches up with its schedule (samples go out at once until it is on
// time again) instead of shifting every later sample by the stall.
TEST_F(ReplayPacer, CatchesUpAfterAStall) {
  const auto t0 = FakeClock::now();
  Pacer p(1.0);
  EXPECT_TRUE(p.wait_for(0.00, never));
  EXPECT_TRUE(p.wait_for(0.01, never));
  FakeClock::advance(1s);  // stalled (a slow reader) for 1 s after the sample at 0.01 s
  const std::size_t slept = FakeClock::sleeps.size();
  for (int k = 2; k <= 100; ++k) EXPECT_TRUE(p.wait_for(0.01 * k, never));  // all due by now
  EXPECT_EQ(FakeClock::sleeps.size(), slept);
  EXPECT_TRUE(p.wait_for(1.5, never));  // on schedule again: due 1.5 s after the start
  EXPECT_EQ(since(t0), 1500ms);
}

TEST_F(ReplayPacer, RateIsASpeedFactor) {
  const auto t0 = FakeClock::now();
  Pacer twice(2.0);
  EXPECT_TRUE(twice.wait_for(1.0, never));
  EXPECT_EQ(since(t0), 500ms);
  FakeClock::reset();
  const auto t1 = FakeClock::now();
  Pacer slow(0.25);
  EXPECT_TRUE(slow.wait_for(0.05, never));
  EXPECT_EQ(since(t1), 200ms);
  EXPECT_EQ(slow.due(0.05) - t1, 200ms);
}

TEST_F(ReplayPacer, RateZeroNeverWaits) {
  const auto t0 = FakeClock::now();
  for (double rate : {0.0, -1.0}) {
    Pacer p(rate);
    EXPECT_FALSE(p.paced());
    EXPECT_TRUE(p.wait_for(3600.0, never));
  }
  EXPECT_TRUE(FakeClock::sleeps.empty());
  EXPECT_EQ(since(t0), FakeClock::duration::zero());
}

// A long gap is slept in slices, each preceded by a look at `stop`: a SIGTERM is seen within one
// slice, and the wait then says it was stopped.
TEST_F(ReplayPacer, LongGapsAreSleptInSlicesThatSeeAStop) {
  const auto t0 = FakeClock::now();
  Pacer p(1.0);
  EXPECT_TRUE(p.wait_for(0.35, never));
  EXPECT_EQ(FakeClock::sleeps, (std::vector<FakeClock::duration>{100ms, 100ms, 100ms, 50ms}));
  int looks = 0;
  EXPECT_FALSE(p.wait_for(10.0, [&] { return ++looks > 3; }));
  EXPECT_EQ(since(t0), 650ms);  // three more slices, then stopped
  // Restarting the schedule (a replay's next --loop pass): offset 0 is due now again.
  p.start();
  const std::size_t slept = FakeClock::sleeps.size();
  EXPECT_TRUE(p.wait_for(0.0, never));
  EXPECT_EQ(FakeClock::sleeps.size(), slept);
}

}  // namespace
