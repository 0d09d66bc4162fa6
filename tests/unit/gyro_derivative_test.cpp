// The 5-point stencil and the two-sample look-ahead of the streaming delay line.
#include <gtest/gtest.h>

#include <cmath>

#include "jointflow/gyro_derivative.hpp"

namespace jf = jointflow;

namespace {
jf::ImuPairSample sample_at(double t) {
  jf::ImuPairSample s;
  s.t = t;
  s.gyr_t = {std::sin(2 * t), std::cos(3 * t), t * t};
  s.gyr_s = {std::cos(t), 0.5 * t, std::sin(t)};
  return s;
}
}  // namespace

TEST(GyroDerivative, FivePointIsFourthOrder) {
  // Error should drop ~16x when h halves.
  auto err = [](double h) {
    const double t = 0.7;
    const jf::Vec3 d = jf::five_point_derivative(sample_at(t - 2 * h).gyr_t, sample_at(t - h).gyr_t,
                                                 sample_at(t + h).gyr_t, sample_at(t + 2 * h).gyr_t,
                                                 t - 2 * h, t + 2 * h);
    const jf::Vec3 exact(2 * std::cos(2 * t), -3 * std::sin(3 * t), 2 * t);
    return (d - exact).norm();
  };
  const double e1 = err(0.02), e2 = err(0.01);
  EXPECT_LT(e1, 1e-5);
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(GyroDerivative, DelayLineLagsTwoSamplesAndFlushes) {
  jf::DerivativeDelayLine dl;
  std::vector<jf::DerivedSample> out;
  const int n = 50;
  for (int k = 0; k < n; ++k) {
    auto d = dl.push(sample_at(0.01 * k));
    if (k < 2) {
      EXPECT_FALSE(d.has_value());
    } else {
      ASSERT_TRUE(d.has_value());
      EXPECT_EQ(d->index, static_cast<std::uint64_t>(k - 2));
      out.push_back(*d);
    }
  }
  for (auto& d : dl.finish()) out.push_back(d);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) EXPECT_EQ(out[k].index, static_cast<std::uint64_t>(k));
  // Interior samples use the 5-point stencil exactly.
  const int k = 20;
  const jf::Vec3 expect = jf::five_point_derivative(sample_at(0.01 * (k - 2)).gyr_t, sample_at(0.01 * (k - 1)).gyr_t,
                                                    sample_at(0.01 * (k + 1)).gyr_t, sample_at(0.01 * (k + 2)).gyr_t,
                                                    0.01 * (k - 2), 0.01 * (k + 2));
  EXPECT_EQ(out[k].dgyr_t, expect);
  // Ends use one-sided differences that still approximate the derivative.
  EXPECT_NEAR(out[0].dgyr_t.x(), 2.0, 0.05);
  EXPECT_NEAR(out[n - 1].dgyr_s.z(), std::cos(0.49), 0.05);
}
