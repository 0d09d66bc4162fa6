#pragma once
// The fusion's side of sensor_lost (live mode): feeds core::SensorLiveness with the times at
// which each of a joint's two sensors was last taken from jointflow/imu, and builds the status
// samples (angles NaN) that the fusion publishes while one is lost: one as soon as the loss is
// seen, then one every repeat_ns, so that a viewer that joins late, the angle CSV and a recording
// show it for as long as it lasts. Which sensor is lost and the sample's status (SensorLost) are
// the core's decisions (SensorLiveness, decide_angle_status).
#include <cstdint>
#include <limits>
#include <string>

#include "jointflow/fusion.hpp"
#include "jointflow/sensor_liveness.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/imu_input.hpp"

namespace jointflow::svc {

class LostSensorWatch {
 public:
  enum class Event { None, Lost, StillLost, Found };
  static constexpr std::int64_t kRepeatNs = 100'000'000;  // a status sample every 100 ms while lost

  LostSensorWatch(const JointConfig& j, SensorLivenessParams p)
      : proximal_(j.proximal), distal_(j.distal), liveness_({j.proximal, j.distal}, p) {}

  // Call after each take from the reader. Lost: a sensor was lost (or another one joined the
  // lost); StillLost: repeat the status sample now; Found: none is lost any more.
  Event poll(const ImuInput& in, std::int64_t now_ns) {
    feed(in.heard(proximal_), 0);
    feed(in.heard(distal_), 1);
    const bool changed = liveness_.update(now_ns);
    if (changed && liveness_.any_lost()) {
      if (!lost_since_ns_) lost_since_ns_ = now_ns;
      last_status_ns_ = now_ns;
      return Event::Lost;
    }
    if (changed) {
      found_after_ns_ = now_ns - lost_since_ns_;
      lost_since_ns_ = 0;
      return Event::Found;
    }
    if (liveness_.any_lost() && now_ns - last_status_ns_ >= kRepeatNs) {
      last_status_ns_ = now_ns;
      return Event::StillLost;
    }
    return Event::None;
  }
  // The newest angle published (its version and zero carry over into the status samples).
  void note_output(const AngleOutput& o) { last_out_ = o; }
  // A status sample at the newest time heard from the joint's sensors (its gateway timestamp in
  // *timestamp_ns). index = that of the newest angle published (a status sample adds no index).
  // Its status is the status model's for `fusion` (the joint's AngleFusion::status_inputs())
  // with a sensor lost: SensorLost, which outranks the rest (angle_status.hpp).
  AngleOutput status_sample(const ImuInput& in, AngleStatusInputs fusion, std::int64_t* timestamp_ns) const {
    AngleOutput o;
    o.index = last_out_.index;
    o.params_version = last_out_.params_version;
    o.zero_source = last_out_.zero_source;
    o.zero_settled = last_out_.zero_settled;
    fusion.sensor_lost = liveness_.any_lost();
    o.status = decide_angle_status(fusion);
    o.lost_sensors = liveness_.lost_names();
    *timestamp_ns = 0;
    o.t = last_out_.t;
    for (const auto* h : {in.heard(proximal_), in.heard(distal_)})
      if (h && h->timestamp_ns > *timestamp_ns) {
        *timestamp_ns = h->timestamp_ns;
        o.t = h->time_s;
      }
    return o;
  }
  const std::string& lost_names() const { return liveness_.lost_names(); }
  std::int64_t found_after_ns() const { return found_after_ns_; }

 private:
  void feed(const HeardSample* h, std::size_t k) {
    if (h && h->taken_ns != fed_[k]) {
      liveness_.heard(k, h->taken_ns);
      fed_[k] = h->taken_ns;
    }
  }
  std::string proximal_, distal_;
  SensorLiveness liveness_;
  std::int64_t fed_[2] = {0, 0};
  std::int64_t lost_since_ns_ = 0;
  std::int64_t last_status_ns_ = 0;
  std::int64_t found_after_ns_ = 0;
  AngleOutput last_out_;
};

}  // namespace jointflow::svc
