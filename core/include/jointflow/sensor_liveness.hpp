#pragma once
// Which of a joint's sensors have stopped sending (issue 9: a lost sensor must be said within
// 100 ms at 100 Hz). DDS-free and clock-agnostic: the caller says when it heard each sensor and
// asks at a time of its choosing, both on one clock in ns. The fusion service feeds it the
// monotonic wall clock at which each ImuSample was taken from the reader (the stream's own time
// cannot be used: a stream whose every sensor stopped has no time that advances). Offline runs
// need none of it: every CSV row carries every sensor.
//
// The rule: a sensor is lost when it has not been heard for lost_after_ns, or, never heard, when
// another sensor of the joint was first heard more than lost_after_ns ago (a sensor that never
// starts is reported too). Before any sensor is heard nothing is lost (the stream has not begun).
// A lost sensor is found again the moment it is heard.
#include <cstdint>
#include <string>
#include <vector>

namespace jointflow {

struct SensorLivenessParams {
  // ns without a sample before a sensor counts as lost. Default 60 ms: 6 samples at 100 Hz, more
  // than a board's batch interval (5 readings per datagram at 100 Hz = 50 ms), and with the
  // fusion's 10 ms check period under the 100 ms the issue asks for.
  std::int64_t lost_after_ns = 60'000'000;
};

class SensorLiveness {
 public:
  SensorLiveness(std::vector<std::string> sensors, SensorLivenessParams p = {});
  // A sample of sensor `k` (index into the constructor's list) was received at now_ns.
  void heard(std::size_t k, std::int64_t now_ns);
  // Re-evaluates at now_ns; true if the set of lost sensors changed since the last call.
  bool update(std::int64_t now_ns);
  bool any_lost() const { return !lost_names_.empty(); }
  // The lost sensors' names in constructor order, joined by '+' ("" = none): "thigh+shank".
  const std::string& lost_names() const { return lost_names_; }
  bool lost(std::size_t k) const { return lost_[k]; }

 private:
  std::vector<std::string> sensors_;
  SensorLivenessParams p_;
  std::vector<bool> ever_;               // heard at least once
  std::vector<std::int64_t> last_ns_;    // when last heard
  std::vector<bool> lost_;
  bool started_ = false;                 // any sensor heard
  std::int64_t first_ns_ = 0;            // when the first sensor was first heard
  std::string lost_names_;
};

}  // namespace jointflow
