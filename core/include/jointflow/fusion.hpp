#pragma once
// AngleFusion: gyroscope angle (trapezoid rule), signed accelerometer angle in a carried-over
// plane basis, and the complementary Kalman filter of the paper's Algorithm 1.
//
// push() delays by two samples (for g_dot in the accelerometer correction); adopt() installs the
// update of the boundary that ended at the last sample output, so it takes effect from the next
// output. This is the only way parameters change, in the offline tool and in the services alike.
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "jointflow/angle_status.hpp"
#include "jointflow/complementary_filter.hpp"
#include "jointflow/fitter.hpp"
#include "jointflow/fusion_state.hpp"
#include "jointflow/gyro_derivative.hpp"
#include "jointflow/params_update.hpp"
#include "jointflow/plane_basis.hpp"
#include "jointflow/sample_window.hpp"
#include "jointflow/zero_calibration.hpp"
#include "jointflow/zero_command.hpp"

namespace jointflow {

struct FusionParams {
  double ckf_q = 5e-6;   // rad^2, process noise of the angle error (paper: 5e-6)
  double ckf_r = 0.2;    // rad^2, accelerometer-angle noise (paper: 0.2)
  double ckf_p0 = 1.0;   // initial error variance (paper: 1)
  // s, the step ckf_q is meant for. Q of each step is ckf_q (dt / ckf_dt_ref_s)^2, which keeps the
  // filter's time constant in seconds at any rate (the paper's constants are per sample at
  // 100 Hz). Measured at 1 kHz (window 5000): 1.4 -> 0.25 deg RMSE; 100 Hz unchanged, real
  // recordings (40 / 125 Hz) within 0.03 deg. 0 = the same Q every step (the paper).
  double ckf_dt_ref_s = 0.01;
  // R is scaled by (9.81 / m)^2 where m is the smaller in-plane joint-centre acceleration (m/s^2),
  // floored at this value; the paper's fixed R is the case m = 1 g.
  double min_in_plane_acc = 0.5;  // m/s^2
  // s, time constant of the running innovation variance; R is raised to it when larger. 0 = off.
  double adaptive_r_tau_s = 2.0;
  // s, length of the centred moving mean of the in-plane joint-centre accelerations from which the
  // complementary filter's accelerometer angle is taken; the filter then compares it with the gyro
  // angle at the centre of that span (a delay of half the span, harmless for the slowly varying
  // correction it estimates). Soft-tissue wobble (3-15 Hz) makes single-sample accelerometer
  // angles useless (tens of degrees RMS at 1 deg wobble); the mean removes most of it before the
  // nonlinear angle is taken. Each sample's vector is first turned into the centre sample's frame
  // with the gyro (see FusionState::SmoothEntry), so rigid motion gives no lag or curvature error.
  // Measured (docs/ACCURACY.md): 1 deg wobble 1.8-3.5 -> 1.6-2.0 deg RMSE; rigid and real
  // recordings within +-0.02 deg. 0 = one sample (the paper). The angle_acc output stays the
  // single-sample angle.
  double acc_smoothing_s = 0.3;
  // s, buffered samples the filter runs over when the first parameters arrive, before its first
  // output (issue 13, "no transient after the first fit"). Without it the filter starts at the
  // first output with P0, follows the accelerometer angle closely for its first seconds, and
  // shows that angle's gait-band error (at 1 kHz: 4.4 deg peaks, 1.3 deg RMS over the first 4 s).
  // The warm-up replays the newest `warm_up_s` of the history (standing included) through the
  // same steps as live samples, so the first output is the filter's state as if these parameters
  // had been known since then. Bounded by the history (history_s). 0 = start at the first output.
  double warm_up_s = 10.0;
  // Samples kept for slip re-anchoring and the zero reference (>= window). 0 = `history_s` at the
  // data's rate (sample_rate.hpp), at least 2048 (the former fixed default: 20 s at 100 Hz).
  int history = 0;
  double history_s = 20.0;  // s, the history when `history` is 0
};

// Checks a parameter set (every numeric field against fusion_param_ranges()); the CLIs and the
// config loader report its message.
Status validate(const FusionParams& p);
// The range of every numeric FusionParams field, by field name (history bounds the memory of one
// joint's fusion: 500000 samples are about 0.2 GB).
const std::vector<ParamRange>& fusion_param_ranges();

struct AngleOutput {
  std::uint64_t index = 0;     // sample index in the stream
  double t = 0.0;              // s
  double angle = std::numeric_limits<double>::quiet_NaN();        // rad, alpha = gyro + dAlpha
  double angle_gyro = std::numeric_limits<double>::quiet_NaN();   // rad
  double angle_acc = std::numeric_limits<double>::quiet_NaN();    // rad, unwrapped
  // rad, 1-sigma of `angle` (angle_uncertainty.hpp): the filter's error and the gyro angle's fast
  // error; not the arbitrary constant of an uncalibrated zero. NaN while initialising.
  double sigma = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t params_version = 0;
  AngleStatus status = AngleStatus::Initialising;  // decide_angle_status() (angle_status.hpp)
  bool zero_settled = false;   // the zero reference offset is applied
  ZeroSource zero_source = ZeroSource::Uncalibrated;  // what made the zero in use
  std::string lost_sensors;    // SensorLost: the sensors not heard, joined by '+' (else empty)
};
// The status as written in the angle CSV: angle_status_label(a.status, a.lost_sensors).
std::string status_label(const AngleOutput& a);

class AngleFusion {
 public:
  // `zero`: the joint's zero (PipelineParams::zero): an explicit neutral pose and/or the
  // automatic standing calibration that make the output absolute (zero_calibration.hpp).
  AngleFusion(const FusionParams& params, const JointZero& zero);

  std::optional<AngleOutput> push(const ImuPairSample& sample);
  std::vector<AngleOutput> finish();
  // End of stream, one sample at a time, so a caller can adopt updates between the last outputs.
  std::optional<AngleOutput> finish_next();
  // Install the update of the boundary that ended at the last sample output.
  void adopt(const ParamsUpdate& u);
  // Whether the parameters in use are the fitter's current ones (an input of the status model,
  // angle_status.hpp): live, core::LiveAdoption decides it at each boundary; offline and in
  // lockstep it is never called (Current). Takes effect from the next output.
  void set_params_freshness(ParamsFreshness f) { state_.params_freshness = f; }
  // What the next output's status is decided from (decide_angle_status), sensor_lost false: the
  // fusion only sees the pairs its caller makes, so a lost sensor is the caller's to add.
  AngleStatusInputs status_inputs() const;
  // Queues a run-time re-zero; it applies at the output of sample c.apply_index (or the next output
  // if that has passed). Invalid commands are refused with the reason.
  Status request_zero(const ZeroCommand& c);
  // The outcomes of queued re-zeros decided since the last call (applied at their sample, or
  // rejected there: no angle to zero yet), in the order they were decided (zero_command.hpp).
  std::vector<ZeroCommandOutcome> take_command_outcomes();
  // Rejects every queued re-zero with `reason` (end of stream: their sample will never come).
  void cancel_pending_commands(const std::string& reason);
  std::uint64_t params_version() const { return state_.version; }
  // The data's rate measured from the first time stamps, as the fitter measures it; the fusion
  // service derives the fitter's boundary grid from it (BoundaryGrid::once_known).
  bool rate_known() const { return state_.rate.ready(); }
  double rate_hz() const { return state_.rate.rate_hz(); }
  // Everything the fusion has changed since construction (buffers, parameters in use, filter).
  const FusionState& state() const { return state_; }
  // Allocates the history's next block ahead of need (SampleWindow::prepare_ahead): for callers
  // with idle time between samples. Changes no output. True if it allocated.
  bool prepare_history() { return state_.history.prepare_ahead(); }

 private:
  AngleOutput process(const DerivedSample& d);
  // process() in steps (core/src/fusion.cpp).
  struct SampleAngles {
    double rate = 0.0;        // rad/s, relative rate about the axes
    Vec3 at, as;              // m/s^2, joint-centre accelerations of each sensor
    double in_plane = 0.0;    // m/s^2, the smaller in-plane acceleration
    double raw = 0.0;         // rad, signed accelerometer angle in the current bases
  };
  struct FilterMeasurement {
    double z_acc = 0.0, z_gyro = 0.0;  // rad, accelerometer and gyro angle at the same instant
    double in_plane = 0.0;             // m/s^2, of that instant
    bool available = true;             // false while the smoothing span fills
  };
  SampleAngles sample_angles(const DerivedSample& d) const;
  double advance_angles(const DerivedSample& d, const SampleAngles& a);
  FilterMeasurement filter_measurement(const DerivedSample& d, const SampleAngles& a, double step_dt);
  double step_noise(double step_dt) const;
  double measurement_noise(const DerivedSample& d, const FilterMeasurement& m);
  double filter_step(const DerivedSample& d, const FilterMeasurement& m, double step_dt);
  void fill_output(AngleOutput& o, double fused) const;
  void size_history(double rate_hz);
  double accel_angle(const DerivedSample& d) const;  // raw signed angle in the current basis
  void reanchor_after_slip(std::int64_t slip_sample, std::uint64_t fit_first);
  void try_settle_zero(double t_now);
  void try_settle_standing();
  void apply_pending_commands(std::uint64_t index, double t_now);
  // Mean angle (rad, before the zero offset) over the given samples: the fused output where it
  // exists for all of them, else the accelerometer angle with the parameters in use.
  double span_mean_angle(const std::vector<const DerivedSample*>& span) const;
  void set_zero(double angle_deg, double mean, ZeroSource source, double t0, double t1);
  std::size_t smoothing_length() const;
  void smooth_push(const DerivedSample& d, const Vec3& at, const Vec3& as, double gyro_angle, double dt);
  bool smoothed_measurement(double* z_acc, double* z_gyro, double* in_plane) const;
  bool smoothed_raw(double* raw, double* gyro, std::uint64_t from) const;
  void smooth_prefill();
  void warm_up();
  double filter_sample(const DerivedSample& d);
  void smooth_recompute();

  FusionParams p_;
  JointZero zero_;
  FusionState state_;
};

}  // namespace jointflow
