// Every analytic Jacobian of the estimator against central finite differences
// (tests/unit/finite_difference.hpp), at three kinds of input, as manif's common tester does:
// identity (axes along x, zero angles, zero offsets), degenerate (the norms at zero, where the
// code takes the gradient as zero) and random. The functions tested are the ones the fitter's
// normal equations are built from (window_fit.cpp calls axis_residual_and_jacobian with an
// AxisPairLinearization, axial_residual_and_jacobian and position_residual_and_jacobian).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "finite_difference.hpp"
#include "jointflow/axis_model.hpp"
#include "jointflow/position_model.hpp"
#include "jointflow/spherical.hpp"

namespace jf = jointflow;
using jf::Vec3;
using jf::test::expect_jacobian_matches;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

namespace {
std::mt19937 rng(12345);
Vec3 rand_vec(double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}
Vec4 rand_psi() {
  std::uniform_real_distribution<double> phi(-1.3, 1.3), theta(0.0, 6.28);
  return {phi(rng), theta(rng), phi(rng), theta(rng)};
}
constexpr double kTol = 1e-6;  // relative, see finite_difference.hpp
constexpr int kRandomCases = 200;

Vec3 axis_of(const Vec4& psi, int which) {
  return jf::axis_from_spherical(psi[2 * which], psi[2 * which + 1]);
}
}  // namespace

// --- d j / d (phi, theta) --------------------------------------------------------------------
void check_spherical(double phi, double theta, const std::string& what) {
  const Eigen::Vector2d x(phi, theta);
  const auto f = [](const Eigen::Vector2d& p) { return jf::axis_from_spherical(p[0], p[1]); };
  expect_jacobian_matches(jf::axis_jacobian_spherical(phi, theta), f, x, kTol, what);
  EXPECT_NEAR(f(x).norm(), 1.0, 1e-12) << what;
}

TEST(Jacobians, SphericalAxis) {
  check_spherical(0.0, 0.0, "identity");
  check_spherical(M_PI / 2 - 1e-9, 1.0, "pole (theta has no effect)");
  std::uniform_real_distribution<double> u(-1.4, 1.4), th(0.0, 6.28);
  for (int i = 0; i < kRandomCases; ++i) check_spherical(u(rng), th(rng), "random");
}

TEST(Jacobians, SphericalRoundTrip) {
  for (const Vec3& j : {Vec3(Vec3::UnitX()), Vec3(Vec3::UnitZ()), Vec3(-Vec3::UnitY())}) {
    const auto a = jf::spherical_from_axis(j);
    EXPECT_LT((jf::axis_from_spherical(a.phi, a.theta) - j).norm(), 1e-12) << j.transpose();
  }
  for (int i = 0; i < 100; ++i) {
    const Vec3 j = rand_vec(1.0).normalized();
    const auto a = jf::spherical_from_axis(j);
    EXPECT_LT((jf::axis_from_spherical(a.phi, a.theta) - j).norm(), 1e-12);
  }
}

// --- d|g x j| / d j (eq. 11) ----------------------------------------------------------------
void check_cross_norm(const Vec3& g, const Vec3& j, const std::string& what) {
  Eigen::RowVector3d grad;
  const double n = jf::cross_norm_and_gradient(g, j, &grad);
  EXPECT_NEAR(n, g.cross(j).norm(), 1e-15) << what;
  EXPECT_EQ(grad, jf::cross_norm_gradient(g, j)) << what;
  const auto f = [&g](const Vec3& jj) { return g.cross(jj).norm(); };
  expect_jacobian_matches(grad, f, j, kTol, what);
}

TEST(Jacobians, CrossNormGradientEq11) {
  check_cross_norm(Vec3::UnitY(), Vec3::UnitX(), "identity");
  // Degenerate: |g x j| = 0. The code returns a zero row; the central difference of a norm
  // through its zero is symmetric, hence zero too.
  check_cross_norm(Vec3(2.0, 0.0, 0.0), Vec3::UnitX(), "g parallel to j");
  check_cross_norm(Vec3::Zero(), Vec3::UnitX(), "g = 0");
  for (int i = 0; i < kRandomCases; ++i)
    check_cross_norm(rand_vec(2.0), rand_vec(1.0).normalized(), "random");
}

// --- e_j and d e_j / d psi (eq. 10), the fitter's axis rows ----------------------------------
void check_axis_row(const Vec3& g_t, const Vec3& g_s, const Vec4& psi, const std::string& what) {
  const jf::AxisPairLinearization axes = jf::AxisPairLinearization::at(psi);
  Eigen::RowVector4d jac;
  const double e = jf::axis_residual_and_jacobian(g_t, g_s, axes, &jac);
  const auto f = [&](const Vec4& p) {
    return jf::axis_residual(g_t, g_s, axis_of(p, 0), axis_of(p, 1));
  };
  EXPECT_NEAR(e, f(psi), 1e-12) << what;
  EXPECT_EQ(e, jf::axis_residual_and_jacobian(g_t, g_s, axes, nullptr)) << what;
  Eigen::RowVector4d jac_psi;
  EXPECT_EQ(e, jf::axis_residual_and_jacobian(g_t, g_s, psi, &jac_psi)) << what;
  EXPECT_EQ(jac, jac_psi) << what;
  expect_jacobian_matches(jac, f, psi, kTol, what);
}

TEST(Jacobians, AxisResidualEq10) {
  check_axis_row(Vec3(0.3, 1.0, -0.5), Vec3(-0.2, 0.7, 0.9), Vec4::Zero(), "identity");
  const Vec4 psi = rand_psi();
  check_axis_row(2.0 * axis_of(psi, 0), rand_vec(2.0), psi, "g_T parallel to j_T");
  check_axis_row(Vec3::Zero(), Vec3::Zero(), psi, "both gyros zero");
  for (int i = 0; i < kRandomCases; ++i) check_axis_row(rand_vec(2.0), rand_vec(2.0), rand_psi(), "random");
}

// --- the weighted axial row and d / d psi ---------------------------------------------------
void check_axial_row(const Vec3& a_t, const Vec3& a_s, double w, const Vec4& psi,
                     const std::string& what) {
  Eigen::RowVector4d jac;
  const double e = jf::axial_residual_and_jacobian(a_t, a_s, w, jf::AxisPairLinearization::at(psi), &jac);
  const auto f = [&](const Vec4& p) { return w * (a_t.dot(axis_of(p, 0)) - a_s.dot(axis_of(p, 1))); };
  EXPECT_NEAR(e, f(psi), 1e-12) << what;
  expect_jacobian_matches(jac, f, psi, kTol, what);
}

TEST(Jacobians, AxialRow) {
  check_axial_row(Vec3(0.0, 0.0, 9.81), Vec3(0.0, 0.0, 9.81), 0.1, Vec4::Zero(), "identity");
  check_axial_row(Vec3::Zero(), Vec3::Zero(), 0.1, rand_psi(), "no acceleration");
  for (int i = 0; i < kRandomCases; ++i)
    check_axial_row(rand_vec(5.0), rand_vec(5.0), 0.01 + std::abs(rand_vec(1.0)[0]), rand_psi(), "random");
}

// --- d|a - Gamma(o)| / d o (eq. 13) ---------------------------------------------------------
void check_centre_norm(const Vec3& a, const Vec3& g, const Vec3& dg, const Vec3& o,
                       const std::string& what) {
  Eigen::RowVector3d grad;
  const double n = jf::centre_norm_and_gradient(a, g, dg, o, &grad);
  EXPECT_NEAR(n, jf::joint_centre_acceleration(a, g, dg, o).norm(), 1e-12 * (1 + n)) << what;
  EXPECT_EQ(grad, jf::centre_norm_gradient(a, g, dg, o)) << what;
  const auto f = [&](const Vec3& oo) { return jf::joint_centre_acceleration(a, g, dg, oo).norm(); };
  expect_jacobian_matches(grad, f, o, kTol, what);
}

TEST(Jacobians, CentreNormGradientEq13) {
  check_centre_norm(Vec3(0, 0, 9.81), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), "identity (at rest)");
  {
    // Degenerate: the joint-centre acceleration is zero (a = Gamma(o)).
    const Vec3 g = rand_vec(2.0), dg = rand_vec(10.0), o = rand_vec(0.3);
    check_centre_norm(jf::rotational_acceleration(g, dg, o), g, dg, o, "a~ = 0");
  }
  for (int i = 0; i < kRandomCases; ++i)
    check_centre_norm(rand_vec(5.0), rand_vec(2.0), rand_vec(10.0), rand_vec(0.3), "random");
}

// --- e_o and d e_o / d [o_T, o_S] (eq. 12), the fitter's position rows -----------------------
struct PositionCase {
  Vec3 at, gt, dgt, as, gs, dgs;
  Vec6 o;
};

void check_position_row(const PositionCase& c, const std::string& what) {
  Eigen::Matrix<double, 1, 6> jac;
  const auto f = [&](const Vec6& x) {
    return jf::position_residual(c.at, c.gt, c.dgt, x.head<3>(), c.as, c.gs, c.dgs, x.tail<3>());
  };
  const double e = jf::position_residual_and_jacobian(c.at, c.gt, c.dgt, c.o.head<3>(), c.as, c.gs,
                                                      c.dgs, c.o.tail<3>(), &jac);
  EXPECT_NEAR(e, f(c.o), 1e-12 * (1 + std::abs(e))) << what;
  expect_jacobian_matches(jac, f, c.o, kTol, what);
}

TEST(Jacobians, PositionResidualEq12) {
  PositionCase id{Vec3(0, 0, 9.81), Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, 9.81), Vec3::Zero(), Vec3::Zero(),
                  Vec6::Zero()};
  check_position_row(id, "identity (at rest)");
  PositionCase deg{Vec3::Zero(), rand_vec(2.0), rand_vec(10.0), rand_vec(5.0), rand_vec(2.0), rand_vec(10.0),
                   Vec6::Zero()};
  deg.o << rand_vec(0.3), rand_vec(0.3);
  deg.at = jf::rotational_acceleration(deg.gt, deg.dgt, deg.o.head<3>());
  check_position_row(deg, "thigh a~ = 0");
  for (int i = 0; i < kRandomCases; ++i) {
    PositionCase c{rand_vec(5.0), rand_vec(2.0), rand_vec(10.0), rand_vec(5.0), rand_vec(2.0), rand_vec(10.0),
                   Vec6::Zero()};
    c.o << rand_vec(0.3), rand_vec(0.3);
    check_position_row(c, "random");
  }
}
