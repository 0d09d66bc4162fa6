// core SensorLiveness: which of a joint's sensors stopped sending (issue 9, sensor_lost).
#include <gtest/gtest.h>

#include "jointflow/fusion.hpp"
#include "jointflow/sensor_liveness.hpp"

namespace jf = jointflow;

namespace {
constexpr std::int64_t kMs = 1'000'000;
jf::SensorLiveness knee() { return jf::SensorLiveness({"thigh", "shank"}, {60 * kMs}); }
// Both sensors at 100 Hz from t0 to t1 (ms).
void both(jf::SensorLiveness& s, int t0, int t1) {
  for (int t = t0; t <= t1; t += 10) {
    s.heard(0, t * kMs);
    s.heard(1, t * kMs);
  }
}
}  // namespace

TEST(SensorLiveness, NothingLostBeforeAnySensorIsHeard) {
  auto s = knee();
  EXPECT_FALSE(s.update(10'000 * kMs));
  EXPECT_FALSE(s.any_lost());
}

TEST(SensorLiveness, StoppedSensorIsLostAfterTheTimeoutAndFoundWhenHeard) {
  auto s = knee();
  both(s, 0, 1000);
  EXPECT_FALSE(s.update(1000 * kMs));
  for (int t = 1010; t <= 1060; t += 10) s.heard(1, t * kMs);  // thigh stopped after 1000 ms
  EXPECT_FALSE(s.update(1060 * kMs)) << "exactly lost_after: not yet";
  s.heard(1, 1070 * kMs);
  EXPECT_TRUE(s.update(1070 * kMs));
  EXPECT_EQ(s.lost_names(), "thigh");
  EXPECT_TRUE(s.lost(0));
  EXPECT_FALSE(s.lost(1));
  EXPECT_FALSE(s.update(1100 * kMs)) << "no change while it stays lost";
  s.heard(0, 1500 * kMs);
  s.heard(1, 1500 * kMs);
  EXPECT_TRUE(s.update(1500 * kMs));
  EXPECT_FALSE(s.any_lost());
  EXPECT_EQ(s.lost_names(), "");
}

TEST(SensorLiveness, BothStoppedAreBothLostOnTheCallersClock) {
  auto s = knee();
  both(s, 0, 500);
  EXPECT_TRUE(s.update(600 * kMs));
  EXPECT_EQ(s.lost_names(), "thigh+shank");
}

TEST(SensorLiveness, SensorThatNeverStartsIsLost) {
  auto s = knee();
  for (int t = 0; t <= 100; t += 10) s.heard(1, t * kMs);
  EXPECT_TRUE(s.update(100 * kMs));
  EXPECT_EQ(s.lost_names(), "thigh");
}

TEST(SensorLiveness, OutOfRangeIndexIsIgnored) {
  auto s = knee();
  s.heard(7, 0);
  EXPECT_FALSE(s.update(1000 * kMs)) << "an unknown index does not start the clock";
}

TEST(SensorLiveness, JitterBelowTheTimeoutIsNotALoss) {
  auto s = knee();
  // Batches of 5 readings every 50 ms (a board at 100 Hz): never lost.
  for (int t = 0; t <= 2000; t += 50) {
    s.heard(0, t * kMs);
    s.heard(1, t * kMs);
    EXPECT_FALSE(s.update((t + 49) * kMs));
    EXPECT_FALSE(s.any_lost()) << t;
  }
}

TEST(SensorLiveness, StatusLabelNamesTheSensorsWithoutBreakingTheCsv) {
  jf::AngleOutput o;
  o.status = jf::AngleStatus::SensorLost;
  o.lost_sensors = "thigh+shank";
  EXPECT_EQ(jf::status_label(o), "sensor_lost:thigh+shank");
  o.lost_sensors = "a,b\"c\n";
  EXPECT_EQ(jf::status_label(o), "sensor_lost:a_b_c_");
  o.status = jf::AngleStatus::Tracking;
  EXPECT_EQ(jf::status_label(o), "tracking");
  EXPECT_STREQ(jf::angle_status_name(5), "sensor_lost");
  EXPECT_STREQ(jf::angle_status_name(6, "none"), "none");
}
