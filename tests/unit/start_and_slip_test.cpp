// Issue 13 items 5 (fast start) and 4 (zero kept through slips) on simulated gait with truth.
// Seeds 5-6 were not used while choosing the changes (bench/accuracy_bench.py ran seeds 21-22
// and 31-32); the bounds sit a stated margin above the values measured here.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <deque>

#include <Eigen/Geometry>

#include "jointflow/pipeline.hpp"
#include "jointflow/plane_basis.hpp"
#include "jointflow/sim/motion_preset.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;

namespace {
struct SimRun {
  jf::sim::SimResult sim;
  jf::PipelineRun run;
  double err(std::size_t i) const { return run.angles[i].angle * 180.0 / M_PI - sim.angle_deg[i]; }
  double t(std::size_t i) const { return sim.samples[i].t; }
  double mean_err(double t0, double t1) const {
    double m = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < run.angles.size(); ++i)
      if (t(i) >= t0 && t(i) < t1 && std::isfinite(run.angles[i].angle)) {
        m += err(i);
        ++n;
      }
    return n ? m / n : NAN;
  }
};

SimRun simulate_and_run(jf::sim::SimParams sp) {
  sp.gyr_noise = 0.01;
  sp.acc_noise = 0.05;
  auto r = jf::sim::simulate(sp);
  EXPECT_TRUE(r.is_ok()) << r.status().message();
  SimRun out{std::move(r).value(), {}};
  out.run = jf::run_pipeline(jf::PipelineParams{}, out.sim.samples);
  for (const auto& a : out.run.angles)
    if (std::isfinite(a.angle)) EXPECT_TRUE(std::isfinite(a.angle_gyro));
  return out;
}

// Seconds from the slip until the trailing 1-s RMS error against the pre-slip offset stays < 2 deg.
double recovery_s(const SimRun& r, double t_slip, double pre) {
  std::deque<std::pair<double, double>> win;
  double sum = 0.0, last_bad = t_slip;
  for (std::size_t i = 0; i < r.run.angles.size(); ++i) {
    if (r.t(i) < t_slip) continue;
    const double e = r.err(i) - pre;
    win.emplace_back(r.t(i), e * e);
    sum += e * e;
    while (win.front().first <= r.t(i) - 1.0) {
      sum -= win.front().second;
      win.pop_front();
    }
    if (r.t(i) >= t_slip + 1.0 && std::sqrt(sum / win.size()) >= 2.0) last_bad = r.t(i);
  }
  return last_bad - t_slip;
}
}  // namespace

// 6 s standing, then gait. Measured (seed 5): first angle 1.50 s after motion starts at 40 Hz and
// 1 kHz; first 4 s after the first fit 0.16 deg RMS at 40 Hz, 1.29 deg at 1 kHz. Without the fast
// start the first angle comes with the first full window after the stand (4 s into the motion at
// 100 Hz, 6.5 s at 40 Hz with the former 500-sample window). Bounds: +0.1 s, +0.09 / +0.16 deg.
TEST(FastStart, FirstAngleWithinTwoSecondsOfMotionAndNoTransient) {
  for (double rate : {40.0, 1000.0}) {
    jf::sim::SimParams sp;
    sp.seed = 5;
    sp.rate_hz = rate;
    sp.duration_s = rate > 500 ? 20.0 : 30.0;
    sp.standing_s = 6.0;
    const SimRun r = simulate_and_run(sp);
    std::size_t first = 0;
    while (first < r.run.angles.size() && !std::isfinite(r.run.angles[first].angle)) ++first;
    ASSERT_LT(first, r.run.angles.size());
    const double tf = r.t(first);
    EXPECT_LE(tf - sp.standing_s, 1.6) << rate << " Hz";
    // Error of the first 4 s against the offset of the rest of the run.
    const double rest = r.mean_err(tf + 4.0, 1e9);
    double se = 0.0;
    int n = 0;
    for (std::size_t i = first; i < r.run.angles.size() && r.t(i) < tf + 4.0; ++i) {
      const double e = r.err(i) - rest;
      se += e * e;
      ++n;
    }
    const double transient = std::sqrt(se / n);
    RecordProperty(rate > 500 ? "transient_1khz_deg" : "transient_40hz_deg", std::to_string(transient));
    if (rate < 500) EXPECT_LT(transient, 0.25) << "40 Hz";
    else EXPECT_LT(transient, 0.30) << "1 kHz";
  }
}

// A 50 deg thigh slip and a -35 deg shank slip at 30 s, 100 Hz: the zero after the slip (mean
// error 10 s after) against the zero before it, and the recovery time. Measured (seeds 5, 6) since
// slip refits also run the multi-start: shifts -0.078 / -0.021 / -0.105 deg and recovery 1.93 /
// 1.89 / 1.90 s for thigh +50 / thigh -50 / shank -35 (seed 5), -0.168 / +0.034 / -0.144 deg and
// 1.93 / 1.89 / 1.90 s (seed 6). Before it the thigh -50 deg recoveries were 2.31-2.36 s (the
// refit from the pre-slip axes stopped in another basin); before issue 13, on seeds 21-22,
// shifts up to 0.56 deg and 2.94-2.96 s. Bounds: each value +-0.05 deg, +-0.05 s.
TEST(SlipZero, ZeroKeptAndRecoveredWithinTwoSeconds) {
  struct Case { std::uint64_t seed; jf::sim::Sensor sensor; double deg; double shift; double recovery; };
  const jf::sim::Sensor T = jf::sim::Sensor::T, S = jf::sim::Sensor::S;
  for (const Case c : {Case{5, T, 50.0, -0.078, 1.93}, Case{5, T, -50.0, -0.021, 1.89}, Case{5, S, -35.0, -0.105, 1.90},
                       Case{6, T, 50.0, -0.168, 1.93}, Case{6, T, -50.0, 0.034, 1.89}, Case{6, S, -35.0, -0.144, 1.90}}) {
    jf::sim::SimParams sp;
    sp.seed = c.seed;
    sp.duration_s = 50.0;
    sp.slips.push_back({30.0, c.sensor, c.deg, 0.2});
    const SimRun r = simulate_and_run(sp);
    const double pre = r.mean_err(20.0, 30.0);
    const double post = r.mean_err(40.0, 50.0);
    const double rec = recovery_s(r, 30.0, pre);
    const std::string what = "seed " + std::to_string(c.seed) + " slip " + std::to_string(c.deg);
    const std::string tag = std::to_string(c.seed) + "_" + std::to_string(static_cast<int>(c.deg));
    RecordProperty("shift_" + tag, std::to_string(post - pre));
    RecordProperty("recovery_" + tag, std::to_string(rec));
    EXPECT_NEAR(post - pre, c.shift, 0.05) << what;
    EXPECT_NEAR(rec, c.recovery, 0.05) << what;
  }
}

// The slip refit's multi-start (ParameterFitter::fit_axes_for). Exo gait is slow and nearly
// planar; after a thigh slip of -50 deg (seed 41, the case found with the benchmark) the fit from
// the pre-slip axes stopped 9.5 deg from the new thigh axis (6 deg before the axial refinement),
// and the refits that followed stayed in that basin for 15 s. Measured with the multi-start: the
// first slip refit 0.75 s after the slip lands 0.19 deg from the true axis. Bound: 0.5 deg.
TEST(SlipZero, SlipRefitLeavesThePreSlipBasin) {
  jf::sim::SimParams sp = jf::sim::with_motion(jf::sim::SimParams{}, jf::sim::Motion::Exo);
  sp.seed = 41;
  sp.duration_s = 35.0;
  sp.slips.push_back({30.0, jf::sim::Sensor::T, -50.0, 0.2});
  const SimRun r = simulate_and_run(sp);
  const jf::ParamsUpdate* refit = nullptr;
  for (const jf::ParamsUpdate& u : r.run.updates)
    if (u.status == jf::FitStatus::SlipRefit) {
      refit = &u;
      break;
    }
  ASSERT_NE(refit, nullptr) << "the slip was not detected";
  const std::size_t k = static_cast<std::size_t>(refit->fit_last_sample);
  ASSERT_LT(k, r.sim.truth.size());
  const double off_deg =
      std::acos(std::min(1.0, std::abs(refit->params.j_t.dot(r.sim.truth[k].j_t)))) * 180.0 / M_PI;
  RecordProperty("first_slip_refit_axis_error_deg", std::to_string(off_deg));
  EXPECT_LT(off_deg, 0.5);
  EXPECT_GT(refit->t_end - 30.0, 0.7);  // the first refit, on ~0.75 s of post-slip data
  EXPECT_LT(refit->t_end - 30.0, 1.3);
}

// A slip turns the sensor about an axis across the hinge: the turned basis must be the old one
// turned the same way (the accelerometer angle keeps its zero); the projected one is not.
TEST(SlipZero, PlaneBasisTurnsWithTheSensor) {
  const jf::Vec3 j_old = jf::Vec3(0.3, -0.5, 0.81).normalized();
  const jf::PlaneBasis b = jf::PlaneBasis::initial(j_old);
  const jf::Vec3 across = j_old.cross(jf::Vec3(0.2, 0.9, 0.1)).normalized();  // perpendicular to j
  const Eigen::Matrix3d r = Eigen::AngleAxisd(50.0 * M_PI / 180.0, across).toRotationMatrix();
  const jf::Vec3 j_new = r * j_old;
  const jf::PlaneBasis turned = b.rotated_to(j_old, j_new);
  EXPECT_LT((turned.x - r * b.x).norm(), 1e-12);
  EXPECT_LT((turned.y - r * b.y).norm(), 1e-12);
  const jf::PlaneBasis projected = b.carried_to(j_new);
  const double off_deg = std::acos(std::clamp(projected.x.dot(r * b.x), -1.0, 1.0)) * 180.0 / M_PI;
  EXPECT_GT(off_deg, 3.0);  // the zero error the former re-anchoring had to repair
  RecordProperty("projected_basis_error_deg", std::to_string(off_deg));
}

// Issue 13's "exoskeleton motion" slip: the same +-50 deg thigh slips at 30 s, 100 Hz, in
// jointflow-sim's exo gait preset (70 steps/min, 0.45 m/s, no turns; sim/motion_preset.hpp),
// 55 s as in bench/accuracy_bench.py --motion exo. Measured (seeds 5, 6; jointflow-offline gives
// the same): shift +0.004 / -0.084 / +0.002 / +0.029 deg and recovery 1.75 / 1.96 / 1.76 / 1.96 s
// for +50 / -50 (seed 5), +50 / -50 (seed 6); before the slip refit's multi-start seed 5 +50 deg
// was -0.126 deg, 1.74 s. Bounds: each value +-0.05 deg, +-0.05 s (the recovery moves in steps
// of a check block, 0.25 s, when a refit lands elsewhere).
TEST(SlipZero, ExoskeletonGaitFiguresStayWhereMeasured) {
  struct Case { std::uint64_t seed; double deg; double shift; double recovery; };
  for (const Case c : {Case{5, 50.0, 0.004, 1.75}, Case{5, -50.0, -0.084, 1.96}, Case{6, 50.0, 0.002, 1.76},
                       Case{6, -50.0, 0.029, 1.96}}) {
    jf::sim::SimParams sp = jf::sim::with_motion(jf::sim::SimParams{}, jf::sim::Motion::Exo);
    sp.seed = c.seed;
    sp.duration_s = 55.0;
    sp.slips.push_back({30.0, jf::sim::Sensor::T, c.deg, 0.2});
    const SimRun r = simulate_and_run(sp);
    const double pre = r.mean_err(20.0, 30.0);
    const double shift = r.mean_err(40.0, 55.0) - pre;
    const double rec = recovery_s(r, 30.0, pre);
    const std::string what = "seed " + std::to_string(c.seed) + " slip " + std::to_string(c.deg);
    const std::string tag = std::to_string(c.seed) + "_" + std::to_string(static_cast<int>(c.deg));
    RecordProperty("exo_shift_" + tag, std::to_string(shift));
    RecordProperty("exo_recovery_" + tag, std::to_string(rec));
    EXPECT_NEAR(shift, c.shift, 0.05) << what;
    EXPECT_NEAR(rec, c.recovery, 0.05) << what;
  }
}
