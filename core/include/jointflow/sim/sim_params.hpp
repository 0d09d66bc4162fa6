#pragma once
// Everything that configures the knee simulator, with units and defaults on every field.
//
// World frame: x forward at t = 0, y left, z up; gravity (0, 0, -9.81) m/s^2.
// The simulated leg is a RIGHT leg. Segment frames (thigh and shank) in the neutral standing pose:
// x anterior (forward), y left (= medial for the right leg), z up along the bone line. The knee
// is a pure hinge about the common segment y axis: R_shank = R_thigh * Ry(knee_flexion).
#include <cstdint>
#include <string>
#include <vector>

#include "jointflow/status.hpp"
#include "jointflow/types.hpp"

namespace jointflow::sim {

enum class Sensor { T, S };  // T = thigh (proximal), S = shank (distal)

// The sensor's cuff turns about its segment's long axis (bone line): both the sensor orientation
// and its position on the circumference rotate by angle_deg, smoothly (C2 quintic) over duration_s.
struct SlipEvent {
  double t_s = 0.0;         // s, start of the slip
  Sensor sensor = Sensor::T;
  double angle_deg = 0.0;   // deg, about the segment +z (up) axis, right-hand rule
  double duration_s = 0.2;  // s, time the slip takes (> 0)
  // m, the cuff also moves along the segment's long axis (+z, towards the hip) by this much
  // during the slip: a strap that slides as well as turns (issue 13: "-35 deg plus 2 cm").
  double shift_m = 0.0;
};

// A standing pause in the middle of the walk. The gait fades out over gait_ramp_s before t_s,
// the leg is completely still during [t_s, t_s + duration_s], and the gait fades back in after.
struct PauseEvent {
  double t_s = 0.0;         // s, start of the still interval
  double duration_s = 5.0;  // s, length of the still interval
};

// Knee-only motion: with the thigh held still the knee flexes by
// amplitude_deg * (1 - cos(2 pi freq_hz (t - t_s))) / 2 on top of the standing angle, faded in
// and out over min(0.5 s, duration_s / 4). Place it inside a standing phase (a pause or the initial
// standing): then all motion is about the hinge axis only, which does not determine j.
struct KneeSwingEvent {
  double t_s = 0.0;             // s, start
  double duration_s = 5.0;      // s
  double amplitude_deg = 40.0;  // deg, peak extra flexion
  double freq_hz = 0.5;         // Hz
};

struct SimParams {
  // --- Sampling ---
  double rate_hz = 100.0;    // Hz, sample rate of both sensors (synchronous)
  double duration_s = 90.0;  // s, samples at t = k / rate_hz for t < duration_s
  std::uint64_t seed = 1;    // seeds mounting (if random), turns, wobble, gait variability, noise

  // --- Activity ---
  double standing_s = 0.0;            // s, standing completely still at the start (0 = walk at t=0)
  std::vector<PauseEvent> pauses;     // standing pauses mid-run (activity mix)
  double gait_ramp_s = 1.0;           // s, fade between standing and walking (gait amplitude 0..1)
  double knee_standing_deg = 2.0;     // deg, knee flexion while standing
  std::vector<KneeSwingEvent> knee_swings;  // knee-only motion (thigh still), see KneeSwingEvent

  // --- Gait (pelvis) ---
  double cadence_spm = 110.0;         // steps/min (one stride = two steps)
  double walk_speed_mps = 1.3;        // m/s, forward pelvis speed while walking
  double pelvis_height_m = 0.95;      // m, pelvis centre height (only affects positions)
  double pelvis_bob_vert_m = 0.02;    // m, vertical pelvis oscillation amplitude (2x per stride)
  double pelvis_bob_lat_m = 0.02;     // m, lateral pelvis sway amplitude (1x per stride)
  double pelvis_yaw_deg = 4.0;        // deg, pelvis rotation amplitude about vertical
  double pelvis_obliquity_deg = 3.0;  // deg, pelvis roll amplitude
  double pelvis_tilt_deg = 2.0;       // deg, pelvis pitch amplitude (2x per stride)
  // Turns (heading changes) while walking: one every turn_interval_s on average (0 = walk
  // straight), angle uniform in [turn_min_deg, turn_max_deg] with random sign, C2 over
  // turn_duration_s. Turns that would overlap a standing phase are dropped.
  double turn_interval_s = 12.0;      // s
  double turn_min_deg = 45.0;         // deg
  double turn_max_deg = 180.0;        // deg
  double turn_duration_s = 1.5;       // s

  // --- Gait (hip, right leg, relative to pelvis) ---
  double hip_flex_mean_deg = 10.0;    // deg, mean hip flexion during gait (flexion = thigh forward)
  double hip_flex_amp_deg = 20.0;     // deg, hip flexion amplitude (peak ~ late swing)
  double hip_abd_amp_deg = 5.0;       // deg, hip abduction amplitude (abduction = thigh outward)
  double hip_rot_amp_deg = 5.0;       // deg, hip internal/external rotation amplitude
  double hip_offset_m = 0.09;         // m, lateral distance from pelvis centre to the hip joint

  // --- Gait (knee flexion profile over the stride; flexion positive, 0 = straight leg) ---
  // knee(s) = knee_min_deg + loading bump (~15 % of stride) + swing bump (~72 % of stride).
  double knee_min_deg = 2.0;          // deg, flexion in mid/terminal stance
  double knee_loading_deg = 5.0;      // deg, extra flexion of the loading-response bump
  double knee_swing_peak_deg = 60.0;  // deg, peak flexion in swing (absolute)
  double gait_variability = 0.05;     // fraction, slow random stride-to-stride amplitude change

  // --- Segments ---
  double thigh_length_m = 0.45;  // m, hip to knee centre
  double shank_length_m = 0.43;  // m, knee centre to ankle (only bounds the shank sensor distance)

  // --- Sensor mounting ---
  // Position: on the segment, dist_*_m from the knee centre along the bone line (towards the hip
  // for T, towards the ankle for S), radial_*_m away from the bone line at azimuth azimuth_*_deg
  // about the segment z axis (0 = anterior/+x, +90 = medial/+y, -90 = lateral for the right leg).
  double dist_t_m = 0.20;        // m
  double dist_s_m = 0.15;        // m
  double radial_t_m = 0.07;      // m
  double radial_s_m = 0.05;      // m
  double azimuth_t_deg = -60.0;  // deg (front-lateral thigh)
  double azimuth_s_deg = 20.0;   // deg (front-medial tibia)
  // Orientation: R_segment_sensor = Rz(azimuth + slip) * R_mount. With R_mount = I the sensor
  // x points radially out of the limb, y tangentially, z up along the bone. random_mount draws
  // each R_mount uniformly over SO(3) from the seed; otherwise R_mount = exp([mount_rotvec_*]x).
  bool random_mount = true;
  Vec3 mount_rotvec_t = Vec3::Zero();  // rad, rotation vector (used when random_mount == false)
  Vec3 mount_rotvec_s = Vec3::Zero();  // rad

  // --- Soft tissue (0 = rigid) ---
  // Extra sensor rotation relative to the cuff: per axis a sum of sinusoids with random
  // frequencies in [wobble_min_hz, wobble_max_hz], RMS wobble_deg while walking, scaled by the
  // gait amplitude (so zero while standing). Matching translation, RMS wobble_trans_m_per_deg
  // per degree of wobble_deg, per axis.
  double wobble_deg = 0.0;               // deg RMS per axis
  double wobble_min_hz = 3.0;            // Hz
  double wobble_max_hz = 15.0;           // Hz
  double wobble_trans_m_per_deg = 1e-3;  // m RMS per deg of wobble_deg

  // --- Slips ---
  std::vector<SlipEvent> slips;

  // --- Sensor errors (added after the exact kinematics) ---
  double gyr_noise = 0.0;              // rad/s, white noise std per axis per sample
  double acc_noise = 0.0;              // m/s^2, white noise std per axis per sample
  Vec3 gyr_bias_t = Vec3::Zero();      // rad/s, constant gyro bias of T (sensor frame)
  Vec3 gyr_bias_s = Vec3::Zero();      // rad/s
  Vec3 acc_bias_t = Vec3::Zero();      // m/s^2, constant accelerometer bias of T (sensor frame)
  Vec3 acc_bias_s = Vec3::Zero();      // m/s^2
};

// Checks ranges and consistency (positive rate/duration, slip durations, distances within the
// segments, ...). The message names the offending field.
Status validate(const SimParams& p);

inline const char* sensor_name(Sensor s) { return s == Sensor::T ? "T" : "S"; }

}  // namespace jointflow::sim
