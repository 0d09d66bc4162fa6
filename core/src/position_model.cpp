#include "jointflow/position_model.hpp"

#include "jointflow/spherical.hpp"

namespace jointflow {
namespace {
// Gamma(o) = M o with M = [g]x^2 + [g_dot]x.
Mat3 rotational_matrix(const Vec3& g, const Vec3& g_dot) {
  const Mat3 sg = skew(g);
  return sg * sg + skew(g_dot);
}
}  // namespace

Vec3 rotational_acceleration(const Vec3& g, const Vec3& g_dot, const Vec3& o) {
  return g.cross(g.cross(o)) + g_dot.cross(o);
}

double position_residual(const Vec3& a_t, const Vec3& g_t, const Vec3& dg_t, const Vec3& o_t,
                         const Vec3& a_s, const Vec3& g_s, const Vec3& dg_s, const Vec3& o_s) {
  return joint_centre_acceleration(a_t, g_t, dg_t, o_t).norm() -
         joint_centre_acceleration(a_s, g_s, dg_s, o_s).norm();
}

// |a~| = |a - M o|  =>  d|a~|/do = -(a~/|a~|)^T M.
// (The paper's eq. 13 writes +(([g]x^2 - [g_dot]x) a~/|a~|)^T, which equals +(a~/|a~|)^T M: the
//  opposite sign. The finite-difference test in tests/unit/jacobians_test.cpp settles it.)
double centre_norm_and_gradient(const Vec3& a, const Vec3& g, const Vec3& g_dot, const Vec3& o,
                                Eigen::RowVector3d* grad) {
  const Mat3 m = rotational_matrix(g, g_dot);
  const Vec3 at = a - m * o;
  const double n = at.norm();
  if (grad) {
    if (n < 1e-12)
      grad->setZero();  // the norm's gradient is undefined at zero; a zero row adds nothing
    else
      *grad = -(at / n).transpose() * m;
  }
  return n;
}

Eigen::RowVector3d centre_norm_gradient(const Vec3& a, const Vec3& g, const Vec3& g_dot,
                                        const Vec3& o) {
  Eigen::RowVector3d grad;
  centre_norm_and_gradient(a, g, g_dot, o, &grad);
  return grad;
}

double position_residual_and_jacobian(const Vec3& a_t, const Vec3& g_t, const Vec3& dg_t,
                                      const Vec3& o_t, const Vec3& a_s, const Vec3& g_s,
                                      const Vec3& dg_s, const Vec3& o_s,
                                      Eigen::Matrix<double, 1, 6>* jac) {
  Eigen::RowVector3d d_t, d_s;
  const double n_t = centre_norm_and_gradient(a_t, g_t, dg_t, o_t, jac ? &d_t : nullptr);
  const double n_s = centre_norm_and_gradient(a_s, g_s, dg_s, o_s, jac ? &d_s : nullptr);
  if (jac) {
    jac->head<3>() = d_t;
    jac->tail<3>() = -d_s;
  }
  return n_t - n_s;
}

}  // namespace jointflow
