// Run-time re-zero commands (issue 13 item 2): where a request lands (place_zero_request), what
// the fusion reports for each one (outcomes), and how a sender reads the answers (ZeroAnswers).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "../../services/common/include/jointflow/svc/zero_answers.hpp"
#include "jointflow/pipeline.hpp"
#include "jointflow/sim/simulate.hpp"
#include "jointflow/zero_command.hpp"

namespace jf = jointflow;

namespace {

jf::sim::SimResult still_pause_walk() {
  jf::sim::SimParams sp;
  sp.seed = 11;
  sp.duration_s = 30.0;
  sp.gyr_noise = 0.01;
  sp.acc_noise = 0.05;
  sp.pauses.push_back({15.0, 4.0});  // still 15..19 s
  auto r = jf::sim::simulate(sp);
  EXPECT_TRUE(r.is_ok()) << r.status().message();
  return std::move(r).value();
}

}  // namespace

TEST(PlaceZeroRequest, UntaggedAtTheNextOutputTaggedAtItsSample) {
  auto a = jf::place_zero_request({7, -1, 5.0, 2.0}, 1234);
  ASSERT_TRUE(a.is_ok()) << a.status().message();
  EXPECT_EQ(a->apply_index, 1234u);
  EXPECT_EQ(a->id, 7u);
  EXPECT_EQ(a->angle_deg, 5.0);
  EXPECT_EQ(a->last_s, 2.0);
  auto b = jf::place_zero_request({8, 1234, 0.0, 1.0}, 1234);
  ASSERT_TRUE(b.is_ok());
  EXPECT_EQ(b->apply_index, 1234u);
  auto c = jf::place_zero_request({9, 99999, 0.0, 1.0}, 10);
  ASSERT_TRUE(c.is_ok());
  EXPECT_EQ(c->apply_index, 99999u);
}

TEST(PlaceZeroRequest, RefusesHostileFields) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  struct Case {
    jf::ZeroRequest r;
    const char* want;  // part of the reason
  } cases[] = {
      {{1, 1233, 0.0, 1.0}, "already output"},  // a tag that has passed: it cannot apply where it says
      {{1, -2, 0.0, 1.0}, "apply_index"},
      {{1, -1, nan, 1.0}, "finite angle"},
      {{1, -1, inf, 1.0}, "finite angle"},
      {{1, -1, 361.0, 1.0}, "[-360, 360]"},
      {{1, -1, 0.0, 0.0}, "last_s"},
      {{1, -1, 0.0, -1.0}, "last_s"},
      {{1, -1, 0.0, 60.0001}, "last_s"},
      {{1, -1, 0.0, nan}, "last_s"},
      {{1, -1, 0.0, 1e300}, "last_s"},
  };
  for (const auto& c : cases) {
    auto p = jf::place_zero_request(c.r, 1234);
    ASSERT_FALSE(p.is_ok()) << c.want;
    EXPECT_NE(p.status().message().find(c.want), std::string::npos) << p.status().message();
  }
}

// Each queued command gets one outcome: rejected where no angle exists yet, applied at its sample
// with the span averaged, rejected at the end of the stream when its sample never came.
TEST(ZeroCommandOutcomes, OneOutcomePerCommandWithItsSample) {
  const auto s = still_pause_walk();
  jf::Pipeline pipe(jf::PipelineParams{}, [](const jf::AngleOutput&) {});
  ASSERT_TRUE(pipe.request_zero({10, 0.0, 1.0, 3}));          // before the first fit: no angle
  ASSERT_TRUE(pipe.request_zero({1800, 5.0, 1.0, 7}));        // t = 18 s, in the pause
  ASSERT_TRUE(pipe.request_zero({1u << 30, 0.0, 1.0, 9}));    // beyond the stream
  std::vector<jf::ZeroCommandOutcome> got;
  for (std::size_t i = 0; i < s.samples.size(); ++i) {
    pipe.push(s.samples[i]);
    for (auto& o : pipe.take_command_outcomes()) got.push_back(o);
    if (i == 1802) {
      // Applied at the output of 1800, which the push of sample 1802 releases (2-sample look-ahead).
      ASSERT_EQ(got.size(), 2u);
      EXPECT_EQ(got[1].id, 7u);
    }
  }
  pipe.finish();
  for (auto& o : pipe.take_command_outcomes()) got.push_back(o);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].id, 3u);
  EXPECT_FALSE(got[0].applied);
  EXPECT_EQ(got[0].apply_index, 10u);
  EXPECT_NE(got[0].reason.find("no angle yet"), std::string::npos) << got[0].reason;
  EXPECT_EQ(got[1].id, 7u);
  EXPECT_TRUE(got[1].applied);
  EXPECT_EQ(got[1].apply_index, 1800u);
  EXPECT_EQ(got[1].t1, s.samples[1800].t);
  EXPECT_EQ(got[1].t0, s.samples[1701].t);  // 1 s at 100 Hz: the 100 outputs 1701..1800
  EXPECT_EQ(got[1].angle_deg, 5.0);
  EXPECT_TRUE(got[1].reason.empty());
  EXPECT_EQ(got[2].id, 9u);
  EXPECT_FALSE(got[2].applied);
  EXPECT_NE(got[2].reason.find("stream ended"), std::string::npos) << got[2].reason;
  EXPECT_EQ(pipe.fusion().state().commands_applied, 1u);
  EXPECT_EQ(pipe.fusion().state().commands_rejected, 2u);
  EXPECT_TRUE(pipe.fusion().state().pending_commands.empty());
}

// What the user sees: re-zeroed to 5 deg while still, the still pose reads 5 deg afterwards too
// (the rest of the pause, 18.01..19 s), and the zero state says `command`.
TEST(ZeroCommandOutcomes, StillPoseReadsTheCommandedAngle) {
  const auto s = still_pause_walk();
  jf::PipelineRun run;
  jf::Pipeline pipe(jf::PipelineParams{}, [&](const jf::AngleOutput& a) { run.angles.push_back(a); });
  ASSERT_TRUE(pipe.request_zero({1800, 5.0, 1.0, 1}));
  for (const auto& x : s.samples) pipe.push(x);
  pipe.finish();
  double m = 0.0, worst = 0.0;
  int n = 0;
  for (std::size_t k = 1801; k < run.angles.size() && s.samples[k].t < 19.0; ++k) {
    const double d = run.angles[k].angle * 180.0 / M_PI;
    EXPECT_EQ(run.angles[k].zero_source, jf::ZeroSource::Command);
    m += d;
    worst = std::max(worst, std::abs(d - 5.0));
    ++n;
  }
  ASSERT_GT(n, 90);
  std::printf("still pose after the re-zero: mean %.4f deg, max |d - 5| %.4f deg over %d samples\n", m / n, worst, n);
  // Measured (seed 11): mean 5.0281 deg, max |d - 5| 0.0997 deg (sensor noise through the filter
  // after the averaged second). Bounds +25 % and +20 %.
  EXPECT_NEAR(m / n, 5.0, 0.035);
  EXPECT_LT(worst, 0.12);
}

TEST(ZeroAnswers, FirstServingFusionSettlesUnknownOnlyWhenAllSaySo) {
  using jointflow::svc::ZeroAnswer;
  using jointflow::svc::ZeroAnswers;
  ZeroAnswer unknown{ZeroAnswer::Kind::Rejected, -1, 0, 0, "unknown joint 'ankle'"};
  ZeroAnswer applied{ZeroAnswer::Kind::Applied, 1800, 18.0, 17.01, ""};
  ZeroAnswer nan{ZeroAnswer::Kind::Rejected, -1, 0, 0, "zero command angle must be a finite angle"};
  {
    ZeroAnswers a;  // two fusions: one does not serve the joint, the other applies it
    EXPECT_FALSE(a.add(unknown, 2));
    auto d = a.add(applied, 2);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->kind, ZeroAnswer::Kind::Applied);
  }
  {
    ZeroAnswers a;  // a real rejection settles at once
    auto d = a.add(nan, 2);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->kind, ZeroAnswer::Kind::Rejected);
  }
  {
    ZeroAnswers a;  // nobody serves it
    EXPECT_FALSE(a.add(unknown, 2));
    auto d = a.add(unknown, 2);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->reason, unknown.reason);
  }
}
