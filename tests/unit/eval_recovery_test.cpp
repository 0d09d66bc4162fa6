// Moving RMS and recovery time on constructed error series with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "jointflow/eval/recovery.hpp"

using namespace jointflow::eval;

TEST(EvalRecovery, MovingRmsUsesATrailingTimeWindow) {
  // 10 Hz, 1 s window = 10 samples (t in (t_k - 1, t_k]).
  std::vector<double> t, e;
  for (int k = 0; k < 30; ++k) {
    t.push_back(k * 0.1);
    e.push_back(k < 10 ? 0.0 : 2.0);  // step at t = 1.0 s
  }
  const auto m = moving_rms(t, e, 1.0);
  EXPECT_DOUBLE_EQ(m[0], 0.0);
  EXPECT_DOUBLE_EQ(m[9], 0.0);
  // t = 1.0: samples 0.1..1.0 (10 of them), one of which is 2 -> sqrt(4/10).
  EXPECT_NEAR(m[10], std::sqrt(0.4), 1e-12);
  EXPECT_NEAR(m[14], std::sqrt(5 * 4.0 / 10), 1e-12);
  EXPECT_NEAR(m[19], 2.0, 1e-12);
  EXPECT_NEAR(m[29], 2.0, 1e-12);
}

TEST(EvalRecovery, MovingRmsStartsWithShortHistory) {
  std::vector<double> t{0.0, 0.1, 0.2}, e{3.0, 4.0, 0.0};
  const auto m = moving_rms(t, e, 1.0);
  EXPECT_DOUBLE_EQ(m[0], 3.0);
  EXPECT_NEAR(m[1], std::sqrt(12.5), 1e-12);
  EXPECT_NEAR(m[2], std::sqrt(25.0 / 3.0), 1e-12);
}

namespace {
// 100 Hz error series: 0.5 deg baseline; after the slip at t = 10 s the error is 20 deg and then
// decays linearly to the baseline over 10..14 s; a second event at 30 s never recovers.
struct Constructed {
  std::vector<double> t, e;
};
Constructed constructed() {
  Constructed c;
  for (int k = 0; k < 4000; ++k) {
    const double t = k / 100.0;
    double e = 0.5;
    if (t > 10.0 && t < 14.0) e = 20.0 - (t - 10.0) * (19.5 / 4.0);
    if (t > 30.0) e = 8.0;
    c.t.push_back(t);
    c.e.push_back(e);
  }
  return c;
}
}  // namespace

TEST(EvalRecovery, RecoveryTimeOnAConstructedSeries) {
  const Constructed c = constructed();
  const auto m = moving_rms(c.t, c.e, 1.0);
  const auto rec = recovery_times(c.t, m, {30.0, 10.0}, 5.0);  // unsorted on purpose
  ASSERT_EQ(rec.size(), 2u);
  // Event 10 s: the recovery is the first sample after which the trailing 1 s RMS stays < 5.
  // Find it by brute force, independently of the implementation's backward scan.
  double expect_t = NAN;
  for (std::size_t k = 0; k < c.t.size(); ++k) {
    if (c.t[k] <= 10.0 || c.t[k] >= 30.0) continue;
    bool ok = true;
    for (std::size_t j = k; j < c.t.size() && c.t[j] < 30.0; ++j) {
      // RMS over (t_j - 1, t_j], recomputed directly.
      double ss = 0;
      int n = 0;
      for (std::size_t i = 0; i <= j; ++i)
        if (c.t[i] > c.t[j] - 1.0) {
          ss += c.e[i] * c.e[i];
          ++n;
        }
      if (!(std::sqrt(ss / n) < 5.0)) {
        ok = false;
        break;
      }
    }
    if (ok) {
      expect_t = c.t[k];
      break;
    }
  }
  EXPECT_DOUBLE_EQ(rec[0].event_t_s, 10.0);
  EXPECT_TRUE(rec[0].recovered);
  EXPECT_NEAR(rec[0].recovered_t_s, expect_t, 1e-12);
  EXPECT_NEAR(rec[0].recovery_s, expect_t - 10.0, 1e-12);
  // Sanity on the value itself: the instantaneous error falls below 5 deg at t = 10 + 4*15/19.5
  // = 13.08 s, and the trailing window lags that; recovery is between 13 and 14.5 s.
  EXPECT_GT(rec[0].recovery_s, 3.0);
  EXPECT_LT(rec[0].recovery_s, 4.5);
  // Peak of the trailing RMS is at t = 11 s: RMS of 20 - 4.875 s over s in (0, 1] = sqrt(310.42)
  // = 17.62 deg continuous; the 100 Hz samples give slightly less.
  EXPECT_NEAR(rec[0].peak_rms_deg, 17.6, 0.1);
  EXPECT_DOUBLE_EQ(rec[0].span_end_t_s, 30.0);
  // Event 30 s: error stays at 8 deg > 5 deg, never recovers.
  EXPECT_DOUBLE_EQ(rec[1].event_t_s, 30.0);
  EXPECT_FALSE(rec[1].recovered);
  EXPECT_TRUE(std::isnan(rec[1].recovery_s));
}

TEST(EvalRecovery, DipBelowThresholdThatDoesNotLastIsNotARecovery) {
  // 10 Hz; bad (10) until 2 s, good (0) for 2..2.5 s, bad again until 4 s, good after.
  std::vector<double> t, m;
  for (int k = 0; k < 80; ++k) {
    const double tk = k * 0.1;
    t.push_back(tk);
    const bool good = (tk >= 2.0 - 1e-9 && tk < 2.5 - 1e-9) || tk >= 4.0 - 1e-9;
    m.push_back(good ? 0.0 : 10.0);  // pass as the moving RMS directly
  }
  const auto rec = recovery_times(t, m, {1.0}, 5.0);
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_TRUE(rec[0].recovered);
  EXPECT_NEAR(rec[0].recovered_t_s, 4.0, 1e-9);
  EXPECT_NEAR(rec[0].recovery_s, 3.0, 1e-9);
}

TEST(EvalRecovery, AlreadyGoodMeansRecoveredAtTheFirstSampleAfterTheEvent) {
  std::vector<double> t{0, 1, 2, 3}, m{0, 0, 0, 0};
  const auto rec = recovery_times(t, m, {1.5}, 1.0);
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_TRUE(rec[0].recovered);
  EXPECT_DOUBLE_EQ(rec[0].recovered_t_s, 2.0);
  EXPECT_DOUBLE_EQ(rec[0].recovery_s, 0.5);
}

TEST(EvalRecovery, EventAfterTheLastSampleIsNotRecovered) {
  std::vector<double> t{0, 1}, m{0, 0};
  const auto rec = recovery_times(t, m, {5.0}, 1.0);
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_FALSE(rec[0].recovered);
}

TEST(EvalRecovery, NaNInTheMovingRmsCountsAsNotRecovered) {
  std::vector<double> t{0, 1, 2, 3, 4}, m{0, 0, NAN, 0, 0};
  const auto rec = recovery_times(t, m, {0.5}, 1.0);
  EXPECT_DOUBLE_EQ(rec[0].recovered_t_s, 3.0);
}
