#include "jointflow/axis_model.hpp"

#include "jointflow/spherical.hpp"

namespace jointflow {

double cross_norm_and_gradient(const Vec3& g, const Vec3& j, Eigen::RowVector3d* grad) {
  const Vec3 c = g.cross(j);
  const double n = c.norm();
  if (grad) {
    // The gradient of a norm at its zero is undefined; a zero row adds no information there.
    if (n > kAxisNormEpsilon)
      *grad = (c.cross(g) / n).transpose();
    else
      grad->setZero();
  }
  return n;
}

Eigen::RowVector3d cross_norm_gradient(const Vec3& g, const Vec3& j) {
  Eigen::RowVector3d grad;
  cross_norm_and_gradient(g, j, &grad);
  return grad;
}

double axis_residual(const Vec3& g_t, const Vec3& g_s, const Vec3& j_t, const Vec3& j_s) {
  return cross_norm_and_gradient(g_t, j_t, nullptr) - cross_norm_and_gradient(g_s, j_s, nullptr);
}

AxisPairLinearization AxisPairLinearization::at(const Eigen::Vector4d& psi) {
  AxisPairLinearization l;
  l.j_t = axis_from_spherical(psi[0], psi[1]);
  l.j_s = axis_from_spherical(psi[2], psi[3]);
  l.dj_t = axis_jacobian_spherical(psi[0], psi[1]);
  l.dj_s = axis_jacobian_spherical(psi[2], psi[3]);
  return l;
}

double axis_residual_and_jacobian(const Vec3& g_t, const Vec3& g_s,
                                  const AxisPairLinearization& axes, Eigen::RowVector4d* jac) {
  // Chain rule: d|g x j|/dj (eq. 11) times dj/d(phi, theta).
  Eigen::RowVector3d d_t, d_s;
  const double n_t = cross_norm_and_gradient(g_t, axes.j_t, jac ? &d_t : nullptr);
  const double n_s = cross_norm_and_gradient(g_s, axes.j_s, jac ? &d_s : nullptr);
  if (jac) {
    jac->head<2>() = d_t * axes.dj_t;
    jac->tail<2>() = -d_s * axes.dj_s;
  }
  return n_t - n_s;
}

double axis_residual_and_jacobian(const Vec3& g_t, const Vec3& g_s, const Eigen::Vector4d& psi,
                                  Eigen::RowVector4d* jac) {
  return axis_residual_and_jacobian(g_t, g_s, AxisPairLinearization::at(psi), jac);
}

double axial_residual_and_jacobian(const Vec3& a_t, const Vec3& a_s, double weight,
                                   const AxisPairLinearization& axes, Eigen::RowVector4d* jac) {
  if (jac) {
    jac->head<2>() = weight * a_t.transpose() * axes.dj_t;
    jac->tail<2>() = -weight * a_s.transpose() * axes.dj_s;
  }
  return weight * (a_t.dot(axes.j_t) - a_s.dot(axes.j_s));
}

}  // namespace jointflow
