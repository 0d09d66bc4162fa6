// Zero calibration (README decision 13, issue 13 items 1-3 and 6): the standing N-pose, the
// precedence of zero sources, run-time re-zero commands and the warm start, on simulated data
// with known ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "jointflow/pipeline.hpp"
#include "jointflow/sim/simulate.hpp"
#include "jointflow/warm_start.hpp"
#include "jointflow/zero_calibration.hpp"

namespace jf = jointflow;

// Bounds near the measured values (measured: see each test's printout and docs/ACCURACY.md).
// Standing calibration, seeds 11-13, absolute error over 8..40 s: RMSE 0.216 / 0.143 / 0.132 deg,
// mean -0.112 / 0.090 / 0.059 deg, max 0.80 deg (bounds: +16 % and +25 %). Without taking the
// zero again from the kept span at each refit it was 0.50-0.71 deg RMSE, mean 0.49-0.66 deg.
constexpr double ZERO_STANDING_RMS_BOUND = 0.25;
constexpr double ZERO_STANDING_MEAN_BOUND = 0.14;
// Warm start, seed 21: offset-free RMSE 0.103 deg over 0.25..5 s; a wrong seed (seed 22's
// mounting) replaced at t = 0.99 s, then 0.169 deg over 10..30 s. (Before the slip path turned the
// plane basis with the sensor and refitted after 0.75 s, docs/ACCURACY.md: replaced at 1.99 s,
// then 0.095 deg: the earlier, shorter slip refit leaves a larger error in the zero.)
constexpr double WARM_SAME_RMS_BOUND = 0.12;
constexpr double WARM_WRONG_REPLACED_BY_S = 1.3;
constexpr double WARM_WRONG_AFTER_RMS_BOUND = 0.19;

namespace {
jf::sim::SimResult simulate_or_die(const jf::sim::SimParams& p) {
  auto r = jf::sim::simulate(p);
  EXPECT_TRUE(r.is_ok()) << r.status().message();
  return std::move(r).value();
}
jf::sim::SimParams standing_gait(std::uint64_t seed, double standing_s) {
  jf::sim::SimParams sp;
  sp.seed = seed;
  sp.duration_s = 40.0;
  sp.standing_s = standing_s;
  sp.gyr_noise = 0.01;  // rad/s
  sp.acc_noise = 0.05;  // m/s^2
  return sp;
}
// Absolute (no offset removed) RMS and max error, deg, over [t_from, t_to).
struct AbsError {
  double rms = 0.0, max = 0.0, mean = 0.0;
};
AbsError abs_error(const jf::PipelineRun& run, const jf::sim::SimResult& s, double t_from, double t_to) {
  AbsError e;
  double se = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < run.angles.size(); ++i) {
    const double t = s.samples[i].t;
    if (t < t_from || t >= t_to) continue;
    const double d = run.angles[i].angle * 180.0 / M_PI - s.angle_deg[i];
    se += d * d;
    e.mean += d;
    e.max = std::max(e.max, std::abs(d));
    ++n;
  }
  EXPECT_GT(n, 0);
  e.rms = std::sqrt(se / n);
  e.mean /= n;
  return e;
}
jf::DerivedSample still_sample(std::uint64_t k, double rate, double gyro) {
  jf::DerivedSample d;
  d.index = k;
  d.pair.t = static_cast<double>(k) / rate;
  d.pair.gyr_t = jf::Vec3(gyro, 0, 0);
  d.pair.gyr_s = jf::Vec3(0, gyro, 0);
  d.pair.acc_t = jf::Vec3(0, 0, 9.81);
  d.pair.acc_s = jf::Vec3(0, 9.81, 0);
  return d;
}
}  // namespace

TEST(StillSpan, FindsTheFirstSpanLongEnoughAndRestartsOnMotion) {
  jf::StandingZero p;
  p.enabled = true;
  p.min_still_s = 1.0;
  jf::StillSpanDetector det(p);
  int found_at = -1;
  for (std::uint64_t k = 0; k < 400; ++k) {
    // Still for 0.8 s, one moving sample, then still again.
    const double g = k == 80 ? 0.5 : 0.02;
    if (det.push(still_sample(k, 100.0, g))) found_at = static_cast<int>(k);
  }
  EXPECT_EQ(found_at, 181);  // 81 .. 181: 1.0 s from the first still sample after the motion
  ASSERT_TRUE(det.found());
  EXPECT_EQ(det.samples().size(), 101u);
  EXPECT_EQ(det.samples().front().index, 81u);
}

TEST(StillSpan, RejectsAccelerationAwayFromGravityAndBadConfig) {
  jf::StandingZero p;
  p.enabled = true;
  jf::DerivedSample d = still_sample(0, 100.0, 0.0);
  EXPECT_TRUE(jf::StillSpanDetector::is_still(d, p));
  d.pair.acc_t = jf::Vec3(0, 0, 12.0);  // accelerating: not a pose
  EXPECT_FALSE(jf::StillSpanDetector::is_still(d, p));
  d.pair.acc_t = jf::Vec3(0, 0, std::nan(""));
  EXPECT_FALSE(jf::StillSpanDetector::is_still(d, p));
  p.min_still_s = 0.0;
  EXPECT_FALSE(jf::validate(p));
  p.min_still_s = 61.0;
  EXPECT_FALSE(jf::validate(p));
  p.min_still_s = 1.0;
  p.angle_deg = std::nan("");
  EXPECT_FALSE(jf::validate(p));
}

// Item 1: standing 4 s at the start, then walking; the standing pose is given as the simulator's
// standing knee angle. Measured absolute RMSE over 8..40 s: see the bounds' comments.
TEST(StandingZero, GivesAbsoluteAngleOnUntunedSeeds) {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const jf::sim::SimParams sp = standing_gait(seed, 4.0);
    const auto s = simulate_or_die(sp);
    jf::PipelineParams pp;
    pp.zero.standing.enabled = true;
    pp.zero.standing.angle_deg = sp.knee_standing_deg;
    const auto run = jf::run_pipeline(pp, s.samples);
    const AbsError e = abs_error(run, s, 8.0, 40.0);
    std::printf("seed %llu: absolute RMSE %.3f deg, mean %.3f, max %.3f\n",
                static_cast<unsigned long long>(seed), e.rms, e.mean, e.max);
    EXPECT_LT(e.rms, ZERO_STANDING_RMS_BOUND) << "seed " << seed;
    EXPECT_LT(std::abs(e.mean), ZERO_STANDING_MEAN_BOUND) << "seed " << seed;
    std::size_t first_angle = run.angles.size();
    for (std::size_t i = 0; i < run.angles.size(); ++i)
      if (std::isfinite(run.angles[i].angle)) {
        first_angle = i;
        break;
      }
    ASSERT_LT(first_angle, run.angles.size());
    // The stand was before the first fit and still counts: every angle carries the zero.
    for (std::size_t i = first_angle; i < run.angles.size(); ++i)
      ASSERT_EQ(run.angles[i].zero_source, jf::ZeroSource::Standing) << "sample " << i;
    for (std::size_t i = 0; i < first_angle; ++i) ASSERT_EQ(run.angles[i].zero_source, jf::ZeroSource::Uncalibrated);
  }
}

// The stand is long gone from the fusion's history when the first fit arrives (history 256
// samples = 2.6 s; first fit at >= 5 s): the kept span still sets the same zero.
TEST(StandingZero, StandOutsideTheHistoryStillCounts) {
  const jf::sim::SimParams sp = standing_gait(11, 2.0);
  const auto s = simulate_or_die(sp);
  jf::PipelineParams pp;
  pp.zero.standing.enabled = true;
  pp.zero.standing.angle_deg = sp.knee_standing_deg;
  pp.fusion.history = 256;
  const auto run = jf::run_pipeline(pp, s.samples);
  const AbsError e = abs_error(run, s, 10.0, 40.0);
  EXPECT_LT(e.rms, ZERO_STANDING_RMS_BOUND);
  EXPECT_EQ(run.angles.back().zero_source, jf::ZeroSource::Standing);
}

// Without a still span the angle stays uncalibrated (and is bit-identical to no option at all).
TEST(StandingZero, NoStillSpanLeavesTheOutputUntouched) {
  jf::sim::SimParams sp = standing_gait(12, 0.0);
  sp.duration_s = 20.0;
  const auto s = simulate_or_die(sp);
  jf::PipelineParams plain;
  jf::PipelineParams pp;
  pp.zero.standing.enabled = true;
  const auto a = jf::run_pipeline(plain, s.samples);
  const auto b = jf::run_pipeline(pp, s.samples);
  ASSERT_EQ(a.angles.size(), b.angles.size());
  for (std::size_t i = 0; i < a.angles.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a.angles[i].angle, &b.angles[i].angle, sizeof(double)), 0) << i;
    ASSERT_EQ(b.angles[i].zero_source, jf::ZeroSource::Uncalibrated);
  }
}

// Precedence: an explicit zero_at interval replaces the standing zero when it settles.
TEST(StandingZero, ZeroAtTakesPrecedenceOnceSettled) {
  jf::sim::SimParams sp = standing_gait(13, 4.0);
  sp.pauses.push_back({20.0, 4.0});  // standing again 20..24 s
  const auto s = simulate_or_die(sp);
  jf::PipelineParams pp;
  pp.zero.standing.enabled = true;
  pp.zero.standing.angle_deg = 0.0;  // deliberately 2 deg off the truth (2 deg)
  pp.zero.at = {true, 20.5, 23.5, sp.knee_standing_deg};
  const auto run = jf::run_pipeline(pp, s.samples);
  bool saw_standing = false;
  for (std::size_t i = 0; i < run.angles.size(); ++i) {
    const double t = s.samples[i].t;
    if (t > 8.0 && t < 20.0) {
      saw_standing = true;
      ASSERT_EQ(run.angles[i].zero_source, jf::ZeroSource::Standing) << t;
    }
    if (t >= 23.5) ASSERT_EQ(run.angles[i].zero_source, jf::ZeroSource::ZeroAt) << t;
  }
  EXPECT_TRUE(saw_standing);
  const AbsError before = abs_error(run, s, 8.0, 19.0);
  const AbsError after = abs_error(run, s, 25.0, 40.0);
  std::printf("mean error: standing zero %.3f deg, zero_at %.3f deg\n", before.mean, after.mean);
  // The standing angle given (0) is 2 deg below the truth (2); zero_at gives the truth.
  EXPECT_NEAR(before.mean - after.mean, -2.0, 0.1);
  EXPECT_LT(std::abs(after.mean), ZERO_STANDING_MEAN_BOUND);
}

// Item 2 (core API): a re-zero applies at the output of its sample, from the mean of the last
// last_s seconds of output, deterministically.
TEST(ZeroCommand, AppliesAtItsSampleFromTheLastSeconds) {
  jf::sim::SimParams sp = standing_gait(11, 0.0);
  sp.duration_s = 30.0;
  sp.pauses.push_back({15.0, 4.0});  // still 15..19 s
  const auto s = simulate_or_die(sp);
  const std::uint64_t at = 1800;  // t = 18 s, inside the pause
  auto run_with = [&](bool early_command) {
    jf::PipelineRun run;
    jf::Pipeline pipe(jf::PipelineParams{}, [&](const jf::AngleOutput& a) { run.angles.push_back(a); });
    // Refused before parameters exist (no angle to zero).
    EXPECT_TRUE(pipe.request_zero({10, 5.0, 1.0}));
    if (early_command) EXPECT_TRUE(pipe.request_zero({at, 10.0, 1.0}));
    for (std::size_t i = 0; i < s.samples.size(); ++i) {
      if (!early_command && i == 1000) EXPECT_TRUE(pipe.request_zero({at, 10.0, 1.0}));
      pipe.push(s.samples[i]);
    }
    pipe.finish();
    EXPECT_EQ(pipe.fusion().state().commands_rejected, 1u);
    EXPECT_EQ(pipe.fusion().state().commands_applied, 1u);
    return run;
  };
  const jf::PipelineRun a = run_with(true), b = run_with(false);
  ASSERT_EQ(a.angles.size(), b.angles.size());
  for (std::size_t i = 0; i < a.angles.size(); ++i)
    ASSERT_EQ(std::memcmp(&a.angles[i].angle, &b.angles[i].angle, sizeof(double)), 0) << i;
  EXPECT_EQ(a.angles[at - 1].zero_source, jf::ZeroSource::Uncalibrated);
  EXPECT_EQ(a.angles[at].zero_source, jf::ZeroSource::Command);
  // Against the run without a command: identical before `at`, a constant offset o from `at` on,
  // and o makes the mean of the 100 outputs ending at `at` (1 s at 100 Hz) 10 deg.
  const auto plain = jf::run_pipeline(jf::PipelineParams{}, s.samples);
  for (std::uint64_t k = 0; k < at; ++k)
    ASSERT_EQ(std::memcmp(&a.angles[k].angle, &plain.angles[k].angle, sizeof(double)), 0) << k;
  const double o = a.angles[at].angle - plain.angles[at].angle;
  for (std::uint64_t k = at; k < a.angles.size(); ++k) ASSERT_NEAR(a.angles[k].angle - plain.angles[k].angle, o, 1e-12);
  double m = 0.0;
  for (std::uint64_t k = at - 99; k <= at; ++k) m += plain.angles[k].angle;
  EXPECT_NEAR((m / 100.0 + o) * 180.0 / M_PI, 10.0, 1e-9);
  // Invalid commands are refused.
  jf::AngleFusion f{jf::FusionParams{}, {}};
  EXPECT_FALSE(f.request_zero({0, std::nan(""), 1.0}));
  EXPECT_FALSE(f.request_zero({0, 0.0, 0.0}));
  EXPECT_FALSE(f.request_zero({0, 0.0, 61.0}));
}

// Item 6: the params file, as hostile input.
TEST(WarmStartFile, RoundTripsExactlyAndNamesFileLineField) {
  jf::WarmStart w;
  w.enabled = true;
  w.joint = "knee";
  w.params.j_t = jf::Vec3(0.1, -0.2, 0.3).normalized();
  w.params.j_s = jf::Vec3(-0.7, 0.1, 0.05).normalized();
  w.params.o_t = jf::Vec3(0.01, -0.2, 0.123456789);
  w.params.o_s = jf::Vec3(-0.3, 0.02, 0.0);
  w.cost_j = 0.0123;
  const auto r = jf::parse_params_text(jf::format_params(w), "p.txt");
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->joint, "knee");
  EXPECT_EQ(r->params.o_t, w.params.o_t);
  EXPECT_EQ(r->cost_j, w.cost_j);
  EXPECT_NEAR((r->params.j_t - w.params.j_t).norm(), 0.0, 1e-15);
  struct Bad {
    const char* text;
    const char* expect;
  };
  const Bad bad[] = {
      {"", "p.txt: empty file"},
      {"something 1\n", "p.txt:1: something: the first line"},
      {"jointflow-params 2\n", "p.txt:1: jointflow-params: unsupported version"},
      {"jointflow-params 1\nj_t 1 0\n", "p.txt:2: j_t: expected 3 number(s)"},
      {"jointflow-params 1\nj_t 1 0 nan\n", "p.txt:2: j_t: 'nan' is not a finite number"},
      {"jointflow-params 1\nj_t 0.1 0 0\n", "p.txt:2: j_t: an axis must have a norm"},
      {"jointflow-params 1\no_t 0 0 1.5\n", "p.txt:2: o_t: each component must be in [-1, 1] m"},
      {"jointflow-params 1\ncost_j -1\n", "p.txt:2: cost_j: must be in [0, 10]"},
      {"jointflow-params 1\nj_t 1 0 0\nj_t 1 0 0\n", "p.txt:3: j_t: given twice"},
      {"jointflow-params 1\nfoo 1\n", "p.txt:2: foo: unknown field"},
      {"jointflow-params 1\nj_t 1 0 0\nj_s 1 0 0\no_t 0 0 0\no_s 0 0 0\n", "p.txt:5: cost_j: missing"},
  };
  for (const Bad& b : bad) {
    const auto e = jf::parse_params_text(b.text, "p.txt");
    ASSERT_FALSE(e) << b.text;
    EXPECT_EQ(e.status().message().rfind(b.expect, 0), 0u) << e.status().message();
  }
}

namespace {
// Parameters fitted on the first `seconds` of a run (the last accepted update).
jf::WarmStart fitted_params(const jf::sim::SimResult& s, double seconds) {
  std::vector<jf::ImuPairSample> head;
  for (const auto& x : s.samples)
    if (x.t < seconds) head.push_back(x);
  const auto run = jf::run_pipeline(jf::PipelineParams{}, head);
  jf::WarmStart w;
  for (const auto& u : run.updates)
    if (u.has_params && u.kind == jf::BoundaryKind::Window && u.status == jf::FitStatus::Fitted) {
      w.enabled = true;
      w.params = u.params;
      w.cost_j = u.cost_j;
    }
  EXPECT_TRUE(w.enabled);
  return w;
}
std::size_t first_finite(const jf::PipelineRun& run) {
  for (std::size_t i = 0; i < run.angles.size(); ++i)
    if (std::isfinite(run.angles[i].angle)) return i;
  return run.angles.size();
}
}  // namespace

// Seeded with the same mounting's parameters (a rebooted exoskeleton): angles from the first
// boundary (0.25 s = 25 samples at 100 Hz) instead of after the cold start's first fit (the fast
// start's 1.5 s of motion = 150 samples), and as accurate.
TEST(WarmStart, SameMountingGivesAnglesFromTheFirstBoundary) {
  jf::sim::SimParams sp = standing_gait(21, 0.0);
  sp.duration_s = 30.0;
  const auto s = simulate_or_die(sp);
  jf::PipelineParams pp;
  pp.fitter.warm_start = fitted_params(s, 30.0);
  ASSERT_TRUE(jf::validate(pp.fitter));
  const auto cold = jf::run_pipeline(jf::PipelineParams{}, s.samples);
  const auto warm = jf::run_pipeline(pp, s.samples);
  EXPECT_EQ(first_finite(warm), 25u);
  EXPECT_GE(first_finite(cold), 150u);
  // Offset-free error over the first 5 s (where the cold start has none for 1.5 s).
  double m = 0.0, se = 0.0;
  int n = 0;
  for (std::size_t i = 25; i < 500; ++i) m += warm.angles[i].angle * 180.0 / M_PI - s.angle_deg[i], ++n;
  m /= n;
  for (std::size_t i = 25; i < 500; ++i) {
    const double d = warm.angles[i].angle * 180.0 / M_PI - s.angle_deg[i] - m;
    se += d * d;
  }
  std::printf("warm start, same mounting: RMSE over 0.25..5 s %.3f deg\n", std::sqrt(se / n));
  EXPECT_LT(std::sqrt(se / n), WARM_SAME_RMS_BOUND);
  for (const auto& u : warm.updates) EXPECT_NE(u.status, jf::FitStatus::SlipRefit) << "boundary " << u.boundary_index;
}

// Seeded with another mounting's parameters (a different seed draws another random mounting):
// the slip check finds them wrong and replaces them by a slip refit.
TEST(WarmStart, WrongSeedIsReplacedByTheSlipCheck) {
  jf::sim::SimParams other = standing_gait(22, 0.0);
  other.duration_s = 15.0;
  jf::sim::SimParams sp = standing_gait(21, 0.0);
  sp.duration_s = 30.0;
  const auto s = simulate_or_die(sp);
  jf::PipelineParams pp;
  pp.fitter.warm_start = fitted_params(simulate_or_die(other), 15.0);
  const auto warm = jf::run_pipeline(pp, s.samples);
  double slip_t = -1.0;
  for (const auto& u : warm.updates)
    if (u.status == jf::FitStatus::SlipRefit && u.version > 1) {
      slip_t = u.t_end;
      break;
    }
  std::printf("wrong seed replaced by a slip refit at t = %.2f s\n", slip_t);
  ASSERT_GT(slip_t, 0.0) << "the wrong seed was never replaced";
  EXPECT_LT(slip_t, WARM_WRONG_REPLACED_BY_S);
  // After the replacement the angle is right (offset-free RMSE over 10..30 s).
  double m = 0.0, se = 0.0;
  int n = 0;
  for (std::size_t i = 1000; i < warm.angles.size(); ++i) m += warm.angles[i].angle * 180.0 / M_PI - s.angle_deg[i], ++n;
  m /= n;
  for (std::size_t i = 1000; i < warm.angles.size(); ++i) {
    const double d = warm.angles[i].angle * 180.0 / M_PI - s.angle_deg[i] - m;
    se += d * d;
  }
  std::printf("after the replacement: RMSE over 10..30 s %.3f deg\n", std::sqrt(se / n));
  EXPECT_LT(std::sqrt(se / n), WARM_WRONG_AFTER_RMS_BOUND);
}

// The joint's zero is one struct (PipelineParams::zero) handed to both estimators; its rules are
// checked once, by validate(JointZero), where the fitter's and the fusion's validate() each used
// to check their own copy.
TEST(JointZero, ValidateChecksEachEnabledPartOnce) {
  jf::JointZero z;
  EXPECT_TRUE(jf::validate(z).is_ok());
  z.at = {false, 5.0, 1.0, 1000.0};  // disabled: not looked at
  EXPECT_TRUE(jf::validate(z).is_ok());
  z.at = {true, 1.0, 3.0, 10.0};
  EXPECT_TRUE(jf::validate(z).is_ok());
  z.at.t1 = 1.0;
  EXPECT_EQ(jf::validate(z).message(), "zero reference needs t0 < t1");
  z.at = {true, 1.0, 3.0, 400.0};
  EXPECT_EQ(jf::validate(z).message().rfind("zero.angle_deg must be in [-360, 360] deg", 0), 0u)
      << jf::validate(z).message();
  z.at.angle_deg = 0.0;
  z.standing.enabled = true;
  z.standing.min_still_s = 0.0;
  EXPECT_EQ(jf::validate(z).message().rfind("auto_standing.min_still_s must be in (0, 60] s", 0), 0u)
      << jf::validate(z).message();
}
