// FitterParams::slip_axis_jump_deg: a slip under soft-tissue wobble, which the block check does not
// see, is found by the scheduled window's refit (an axis turned by more than 25 deg and a slip
// motion in the window) and handled as a slip: a slip refit on the data after the slip motion,
// re-anchored by the fusion from the output before it. Simulated walking at 200 Hz with 1 deg RMS
// wobble, a 50 deg thigh slip at 30 s, seeds 5 and 6 (not used while choosing the detector: the
// benchmark's figures in docs/ACCURACY.md are on seeds 21-58). The slip effect is the zero shift
// of the difference between this run's error and the error of the same simulation without the
// slip (under wobble the zero wanders by itself), as `bench/accuracy_bench.py --cases slip`.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "jointflow/pipeline.hpp"
#include "jointflow/sim/simulate.hpp"
#include "sim_run.hpp"

namespace jf = jointflow;

namespace {
struct WobbleSlipRun {
  std::vector<double> t, err;  // s, deg (angle - truth; NaN while initialising)
  std::vector<jf::ParamsUpdate> slip_refits;
};

WobbleSlipRun run(std::uint64_t seed, bool slip, double jump_deg) {
  jf::sim::SimParams sp;
  sp.seed = seed;
  sp.rate_hz = 200.0;
  sp.duration_s = 55.0;
  sp.wobble_deg = 1.0;
  sp.gyr_noise = 0.01;
  sp.acc_noise = 0.05;
  if (slip) sp.slips.push_back({30.0, jf::sim::Sensor::T, 50.0, 0.2});
  const jf::sim::SimResult sim = jf::test::run_sim(sp);
  jf::PipelineParams p;
  p.fitter.slip_axis_jump_deg = jump_deg;
  const jf::PipelineRun pr = jf::run_pipeline(p, sim.samples);
  WobbleSlipRun out;
  for (std::size_t i = 0; i < pr.angles.size(); ++i) {
    out.t.push_back(sim.samples[i].t);
    out.err.push_back(pr.angles[i].angle * 180.0 / M_PI - sim.angle_deg[i]);
  }
  for (const jf::ParamsUpdate& u : pr.updates)
    if (u.status == jf::FitStatus::SlipRefit && u.slip_sample >= 0) out.slip_refits.push_back(u);
  return out;
}

double mean_diff(const WobbleSlipRun& a, const WobbleSlipRun& b, double t0, double t1) {
  double m = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < std::min(a.err.size(), b.err.size()); ++i)
    if (a.t[i] >= t0 && a.t[i] < t1 && std::isfinite(a.err[i]) && std::isfinite(b.err[i])) {
      m += a.err[i] - b.err[i];
      ++n;
    }
  return n ? m / n : NAN;
}

double slip_effect(const WobbleSlipRun& with, const WobbleSlipRun& without) {
  return mean_diff(with, without, 40.0, 1e9) - mean_diff(with, without, 20.0, 30.0);
}
}  // namespace

// Measured: effect +2.17 deg (seed 5) and -0.12 deg (seed 6), each with one slip refit whose slip
// sample lies at the slip motion (30.13 and 29.88 s; the slip turns the cuff over 30.0-30.2 s);
// without the check (slip_axis_jump_deg 0: the former fitter) no slip refit, and effects -7.07 and
// -1.67 deg. Bounds: each effect +-0.05 deg of the measured one and below the former's in size,
// the slip sample within 0.3 s of the slip motion's middle.
TEST(SlipUnderWobble, FoundByTheWindowsRefitAndReanchored) {
  struct Case { std::uint64_t seed; double effect; };
  for (const Case c : {Case{5, 2.168}, Case{6, -0.124}}) {
    const std::string what = "seed " + std::to_string(c.seed);
    const WobbleSlipRun without = run(c.seed, false, 25.0);
    const WobbleSlipRun with = run(c.seed, true, 25.0);
    const WobbleSlipRun former = run(c.seed, true, 0.0);
    EXPECT_TRUE(without.slip_refits.empty()) << what << ": a slip refit without a slip";
    ASSERT_EQ(with.slip_refits.size(), 1u) << what;
    const double t_slip = with.t[static_cast<std::size_t>(with.slip_refits[0].slip_sample)];
    EXPECT_NEAR(t_slip, 30.1, 0.3) << what;
    EXPECT_TRUE(former.slip_refits.empty()) << what << ": the block check alone found it";
    const double effect = slip_effect(with, without), former_effect = slip_effect(former, without);
    RecordProperty("effect_" + std::to_string(c.seed), std::to_string(effect));
    RecordProperty("former_effect_" + std::to_string(c.seed), std::to_string(former_effect));
    std::printf("seed %llu: slip at %.3f s, effect %+.3f deg (former %+.3f deg)\n",
                static_cast<unsigned long long>(c.seed), t_slip, effect, former_effect);
    EXPECT_NEAR(effect, c.effect, 0.05) << what;
    EXPECT_LT(std::abs(effect), std::abs(former_effect)) << what;
  }
}
