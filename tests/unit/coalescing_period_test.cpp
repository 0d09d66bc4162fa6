// CoalescingPeriod (services/common/include/jointflow/svc/coalescing_period.hpp): the fitter's
// wait between live passes, which must grow to its bound on a light stream and never let a pass
// take so much that the bounded live history overflows. Header-only and DDS-free, hence the
// relative include (unit tests link only jointflow_core).
#include <gtest/gtest.h>

#include "../../services/common/include/jointflow/svc/coalescing_period.hpp"

using jointflow::svc::CoalescingPeriod;

namespace {
// Frames a pass takes when it waits `period_ms` and frames come every `frame_ms` (at least the one
// that woke it).
std::size_t frames_per_pass(int period_ms, double frame_ms) {
  const auto n = static_cast<std::size_t>(period_ms / frame_ms);
  return n > 0 ? n : 1;
}
}  // namespace

TEST(CoalescingPeriod, GrowsToItsBoundOnALightStream) {
  CoalescingPeriod p(256, 50);  // the default depth; frames every 10 ms (batch_ticks 10 at 1 kHz)
  int period = 0;
  for (int pass = 0; pass < 20; ++pass) period = p.after_pass(frames_per_pass(period, 10.0));
  EXPECT_EQ(period, 50);
}

TEST(CoalescingPeriod, NeverLetsAPassTakeMoreThanAQuarterOfTheDepth) {
  // Frames every 1 ms (batch_ticks 1) and the shallowest histories the config allows.
  for (const int depth : {8, 16, 64, 256, 2000}) {
    CoalescingPeriod p(depth, 50);
    int period = 0;
    std::size_t most = 0;
    for (int pass = 0; pass < 200; ++pass) {
      const std::size_t taken = frames_per_pass(period, 1.0);
      if (pass > 0) most = std::max(most, taken);
      period = p.after_pass(taken);
    }
    // Growth stops below an eighth of the depth, so no pass takes more than a quarter; at depth 8
    // the 1 ms waits take one frame each.
    EXPECT_LE(most * 4, static_cast<std::size_t>(std::max(depth, 4))) << "depth " << depth;
    if (depth >= 2000) EXPECT_EQ(period, 50) << "a deep history allows the whole bound";
  }
}

TEST(CoalescingPeriod, HalvesAtOnceWhenAPassTookTooMuch) {
  CoalescingPeriod p(256, 50);
  for (int pass = 0; pass < 10; ++pass) p.after_pass(1);
  ASSERT_EQ(p.period_ms(), 50);
  EXPECT_EQ(p.after_pass(65), 25);  // 65 > 256 / 4: a burst (the gateway caught up)
  EXPECT_EQ(p.after_pass(65), 12);
  EXPECT_EQ(p.after_pass(40), 12);  // between an eighth and a quarter: held
  EXPECT_EQ(p.after_pass(10), 24);
}
