#pragma once
// Spherical parametrisation of a unit axis (paper eq. 2):
//   j(phi, theta) = [cos(phi) cos(theta), cos(phi) sin(theta), sin(phi)],
//   phi in [-pi/2, pi/2] (inclination), theta in [0, 2 pi) (orientation).
#include <Eigen/Core>

#include "jointflow/types.hpp"

namespace jointflow {

struct SphericalAngles {
  double phi = 0.0;    // rad
  double theta = 0.0;  // rad
};

Vec3 axis_from_spherical(double phi, double theta);
// d j / d [phi, theta]: 3x2.
Eigen::Matrix<double, 3, 2> axis_jacobian_spherical(double phi, double theta);
// Inverse of axis_from_spherical for a unit (or any non-zero) vector.
SphericalAngles spherical_from_axis(const Vec3& j);

// Skew-symmetric cross-product matrix: skew(a) b = a x b.
inline Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

}  // namespace jointflow
