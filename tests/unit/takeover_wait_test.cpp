// TakeoverWait (services/fusion/takeover_wait.hpp): how long the fusion holds a boundary for the
// next owner's parameters after its joint's owner lost its liveliness (fail-over).
// Header-only and DDS-free, hence the relative include (unit tests link only jointflow_core).
#include <gtest/gtest.h>

#include "../../services/fusion/takeover_wait.hpp"

using jointflow::svc::TakeoverWait;
using jointflow::svc::TakeoverWaitParams;
using jointflow::svc::WriterId;

namespace {
constexpr std::int64_t kMs = 1'000'000;
const WriterId kPrimary{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0, 0, 1, 3};
const WriterId kStandby{9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 0, 0, 1, 3};
constexpr std::uint64_t kPrimarySession = 0xaaaa;
constexpr std::uint64_t kStandbySession = 0xbbbb;
}  // namespace

TEST(TakeoverWait, NoWaitWithoutALoss) {
  TakeoverWait t(1);
  t.received(0, kPrimary, kPrimarySession);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(t.wait_ns(0, i * 10 * kMs), 0);
}

TEST(TakeoverWait, WaitsUntilTheHoldRunsOutWhenNothingComes) {
  TakeoverWait t(1);  // default hold 35 ms
  t.received(0, kPrimary, kPrimarySession);
  t.writer_lost(kPrimary, 100 * kMs);
  EXPECT_EQ(t.wait_ns(0, 100 * kMs), 35 * kMs);
  EXPECT_EQ(t.wait_ns(0, 120 * kMs), 15 * kMs);
  EXPECT_TRUE(t.waiting(0));
  EXPECT_EQ(t.wait_ns(0, 135 * kMs), 0);  // time is up: the boundary is decided without them
  EXPECT_FALSE(t.waiting(0));
  EXPECT_EQ(t.wait_ns(0, 100 * kMs), 0);  // and that wait is over for good (no second hold)
}

TEST(TakeoverWait, TheNextOwnersSampleEndsTheWait) {
  TakeoverWait t(1);
  t.received(0, kPrimary, kPrimarySession);
  t.writer_lost(kPrimary, 0);
  EXPECT_GT(t.wait_ns(0, 5 * kMs), 0);
  t.received(0, kStandby, kStandbySession);
  EXPECT_EQ(t.wait_ns(0, 6 * kMs), 0);
  EXPECT_FALSE(t.waiting(0));
}

TEST(TakeoverWait, ARepeatOfTheLostOwnersSessionDoesNotEndTheWait) {
  // A sample of the dead fitter's session still in flight is not the new owner's.
  TakeoverWait t(1);
  t.received(0, kPrimary, kPrimarySession);
  t.writer_lost(kPrimary, 0);
  t.received(0, kPrimary, kPrimarySession);
  EXPECT_EQ(t.wait_ns(0, 10 * kMs), 25 * kMs);
}

TEST(TakeoverWait, OnlyTheJointsTheLostWriterOwnedWait) {
  // Joint 0 came from the primary, joint 1 from the standby (e.g. the primary fits only joint 0).
  TakeoverWait t(2);
  t.received(0, kPrimary, kPrimarySession);
  t.received(1, kStandby, kStandbySession);
  t.writer_lost(kPrimary, 0);
  EXPECT_GT(t.wait_ns(0, kMs), 0);
  EXPECT_EQ(t.wait_ns(1, kMs), 0);
  // The standby's loss when it owns nothing here holds no joint.
  TakeoverWait u(1);
  u.received(0, kPrimary, kPrimarySession);
  u.writer_lost(kStandby, 0);
  EXPECT_EQ(u.wait_ns(0, kMs), 0);
}

TEST(TakeoverWait, NoWaitBeforeAnyParametersOrWhenDisabled) {
  TakeoverWait t(1);
  t.writer_lost(kPrimary, 0);  // nothing received: no owner known for the joint
  EXPECT_EQ(t.wait_ns(0, kMs), 0);
  TakeoverWaitParams off;
  off.hold_ns = 0;
  TakeoverWait u(1, off);
  u.received(0, kPrimary, kPrimarySession);
  u.writer_lost(kPrimary, 0);
  EXPECT_EQ(u.wait_ns(0, 0), 0);
}

TEST(TakeoverWait, OutOfRangeJointsAreIgnored) {
  TakeoverWait t(1);
  t.received(3, kPrimary, kPrimarySession);
  t.writer_lost(kPrimary, 0);
  EXPECT_EQ(t.wait_ns(3, 0), 0);
  EXPECT_FALSE(t.waiting(3));
}

TEST(TakeoverWait, TheLostOwnerAliveAgainEndsTheWait) {
  // A live fitter that missed its lease on a loaded host: it still owns the joint, and no other
  // session's parameters will come.
  TakeoverWait t(1);
  t.received(0, kPrimary, kPrimarySession);
  t.writer_lost(kPrimary, 0);
  t.writer_alive(kStandby);  // another writer's return changes nothing
  EXPECT_GT(t.wait_ns(0, kMs), 0);
  t.writer_alive(kPrimary);
  EXPECT_EQ(t.wait_ns(0, 2 * kMs), 0);
  EXPECT_EQ(t.last_end(0), jointflow::svc::WaitEnd::OwnerBack);
}

TEST(TakeoverWait, LastEndSaysWhyTheWaitEnded) {
  using jointflow::svc::WaitEnd;
  TakeoverWait t(1);
  EXPECT_EQ(t.last_end(0), WaitEnd::None);
  t.received(0, kPrimary, kPrimarySession);
  t.writer_lost(kPrimary, 0);
  EXPECT_EQ(t.wait_ns(0, 40 * kMs), 0);
  EXPECT_EQ(t.last_end(0), WaitEnd::TimeUp);
  t.writer_lost(kPrimary, 50 * kMs);
  t.received(0, kStandby, kStandbySession);
  EXPECT_EQ(t.last_end(0), WaitEnd::NewOwner);
}
