#pragma once
// Accelerometer joint angle (eqs. 4-6, signed): both joint-centre accelerations projected onto
// their joint planes, and the signed angle from u_T to u_S. Its rate equals g_T.j_T - g_S.j_S
// when the joint-centre acceleration is fixed in the world, matching the gyroscope angle (eq. 1).
#include <vector>

#include "jointflow/gyro_derivative.hpp"
#include "jointflow/plane_basis.hpp"
#include "jointflow/types.hpp"
#include "jointflow/window_fit.hpp"

namespace jointflow {

// Raw signed angle in (-pi, pi], rad.
double accel_angle(const DerivedSample& d, const JointParams& p, const PlaneBasis& b_t,
                   const PlaneBasis& b_s);
// g_T.j_T - g_S.j_S, rad/s.
inline double relative_rate(const ImuPairSample& sample, const JointParams& p) {
  return sample.gyr_t.dot(p.j_t) - sample.gyr_s.dot(p.j_s);
}
// One trapezoid step of the gyro angle, rad: the mean of two consecutive relative rates (rad/s)
// over the time between their samples (s). Every gyro-angle integral uses this one step, so the
// fitter's angle series, the fusion's re-anchoring and its smoothing prefill agree to the bit.
inline double trapezoid_step(double rate, double prev_rate, double dt) { return 0.5 * (rate + prev_rate) * dt; }

// Gyro angle (trapezoid rule, starting at 0) and unwrapped accelerometer angle over a span.
struct AngleSeries {
  std::vector<double> gyro;  // rad
  std::vector<double> acc;   // rad, unwrapped
};
AngleSeries angle_series(const SampleSpan& w, const JointParams& p, const PlaneBasis& b_t,
                         const PlaneBasis& b_s);

}  // namespace jointflow
