#pragma once
// The basis (x, y) of a sensor's joint plane, used for the accelerometer angle (eqs. 4-5).
// The paper recomputes x = j x c after every fit, which moves the angle's zero whenever j moves
// (docs/METHOD.md trap 5). Here x is carried over: projected onto the new plane and renormalised.
#include "jointflow/types.hpp"

namespace jointflow {

struct PlaneBasis {
  Vec3 x = Vec3::UnitX();
  Vec3 y = Vec3::UnitY();
  bool valid = false;

  // First basis for axis j: x = j x c, with c the canonical axis least parallel to j.
  static PlaneBasis initial(const Vec3& j);
  // Basis for the new axis j keeping x as close as possible to the previous x.
  PlaneBasis carried_to(const Vec3& j) const;
  // Basis for the new axis j_new turned by the smallest rotation taking j_old to j_new. A sensor
  // slip turns the sensor about an axis across the hinge (a strap turning about the segment's
  // long axis): that rotation is then exactly the smallest one between the old and the new j, so
  // the turned basis points where the old one pointed on the segment and the accelerometer angle
  // keeps its zero. Projecting instead (carried_to) distorts the in-plane direction by up to the
  // slip angle's cosine (12 deg for a 50 deg slip). Falls back to carried_to for opposite axes.
  PlaneBasis rotated_to(const Vec3& j_old, const Vec3& j_new) const;
  // (a.x, a.y)
  Eigen::Vector2d project(const Vec3& a) const { return {a.dot(x), a.dot(y)}; }
};

// Signed angle from u_t to u_s (atan2 of cross and dot), in (-pi, pi].
double signed_plane_angle(const Eigen::Vector2d& u_t, const Eigen::Vector2d& u_s);
// The value equal to `angle` modulo 2 pi that is closest to `reference`.
double unwrap_near(double angle, double reference);

}  // namespace jointflow
