#pragma once
// The one finite-difference helper of the unit tests: central differences of a function of an
// Eigen vector (a Jacobian) or of a scalar (a time derivative), and a gtest check of an analytic
// Jacobian against it. Every analytic derivative of the estimator and the simulator is checked
// through these, at identity, degenerate and random inputs (jacobians_test.cpp).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace jointflow::test {

// Central-difference step; with the tolerances below it resolves derivatives of O(1) functions
// to ~1e-9 (truncation h^2 ~ 1e-12, rounding eps/h ~ 1e-10).
inline constexpr double kFiniteStep = 1e-6;

// d f / d x by central differences; f maps an Eigen column vector X to a scalar or a column
// vector. Returns rows = size of f(x), cols = size of x.
template <class F, class X>
Eigen::MatrixXd numeric_jacobian(const F& f, const X& x, double h = kFiniteStep) {
  const auto as_vector = [](const auto& v) -> Eigen::VectorXd {
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(v)>>)
      return Eigen::VectorXd::Constant(1, v);
    else
      return Eigen::VectorXd(v);
  };
  const Eigen::Index m = as_vector(f(x)).size();
  Eigen::MatrixXd jac(m, x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    X xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    jac.col(k) = (as_vector(f(xp)) - as_vector(f(xm))) / (2.0 * h);
  }
  return jac;
}

// d f / d t by a central difference; f maps a double to a double or an Eigen object.
template <class F>
auto numeric_derivative(const F& f, double t, double h) {
  using R = std::decay_t<decltype(f(t))>;
  if constexpr (std::is_arithmetic_v<R>)
    return (f(t + h) - f(t - h)) / (2.0 * h);
  else
    return R((f(t + h) - f(t - h)) / (2.0 * h));
}

// Every entry of `analytic` within tol * (1 + |numeric|) of the central difference of f at x.
template <class F, class X, class J>
void expect_jacobian_matches(const J& analytic, const F& f, const X& x, double tol,
                             const std::string& what) {
  const Eigen::MatrixXd fd = numeric_jacobian(f, x);
  const Eigen::MatrixXd an = Eigen::MatrixXd(analytic);
  ASSERT_EQ(an.rows(), fd.rows()) << what;
  ASSERT_EQ(an.cols(), fd.cols()) << what;
  for (Eigen::Index r = 0; r < fd.rows(); ++r)
    for (Eigen::Index c = 0; c < fd.cols(); ++c)
      EXPECT_NEAR(an(r, c), fd(r, c), tol * (1.0 + std::abs(fd(r, c))))
          << what << ": entry (" << r << ", " << c << ") at x = " << x.transpose();
}

}  // namespace jointflow::test
