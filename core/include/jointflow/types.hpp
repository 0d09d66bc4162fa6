#pragma once
// Plain data shared by every part of the estimator. SI units throughout.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace jointflow {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// One time step of both sensors of a joint, already paired and converted to SI units.
// T = proximal segment (thigh), S = distal segment (shank). Vectors are in each sensor's own frame.
struct ImuPairSample {
  double t = 0.0;             // s, monotonically increasing
  Vec3 gyr_t = Vec3::Zero();  // rad/s
  Vec3 acc_t = Vec3::Zero();  // m/s^2, specific force (includes gravity)
  Vec3 gyr_s = Vec3::Zero();  // rad/s
  Vec3 acc_s = Vec3::Zero();  // m/s^2
};

// The kinematic parameters of one hinge joint, as seen from each sensor.
struct JointParams {
  Vec3 j_t = Vec3::UnitZ();  // unit joint axis in the T sensor frame
  Vec3 j_s = Vec3::UnitZ();  // unit joint axis in the S sensor frame
  Vec3 o_t = Vec3::Zero();   // m, sensor T position relative to the joint centre, T frame
  Vec3 o_s = Vec3::Zero();   // m, sensor S position relative to the joint centre, S frame
};

}  // namespace jointflow
