// Every analytic Jacobian of the estimator against central finite differences on random inputs.
#include <gtest/gtest.h>

#include <random>

#include "jointflow/axis_model.hpp"
#include "jointflow/position_model.hpp"
#include "jointflow/spherical.hpp"

namespace jf = jointflow;
using jf::Vec3;

namespace {
std::mt19937 rng(12345);
Vec3 rand_vec(double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}
constexpr double kH = 1e-6;
}  // namespace

TEST(Jacobians, SphericalAxis) {
  std::uniform_real_distribution<double> u(-1.4, 1.4), th(0.0, 6.28);
  for (int i = 0; i < 200; ++i) {
    const double phi = u(rng), theta = th(rng);
    const auto d = jf::axis_jacobian_spherical(phi, theta);
    const Vec3 dp = (jf::axis_from_spherical(phi + kH, theta) - jf::axis_from_spherical(phi - kH, theta)) / (2 * kH);
    const Vec3 dt = (jf::axis_from_spherical(phi, theta + kH) - jf::axis_from_spherical(phi, theta - kH)) / (2 * kH);
    EXPECT_LT((d.col(0) - dp).norm(), 1e-8);
    EXPECT_LT((d.col(1) - dt).norm(), 1e-8);
    EXPECT_NEAR(jf::axis_from_spherical(phi, theta).norm(), 1.0, 1e-12);
  }
}

TEST(Jacobians, SphericalRoundTrip) {
  for (int i = 0; i < 100; ++i) {
    const Vec3 j = rand_vec(1.0).normalized();
    const auto a = jf::spherical_from_axis(j);
    EXPECT_LT((jf::axis_from_spherical(a.phi, a.theta) - j).norm(), 1e-12);
  }
}

TEST(Jacobians, CrossNormGradientEq11) {
  for (int i = 0; i < 200; ++i) {
    const Vec3 g = rand_vec(2.0), j = rand_vec(1.0).normalized();
    const Eigen::RowVector3d a = jf::cross_norm_gradient(g, j);
    for (int k = 0; k < 3; ++k) {
      Vec3 jp = j, jm = j;
      jp[k] += kH;
      jm[k] -= kH;
      const double fd = (g.cross(jp).norm() - g.cross(jm).norm()) / (2 * kH);
      EXPECT_NEAR(a[k], fd, 1e-6 * (1 + std::abs(fd)));
    }
  }
}

TEST(Jacobians, AxisResidualEq10) {
  std::uniform_real_distribution<double> u(-1.3, 1.3), th(0.0, 6.28);
  for (int i = 0; i < 200; ++i) {
    const Vec3 gt = rand_vec(2.0), gs = rand_vec(2.0);
    const Eigen::Vector4d psi(u(rng), th(rng), u(rng), th(rng));
    Eigen::RowVector4d jac;
    const double e = jf::axis_residual_and_jacobian(gt, gs, psi, &jac);
    auto f = [&](const Eigen::Vector4d& p) {
      return jf::axis_residual(gt, gs, jf::axis_from_spherical(p[0], p[1]), jf::axis_from_spherical(p[2], p[3]));
    };
    EXPECT_NEAR(e, f(psi), 1e-12);
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d pp = psi, pm = psi;
      pp[k] += kH;
      pm[k] -= kH;
      const double fd = (f(pp) - f(pm)) / (2 * kH);
      EXPECT_NEAR(jac[k], fd, 1e-6 * (1 + std::abs(fd))) << "component " << k;
    }
  }
}

TEST(Jacobians, CentreNormGradientEq13) {
  for (int i = 0; i < 200; ++i) {
    const Vec3 a = rand_vec(5.0), g = rand_vec(2.0), dg = rand_vec(10.0), o = rand_vec(0.3);
    const Eigen::RowVector3d an = jf::centre_norm_gradient(a, g, dg, o);
    for (int k = 0; k < 3; ++k) {
      Vec3 op = o, om = o;
      op[k] += kH;
      om[k] -= kH;
      const double fd = (jf::joint_centre_acceleration(a, g, dg, op).norm() -
                         jf::joint_centre_acceleration(a, g, dg, om).norm()) / (2 * kH);
      EXPECT_NEAR(an[k], fd, 1e-6 * (1 + std::abs(fd)));
    }
  }
}

TEST(Jacobians, PositionResidualEq12) {
  for (int i = 0; i < 200; ++i) {
    const Vec3 at = rand_vec(5.0), gt = rand_vec(2.0), dgt = rand_vec(10.0);
    const Vec3 as = rand_vec(5.0), gs = rand_vec(2.0), dgs = rand_vec(10.0);
    Eigen::Matrix<double, 6, 1> o;
    o << rand_vec(0.3), rand_vec(0.3);
    Eigen::Matrix<double, 1, 6> jac;
    auto f = [&](const Eigen::Matrix<double, 6, 1>& x) {
      return jf::position_residual(at, gt, dgt, x.head<3>(), as, gs, dgs, x.tail<3>());
    };
    const double e = jf::position_residual_and_jacobian(at, gt, dgt, o.head<3>(), as, gs, dgs, o.tail<3>(), &jac);
    EXPECT_NEAR(e, f(o), 1e-12);
    for (int k = 0; k < 6; ++k) {
      auto op = o, om = o;
      op[k] += kH;
      om[k] -= kH;
      const double fd = (f(op) - f(om)) / (2 * kH);
      EXPECT_NEAR(jac[k], fd, 1e-6 * (1 + std::abs(fd))) << "component " << k;
    }
  }
}
