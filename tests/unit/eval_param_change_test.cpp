// Window-to-window parameter change: axis angles (deg) and position steps (m).
#include <gtest/gtest.h>

#include <cmath>

#include "jointflow/eval/param_change.hpp"

using namespace jointflow;
using namespace jointflow::eval;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(EvalParamChange, AxisAngleOfKnownVectors) {
  EXPECT_NEAR(axis_angle_deg(Vec3::UnitX(), Vec3::UnitY()), 90.0, 1e-12);
  EXPECT_NEAR(axis_angle_deg(Vec3::UnitX(), Vec3(1, 1, 0)), 45.0, 1e-12);  // not normalised
  EXPECT_NEAR(axis_angle_deg(Vec3::UnitZ(), -Vec3::UnitZ()), 180.0, 1e-12);
  EXPECT_NEAR(axis_angle_deg(Vec3::UnitZ(), -Vec3::UnitZ(), true), 0.0, 1e-12);
  EXPECT_NEAR(axis_angle_deg(Vec3::UnitX(), Vec3(-1, 1, 0), true), 45.0, 1e-12);
  EXPECT_TRUE(std::isnan(axis_angle_deg(Vec3::Zero(), Vec3::UnitX())));
  // Tiny angles stay accurate (1e-6 rad).
  EXPECT_NEAR(axis_angle_deg(Vec3::UnitX(), Vec3(1, 1e-6, 0)), 1e-6 * 180.0 / kPi, 1e-15);
}

TEST(EvalParamChange, StepsAndSummary) {
  auto make = [](double t, double th_t_deg, double th_s_deg, Vec3 o_t, Vec3 o_s) {
    TimedParams p;
    p.t_s = t;
    const double a = th_t_deg * kPi / 180.0, b = th_s_deg * kPi / 180.0;
    p.params.j_t = Vec3(std::cos(a), std::sin(a), 0);
    p.params.j_s = Vec3(0, std::cos(b), std::sin(b));
    p.params.o_t = o_t;
    p.params.o_s = o_s;
    return p;
  };
  std::vector<TimedParams> ps{make(4, 0, 0, {0.1, 0, 0}, {0, 0, 0}),
                              make(8, 2, 1, {0.1, 0.03, 0.04}, {0, 0, 0}),
                              make(12, 52, 1, {0.1, 0.03, 0.04}, {0, 0, 0.2})};
  const auto steps = param_steps(ps);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_DOUBLE_EQ(steps[0].t_s, 8.0);
  EXPECT_NEAR(steps[0].dj_t_deg, 2.0, 1e-9);
  EXPECT_NEAR(steps[0].dj_s_deg, 1.0, 1e-9);
  EXPECT_NEAR(steps[0].do_t_m, 0.05, 1e-12);
  EXPECT_NEAR(steps[0].do_s_m, 0.0, 1e-12);
  EXPECT_NEAR(steps[1].dj_t_deg, 50.0, 1e-9);  // a "slip" of 50 deg
  EXPECT_NEAR(steps[1].dj_s_deg, 0.0, 1e-9);
  EXPECT_NEAR(steps[1].do_s_m, 0.2, 1e-12);
  const ParamChangeSummary s = summarise(steps);
  EXPECT_EQ(s.steps, 2u);
  EXPECT_NEAR(s.mean_dj_t_deg, 26.0, 1e-9);
  EXPECT_NEAR(s.max_dj_t_deg, 50.0, 1e-9);
  EXPECT_NEAR(s.max_do_t_m, 0.05, 1e-12);
  EXPECT_NEAR(s.mean_do_s_m, 0.1, 1e-12);
}

TEST(EvalParamChange, FewerThanTwoSetsHaveNoSteps) {
  EXPECT_TRUE(param_steps({}).empty());
  EXPECT_TRUE(param_steps({TimedParams{}}).empty());
  EXPECT_EQ(summarise({}).steps, 0u);
  EXPECT_TRUE(std::isnan(summarise({}).max_dj_t_deg));
}
