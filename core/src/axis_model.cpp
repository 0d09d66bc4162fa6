#include "jointflow/axis_model.hpp"

#include "jointflow/spherical.hpp"

namespace jointflow {

double axis_residual(const Vec3& g_t, const Vec3& g_s, const Vec3& j_t, const Vec3& j_s) {
  return g_t.cross(j_t).norm() - g_s.cross(j_s).norm();
}

Eigen::RowVector3d cross_norm_gradient(const Vec3& g, const Vec3& j) {
  const Vec3 c = g.cross(j);
  const double n = c.norm();
  if (n < kAxisNormEpsilon) return Eigen::RowVector3d::Zero();
  return (c.cross(g) / n).transpose();
}

double axis_residual_and_jacobian(const Vec3& g_t, const Vec3& g_s, const Eigen::Vector4d& psi,
                                  Eigen::RowVector4d* jac) {
  const Vec3 j_t = axis_from_spherical(psi[0], psi[1]);
  const Vec3 j_s = axis_from_spherical(psi[2], psi[3]);
  const Vec3 c_t = g_t.cross(j_t), c_s = g_s.cross(j_s);
  const double n_t = c_t.norm(), n_s = c_s.norm();
  if (jac) {
    const Eigen::RowVector3d d_t =
        n_t < kAxisNormEpsilon ? Eigen::RowVector3d::Zero() : Eigen::RowVector3d((c_t.cross(g_t) / n_t).transpose());
    const Eigen::RowVector3d d_s =
        n_s < kAxisNormEpsilon ? Eigen::RowVector3d::Zero() : Eigen::RowVector3d((c_s.cross(g_s) / n_s).transpose());
    jac->head<2>() = d_t * axis_jacobian_spherical(psi[0], psi[1]);
    jac->tail<2>() = -d_s * axis_jacobian_spherical(psi[2], psi[3]);
  }
  return n_t - n_s;
}

Eigen::RowVector4d axis_residual_jacobian(const Vec3& g_t, const Vec3& g_s,
                                          const Eigen::Vector4d& psi) {
  Eigen::RowVector4d j;
  axis_residual_and_jacobian(g_t, g_s, psi, &j);
  return j;
}

}  // namespace jointflow
