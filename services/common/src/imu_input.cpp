#include "jointflow/svc/imu_input.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "jointflow/svc/process.hpp"
#include "jointflowPubSubTypes.h"

namespace jointflow::svc {

ImuInput::ImuInput(const LoadedConfig& cfg)
    : publishers_("sensor", topic_name(TopicId::Imu), cfg.pb.dds().system_id()) {
  for (const auto& j : cfg.joints) joints_.push_back({j, JointPairer(cfg.pair_tolerance_ns()), 0});
}

int ImuInput::take(dds::DataReader* r) {
  msg::ImuSample m;
  dds::SampleInfo info;
  int n = 0;
  const std::int64_t now = monotonic_ns();
  while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    ++n;
    publishers_.observe(m.sensor_id(), info);
    const bool eos = m.flags() & msg::IMU_END_OF_STREAM;
    const bool valid = (m.flags() & msg::IMU_GYRO_VALID) && (m.flags() & msg::IMU_ACCEL_VALID);
    // The end-of-stream marker carries the count of samples (replays) or 0 (UDP): not a sample.
    if (eos) {
      count_unseen_at_end(m.sensor_id(), m.seq());
    } else {
      ++received_[m.sensor_id()];
      heard_[m.sensor_id()] = {now, m.timestamp_ns(), m.time_s()};
      const auto o = gaps_.observe(m.sensor_id(), m.seq());
      if (o.kind == SequenceGaps::Kind::Gap && gaps_.missing(m.sensor_id()) == o.missing)
        spdlog::warn("sensor {}: {} IMU sample(s) never received (seq {} to {}); further gaps are counted "
                     "in the end-of-stream summary", m.sensor_id(), o.missing, o.expected, o.got - 1);
    }
    StampedReading rd;
    rd.seq = m.seq();
    rd.timestamp_ns = m.timestamp_ns();
    rd.time_s = m.time_s();
    rd.gyr = Vec3(m.gyro()[0], m.gyro()[1], m.gyro()[2]);
    rd.acc = Vec3(m.accel()[0], m.accel()[1], m.accel()[2]);
    rd.publish_ns = m.publish_ns();
    bool used = false;
    for (auto& j : joints_) {
      const bool prox = j.spec.proximal == m.sensor_id();
      const bool dist = j.spec.distal == m.sensor_id();
      if (!prox && !dist) continue;
      used = true;
      if (eos) {
        if (prox) j.pairer.end_proximal();
        if (dist) j.pairer.end_distal();
      } else if (!valid) {
        ++j.invalid;
      } else if (prox) {
        j.pairer.add_proximal(rd);
      } else {
        j.pairer.add_distal(rd);
      }
    }
    if (!used && unknown_++ == 0) spdlog::warn("ignoring ImuSamples of sensor '{}' (no joint uses it)", m.sensor_id());
  }
  return n;
}

void ImuInput::count_unseen_at_end(const std::string& sensor, std::uint64_t count) {
  // count = 0: the source does not know (UDP). Several copies of the marker: count once.
  if (count == 0 || !ended_.insert(sensor).second) return;
  const std::uint64_t known = received_[sensor] + gaps_.missing(sensor);
  if (count > known) {
    unseen_at_end_[sensor] = count - known;
    spdlog::warn("sensor {}: {} IMU sample(s) before the first or after the last one received never arrived "
                 "(the stream had {})", sensor, count - known, count);
  }
}

void ProgressReporter::processed(const std::string& joint, std::uint64_t seq) {
  if (++count_[joint] % every_ == 0) publish(joint, seq + 1, false);
}

void ProgressReporter::publish(const std::string& joint, std::uint64_t processed_seq, bool finished) {
  if (!w_) return;
  msg::Progress p;
  p.consumer(consumer_);
  p.joint_id(joint);
  p.processed_seq(processed_seq);
  p.finished(finished);
  w_->write(&p);
}

}  // namespace jointflow::svc
