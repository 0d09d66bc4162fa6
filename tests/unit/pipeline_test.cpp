// Properties of the online pipeline on simulated data with known ground truth.
#include <gtest/gtest.h>

#include <cmath>

#include "jointflow/pipeline.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;

namespace {
jf::sim::SimResult simulate_or_die(const jf::sim::SimParams& p) {
  auto r = jf::sim::simulate(p);
  EXPECT_TRUE(r.is_ok()) << r.status().message();
  return std::move(r).value();
}
// The simulated gait every accuracy test uses: 100 Hz, 90 s, random mounting, realistic noise.
jf::sim::SimParams noisy_gait(std::uint64_t seed) {
  jf::sim::SimParams sp;
  sp.seed = seed;
  sp.gyr_noise = 0.01;  // rad/s
  sp.acc_noise = 0.05;  // m/s^2
  return sp;
}
// Offset-removed RMSE in degrees (no sign flip: the estimator must report flexion positive).
double rmse_deg(const jf::PipelineRun& run, const jf::sim::SimResult& s, double t_from, double t_to,
                double* offset = nullptr, bool remove_offset = true) {
  double m = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < run.angles.size(); ++i) {
    const double t = s.samples[i].t;
    if (t < t_from || t >= t_to) continue;
    EXPECT_TRUE(std::isfinite(run.angles[i].angle)) << "t=" << t;
    m += run.angles[i].angle * 180.0 / M_PI - s.angle_deg[i];
    ++n;
  }
  m = remove_offset ? m / n : 0.0;
  if (offset) *offset = m;
  double se = 0.0;
  for (std::size_t i = 0; i < run.angles.size(); ++i) {
    const double t = s.samples[i].t;
    if (t < t_from || t >= t_to) continue;
    const double d = run.angles[i].angle * 180.0 / M_PI - s.angle_deg[i] - m;
    se += d * d;
  }
  return std::sqrt(se / n);
}
// Pearson correlation of the estimated angle with the truth over [t_from, t_to).
double correlation(const jf::PipelineRun& run, const jf::sim::SimResult& s, double t_from, double t_to) {
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < run.angles.size(); ++i) {
    const double t = s.samples[i].t;
    if (t < t_from || t >= t_to) continue;
    const double x = run.angles[i].angle * 180.0 / M_PI, y = s.angle_deg[i];
    sx += x;
    sy += y;
    sxx += x * x;
    syy += y * y;
    sxy += x * y;
    ++n;
  }
  const double cov = sxy - sx * sy / n, vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
  return cov / std::sqrt(vx * vy);
}
}  // namespace

TEST(Pipeline, OneOutputPerSampleAndOneUpdatePerBoundary) {
  jf::sim::SimParams sp;
  sp.duration_s = 20;
  const auto s = simulate_or_die(sp);
  jf::PipelineParams pp;
  const auto run = jf::run_pipeline(pp, s.samples);
  ASSERT_EQ(run.angles.size(), s.samples.size());
  for (std::size_t i = 0; i < run.angles.size(); ++i) EXPECT_EQ(run.angles[i].index, i);
  // 100 Hz: the check grid is 0.25 s = 25 samples.
  const std::size_t boundaries = s.samples.size() / 25u;
  ASSERT_EQ(run.updates.size(), boundaries);
  std::uint64_t last_version = 0;
  for (std::size_t b = 0; b < run.updates.size(); ++b) {
    EXPECT_EQ(run.updates[b].boundary_index, b);
    EXPECT_GE(run.updates[b].version, last_version);
    last_version = run.updates[b].version;
  }
}

TEST(Pipeline, ParamsVersionChangesOnlyAfterBoundaries) {
  jf::sim::SimParams sp;
  sp.duration_s = 30;
  const auto s = simulate_or_die(sp);
  const auto run = jf::run_pipeline(jf::PipelineParams{}, s.samples);
  // The version an output uses is the newest one whose boundary_sample is before it.
  std::size_t u = 0;
  std::uint64_t v = 0;
  for (const auto& a : run.angles) {
    while (u < run.updates.size() && run.updates[u].boundary_sample < a.index) {
      if (run.updates[u].has_params) v = run.updates[u].version;
      ++u;
    }
    EXPECT_EQ(a.params_version, v) << "sample " << a.index;
  }
}

TEST(Pipeline, DeterministicBitForBit) {
  jf::sim::SimParams sp;
  sp.duration_s = 15;
  const auto s = simulate_or_die(sp);
  const auto a = jf::run_pipeline(jf::PipelineParams{}, s.samples);
  const auto b = jf::run_pipeline(jf::PipelineParams{}, s.samples);
  ASSERT_EQ(a.angles.size(), b.angles.size());
  for (std::size_t i = 0; i < a.angles.size(); ++i) {
    const double x = a.angles[i].angle, y = b.angles[i].angle;
    EXPECT_TRUE((std::isnan(x) && std::isnan(y)) || x == y);
  }
}

TEST(Pipeline, StandingStillNeverProducesNaNOrSignFlip) {
  jf::sim::SimParams sp;
  sp.duration_s = 60;
  sp.gyr_noise = 0.005;
  sp.pauses.push_back({25.0, 12.0});  // 12 s still, longer than a window
  const auto s = simulate_or_die(sp);
  const auto run = jf::run_pipeline(jf::PipelineParams{}, s.samples);
  bool saw_held = false;
  for (const auto& u : run.updates)
    if (u.kind == jf::BoundaryKind::Window && u.status == jf::FitStatus::Held) saw_held = true;
  EXPECT_TRUE(saw_held);
  EXPECT_LT(rmse_deg(run, s, 8.0, 60.0), 0.08);  // measured 0.052 deg (2026-12-16)
}

TEST(Pipeline, RigidGaitAccuracy) {
  // Issue target: RMSE <= 1.0 deg, r >= 0.999 on simulated gait at 100 Hz, 90 s, rigid. Bound
  // near what is measured (2026-12-16: RMSE 0.0819 / 0.1057 / 0.1105 deg, r 0.999991 / 0.999984 /
  // 0.999982): each seed's RMSE + 0.03 deg, r >= 0.99995 (the simulator is seeded: deterministic).
  const struct {
    std::uint64_t seed;
    double max_rmse_deg;
  } cases[] = {{1u, 0.11}, {2u, 0.14}, {3u, 0.14}};
  for (const auto& c : cases) {
    jf::sim::SimParams sp = noisy_gait(c.seed);
    const auto s = simulate_or_die(sp);
    const auto run = jf::run_pipeline(jf::PipelineParams{}, s.samples);
    EXPECT_LT(rmse_deg(run, s, 8.0, 90.0), c.max_rmse_deg) << "seed " << c.seed;
    EXPECT_GT(correlation(run, s, 8.0, 90.0), 0.99995) << "seed " << c.seed;
  }
}

TEST(Pipeline, ZeroReferenceGivesAbsoluteAngle) {
  // Issue target: absolute RMSE (no offset removed) <= 1.5 deg with --zero-at on a standing phase.
  for (std::uint64_t seed : {1u, 2u}) {
    jf::sim::SimParams sp;
    sp.seed = seed;
    sp.standing_s = 4.0;
    sp.gyr_noise = 0.01;
    sp.acc_noise = 0.05;
    const auto s = simulate_or_die(sp);
    jf::PipelineParams pp;
    pp.zero.at = {true, 0.5, 3.5, sp.knee_standing_deg};
    const auto run = jf::run_pipeline(pp, s.samples);
    // Measured 0.154 / 0.327 deg (2026-12-16); bound: + ~0.05 deg.
    EXPECT_LT(rmse_deg(run, s, 8.0, 90.0, nullptr, /*remove_offset=*/false), seed == 1u ? 0.20 : 0.38)
        << "seed " << seed;
  }
}

// Time after which the 1-s moving RMS error against the pre-slip zero stays below 2 deg.
double slip_recovery_s(const jf::PipelineRun& run, const jf::sim::SimResult& s, double t_slip) {
  double offset = 0.0;
  rmse_deg(run, s, 8.0, t_slip, &offset);
  double last_bad = t_slip;
  std::vector<double> tt, ee;
  for (std::size_t i = 0; i < run.angles.size(); ++i) {
    if (s.samples[i].t < t_slip) continue;
    tt.push_back(s.samples[i].t);
    ee.push_back(run.angles[i].angle * 180.0 / M_PI - s.angle_deg[i] - offset);
  }
  for (std::size_t i = 0; i < tt.size(); ++i) {
    double se = 0.0;
    int n = 0;
    for (std::size_t j = i + 1; j-- > 0 && tt[j] > tt[i] - 1.0;) {
      se += ee[j] * ee[j];
      ++n;
    }
    if (std::sqrt(se / n) >= 2.0) last_bad = tt[i];
  }
  return last_bad - t_slip;
}

TEST(Pipeline, SlipRecoveryKeepsPreSlipZero) {
  // Issue target: 50 deg slip of the thigh sensor about the thigh's long axis at 100 Hz; the 1-s
  // moving RMS error against the pre-slip zero is back under 2 deg within 5 s and stays there.
  for (std::uint64_t seed : {1u, 2u}) {
    for (double angle : {50.0, -50.0}) {
      jf::sim::SimParams sp = noisy_gait(seed);
      const double t_slip = 45.0;
      sp.slips.push_back({t_slip, jf::sim::Sensor::T, angle, 0.2});
      const auto s = simulate_or_die(sp);
      const auto run = jf::run_pipeline(jf::PipelineParams{}, s.samples);
      EXPECT_LT(slip_recovery_s(run, s, t_slip), 5.0) << "seed " << seed << " slip " << angle;
    }
  }
}

// The same at 200 Hz with the window scaled to the same 5 s. The slip motion (0.2 s) is then two
// check blocks long: a refit that skipped only one block saw the end of the slip, was rejected,
// and the slip was found again 1 s later, outside the change-point search (recovery never came,
// 7-8 deg off the pre-slip zero). FitterParams::slip_settle_s is in seconds for this reason.
TEST(Pipeline, SlipRecoveryAt200Hz) {
  for (std::uint64_t seed : {3u, 4u}) {
    jf::sim::SimParams sp = noisy_gait(seed);
    sp.rate_hz = 200.0;
    sp.duration_s = 70.0;
    const double t_slip = 45.0;
    sp.slips.push_back({t_slip, seed == 3u ? jf::sim::Sensor::T : jf::sim::Sensor::S, 50.0, 0.2});
    const auto s = simulate_or_die(sp);
    jf::PipelineParams pp;
    pp.fitter.window = 1000;
    pp.fusion.history = 2048;
    const auto run = jf::run_pipeline(pp, s.samples);
    EXPECT_LT(slip_recovery_s(run, s, t_slip), 5.0) << "seed " << seed;
  }
}

// 1 kHz, window 5000 (5 s): the complementary filter's Q per step is scaled to the step length
// (FusionParams::ckf_dt_ref_s), so its time constant is the same in seconds as at 100 Hz.
// Measured 0.18-0.25 deg; with the paper's per-sample Q 1.35-1.44 deg.
TEST(Pipeline, RigidGaitAt1kHz) {
  jf::sim::SimParams sp = noisy_gait(1);
  sp.rate_hz = 1000.0;
  sp.duration_s = 40.0;
  const auto s = simulate_or_die(sp);
  jf::PipelineParams pp;
  pp.fitter.window = 5000;
  pp.fusion.history = 8192;
  const auto run = jf::run_pipeline(pp, s.samples);
  EXPECT_LT(rmse_deg(run, s, 8.0, 40.0), 0.6);
}

TEST(Pipeline, WindowDurationAdvice) {
  EXPECT_EQ(jf::window_duration_advice(500, 100.0), "");
  EXPECT_EQ(jf::window_duration_advice(500, 125.0), "");
  EXPECT_EQ(jf::window_duration_advice(500, 40.0), "");   // 12.5 s
  EXPECT_NE(jf::window_duration_advice(500, 200.0), "");  // 2.5 s
  const std::string a = jf::window_duration_advice(500, 1000.0);
  EXPECT_NE(a.find("0.50 s at 1000 Hz"), std::string::npos) << a;
  EXPECT_NE(a.find("window 5000"), std::string::npos) << a;
  EXPECT_NE(jf::window_duration_advice(5000, 100.0), "");  // 50 s
  EXPECT_EQ(jf::window_duration_advice(500, 0.0), "");      // unknown rate: no advice
}

// Issue target for 1 deg RMS soft-tissue wobble: RMSE <= 2.5 deg. About 1.4 deg of it is the
// wobble's own rotation about j, which no estimator can separate from the joint's (sqrt(2) x 1 deg).
// Seeds 7-8 were never looked at while the accelerometer smoothing was chosen.
TEST(Pipeline, WobbleAccuracyTarget) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
    jf::sim::SimParams sp = noisy_gait(seed);
    sp.wobble_deg = 1.0;
    const auto s = simulate_or_die(sp);
    const auto run = jf::run_pipeline(jf::PipelineParams{}, s.samples);
    EXPECT_LT(rmse_deg(run, s, 8.0, 90.0), 2.5) << "seed " << seed;
  }
}

TEST(Pipeline, RecoversAxisAfterSlip) {
  // The fitter must detect a 50 deg thigh slip and refit the axis to the new mounting.
  jf::sim::SimParams sp = noisy_gait(1);
  sp.slips.push_back({45.0, jf::sim::Sensor::T, 50.0, 0.2});
  const auto s = simulate_or_die(sp);
  const auto run = jf::run_pipeline(jf::PipelineParams{}, s.samples);
  bool refit = false;
  for (const auto& u : run.updates)
    if (u.status == jf::FitStatus::SlipRefit && u.slip_sample >= 0) {
      refit = true;
      const double t = s.samples[u.boundary_sample].t;
      EXPECT_GT(t, 45.0);
      EXPECT_LT(t, 49.0);
      const auto& truth = s.truth[u.boundary_sample];
      const double ang = std::acos(std::min(1.0, std::abs(u.params.j_t.dot(truth.j_t)))) * 180 / M_PI;
      EXPECT_LT(ang, 5.0);
    }
  EXPECT_TRUE(refit);
}
