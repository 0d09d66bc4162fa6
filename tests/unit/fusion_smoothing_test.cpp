// The gyro-compensated accelerometer smoothing of AngleFusion (FusionParams::acc_smoothing_s),
// checked with the true parameters so that only the fusion is under test.
#include <gtest/gtest.h>

#include <cmath>

#include "jointflow/fusion.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;

namespace {

struct FusionRun {
  std::vector<double> angle_deg;
  std::vector<double> acc_deg;
};

// Runs AngleFusion over the simulation with the true parameters adopted at sample 499.
FusionRun run_with_truth(const jf::sim::SimResult& s, const jf::FusionParams& fp) {
  jf::AngleFusion f(fp, {});
  FusionRun out;
  bool adopted = false;
  auto take = [&](const jf::AngleOutput& o) {
    out.angle_deg.push_back(o.angle * 180.0 / M_PI);
    out.acc_deg.push_back(o.angle_acc * 180.0 / M_PI);
    if (!adopted && o.index == 499) {
      jf::ParamsUpdate u;
      u.version = 1;
      u.has_params = true;
      u.status = jf::FitStatus::Fitted;
      u.params = s.truth[499];
      u.boundary_sample = 499;
      f.adopt(u);
      adopted = true;
    }
  };
  for (const auto& x : s.samples)
    if (auto o = f.push(x)) take(*o);
  for (const auto& o : f.finish()) take(o);
  return out;
}

// RMS of (a - ref - mean offset) from sample `from` on.
double rmse_offset_removed(const std::vector<double>& a, const std::vector<double>& ref, std::size_t from) {
  double m = 0.0;
  for (std::size_t i = from; i < a.size(); ++i) m += a[i] - ref[i];
  m /= static_cast<double>(a.size() - from);
  double se = 0.0;
  for (std::size_t i = from; i < a.size(); ++i) se += (a[i] - ref[i] - m) * (a[i] - ref[i] - m);
  return std::sqrt(se / static_cast<double>(a.size() - from));
}

jf::sim::SimResult gait(double wobble_deg, double gyr_noise, double acc_noise) {
  jf::sim::SimParams sp;
  sp.duration_s = 60.0;
  sp.seed = 4;
  sp.wobble_deg = wobble_deg;
  sp.gyr_noise = gyr_noise;
  sp.acc_noise = acc_noise;
  auto r = jf::sim::simulate(sp);
  EXPECT_TRUE(r.is_ok()) << r.status().message();
  return std::move(r).value();
}

}  // namespace

// Rigid, noise-free motion: the mean of the span, turned into the centre sample's frame with the
// gyro, must give the joint angle at that centre sample, so smoothing costs no accuracy. A plain
// mean of the unturned vectors would lag and bend the angle during the 300 deg/s knee swing.
TEST(FusionSmoothing, RigidMotionGivesNoLagOrCurvatureError) {
  const auto s = gait(0.0, 0.0, 0.0);
  jf::FusionParams smooth;
  smooth.acc_smoothing_s = 0.5;
  jf::FusionParams single;
  single.acc_smoothing_s = 0.0;
  const double e_smooth = rmse_offset_removed(run_with_truth(s, smooth).angle_deg, s.angle_deg, 800);
  const double e_single = rmse_offset_removed(run_with_truth(s, single).angle_deg, s.angle_deg, 800);
  EXPECT_LT(e_smooth, 0.05) << "single-sample: " << e_single;
  EXPECT_LT(e_single, 0.05);
}

// 1 deg wobble makes single-sample accelerometer angles tens of degrees wrong; the smoothed
// measurement must make the fused angle clearly better with the same (true) parameters.
TEST(FusionSmoothing, ReducesWobbleErrorWithTrueParameters) {
  const auto s = gait(1.0, 0.01, 0.05);
  jf::FusionParams smooth;  // default span
  jf::FusionParams single;
  single.acc_smoothing_s = 0.0;
  const double e_smooth = rmse_offset_removed(run_with_truth(s, smooth).angle_deg, s.angle_deg, 800);
  const double e_single = rmse_offset_removed(run_with_truth(s, single).angle_deg, s.angle_deg, 800);
  // Measured (seed 4, from sample 800): smoothed 1.459 deg, single-sample 1.776 deg (ratio 0.82).
  // Before the filter's warm-up (FusionParams::warm_up_s) the single-sample run also carried its
  // start transient (2.085 deg, ratio 0.70) and the bound was 0.8; from sample 2000 on, past any
  // transient, the ratio is 1.439 / 1.805 = 0.80 either way. Bounds: measured + 0.04 deg / + 0.04.
  EXPECT_LT(e_smooth, 1.50);
  EXPECT_LT(e_smooth, 0.86 * e_single) << "smoothed " << e_smooth << " deg, single-sample " << e_single << " deg";
  // The angle_acc output stays the single-sample accelerometer angle (documented): identical in both.
  const auto a = run_with_truth(s, smooth).acc_deg, b = run_with_truth(s, single).acc_deg;
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 800; i < a.size(); ++i) worst = std::max(worst, std::abs(std::remainder(a[i] - b[i], 360.0)));
  EXPECT_LT(worst, 1e-9);
}

TEST(FusionSmoothing, ValidatesItsSpan) {
  jf::FusionParams p;
  EXPECT_TRUE(jf::validate(p).is_ok());
  p.acc_smoothing_s = -0.1;
  EXPECT_FALSE(jf::validate(p).is_ok());
  p.acc_smoothing_s = 6.0;
  EXPECT_FALSE(jf::validate(p).is_ok());
  EXPECT_NE(jf::validate(p).message().find("acc_smoothing_s"), std::string::npos);
}
