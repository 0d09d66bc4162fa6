// Live statistics of the monitor: message rate, angle rate, age and latency on a constructed
// stream with known timing.
#include <gtest/gtest.h>

#include <cmath>

#include "jointflow/eval/live_stats.hpp"

using namespace jointflow::eval;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kMs = 1000000;  // ns per ms
}  // namespace

TEST(EvalLiveStats, RateAgeAndLatencyOfAConstructedStream) {
  LiveJointStats st(1.0, 0.05);
  // 100 Hz for 3 s; angle = 10 deg/s * t; fusion publishes 2 ms after the gateway, received 1 ms later.
  const std::int64_t t0 = 1000 * kMs;
  for (int k = 0; k < 300; ++k) {
    const std::int64_t gw = t0 + k * 10 * kMs;
    const double t = k * 0.01;
    st.on_angle(gw + 3 * kMs, t, (10.0 * t) * kPi / 180.0, 4, 1, gw, gw + 2 * kMs);
  }
  st.on_params(t0 + 2500 * kMs, 5, 1);
  const std::int64_t last_recv = t0 + 299 * 10 * kMs + 3 * kMs;
  const LiveSnapshot s = st.snapshot(last_recv + 250 * kMs);  // 0.25 s after the last message
  EXPECT_TRUE(s.has_angle);
  EXPECT_NEAR(s.angle_deg, 29.9, 1e-9);
  EXPECT_NEAR(s.rate_deg_s, 10.0, 1e-6);
  EXPECT_NEAR(s.age_s, 0.25, 1e-9);
  // Window (now - 1 s, now]: messages received in the last 0.75 s of the stream = 75.
  EXPECT_NEAR(s.msg_rate_hz, 75.0, 1.0);
  EXPECT_NEAR(s.latency_ms, 1.0, 1e-9);
  EXPECT_NEAR(s.e2e_latency_ms, 3.0, 1e-9);
  EXPECT_NEAR(s.max_e2e_latency_ms, 3.0, 1e-9);
  EXPECT_EQ(s.angle_params_version, 4u);
  EXPECT_EQ(s.params_version, 5u);
  EXPECT_EQ(s.fit_status, 1);
  EXPECT_EQ(s.angles_total, 300u);
  EXPECT_EQ(s.params_total, 1u);
}

TEST(EvalLiveStats, SilenceEmptiesTheRateButKeepsTheLastValues) {
  LiveJointStats st(1.0);
  st.on_angle(1 * kMs, 0.0, 0.0, 0, 0, 0, 0);  // unstamped: no latency
  const LiveSnapshot s = st.snapshot(5000 * kMs);
  EXPECT_EQ(s.msg_rate_hz, 0.0);
  EXPECT_TRUE(std::isnan(s.latency_ms));
  EXPECT_TRUE(std::isnan(s.rate_deg_s));
  EXPECT_NEAR(s.age_s, 4.999, 1e-9);
  EXPECT_FALSE(s.has_params);
}

TEST(EvalLiveStats, NaNAnglesAreSkippedForTheRate) {
  LiveJointStats st(1.0, 0.05);
  st.on_angle(1 * kMs, 0.00, 0.0, 0, 1, 0, 0);
  st.on_angle(2 * kMs, 0.01, std::nan(""), 0, 0, 0, 0);
  st.on_angle(3 * kMs, 0.02, 1.0 * kPi / 180.0, 0, 1, 0, 0);
  EXPECT_NEAR(st.snapshot(3 * kMs).rate_deg_s, 50.0, 1e-9);  // 1 deg over 0.02 s
}

// A replay without --restamp shows latencies of many seconds (recorded publish times): the
// monitor then says why and what to do (issue 11, 5). Live values, NaN (not stamped) and the
// threshold itself give no hint.
TEST(LiveStats, StaleLatencyGetsAHint) {
  EXPECT_EQ(jointflow::eval::stale_latency_hint(23840.0).find("--restamp") != std::string::npos, true);
  EXPECT_TRUE(jointflow::eval::stale_latency_hint(12.5).empty());
  EXPECT_TRUE(jointflow::eval::stale_latency_hint(jointflow::eval::kStaleLatencyMs).empty());
  EXPECT_TRUE(jointflow::eval::stale_latency_hint(std::nan("")).empty());
}
