// README "method" rule 9, the information part: a first fit whose axis information (the smallest
// eigenvalue of H^T H / N for j, FitterParams::min_axis_info) is below the threshold is not
// taken: no parameters, status initialising (there are no previous ones to hold); at or above
// it, fitted. Checked at the threshold's edge: the first window's own
// measured information, a hair above and a hair below, on simulated gait (fast start off, so the
// first fit is the first full window's).
#include <gtest/gtest.h>

#include <optional>

#include "jointflow/fitter.hpp"
#include "jointflow/sim/simulate.hpp"

namespace jf = jointflow;

namespace {

// The first window boundary's update of a fitter with these parameters over `samples`.
std::optional<jf::ParamsUpdate> first_window(const std::vector<jf::ImuPairSample>& samples, const jf::FitterParams& p) {
  jf::ParameterFitter f(p, jf::JointZero{});
  for (const auto& s : samples)
    if (auto u = f.push(s); u && u->kind == jf::BoundaryKind::Window) return u;
  return std::nullopt;
}

}  // namespace

TEST(FitterInformationRule, AFirstFitBelowTheAxisInformationThresholdIsNotTaken) {
  jf::sim::SimParams sp;
  sp.duration_s = 8.0;  // one 5 s window and some
  sp.seed = 7;
  auto sim = jf::sim::simulate(sp);
  ASSERT_TRUE(sim.is_ok()) << sim.status().message();

  jf::FitterParams p;
  p.fast_start_s = 0.0;  // the first fit is the first full window's
  const auto base = first_window(sim.value().samples, p);
  ASSERT_TRUE(base.has_value());
  ASSERT_EQ(base->status, jf::FitStatus::Fitted);
  ASSERT_TRUE(base->has_params);
  const double info = base->axis_info;
  // Simulated gait measures 0.5-1.5 (fitter.hpp): far above the 1e-8 default.
  EXPECT_GT(info, 0.1);
  EXPECT_LT(info, 10.0);

  p.min_axis_info = info * 1.001;  // the same window, a hair short of the threshold
  const auto above = first_window(sim.value().samples, p);
  ASSERT_TRUE(above.has_value());
  EXPECT_EQ(above->status, jf::FitStatus::Initialising);
  EXPECT_FALSE(above->has_params);
  EXPECT_EQ(above->version, 0u);

  p.min_axis_info = info * 0.999;  // just enough
  const auto below = first_window(sim.value().samples, p);
  ASSERT_TRUE(below.has_value());
  EXPECT_EQ(below->status, jf::FitStatus::Fitted);
  EXPECT_TRUE(below->has_params);
}
