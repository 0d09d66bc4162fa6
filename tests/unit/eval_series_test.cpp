// Alignment of an estimate onto a reference's time base: interpolation, NaN handling, exclusion.
#include <gtest/gtest.h>

#include <cmath>

#include "jointflow/eval/series.hpp"

using namespace jointflow::eval;

namespace {
const double kNan = std::numeric_limits<double>::quiet_NaN();
}

TEST(EvalSeries, InterpolatesLinearlyBetweenReferenceSamples) {
  Series ref{{0.0, 1.0, 2.0}, {0.0, 10.0, 30.0}};
  EXPECT_DOUBLE_EQ(interpolate_at(ref, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(interpolate_at(ref, 1.25), 15.0);
  EXPECT_DOUBLE_EQ(interpolate_at(ref, 1.0), 10.0);  // exact hit
  EXPECT_DOUBLE_EQ(interpolate_at(ref, 0.0), 0.0);   // first sample
  EXPECT_DOUBLE_EQ(interpolate_at(ref, 2.0), 30.0);  // last sample
  EXPECT_TRUE(std::isnan(interpolate_at(ref, -0.1)));  // outside the span
  EXPECT_TRUE(std::isnan(interpolate_at(ref, 2.1)));
}

TEST(EvalSeries, NeverBridgesANaNHoleOrALargeGap) {
  Series ref{{0.0, 1.0, 2.0, 3.0, 10.0}, {0.0, kNan, 2.0, 3.0, 10.0}};
  EXPECT_TRUE(std::isnan(interpolate_at(ref, 0.5)));
  EXPECT_TRUE(std::isnan(interpolate_at(ref, 1.5)));
  EXPECT_DOUBLE_EQ(interpolate_at(ref, 2.5), 2.5);
  AlignOptions opt;
  opt.max_ref_gap_s = 2.0;
  EXPECT_TRUE(std::isnan(interpolate_at(ref, 5.0, opt)));  // 3 -> 10 s is a 7 s gap
  EXPECT_DOUBLE_EQ(interpolate_at(ref, 5.0), 5.0);         // default: no gap limit
}

TEST(EvalSeries, AlignSkipsNaNEstimatesAndTimesOutsideTheReference) {
  Series est{{-1.0, 0.0, 0.5, 1.0, 1.5, 3.0}, {7.0, 1.0, kNan, 3.0, 4.0, 9.0}};
  Series ref{{0.0, 2.0}, {0.0, 20.0}};
  const AlignedPair p = align_by_time(est, ref);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p.t[0], 0.0);
  EXPECT_DOUBLE_EQ(p.t[1], 1.0);
  EXPECT_DOUBLE_EQ(p.t[2], 1.5);
  EXPECT_DOUBLE_EQ(p.est[1], 3.0);
  EXPECT_DOUBLE_EQ(p.ref[1], 10.0);
  EXPECT_DOUBLE_EQ(p.ref[2], 15.0);
}

TEST(EvalSeries, AlignsDifferentRatesExactlyForALinearReference) {
  // Reference at 30 Hz, estimate at 100 Hz: a linear reference interpolates exactly.
  Series ref, est;
  for (int k = 0; k <= 300; ++k) {
    ref.t.push_back(k / 30.0);
    ref.v.push_back(2.0 * k / 30.0 + 1.0);
  }
  for (int k = 0; k <= 1000; ++k) {
    est.t.push_back(k / 100.0);
    est.v.push_back(0.0);
  }
  const AlignedPair p = align_by_time(est, ref);
  ASSERT_EQ(p.size(), 1001u);
  for (std::size_t k = 0; k < p.size(); ++k) EXPECT_NEAR(p.ref[k], 2.0 * p.t[k] + 1.0, 1e-12);
}

TEST(EvalSeries, DropBeforeKeepsTheLaterSamples) {
  AlignedPair p{{0.0, 4.0, 8.0, 12.0}, {1, 2, 3, 4}, {5, 6, 7, 8}};
  const AlignedPair q = drop_before(p, 8.0);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_DOUBLE_EQ(q.t[0], 8.0);
  EXPECT_DOUBLE_EQ(q.est[1], 4.0);
  EXPECT_DOUBLE_EQ(q.ref[1], 8.0);
}
