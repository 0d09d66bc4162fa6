// ConsumerProgress (services/common/include/jointflow/svc/consumer_gate.hpp): the lockstep flow
// control's bookkeeping, shared by jointflow-gateway and jointflow-replay --lockstep.
#include <gtest/gtest.h>

#include "jointflow/svc/consumer_gate.hpp"

using jointflow::svc::ConsumerProgress;

TEST(ConsumerProgress, TheSlowestConsumerOfEveryJointBounds) {
  ConsumerProgress p({"knee", "ankle"});
  EXPECT_FALSE(p.all_seen());
  EXPECT_EQ(p.missing(), "fitter/ankle, fitter/knee, fusion/ankle, fusion/knee");
  EXPECT_EQ(p.min_processed(), 0u);
  p.report("fitter", "knee", 500, false);
  p.report("fusion", "knee", 300, false);
  p.report("fitter", "ankle", 700, false);
  EXPECT_EQ(p.missing(), "fusion/ankle");
  EXPECT_EQ(p.min_processed(), 0u);  // fusion/ankle has not reported: nothing may be assumed
  p.report("fusion", "ankle", 400, false);
  EXPECT_TRUE(p.all_seen());
  EXPECT_EQ(p.min_processed(), 300u);
  p.report("fusion", "knee", 900, false);
  EXPECT_EQ(p.min_processed(), 400u);
}

TEST(ConsumerProgress, AReportNeverMovesBackAndStrangersAreIgnored) {
  ConsumerProgress p({"knee"});
  p.report("fitter", "knee", 800, false);
  p.report("fusion", "knee", 800, false);
  p.report("fitter", "knee", 100, false);  // late, out of order
  EXPECT_EQ(p.min_processed(), 800u);
  p.report("recorder", "knee", 1, false);  // not a consumer the run waits for
  p.report("fusion", "hip", 1, false);     // not a joint of this config
  EXPECT_EQ(p.min_processed(), 800u);
  EXPECT_TRUE(p.all_seen());
}

TEST(ConsumerProgress, FinishedOnlyWhenEveryoneSaidSo) {
  ConsumerProgress p({"knee"});
  p.report("fitter", "knee", 10, true);
  EXPECT_FALSE(p.all_finished());
  p.report("fusion", "knee", 10, false);
  EXPECT_FALSE(p.all_finished());
  p.report("fusion", "knee", 10, true);
  EXPECT_TRUE(p.all_finished());
  p.report("fusion", "knee", 11, false);  // finished stays
  EXPECT_TRUE(p.all_finished());
}
