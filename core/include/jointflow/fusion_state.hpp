#pragma once
// FusionState: everything AngleFusion changes while it runs, kept apart from its tunables
// (FusionParams). Angles in rad, times in s, sample indices 0-based.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <complex>
#include <cstdint>
#include <limits>
#include <vector>

#include "jointflow/angle_status.hpp"
#include "jointflow/angle_uncertainty.hpp"
#include "jointflow/complementary_filter.hpp"
#include "jointflow/gyro_derivative.hpp"
#include "jointflow/params_update.hpp"
#include "jointflow/plane_basis.hpp"
#include "jointflow/sample_rate.hpp"
#include "jointflow/sample_window.hpp"
#include "jointflow/types.hpp"
#include "jointflow/zero_calibration.hpp"
#include "jointflow/zero_command.hpp"

namespace jointflow {

struct FusionState {
  FusionState(std::size_t history_capacity, double ckf_q, double ckf_r, double ckf_p0)
      : history(history_capacity),
        out_angle(history_capacity, std::numeric_limits<double>::quiet_NaN()),
        ckf(ckf_q, ckf_r, ckf_p0) {}

  // --- Sample buffers ---
  DerivativeDelayLine delay;        // 2-sample look-ahead of the gyro derivative
  RateProbe rate;                   // the data's rate from the first time stamps (history size)
  SampleWindow history;             // past samples: slip re-anchoring, zero reference
  std::vector<double> out_angle;    // rad, ring of past output angles (before the zero offset)

  // --- Parameters in use (changed only by adopt()) ---
  bool has_params = false;
  JointParams current;              // j (unit), o (m)
  PlaneBasis basis_t, basis_s;      // accelerometer-angle planes, carried across refits
  std::uint64_t version = 0;
  FitStatus fit_status = FitStatus::Initialising;
  // Live: LiveAdoption's verdict on the parameters in use (AngleFusion::set_params_freshness);
  // offline and in lockstep always Current. An input of the status model (angle_status.hpp).
  ParamsFreshness params_freshness = ParamsFreshness::Current;

  // --- Filter ---
  ComplementaryFilter ckf;          // error state dAlpha and its variance
  double gyro_angle = 0.0;          // rad, trapezoid integral of the relative rate
  double acc_angle = 0.0;           // rad, unwrapped, including acc_offset
  double acc_offset = 0.0;          // rad, added to the raw accelerometer angle (slip re-anchoring)
  bool have_prev = false;           // a previous sample exists for the trapezoid rule
  double prev_rate = 0.0;           // rad/s, g_T.j_T - g_S.j_S at the previous sample
  double prev_t = 0.0;              // s
  bool have_innov = false;
  double innov_var = 0.0;           // rad^2, running variance of the CKF innovation
  double last_innov_t = 0.0;        // s
  AngleUncertainty uncertainty;     // the 1-sigma of each output (AngleOutput::sigma)

  // --- Accelerometer smoothing (FusionParams::acc_smoothing_s) ---
  // Each sample's joint-centre acceleration is stored in a frame that does not turn with its
  // sensor (the sensor's orientation since the ring's reset, integrated from its gyro); the mean,
  // turned back by the centre sample's orientation, is the mean vector in the centre sample's
  // frame, which both sensors see as the same physical vector: their plane angle is the joint
  // angle at the centre sample, without the lag/curvature error of a plain mean.
  struct SmoothEntry {
    std::uint64_t index = 0;        // sample index (for recomputing it from the history)
    Vec3 at = Vec3::Zero(), as = Vec3::Zero();  // m/s^2, in the reset frames of T and S
    Eigen::Quaterniond qt = Eigen::Quaterniond::Identity(), qs = Eigen::Quaterniond::Identity();
    double gyro_angle = 0.0;        // rad, the gyro angle at that sample
  };
  std::vector<SmoothEntry> smooth_ring;  // the last smooth_len samples (ring)
  std::size_t smooth_len = 1;       // samples in the mean (odd); set at the first adoption
  std::uint64_t smooth_count = 0;   // samples pushed into the ring since its last reset
  Vec3 sum_at = Vec3::Zero(), sum_as = Vec3::Zero();  // sums over the ring
  Eigen::Quaterniond qt = Eigen::Quaterniond::Identity(), qs = Eigen::Quaterniond::Identity();
  Vec3 prev_gyr_t = Vec3::Zero(), prev_gyr_s = Vec3::Zero();  // rad/s, previous sample's gyros
  bool smooth_started = false;      // the first smoothed measurement has (re)started the filter

  // --- The last slip: what the refits of the same slip turn and re-anchor from ---
  std::int64_t slip_sample = -1;    // sample of the slip (ParamsUpdate::slip_sample), -1 = none
  JointParams pre_slip;             // parameters in use before it
  PlaneBasis pre_slip_t, pre_slip_s;
  double pre_slip_acc_offset = 0.0; // rad

  // --- Zero reference ---
  bool zero_settled = false;        // the zero_at interval has been dealt with
  double zero_offset = 0.0;         // rad, added to every output once a zero is set
  ZeroSource zero_source = ZeroSource::Uncalibrated;  // what set zero_offset
  double zero_t0 = 0.0, zero_t1 = 0.0;  // s, the span the zero in use was taken over
  double zero_deg = 0.0;            // deg, the angle that span was given
  StillSpanDetector standing;       // automatic standing calibration (FusionParams::standing)
  bool standing_done = false;       // the standing span was used (or could not be)
  bool standing_valid = true;       // no slip since: the kept span still describes the mounting
  std::vector<ZeroCommand> pending_commands;  // run-time re-zeros not yet applied (apply order)
  std::uint64_t commands_applied = 0, commands_rejected = 0;
  std::vector<ZeroCommandOutcome> command_outcomes;  // decided, not yet taken (take_command_outcomes)

  // --- Output bookkeeping ---
  std::uint64_t last_index = 0;     // index of the last output
  bool any_output = false;
  std::vector<DerivedSample> pending_tail;  // finish_next(): the delay line's remaining samples
  std::size_t tail_pos = 0;
  bool tail_taken = false;
};

}  // namespace jointflow
