#include "jointflow/sensor_liveness.hpp"

#include <utility>

namespace jointflow {

SensorLiveness::SensorLiveness(std::vector<std::string> sensors, SensorLivenessParams p)
    : sensors_(std::move(sensors)),
      p_(p),
      ever_(sensors_.size(), false),
      last_ns_(sensors_.size(), 0),
      lost_(sensors_.size(), false) {}

void SensorLiveness::heard(std::size_t k, std::int64_t now_ns) {
  if (k >= sensors_.size()) return;
  if (!started_) {
    started_ = true;
    first_ns_ = now_ns;
  }
  ever_[k] = true;
  last_ns_[k] = now_ns;
}

bool SensorLiveness::update(std::int64_t now_ns) {
  std::string names;
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const std::int64_t since = ever_[k] ? last_ns_[k] : first_ns_;
    // Subtraction in the order that cannot overflow for clocks of the same origin.
    lost_[k] = started_ && now_ns - since > p_.lost_after_ns;
    if (lost_[k]) names += (names.empty() ? "" : "+") + sensors_[k];
  }
  const bool changed = names != lost_names_;
  lost_names_ = std::move(names);
  return changed;
}

}  // namespace jointflow
