// TakeoverRepublish (services/fitter/takeover_republish.hpp): when a standby fitter writes its
// latest parameters again after another fitter's parameters writer lost its liveliness.
// Header-only and DDS-free, hence the relative include (unit tests link only jointflow_core).
#include <gtest/gtest.h>

#include "../../services/fitter/takeover_republish.hpp"

using jointflow::svc::TakeoverRepublish;
using jointflow::svc::TakeoverRepublishParams;
using Joints = std::vector<std::size_t>;

namespace {
constexpr std::int64_t kMs = 1'000'000;
TakeoverRepublishParams confirm_after(std::int64_t ms) {
  TakeoverRepublishParams p;
  p.confirm_ns = ms * kMs;
  return p;
}
}  // namespace

TEST(TakeoverRepublish, NothingWithoutALoss) {
  TakeoverRepublish t(2);
  t.published(0);
  t.published(1);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(t.due(i * 10 * kMs).empty());
  t.writers_lost(0, 0);  // a status read with no change
  EXPECT_TRUE(t.due(kMs).empty());
  EXPECT_EQ(t.takeovers(), 0u);
}

TEST(TakeoverRepublish, StandbyWritesAtOnceAndOnceMoreAfterConfirm) {
  TakeoverRepublish t(2, confirm_after(25));
  t.published(0);
  t.published(1);
  t.writers_lost(1, 1000 * kMs);
  EXPECT_EQ(t.due(1000 * kMs), (Joints{0, 1}));  // the moment it is noticed
  EXPECT_TRUE(t.due(1010 * kMs).empty());
  EXPECT_TRUE(t.due(1024 * kMs).empty());
  EXPECT_EQ(t.due(1025 * kMs), (Joints{0, 1}));  // for a reader that released the owner later
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(t.due((1026 + i * 10) * kMs).empty());  // then nothing more
  EXPECT_EQ(t.takeovers(), 1u);
}

TEST(TakeoverRepublish, EveryJointWithParametersToWrite) {
  // Whoever owned each joint: this fitter's reader does not see ownership as the fusion's does.
  TakeoverRepublish t(3, confirm_after(25));
  t.published(0);
  t.published(1);  // joint 2 has no parameters yet: nothing to write
  t.writers_lost(1, 0);
  EXPECT_EQ(t.due(0), (Joints{0, 1}));
  t.published(2);  // its first fit, between the rounds: included in the second
  EXPECT_EQ(t.due(25 * kMs), (Joints{0, 1, 2}));
}

TEST(TakeoverRepublish, LateWakeWritesOnceNotTwice) {
  // A loop that wakes after both rounds were due writes once (both rounds are past).
  TakeoverRepublish t(1, confirm_after(25));
  t.published(0);
  t.writers_lost(1, 0);
  EXPECT_EQ(t.due(100 * kMs), (Joints{0}));
  EXPECT_TRUE(t.due(200 * kMs).empty());
}

TEST(TakeoverRepublish, SecondLossRestartsTheTakeover) {
  TakeoverRepublish t(1, confirm_after(25));
  t.published(0);
  t.writers_lost(1, 0);
  EXPECT_EQ(t.due(0), (Joints{0}));
  t.writers_lost(1, 10 * kMs);  // a second fitter died
  EXPECT_EQ(t.due(10 * kMs), (Joints{0}));
  EXPECT_TRUE(t.due(25 * kMs).empty());  // the first takeover's second round was replaced
  EXPECT_EQ(t.due(35 * kMs), (Joints{0}));
  EXPECT_EQ(t.takeovers(), 2u);
}

TEST(TakeoverRepublish, OutOfRangeJointsAreIgnored) {
  TakeoverRepublish t(1);
  t.published(5);
  t.writers_lost(1, 0);
  EXPECT_TRUE(t.due(0).empty());  // joint 0 never published
}
