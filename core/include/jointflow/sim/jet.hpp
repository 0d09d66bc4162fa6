#pragma once
// Second-order time jets: a quantity together with its exact first and second time derivatives.
//
// The simulator builds every pose as a composition of smooth functions of time. Carrying
// (value, d/dt, d²/dt²) through each operation with the product and chain rules gives the
// angular velocities, angular accelerations and linear accelerations analytically, so the
// synthetic gyro/accelerometer signals have no finite-difference error at all.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "jointflow/types.hpp"

namespace jointflow::sim {

// A scalar function of time at one instant: f(t), f'(t), f''(t).
struct Jet {
  double v = 0.0;
  double d = 0.0;
  double dd = 0.0;

  static Jet constant(double c) { return {c, 0.0, 0.0}; }
  static Jet time(double t) { return {t, 1.0, 0.0}; }  // the identity function t -> t
};

inline Jet operator+(const Jet& a, const Jet& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
inline Jet operator-(const Jet& a, const Jet& b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
inline Jet operator-(const Jet& a) { return {-a.v, -a.d, -a.dd}; }
inline Jet operator*(double k, const Jet& a) { return {k * a.v, k * a.d, k * a.dd}; }
inline Jet operator*(const Jet& a, double k) { return k * a; }
inline Jet operator+(const Jet& a, double k) { return {a.v + k, a.d, a.dd}; }
inline Jet operator*(const Jet& a, const Jet& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}

// Chain rule for y = f(x(t)) given f(x), f'(x), f''(x).
inline Jet chain(const Jet& x, double f, double df, double ddf) {
  return {f, df * x.d, ddf * x.d * x.d + df * x.dd};
}
inline Jet sin(const Jet& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return chain(x, s, c, -s);
}
inline Jet cos(const Jet& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return chain(x, c, -s, -c);
}
inline Jet exp(const Jet& x) {
  const double e = std::exp(x.v);
  return chain(x, e, e, e);
}

// A vector function of time (world or body coordinates, whatever the caller says).
struct JetVec {
  Vec3 v = Vec3::Zero();
  Vec3 d = Vec3::Zero();
  Vec3 dd = Vec3::Zero();

  static JetVec constant(const Vec3& c) { return {c, Vec3::Zero(), Vec3::Zero()}; }
  static JetVec from(const Jet& x, const Jet& y, const Jet& z) {
    return {Vec3(x.v, y.v, z.v), Vec3(x.d, y.d, z.d), Vec3(x.dd, y.dd, z.dd)};
  }
};

inline JetVec operator+(const JetVec& a, const JetVec& b) {
  return {a.v + b.v, a.d + b.d, a.dd + b.dd};
}
inline JetVec operator-(const JetVec& a, const JetVec& b) {
  return {a.v - b.v, a.d - b.d, a.dd - b.dd};
}
inline JetVec operator*(const Jet& k, const JetVec& a) {
  return {k.v * a.v, k.d * a.v + k.v * a.d, k.dd * a.v + 2.0 * k.d * a.d + k.v * a.dd};
}

// A matrix function of time; used for rotation matrices R(t) and their derivatives.
struct JetMat {
  Mat3 v = Mat3::Identity();
  Mat3 d = Mat3::Zero();
  Mat3 dd = Mat3::Zero();

  static JetMat constant(const Mat3& c) { return {c, Mat3::Zero(), Mat3::Zero()}; }
};

inline JetMat operator*(const JetMat& a, const JetMat& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
inline JetVec operator*(const JetMat& a, const JetVec& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}

inline Mat3 skew(const Vec3& u) {
  Mat3 k;
  k << 0.0, -u.z(), u.y(), u.z(), 0.0, -u.x(), -u.y(), u.x(), 0.0;
  return k;
}
// Inverse of skew() for a (numerically) skew-symmetric matrix; uses the antisymmetric part.
inline Vec3 vee(const Mat3& m) {
  return 0.5 * Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

// Rotation by a time-varying angle about a FIXED unit axis u: R = exp(angle [u]x).
// Since [u]x commutes with R: R' = angle' [u]x R, R'' = (angle'' [u]x + angle'^2 [u]x^2) R.
inline JetMat rot_axis(const Vec3& u, const Jet& angle) {
  const Mat3 k = skew(u);
  const Mat3 r = Eigen::AngleAxisd(angle.v, u).toRotationMatrix();
  return {r, angle.d * k * r, (angle.dd * k + angle.d * angle.d * k * k) * r};
}

// Body-frame angular velocity of a rotation jet R(t) (body -> world): omega_b = vee(R^T R').
inline Vec3 body_rate(const JetMat& r) { return vee(r.v.transpose() * r.d); }
// Body-frame angular acceleration: d/dt vee(R^T R') = vee(R'^T R' + R^T R''); the first term is
// symmetric, so only the antisymmetric part of R^T R'' contributes. Equals R^T (world accel).
inline Vec3 body_rate_dot(const JetMat& r) { return vee(r.v.transpose() * r.dd); }

// Quintic "smootherstep" 0 -> 1 on x in [0, 1], C2 at both ends (zero velocity and acceleration),
// applied to x(t) = (t - t0) / duration. Before t0 it is 0, after t0 + duration it is 1.
inline Jet smootherstep(double t, double t0, double duration) {
  if (duration <= 0.0) return Jet::constant(t >= t0 ? 1.0 : 0.0);
  const double x = (t - t0) / duration;
  if (x <= 0.0) return Jet::constant(0.0);
  if (x >= 1.0) return Jet::constant(1.0);
  const double f = x * x * x * (x * (6.0 * x - 15.0) + 10.0);
  const double df = 30.0 * x * x * (x - 1.0) * (x - 1.0);
  const double ddf = 60.0 * x * (2.0 * x * x - 3.0 * x + 1.0);
  return {f, df / duration, ddf / (duration * duration)};
}

}  // namespace jointflow::sim
