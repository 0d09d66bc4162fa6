#pragma once
// simulate(): synthetic IMU-pair data of a walking knee with exact ground truth.
//
// Conventions (all checked by tests/unit/sim_*_test.cpp):
// - Knee angle: flexion positive, 0 = straight leg, in degrees in the truth.
// - Joint axis j: unit vector in each sensor's frame, pointing LATERALLY (to the right for the
//   simulated right leg), i.e. segment -y. With this sign, for a rigid mounting,
//     d(angle)/dt = g_T . j_T - g_S . j_S     (rad/s),
//   so the trapezoid integral of (g_T.j_T - g_S.j_S) reproduces the flexion change.
// - Joint centre: the point where the hinge axis crosses the bone line (origin of the shank
//   frame, at thigh_length_m below the hip). o_i = R_i^T (p_sensor_i - p_knee), in metres in the
//   sensor frame. Any point on the axis is equally valid for the estimator: compare o modulo
//   (o_T + l j_T, o_S + l j_S), e.g. with shift_to_closest_point().
// - Gyro g = body angular velocity in the sensor frame; accelerometer a = R^T (p'' - g_world),
//   g_world = (0, 0, -9.81). Noise and constant biases are added after; `clean` holds the exact
//   signals and dgyr_* the exact angular accelerations (sensor frame, rad/s^2).
// - With wobble or during a slip the sensor moves relative to its segment; the truth (j, o) then
//   follows the instantaneous sensor pose.
#include <string>
#include <vector>

#include "jointflow/sim/sim_params.hpp"
#include "jointflow/status.hpp"
#include "jointflow/types.hpp"

namespace jointflow::sim {

struct SimEvent {
  enum class Kind { Standing, Slip, Turn, KneeSwing };
  Kind kind = Kind::Standing;
  Sensor sensor = Sensor::T;  // only meaningful for Slip
  double t_start_s = 0.0;     // s
  double t_end_s = 0.0;       // s
  double angle_deg = 0.0;     // deg: slip angle (Slip), heading change (Turn), amplitude
                              // (KneeSwing), 0 (Standing)
};
const char* kind_name(SimEvent::Kind k);  // "standing", "slip", "turn", "knee_swing"

struct SimResult {
  std::vector<ImuPairSample> samples;  // with noise and biases
  std::vector<ImuPairSample> clean;    // exact signals, no noise/bias
  std::vector<double> angle_deg;       // deg, true knee flexion per sample
  std::vector<double> rate_dps;        // deg/s, true knee flexion rate per sample
  std::vector<JointParams> truth;      // true j_t, j_s, o_t, o_s per sample (see conventions)
  std::vector<Vec3> dgyr_t, dgyr_s;    // rad/s^2, exact angular acceleration, sensor frames
  // By start time: standing phases (pelvis and thigh still; the shank too unless a knee swing
  // overlaps), slips, turns, knee swings.
  std::vector<SimEvent> events;
  Mat3 mount_t = Mat3::Identity();     // R_mount used for T (see SimParams)
  Mat3 mount_s = Mat3::Identity();
};

// Runs the simulation. Invalid parameters give Status::invalid naming the field.
Result<SimResult> simulate(const SimParams& p);

// Seel et al.'s normalisation of o: moves both o_i along their axes to the point of the hinge axis
// closest to the two sensors, o_i - j_i (o_T.j_T + o_S.j_S) / 2. Use it on truth and estimate
// before comparing o.
JointParams shift_to_closest_point(const JointParams& jp);

// Truth CSV: header "t,j_t_x,j_t_y,j_t_z,j_s_x,j_s_y,j_s_z,o_t_x,o_t_y,o_t_z,o_s_x,o_s_y,o_s_z,
// angle_deg"; t in s, o in m, angle in deg.
Status write_truth_csv(const std::string& path, const SimResult& r);
// Events CSV: header "kind,sensor,t_start_s,t_end_s,angle_deg"; kind standing|slip|turn|knee_swing, sensor
// T|S for slips and empty otherwise.
Status write_events_csv(const std::string& path, const SimResult& r);

}  // namespace jointflow::sim
