#include "jointflow/plane_basis.hpp"

#include <cmath>

namespace jointflow {

PlaneBasis PlaneBasis::initial(const Vec3& j_in) {
  const Vec3 j = j_in.normalized();
  // c = the canonical axis least parallel to j (the paper fixes c = [1,0,0], which fails for j
  // along x).
  Eigen::Index k = 0;
  j.cwiseAbs().minCoeff(&k);
  const Vec3 c = Vec3::Unit(k);
  PlaneBasis b;
  b.x = j.cross(c).normalized();
  b.y = j.cross(b.x);
  b.valid = true;
  return b;
}

PlaneBasis PlaneBasis::carried_to(const Vec3& j_in) const {
  const Vec3 j = j_in.normalized();
  if (!valid) return initial(j);
  Vec3 x_new = x - x.dot(j) * j;
  if (x_new.norm() < 0.2) {
    // The old x is nearly along the new axis (a large change of j): carry y instead.
    Vec3 y_new = y - y.dot(j) * j;
    if (y_new.norm() < 1e-6) return initial(j);
    y_new.normalize();
    PlaneBasis b;
    b.y = y_new;
    b.x = y_new.cross(j);
    b.valid = true;
    return b;
  }
  PlaneBasis b;
  b.x = x_new.normalized();
  b.y = j.cross(b.x);
  b.valid = true;
  return b;
}

PlaneBasis PlaneBasis::rotated_to(const Vec3& j_old_in, const Vec3& j_new_in) const {
  const Vec3 a = j_old_in.normalized(), b = j_new_in.normalized();
  const double c = a.dot(b);
  if (!valid || !(c > -0.9)) return carried_to(b);
  // Rodrigues for the rotation taking a to b: R = I + [k]x + [k]x^2 / (1 + c), k = a x b.
  const Vec3 k = a.cross(b);
  auto turn = [&](const Vec3& v) { return Vec3(v + k.cross(v) + k.cross(k.cross(v)) / (1.0 + c)); };
  Vec3 x_new = turn(x);
  x_new -= x_new.dot(b) * b;  // rounding only
  if (x_new.norm() < 1e-9) return carried_to(b);
  PlaneBasis out;
  out.x = x_new.normalized();
  out.y = b.cross(out.x);
  out.valid = true;
  return out;
}

double signed_plane_angle(const Eigen::Vector2d& u_t, const Eigen::Vector2d& u_s) {
  const double cross = u_t.x() * u_s.y() - u_t.y() * u_s.x();
  const double dot = u_t.dot(u_s);
  return std::atan2(cross, dot);
}

double unwrap_near(double angle, double reference) {
  const double two_pi = 2.0 * M_PI;
  return angle + two_pi * std::round((reference - angle) / two_pi);
}

}  // namespace jointflow
