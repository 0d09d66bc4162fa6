// svc::wait_until and svc::BasicDeadline (services/common/include/jointflow/svc/deadline.hpp),
// the one bounded wait of the services and clients, on a fake clock that each step moves on.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>

#include "jointflow/svc/deadline.hpp"

namespace {

using namespace std::chrono_literals;
using jointflow::svc::WaitResult;

struct FakeClock {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<FakeClock, duration>;
  static inline time_point t{};
  static time_point now() { return t; }
};
using Deadline = jointflow::svc::BasicDeadline<FakeClock>;

class Wait : public ::testing::Test {
 protected:
  void SetUp() override { FakeClock::t = FakeClock::time_point(5000s); }
  int steps = 0;
  // One step: 10 ms pass (a DDS wait that timed out, a sleep).
  std::function<void()> step = [this] {
    ++steps;
    FakeClock::t += 10ms;
  };
  static bool never() { return false; }
};

TEST_F(Wait, MetAtOnceTakesNoStep) {
  const Deadline d(100ms);
  EXPECT_EQ(jointflow::svc::wait_until(d, [] { return true; }, step, never), WaitResult::Met);
  EXPECT_EQ(steps, 0);
}

TEST_F(Wait, MetAfterSomeStepsStopsThere) {
  const Deadline d(100ms);
  EXPECT_EQ(jointflow::svc::wait_until(d, [&] { return steps == 3; }, step, never), WaitResult::Met);
  EXPECT_EQ(steps, 3);
}

// 100 ms in steps of 10 ms: ten steps, then the deadline (reached, not only exceeded) has passed.
TEST_F(Wait, TimesOutAtTheDeadline) {
  const auto t0 = FakeClock::now();
  const Deadline d = Deadline::in_ms(100);
  int looks = 0;
  EXPECT_EQ(jointflow::svc::wait_until(d, [&] { return ++looks < 0; }, step, never), WaitResult::TimedOut);
  EXPECT_EQ(steps, 10);
  EXPECT_EQ(looks, 11);  // one look after the last step
  EXPECT_EQ(FakeClock::now() - t0, 100ms);
}

// What the last step brought counts even when that step ran past the deadline (a 1 s stall).
TEST_F(Wait, ALateResultStillCounts) {
  const Deadline d(100ms);
  bool arrived = false;
  auto stalled = [&] {
    FakeClock::t += 1s;
    arrived = true;
  };
  EXPECT_EQ(jointflow::svc::wait_until(d, [&] { return arrived; }, stalled, never), WaitResult::Met);
  // A deadline already passed still gets one look, and no step.
  const Deadline gone(0ms);
  EXPECT_EQ(jointflow::svc::wait_until(gone, [] { return true; }, step, never), WaitResult::Met);
  EXPECT_EQ(jointflow::svc::wait_until(gone, [] { return false; }, step, never), WaitResult::TimedOut);
  EXPECT_EQ(steps, 0);
}

TEST_F(Wait, AStopEndsTheWait) {
  const Deadline d(1h);
  EXPECT_EQ(jointflow::svc::wait_until(d, never, step, [&] { return steps == 2; }), WaitResult::Stopped);
  EXPECT_EQ(steps, 2);
  // Without a stop predicate the wait is stopped by a shutdown request, of which there is none.
  EXPECT_EQ(jointflow::svc::wait_until(Deadline(30ms), never, step), WaitResult::TimedOut);
}

TEST_F(Wait, TimeLeftIsNeverNegative) {
  const Deadline d(25ms);
  EXPECT_EQ(d.left(), 25ms);
  EXPECT_EQ(d.left_ms(), 25);
  FakeClock::t += 20ms;
  EXPECT_EQ(d.left_ms(), 5);
  EXPECT_FALSE(d.passed());
  FakeClock::t += 20ms;
  EXPECT_TRUE(d.passed());
  EXPECT_EQ(d.left(), FakeClock::duration::zero());
  EXPECT_EQ(d.left_ms(), 0);
  EXPECT_TRUE(Deadline(-5ms).passed());  // a negative timeout is zero
  EXPECT_EQ(Deadline(-5ms).left_ms(), 0);
}

}  // namespace
