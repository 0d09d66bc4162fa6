#pragma once
// Zero calibration: where the angle's zero comes from (README decision 13) and the detection of a
// standing (still) pose for the automatic N-pose calibration. Math only, no I/O.
//
// Without a zero the estimator's angle is right up to a constant (the joint-plane bases' arbitrary
// alignment). Three things can set that constant, in increasing precedence:
//   standing  the first span in which both sensors are still for min_still_s (StandingZero)
//   zero_at   an explicit interval [t0, t1] with its known angle (ZeroReference, --zero-at)
//   command   a run-time re-zero (ZeroCommand, jointflow-ctl zero)
// A zero of higher or equal precedence replaces the one in use when it settles; a lower one never
// replaces a higher one (a standing pose found after --zero-at settled is ignored).
#include <cstdint>
#include <vector>

#include "jointflow/gyro_derivative.hpp"
#include "jointflow/param_range.hpp"
#include "jointflow/status.hpp"

namespace jointflow {

// Wire codes: JointAngle.zero_source, the angle CSV's `zero` column (by name).
enum class ZeroSource : std::uint8_t {
  Uncalibrated = 0,  // no zero set: the angle is right up to an arbitrary constant
  Standing = 1,      // automatic standing calibration (first still span)
  ZeroAt = 2,        // explicit interval (--zero-at, config zero { t0 t1 })
  Command = 3,       // run-time re-zero command
};
const char* to_string(ZeroSource source);
// Name of a wire code of ZeroSource, or `none` when it is not one.
const char* zero_source_name(int code, const char* none = "unknown");
// Precedence of a source (higher replaces lower).
int zero_precedence(ZeroSource source);

// Automatic standing calibration (an N-pose, as Xsens MVN and OpenSense do).
struct StandingZero {
  bool enabled = false;
  double angle_deg = 0.0;       // deg, the joint angle while standing (0 = straight knee)
  double min_still_s = 1.0;     // s, how long both sensors must be still, (0, 60]
  double max_gyro = 0.1;        // rad/s, each sensor's |gyro| below which a sample is still
  double max_acc_dev = 1.0;     // m/s^2, each sensor's | |acc| - 9.81 | below which it is still
};
Status validate(const StandingZero& p);

// An explicit neutral pose: the joint is at angle_deg during [t0, t1] (--zero-at, config
// joint { zero { t0 t1 angle_deg } }).
struct ZeroReference {
  bool enabled = false;
  double t0 = 0.0;          // s
  double t1 = 0.0;          // s
  double angle_deg = 0.0;   // deg, the joint angle during [t0, t1]
};
// Ranges of ZeroReference's fields (checked when it is enabled).
const std::vector<ParamRange>& zero_reference_ranges();

// How one joint's angle gets its zero, given once per joint (PipelineParams::zero, from
// --zero-at / --zero-standing or the config's joint { zero }) and handed to both estimators:
// the fitter takes the flexion sign's neutral pose from it, the fusion the angle's offset. One
// owner, so the two can never be given different zeros.
struct JointZero {
  ZeroReference at;       // explicit interval; once reached it takes precedence over `standing`
  StandingZero standing;  // automatic standing calibration (off by default)
};
// Each enabled part: ZeroReference's ranges ("zero.t0 must be in ...") and t0 < t1, then the
// StandingZero rules.
Status validate(const JointZero& z);

// A run-time re-zero: at the output of sample `apply_index` (the fusion's sample index), the mean
// output angle over the last `last_s` seconds (those samples included) becomes `angle_deg`. It
// carries the sample it applies at, so a recorded command replays to the same output.
struct ZeroCommand {
  std::uint64_t apply_index = 0;  // sample index at whose output it applies
  double angle_deg = 0.0;         // deg
  double last_s = 1.0;            // s, (0, 60]: span of past outputs averaged
  std::uint64_t id = 0;           // the sender's tag, echoed in its outcome (zero_command.hpp)
};
Status validate(const ZeroCommand& c);

// Finds the first span of consecutive samples in which both sensors are still for min_still_s
// (measured sample time from the first to the last sample of the span) and keeps its samples.
class StillSpanDetector {
 public:
  StillSpanDetector() = default;
  explicit StillSpanDetector(const StandingZero& p) : p_(p) {}
  // Feeds the next sample; true exactly once, at the sample that completes the span.
  bool push(const DerivedSample& d);
  bool found() const { return found_; }
  // The still span's samples (all of them once found(); the current run before).
  const std::vector<DerivedSample>& samples() const { return run_; }
  static bool is_still(const DerivedSample& d, const StandingZero& p);

 private:
  StandingZero p_;
  bool found_ = false;
  std::vector<DerivedSample> run_;
};

}  // namespace jointflow
