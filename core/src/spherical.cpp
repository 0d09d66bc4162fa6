#include "jointflow/spherical.hpp"

#include <algorithm>
#include <cmath>

namespace jointflow {

Vec3 axis_from_spherical(double phi, double theta) {
  const double cp = std::cos(phi), sp = std::sin(phi);
  return {cp * std::cos(theta), cp * std::sin(theta), sp};
}

Eigen::Matrix<double, 3, 2> axis_jacobian_spherical(double phi, double theta) {
  const double cp = std::cos(phi), sp = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  Eigen::Matrix<double, 3, 2> d;
  d << -sp * ct, -cp * st,  //
      -sp * st, cp * ct,    //
      cp, 0.0;
  return d;
}

SphericalAngles spherical_from_axis(const Vec3& j) {
  const Vec3 u = j.normalized();
  SphericalAngles a;
  a.phi = std::asin(std::clamp(u.z(), -1.0, 1.0));
  a.theta = std::atan2(u.y(), u.x());
  if (a.theta < 0.0) a.theta += 2.0 * M_PI;
  return a;
}

}  // namespace jointflow
