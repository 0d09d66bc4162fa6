// jointflow-fusion's per-joint bookkeeping of where each output came from
// (services/fusion/joint_fusion_state.hpp, OutputOrigins): the JointAngle of output i carries the seq
// and stamps of the i-th pair pushed, whatever the fusion's delay.
#include <gtest/gtest.h>

#include "joint_fusion_state.hpp"

using jointflow::svc::OutputOrigin;
using jointflow::svc::OutputOrigins;

TEST(OutputOrigins, EachOutputGetsThePairItWasMadeFrom) {
  OutputOrigins q;
  for (std::uint64_t i = 0; i < 5; ++i) q.push({100 + i, static_cast<std::int64_t>(1000 * i), static_cast<std::int64_t>(7 + i)});
  const OutputOrigin o0 = q.take(0);
  EXPECT_EQ(o0.seq, 100u);
  EXPECT_EQ(o0.timestamp_ns, 0);
  EXPECT_EQ(o0.publish_ns, 7);
  const OutputOrigin o2 = q.take(2);  // output 1 never came (the fusion skips none, but be safe)
  EXPECT_EQ(o2.seq, 102u);
  EXPECT_EQ(o2.timestamp_ns, 2000);
  const OutputOrigin o3 = q.take(3);
  EXPECT_EQ(o3.seq, 103u);
  EXPECT_EQ(o3.publish_ns, 10);
}

TEST(OutputOrigins, UnknownOutputsHaveNoOrigin) {
  OutputOrigins q;
  EXPECT_EQ(q.take(0).seq, 0u);  // nothing pushed
  q.push({5, 50, 500});
  q.push({6, 60, 600});
  EXPECT_EQ(q.take(1).seq, 6u);
  EXPECT_EQ(q.take(0).seq, 0u);  // already forgotten
  EXPECT_EQ(q.take(1).seq, 0u);
  q.push({7, 70, 700});
  EXPECT_EQ(q.take(2).seq, 7u);   // numbering continues after the forgotten ones
  EXPECT_EQ(q.take(9).seq, 0u);   // beyond what was pushed: no origin, nothing read out of range
}
