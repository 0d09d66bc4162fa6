#pragma once
// Joint-axis constraint (paper eq. 3) and its analytic Jacobian (eqs. 10-11):
//   e_j = |g_T x j_T| - |g_S x j_S|
// A hinge lets the two segments share every angular-velocity component orthogonal to the axis,
// so e_j vanishes for the true axes (each up to sign).
#include <Eigen/Core>

#include "jointflow/types.hpp"

namespace jointflow {

// Below this norm |g x j| (rad/s) the gradient of the norm is undefined; it is taken as zero there.
inline constexpr double kAxisNormEpsilon = 1e-9;

double axis_residual(const Vec3& g_t, const Vec3& g_s, const Vec3& j_t, const Vec3& j_s);

// |g x j| and its gradient d|g x j| / d j (eq. 11): ((g x j) x g)^T / |g x j|, a 1x3 row, taken as
// zero where |g x j| <= kAxisNormEpsilon. The one place this gradient is written; `grad` may be null.
double cross_norm_and_gradient(const Vec3& g, const Vec3& j, Eigen::RowVector3d* grad);
Eigen::RowVector3d cross_norm_gradient(const Vec3& g, const Vec3& j);

// Both axes and their spherical Jacobians at one psi = [phi_T, theta_T, phi_S, theta_S].
// A window fit evaluates these once per iteration and reuses them for every sample's row.
struct AxisPairLinearization {
  Vec3 j_t = Vec3::UnitX();
  Vec3 j_s = Vec3::UnitX();
  Eigen::Matrix<double, 3, 2> dj_t = Eigen::Matrix<double, 3, 2>::Zero();  // d j_T / d [phi_T, theta_T]
  Eigen::Matrix<double, 3, 2> dj_s = Eigen::Matrix<double, 3, 2>::Zero();  // d j_S / d [phi_S, theta_S]

  static AxisPairLinearization at(const Eigen::Vector4d& psi);
};

// e_j and d e_j / d psi (eq. 10), 1x4, at the linearization point `axes`. This is the row the
// fitter's normal equations are built from (window_fit.cpp); `jac` may be null.
double axis_residual_and_jacobian(const Vec3& g_t, const Vec3& g_s,
                                  const AxisPairLinearization& axes, Eigen::RowVector4d* jac);
// The same from psi directly (convenience for tests and one-off evaluations).
double axis_residual_and_jacobian(const Vec3& g_t, const Vec3& g_s, const Eigen::Vector4d& psi,
                                  Eigen::RowVector4d* jac);

// Weighted axial row of the fit (the joint-centre accelerations' components along the axes agree):
//   e_a = w (a_T . j_T - a_S . j_S), with a_T, a_S the joint-centre accelerations at the current o
// (independent of psi) and w = EkfConfig::axial_weight. Returns e_a; `jac` (may be null) gets
// d e_a / d psi, 1x4. The weight is applied inside so the fitter's arithmetic stays as it was.
double axial_residual_and_jacobian(const Vec3& a_t, const Vec3& a_s, double weight,
                                   const AxisPairLinearization& axes, Eigen::RowVector4d* jac);

}  // namespace jointflow
