// FitterParams::refit_smoothing_s: under soft-tissue wobble a regular refit that the raw
// improvement test confirms is still taken for its axes when it lowers the RMS e_j of the span
// smoothed over 0.2 s; its positions are held. Simulated gait with 1 deg RMS wobble at 200 Hz,
// seeds 5 and 6 (the benchmark's figures in docs/ACCURACY.md are on other seeds): the mean error
// of both fitted axes against the truth over the scheduled windows from 20 s on, with the
// second reading and without it (refit_smoothing_s = 0).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "jointflow/fitter.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;

namespace {
struct WobbleRun {
  double mean_axis_error_deg = 0.0;  // mean over windows from 20 s of (thigh + shank) / 2
  int axes_only = 0;                 // updates taken for their axes alone
  double max_o_change_m = 0.0;       // largest position change at those updates, off the axis
};

double angle_deg(const jf::Vec3& a, const jf::Vec3& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

// The part of a position change that shift_along_axis cannot make (it moves o along j).
double off_axis_change(const jf::Vec3& a, const jf::Vec3& b, const jf::Vec3& j) {
  const jf::Vec3 d = b - a;
  return (d - d.dot(j.normalized()) * j.normalized()).norm();
}

WobbleRun run(std::uint64_t seed, double refit_smoothing_s) {
  jf::sim::SimParams sp;
  sp.seed = seed;
  sp.rate_hz = 200.0;
  sp.duration_s = 60.0;
  sp.wobble_deg = 1.0;
  sp.gyr_noise = 0.01;
  sp.acc_noise = 0.05;
  auto sim = jf::sim::simulate(sp);
  EXPECT_TRUE(sim.is_ok()) << sim.status().message();
  const jf::sim::SimResult& r = sim.value();
  jf::FitterParams p;
  p.refit_smoothing_s = refit_smoothing_s;
  jf::ParameterFitter f(p, jf::JointZero{});
  std::vector<jf::ParamsUpdate> ups;
  for (const auto& s : r.samples)
    if (auto u = f.push(s)) ups.push_back(*u);
  for (const auto& u : f.finish()) ups.push_back(u);
  WobbleRun out;
  int n = 0;
  const jf::ParamsUpdate* prev = nullptr;
  for (const jf::ParamsUpdate& u : ups) {
    if (!u.has_params) continue;
    if (prev && u.version != prev->version && u.note.rfind("axes refitted on the smoothed e_j", 0) == 0) {
      ++out.axes_only;
      out.max_o_change_m = std::max({out.max_o_change_m, off_axis_change(prev->params.o_t, u.params.o_t, u.params.j_t),
                                     off_axis_change(prev->params.o_s, u.params.o_s, u.params.j_s)});
    }
    prev = &u;
    if (u.kind != jf::BoundaryKind::Window || u.t_end < 20.0) continue;
    const jf::JointParams& t = r.truth[u.boundary_sample];
    out.mean_axis_error_deg += 0.5 * (angle_deg(u.params.j_t, t.j_t) + angle_deg(u.params.j_s, t.j_s));
    ++n;
  }
  out.mean_axis_error_deg /= std::max(1, n);
  return out;
}
}  // namespace

// Measured: mean axis error 3.63 deg with the smoothed reading against 6.88 without (seed 5),
// 2.56 against 9.33 (seed 6), with 2 and 1 refits taken for their axes alone. Bounds: at most 0.3 deg above the
// measured figure, and at least 1.5 x lower than without the reading.
TEST(RefitUnderWobble, SmoothedReadingTakesBetterAxesAndHoldsPositions) {
  struct Case { std::uint64_t seed; double with_deg; };
  for (const Case c : {Case{5, 3.63}, Case{6, 2.56}}) {
    const WobbleRun with = run(c.seed, 0.2), without = run(c.seed, 0.0);
    const std::string tag = std::to_string(c.seed);
    RecordProperty("axis_error_with_" + tag, std::to_string(with.mean_axis_error_deg));
    RecordProperty("axis_error_without_" + tag, std::to_string(without.mean_axis_error_deg));
    RecordProperty("axes_only_refits_" + tag, std::to_string(with.axes_only));
    RecordProperty("max_o_change_" + tag, std::to_string(with.max_o_change_m));
    EXPECT_GT(with.axes_only, 0) << tag;
    EXPECT_EQ(without.axes_only, 0) << tag;
    EXPECT_LT(with.max_o_change_m, 1e-9) << tag;  // held: o moves only along the new axes
    EXPECT_LT(with.mean_axis_error_deg, c.with_deg + 0.3) << tag;
    EXPECT_LT(1.5 * with.mean_axis_error_deg, without.mean_axis_error_deg) << tag;
  }
}
