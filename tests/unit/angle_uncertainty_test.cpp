// The angle's 1-sigma (AngleOutput::sigma, angle_uncertainty.hpp) against the simulator's truth:
// the share of samples with |error| <= sigma and <= 2 sigma, on rigid and on wobbly gait.
// Seeds 9-12 and 13-16 were not used while the uncertainty's constants were chosen (seeds 1-4
// were). Measured (docs/ACCURACY.md), seeds 9-12: rigid 67.7 % / 94.4 %, 1 deg wobble 71.1 % /
// 96.4 %; seeds 13-16: rigid 70.1 % / 95.2 %, 1 deg wobble 71.4 % / 96.3 %. The bounds are 4
// points either side of the 1-sigma figure and 1 point below the 2-sigma one. Before the refits
// under wobble (FitterParams::refit_smoothing_s) and about_axis_fraction 0.35 (was 0.2): rigid
// 66.3 / 93.6 % and 69.2 / 94.6 %, 1 deg wobble 73.4 / 96.1 % and 77.6 / 97.5 % (over the band's
// 76 %). With the new refits and the former 0.2 the wobble fell to 64.7 / 93.2 % on seeds 9-12.
// Without the young Allan variance's floor (UncertaintyParams::gyro_noise_density = 0) rigid
// gait gave 64.4 / 91.9 % and 68.7 / 93.8 % (then); without the turn term (3 in
// angle_uncertainty.hpp) rigid gait gave 90.0 % and 90.9 % within 2 sigma before the filter's
// warm-up.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "jointflow/angle_uncertainty.hpp"

#include "jointflow/pipeline.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;

namespace {
struct Coverage {
  double within_1 = 0.0, within_2 = 0.0;  // %, of the samples from 8 s on
  bool all_finite = true;                 // every sigma with an angle is finite and > 0
};

// Error = angle - truth - one offset (the constant of an uncalibrated zero, which sigma does not
// cover), from 8 s on, pooled over the seeds.
Coverage coverage(double wobble_deg, const std::vector<std::uint64_t>& seeds) {
  Coverage c;
  std::size_t n = 0, n1 = 0, n2 = 0;
  for (std::uint64_t seed : seeds) {
    jf::sim::SimParams sp;
    sp.seed = seed;
    sp.gyr_noise = 0.01;  // rad/s
    sp.acc_noise = 0.05;  // m/s^2
    sp.wobble_deg = wobble_deg;
    auto r = jf::sim::simulate(sp);
    EXPECT_TRUE(r.is_ok());
    const jf::sim::SimResult s = std::move(r).value();
    const jf::PipelineRun run = jf::run_pipeline(jf::PipelineParams{}, s.samples);
    double mean = 0.0;
    std::size_t m = 0;
    for (std::size_t i = 0; i < run.angles.size(); ++i) {
      const jf::AngleOutput& a = run.angles[i];
      if (std::isfinite(a.angle) && !(std::isfinite(a.sigma) && a.sigma > 0.0)) c.all_finite = false;
      if (a.t < 8.0 || !std::isfinite(a.angle)) continue;
      mean += a.angle * 180.0 / M_PI - s.angle_deg[i];
      ++m;
    }
    mean /= static_cast<double>(m);
    for (std::size_t i = 0; i < run.angles.size(); ++i) {
      const jf::AngleOutput& a = run.angles[i];
      if (a.t < 8.0 || !std::isfinite(a.angle)) continue;
      const double err = std::abs(a.angle * 180.0 / M_PI - s.angle_deg[i] - mean);
      const double sigma = a.sigma * 180.0 / M_PI;
      n1 += err <= sigma;
      n2 += err <= 2.0 * sigma;
      ++n;
    }
  }
  c.within_1 = 100.0 * static_cast<double>(n1) / static_cast<double>(n);
  c.within_2 = 100.0 * static_cast<double>(n2) / static_cast<double>(n);
  return c;
}
}  // namespace

// One row per (gait, seeds) case: the share of samples within 1 sigma in [min, max] and within
// 2 sigma at least min (%). The bounds as stated at the top of this file.
struct CoverageCase {
  const char* name;  // the test's name suffix
  double wobble_deg;
  std::vector<std::uint64_t> seeds;
  double within_1_min, within_1_max, within_2_min;
};

// gtest prints the parameter into the ctest name: the case's name, not its bytes.
void PrintTo(const CoverageCase& c, std::ostream* os) { *os << c.name; }

class AngleUncertaintyCoverage : public ::testing::TestWithParam<CoverageCase> {};

TEST_P(AngleUncertaintyCoverage, OneAndTwoSigmaCoverTheTruth) {
  const CoverageCase& k = GetParam();
  const Coverage c = coverage(k.wobble_deg, k.seeds);
  RecordProperty("within_1_pct", std::to_string(c.within_1));
  RecordProperty("within_2_pct", std::to_string(c.within_2));
  EXPECT_TRUE(c.all_finite);
  EXPECT_GE(c.within_1, k.within_1_min);
  EXPECT_LE(c.within_1, k.within_1_max);
  EXPECT_GE(c.within_2, k.within_2_min);
}

INSTANTIATE_TEST_SUITE_P(
    UntunedSeeds, AngleUncertaintyCoverage,
    ::testing::Values(CoverageCase{"RigidGaitSeeds9to12", 0.0, {9, 10, 11, 12}, 63.7, 71.7, 93.4},
                      CoverageCase{"RigidGaitSeeds13to16", 0.0, {13, 14, 15, 16}, 66.1, 74.1, 94.2},
                      CoverageCase{"WobblyGaitSeeds9to12", 1.0, {9, 10, 11, 12}, 67.1, 75.1, 95.4},
                      CoverageCase{"WobblyGaitSeeds13to16", 1.0, {13, 14, 15, 16}, 67.4, 75.4, 95.3}),
    [](const ::testing::TestParamInfo<CoverageCase>& i) { return std::string(i.param.name); });

// Sigma follows the data: wobble makes the angle ~20x worse, and sigma must say so.
TEST(AngleUncertainty, SigmaGrowsWithWobble) {
  jf::sim::SimParams sp;
  sp.seed = 9;
  sp.duration_s = 40;
  sp.gyr_noise = 0.01;
  sp.acc_noise = 0.05;
  const auto rigid = jf::run_pipeline({}, jf::sim::simulate(sp).value().samples);
  sp.wobble_deg = 1.0;
  const auto wobbly = jf::run_pipeline({}, jf::sim::simulate(sp).value().samples);
  auto mean_sigma_deg = [](const jf::PipelineRun& r) {
    double sum = 0.0;
    int n = 0;
    for (const auto& a : r.angles)
      if (a.t >= 8.0 && std::isfinite(a.sigma)) sum += a.sigma * 180.0 / M_PI, ++n;
    return sum / n;
  };
  EXPECT_LT(mean_sigma_deg(rigid), 0.2);
  EXPECT_GT(mean_sigma_deg(wobbly), 1.0);
}

// Term 3 on its own: a rotation both segments share off the hinge axis (a turn) raises sigma by
// axis_error_rad x the angle turned, and each filter correction of gain k removes k of it.
TEST(AngleUncertainty, TurnOffTheAxisRaisesSigmaUntilTheFilterCorrectsIt) {
  jf::UncertaintyParams p;
  p.about_axis_fraction = 0.0;  // the across-axis term sees nothing here anyway (shared rotation)
  p.axis_error_rad = 0.002;     // rad, not the default: the test is of the mechanism
  jf::AngleUncertainty u(p);
  EXPECT_EQ(u.sigma(), 0.0);
  const Eigen::Vector2d w(0.0, 1.0);  // rad/s, in both joint planes (plane angle 0)
  for (int i = 0; i < 100; ++i) u.across_axis(w, w, 0.0, 0.01);  // 1 rad turned in 1 s
  EXPECT_NEAR(u.turn_variance(), p.axis_error_rad * p.axis_error_rad, 1e-15);
  EXPECT_NEAR(u.sigma(), p.axis_error_rad, 1e-9);
  // Rotation about the axis is the joint's own motion: it is not in the joint plane at all, and
  // rotation across the axis that the segments do not share is term 2's, not this one's.
  jf::AngleUncertainty v(p);
  for (int i = 0; i < 100; ++i) v.across_axis(w, -w, 0.0, 0.01);
  EXPECT_EQ(v.turn_variance(), 0.0);
  for (int i = 0; i < 100; ++i) u.correct(0.01, 0.0, 0.01);  // 100 corrections of gain 0.01
  EXPECT_NEAR(std::sqrt(u.turn_variance()), p.axis_error_rad * std::pow(0.99, 100), 1e-12);
}

// Term 1's floor on its own: with no spread in the measurement (the Allan variance of the data is
// 0) R_eff is the gyro angle's random walk at the block, q n^2 / 3 with q = 2 N^2 dt and n =
// block_s / dt, fading by exp(-pairs / tau_blocks); a measurement that spreads more than that is
// taken as it is; density 0 turns the floor off.
TEST(AngleUncertainty, YoungAllanVarianceIsHeldAtTheGyroRandomWalk) {
  jf::UncertaintyParams p;
  p.gyro_noise_density = 2e-3;  // rad/s/sqrt(Hz), not the default: the test is of the mechanism
  const double dt = 1.0 / 128.0, n = p.block_s / dt;  // s; exact in binary: blocks of 384 steps
  const double floor = 2.0 * p.gyro_noise_density * p.gyro_noise_density * dt * n * n / 3.0;
  jf::AngleUncertainty u(p);
  u.correct(0.01, 0.0, dt);
  EXPECT_NEAR(u.measurement_variance(), floor, 1e-12 * floor);
  const int per_block = static_cast<int>(n);
  for (int i = 1; i < 21 * per_block; ++i) u.correct(0.01, 0.0, dt);  // 21 blocks, 20 pairs
  EXPECT_NEAR(u.measurement_variance(), floor * std::exp(-20.0 / p.tau_blocks), 1e-9 * floor);
  // Block means alternating by 2c: R_eff of the data = n (2c)^2 / 2, 100 x the floor.
  jf::AngleUncertainty v(p);
  const double c = std::sqrt(100.0 * floor / (2.0 * n));
  for (int b = 0; b < 12; ++b)
    for (int i = 0; i < per_block; ++i) v.correct(0.01, b % 2 ? c : -c, dt);
  EXPECT_NEAR(v.measurement_variance(), 0.5 * n * 4.0 * c * c, 1e-9 * floor);
  p.gyro_noise_density = 0.0;
  jf::AngleUncertainty w(p);
  for (int i = 0; i < 5 * per_block; ++i) w.correct(0.01, 0.0, dt);
  EXPECT_EQ(w.measurement_variance(), 0.0);
}
