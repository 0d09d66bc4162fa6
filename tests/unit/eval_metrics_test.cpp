// Offset-removed RMSE, sign choice, Pearson r, max error and absolute RMSE on synthetic series
// whose answers are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "jointflow/eval/metrics.hpp"
#include "jointflow/eval/report.hpp"

using namespace jointflow::eval;

namespace {
constexpr double kPi = 3.14159265358979323846;

// ref = 30 sin(2 pi 0.5 t) deg at 100 Hz for `seconds`.
AlignedPair sine_pair(double seconds, double offset, int sign, double noise_sd, unsigned seed = 1) {
  AlignedPair p;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_sd);
  for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
    const double t = k / 100.0;
    const double r = 30.0 * std::sin(2 * kPi * 0.5 * t);
    p.t.push_back(t);
    p.ref.push_back(r);
    p.est.push_back(sign * r + offset + (noise_sd > 0 ? n(rng) : 0.0));
  }
  return p;
}
}  // namespace

TEST(EvalMetrics, KnownOffsetIsRemovedExactly) {
  const AlignedPair p = sine_pair(10, 12.5, +1, 0.0);
  const OffsetFit f = fit_offset(p);
  EXPECT_EQ(f.sign, 1);
  EXPECT_NEAR(f.offset_deg, 12.5, 1e-12);
  EXPECT_NEAR(f.rmse_deg, 0.0, 1e-9);
  EXPECT_NEAR(absolute_rmse(p), 12.5, 1e-9);  // no offset removed: the whole offset is error
}

TEST(EvalMetrics, HandComputedFourSamples) {
  // est - ref = {1, 3, 1, 3}: offset 2, residuals +-1, RMSE 1; |est - ref| RMS = sqrt(5).
  AlignedPair p{{0, 1, 2, 3}, {1, 3, 3, 5}, {0, 0, 2, 2}};
  const OffsetFit f = fit_offset(p);
  EXPECT_DOUBLE_EQ(f.offset_deg, 2.0);
  EXPECT_DOUBLE_EQ(f.rmse_deg, 1.0);
  EXPECT_DOUBLE_EQ(absolute_rmse(p), std::sqrt(5.0));
  const auto e = errors(p, f);
  EXPECT_DOUBLE_EQ(e[0], -1.0);
  EXPECT_DOUBLE_EQ(e[1], 1.0);
  const MaxError m = max_abs_error(p.t, e);
  EXPECT_DOUBLE_EQ(m.abs_deg, 1.0);
  EXPECT_DOUBLE_EQ(m.t_s, 0.0);  // first of the ties
  // Pearson of {1,3,3,5} and {0,0,2,2}: cov 4/4... r = 4 / sqrt(8 * 4) = 1/sqrt(2).
  EXPECT_NEAR(pearson_r(p.est, p.ref), 1.0 / std::sqrt(2.0), 1e-15);
}

TEST(EvalMetrics, OppositeSignIsFoundOnlyWhenAllowed) {
  const AlignedPair p = sine_pair(10, -40.0, -1, 0.0);
  const OffsetFit no_flip = fit_offset_best_sign(p, false);
  EXPECT_EQ(no_flip.sign, 1);
  EXPECT_NEAR(no_flip.rmse_deg, 2.0 * 30.0 / std::sqrt(2.0), 1e-6);  // RMS of 2 * 30 sin
  const OffsetFit flip = fit_offset_best_sign(p, true);
  EXPECT_EQ(flip.sign, -1);
  EXPECT_NEAR(flip.offset_deg, -40.0, 1e-9);
  EXPECT_NEAR(flip.rmse_deg, 0.0, 1e-9);
}

TEST(EvalMetrics, SameSignIsKeptWhenFlipIsAllowedButWorse) {
  const AlignedPair p = sine_pair(10, 3.0, +1, 0.5);
  EXPECT_EQ(fit_offset_best_sign(p, true).sign, 1);
}

TEST(EvalMetrics, GaussianNoiseGivesItsStandardDeviation) {
  const AlignedPair p = sine_pair(100, 5.0, +1, 1.0, 7);  // 10000 samples, sd 1 deg
  const OffsetFit f = fit_offset(p);
  EXPECT_NEAR(f.offset_deg, 5.0, 0.05);
  EXPECT_NEAR(f.rmse_deg, 1.0, 0.03);
  // r = sd_ref / sqrt(sd_ref^2 + sd_noise^2) with sd_ref = 30/sqrt(2).
  const double sr = 30.0 / std::sqrt(2.0);
  EXPECT_NEAR(pearson_r(p.est, p.ref), sr / std::sqrt(sr * sr + 1.0), 1e-3);
}

TEST(EvalMetrics, PearsonEdgeCases) {
  EXPECT_TRUE(std::isnan(pearson_r({1.0}, {2.0})));
  EXPECT_TRUE(std::isnan(pearson_r({1.0, 1.0, 1.0}, {1.0, 2.0, 3.0})));  // constant series
  EXPECT_NEAR(pearson_r({1, 2, 3}, {-2, -4, -6}), -1.0, 1e-15);
}

TEST(EvalMetrics, EmptyInputGivesNaN) {
  AlignedPair p;
  EXPECT_TRUE(std::isnan(fit_offset(p).rmse_deg));
  EXPECT_TRUE(std::isnan(rms({})));
  EXPECT_TRUE(std::isnan(max_abs_error({}, {}).abs_deg));
}

TEST(EvalReport, ExcludesTheInitialSpanAndReportsEverything) {
  // First 8 s of the estimate are garbage (+100 deg); after that est = -ref + 20 exactly,
  // with one 3 deg spike at t = 15 s.
  Series est, ref;
  for (int k = 0; k < 2000; ++k) {  // 20 s at 100 Hz
    const double t = k / 100.0;
    const double r = 30.0 * std::sin(2 * kPi * 0.5 * t);
    ref.t.push_back(t);
    ref.v.push_back(r);
    est.t.push_back(t);
    double e = -r + 20.0;
    if (t < 8.0) e += 100.0;
    if (k == 1500) e += 3.0;
    est.v.push_back(e);
  }
  EvalOptions opt;
  opt.exclude_first_s = 8.0;
  opt.allow_sign_flip = true;
  auto rep = evaluate(est, ref, opt);
  ASSERT_TRUE(rep.is_ok()) << rep.status().message();
  EXPECT_EQ(rep->n_used, 1200u);
  EXPECT_DOUBLE_EQ(rep->t_first_s, 8.0);
  EXPECT_EQ(rep->fit.sign, -1);
  // The spike shifts the mean by 3/1200 and leaves residuals: (3 - 3/1200) once, -3/1200 elsewhere.
  const double d = 3.0 / 1200.0;
  EXPECT_NEAR(rep->fit.offset_deg, 20.0 + d, 1e-9);
  const double rmse = std::sqrt(((3.0 - d) * (3.0 - d) + 1199.0 * d * d) / 1200.0);
  EXPECT_NEAR(rep->fit.rmse_deg, rmse, 1e-9);
  EXPECT_NEAR(rep->max_error.abs_deg, 3.0 - d, 1e-9);
  EXPECT_NEAR(rep->max_error.t_s, 15.0, 1e-9);
  EXPECT_GT(rep->pearson_r, 0.9999);  // of est and -ref
  EXPECT_NEAR(rep->abs_rmse_deg, std::sqrt((1199.0 * 400.0 + 23.0 * 23.0) / 1200.0), 1e-9);
}

TEST(EvalReport, FailsWhenNothingIsLeftToCompare) {
  Series est{{0, 1, 2}, {1, 2, 3}};
  Series ref{{10, 11}, {0, 0}};
  EXPECT_FALSE(evaluate(est, ref, {}).is_ok());
}
