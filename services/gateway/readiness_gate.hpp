#pragma once
// Live UDP: is the pipeline ready to receive what the gateway publishes? jointflow/imu is
// VOLATILE, so a reading published while no reader is matched reaches nobody. The gateway asks
// this gate (fed with its writer's matched-reader count, no DDS here) before publishing each
// batch; a reading that arrives while fewer than `required` readers are matched is counted per
// sensor as lost before ready (and not published), so that an operator sees the loss instead of
// a silent gap at the start of a run (or after every reader went away).
#include <cstdint>
#include <map>
#include <string>

namespace jointflow::gateway {

class ReadinessGate {
 public:
  enum class Change { None, BecameReady, BecameUnready };
  explicit ReadinessGate(int required) : required_(required < 1 ? 1 : required) {}
  // The writer's matched readers now; says whether readiness changed.
  Change update(int matched) {
    matched_ = matched;
    const bool now = matched >= required_;
    if (now == ready_) return Change::None;
    ready_ = now;
    return now ? Change::BecameReady : Change::BecameUnready;
  }
  bool ready() const { return ready_; }
  int matched() const { return matched_; }
  int required() const { return required_; }
  // A reading of `sensor` (an id from the config: already checked) that was not published.
  void lose(const std::string& sensor) {
    ++lost_[sensor];
    ++total_;
  }
  std::uint64_t lost_total() const { return total_; }
  const std::map<std::string, std::uint64_t>& lost() const { return lost_; }
  // " thigh=12 shank=11", or " none".
  std::string describe_lost() const {
    std::string out;
    for (const auto& [id, n] : lost_) out += " " + id + "=" + std::to_string(n);
    return out.empty() ? " none" : out;
  }

 private:
  int required_;
  int matched_ = 0;
  bool ready_ = false;
  std::uint64_t total_ = 0;
  std::map<std::string, std::uint64_t> lost_;
};

}  // namespace jointflow::gateway
