#pragma once
// The kinematic model of the walking right leg: world poses of pelvis, thigh, shank and both
// sensors as smooth functions of time, each with exact first and second time derivatives.
//
// Construction draws everything random (mounting, turn schedule, wobble spectra, gait
// variability) from the seed, so evaluate(t) is a pure, deterministic function of t.
#include <array>
#include <vector>

#include "jointflow/sim/jet.hpp"
#include "jointflow/sim/sim_params.hpp"

namespace jointflow::sim {

// One planned heading change of the pelvis.
struct Turn {
  double t_s = 0.0;         // s, start
  double duration_s = 0.0;  // s
  double angle_deg = 0.0;   // deg, about world +z (positive = turn left)
};

// The state of everything at one instant. Rotations map body -> world.
struct KinematicState {
  double t = 0.0;               // s
  Jet knee;                     // rad, knee flexion (positive = flexed, 0 = straight)
  Jet gait;                     // 1, gait amplitude in [0, 1] (0 = standing still)
  JetMat r_pelvis, r_thigh, r_shank;
  JetVec p_pelvis;              // m, world
  JetVec p_knee;                // m, world, knee centre (on the hinge axis, on the bone line)
  JetMat r_sensor_t, r_sensor_s;  // sensor -> world
  JetVec p_sensor_t, p_sensor_s;  // m, world
};

class KneeModel {
 public:
  // p must satisfy validate(p).
  explicit KneeModel(const SimParams& p);

  KinematicState evaluate(double t) const;

  const std::vector<Turn>& turns() const { return turns_; }
  const SimParams& params() const { return p_; }
  // R_mount of each sensor (cuff frame -> sensor frame orientation), as used.
  const Mat3& mount(Sensor s) const { return s == Sensor::T ? mount_t_ : mount_s_; }

 private:
  // A sum of sinusoids: sum_k a_k sin(2 pi f_k t + phi_k), with exact derivatives.
  struct Spectrum {
    std::vector<double> amp, freq_hz, phase;
    Jet at(double t) const;
  };
  struct Wobble {
    std::array<Spectrum, 3> rot;    // rad, about cuff x, y, z
    std::array<Spectrum, 3> trans;  // m, along cuff x, y, z
  };

  Jet gait_amplitude(double t) const;
  Jet heading(double t) const;
  Jet slip_angle(Sensor s, double t) const;
  Jet slip_shift(Sensor s, double t) const;  // m, along the segment's long axis
  Jet knee_swing_deg(double t) const;
  Vec3 path_position(double t) const;  // m, integral of the horizontal walking velocity
  Vec3 walk_velocity(double t) const;  // m/s
  void sensor_pose(Sensor s, double t, const Jet& gait, const JetMat& r_seg, const JetVec& p_knee,
                   JetMat* r_out, JetVec* p_out) const;

  SimParams p_;
  Mat3 mount_t_ = Mat3::Identity(), mount_s_ = Mat3::Identity();
  std::vector<Turn> turns_;
  Wobble wobble_t_, wobble_s_;
  Spectrum variability_;               // 1, slow relative amplitude modulation of hip/knee
  double stride_hz_ = 1.0;             // Hz
  double path_step_s_ = 0.05;          // s, grid of the precomputed path integral
  std::vector<Vec3> path_cum_;         // m, path_position at k * path_step_s_
};

}  // namespace jointflow::sim
