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

// d|g x j| / d j (eq. 11): ((g x j) x g)^T / |g x j|, a 1x3 row.
Eigen::RowVector3d cross_norm_gradient(const Vec3& g, const Vec3& j);

// d e_j / d [phi_T, theta_T, phi_S, theta_S] (eq. 10), 1x4. `psi` is that 4-vector.
Eigen::RowVector4d axis_residual_jacobian(const Vec3& g_t, const Vec3& g_s,
                                          const Eigen::Vector4d& psi);
// Residual and Jacobian together (shares the trigonometry); returns e_j.
double axis_residual_and_jacobian(const Vec3& g_t, const Vec3& g_s, const Eigen::Vector4d& psi,
                                  Eigen::RowVector4d* jac);

}  // namespace jointflow
