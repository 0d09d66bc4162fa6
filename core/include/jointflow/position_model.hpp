#pragma once
// Joint-position constraint (paper eqs. 6-7) and its Jacobian (eqs. 12-13):
//   Gamma(o) = g x (g x o) + g_dot x o                 (radial + tangential acceleration)
//   a~ = a - Gamma(o)                                   (acceleration moved to the joint centre)
//   e_o = |a~_T| - |a~_S|
// o is the sensor position relative to the joint centre in the sensor frame (m).
#include <Eigen/Core>

#include "jointflow/types.hpp"

namespace jointflow {

Vec3 rotational_acceleration(const Vec3& g, const Vec3& g_dot, const Vec3& o);  // Gamma, m/s^2
inline Vec3 joint_centre_acceleration(const Vec3& a, const Vec3& g, const Vec3& g_dot,
                                      const Vec3& o) {
  return a - rotational_acceleration(g, g_dot, o);
}

double position_residual(const Vec3& a_t, const Vec3& g_t, const Vec3& dg_t, const Vec3& o_t,
                         const Vec3& a_s, const Vec3& g_s, const Vec3& dg_s, const Vec3& o_s);

// |a~| with a~ = a - Gamma(o), and d|a~| / d o (eq. 13; sign as derived in the .cpp), zero where
// |a~| < 1e-12. The one place this gradient is written; `grad` may be null.
double centre_norm_and_gradient(const Vec3& a, const Vec3& g, const Vec3& g_dot, const Vec3& o,
                                Eigen::RowVector3d* grad);
Eigen::RowVector3d centre_norm_gradient(const Vec3& a, const Vec3& g, const Vec3& g_dot,
                                        const Vec3& o);

// d e_o / d [o_T, o_S], 1x6 (eq. 12). Returns e_o.
double position_residual_and_jacobian(const Vec3& a_t, const Vec3& g_t, const Vec3& dg_t,
                                      const Vec3& o_t, const Vec3& a_s, const Vec3& g_s,
                                      const Vec3& dg_s, const Vec3& o_s,
                                      Eigen::Matrix<double, 1, 6>* jac);

}  // namespace jointflow
