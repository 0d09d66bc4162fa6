#pragma once
// Physical plausibility of IMU readings, checked at every entry point (interchange CSV reader,
// gateway sources, the core's Pipeline and the fitter/fusion services) so that one absurd value
// (a gyro reading of 1e308 or 1e20 from a corrupted row or datagram) never reaches filter state.
// Before this guard such a value made every later angle NaN or +-1e18 deg without a warning.
//
// Policy: a reading (one sensor) or a paired sample that fails a check is DROPPED, never
// repaired, and counted by sensor and reason. Why drop rather than interpolate: a finite but
// absurd value means the row/datagram itself is corrupt (bit flip, garbled line), so its other
// fields are not to be trusted either; a live entry point cannot interpolate without waiting for
// the next sample; and dropping makes the result exactly that of a stream without that sample
// (one sample fewer is a short time step, which the estimator integrates over its real dt).
// NaN/empty values in the CSV reader keep their own, older policy (interpolation of up to 3,
// jointflow/io/interchange_csv.hpp): there they mark a logger's missing value, not corruption.
//
// No DDS, no I/O: plain checks and counters.
#include <array>
#include <cstdint>
#include <string>

#include "jointflow/status.hpp"
#include "jointflow/types.hpp"

namespace jointflow {

inline constexpr double kStandardGravityMs2 = 9.80665;  // m/s^2 per g

// Limits of one sensor, per axis (|component|), in SI units. The defaults are the largest ranges
// of common MEMS IMUs (+-2000 deg/s = 34.9 rad/s, +-16 g); a real sensor saturates at its range,
// so a reading beyond it cannot be a measurement.
struct InputLimits {
  double max_gyro_rad_s = 35.0;                    // rad/s, > 0
  double max_acc_m_s2 = 16.0 * kStandardGravityMs2;  // m/s^2 (16 g = 156.9 m/s^2), > 0
};

// Ok when usable; otherwise InvalidArgument naming the field (for option/config errors).
Status check_input_limits(const InputLimits& l);

enum class RejectReason : int {
  TimeNotFinite = 0,     // t is NaN or Inf
  TimeNotIncreasing,     // t <= the last accepted t (a duplicate, or time going back)
  TimeJump,              // t more than max_time_step_s after the last accepted t
  GyroNotFinite,
  GyroOverLimit,
  AccNotFinite,
  AccOverLimit,
};
inline constexpr int kRejectReasonCount = 7;
const char* to_string(RejectReason r);  // "gyro_over_limit", ...

// The first failed check of one sensor's reading (gyro before accel), or false.
bool check_reading(const Vec3& gyr, const Vec3& acc, const InputLimits& l, RejectReason& why);

// Counts of rejected samples: by sensor (T, S; time reasons belong to the pair) and reason. A
// sample is counted once, under its first failed check.
struct RejectCounts {
  enum Who : int { T = 0, S = 1, Time = 2 };
  std::array<std::array<std::uint64_t, kRejectReasonCount>, 3> n{};
  std::uint64_t total() const;
  void add(Who who, RejectReason r) { ++n[who][static_cast<int>(r)]; }
  void merge(const RejectCounts& o);
  // "t_sensor gyro_over_limit=1, time time_not_increasing=2" (only non-zero entries; "" if none).
  std::string describe(const std::string& t_name = "T", const std::string& s_name = "S") const;
};

struct InputGuardParams {
  InputLimits t;  // limits of the proximal (T) sensor
  InputLimits s;  // limits of the distal (S) sensor
  // s, the largest forward step of t accepted without confirmation. A sample beyond it is
  // dropped; if `resync_samples` consecutive dropped samples agree with each other (each within
  // max_time_step_s after the previous one, increasing), the stream's clock has really moved (a
  // board restarted, a replay restarted) and the last of them is accepted. The same holds for t
  // going back. One stray timestamp is thus dropped, a new clock costs resync_samples - 1 samples.
  double max_time_step_s = 600.0;  // s, > 0 (10 min: a longer pause is a new session)
  int resync_samples = 5;         // >= 2
};

// The guard at the core's input: one per joint stream, fed every paired sample in order.
class InputGuard {
 public:
  explicit InputGuard(const InputGuardParams& p = {}) : p_(p) {}
  // true = pass the sample on; false = drop it (counted in rejected()).
  bool accept(const ImuPairSample& sample);
  const RejectCounts& rejected() const { return rejected_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t clock_resyncs() const { return resyncs_; }

 private:
  bool time_ok(double t, RejectReason& why);
  InputGuardParams p_;
  RejectCounts rejected_;
  std::uint64_t accepted_ = 0;
  std::uint64_t resyncs_ = 0;
  bool have_last_ = false;
  double last_t_ = 0.0;
  // Consecutive samples dropped for their time, consistent among themselves (see above).
  int pending_ = 0;
  double pending_t_ = 0.0;
};

}  // namespace jointflow
