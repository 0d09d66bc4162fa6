#include "jointflow/svc/imu_frame_codec.hpp"

#include <fmt/format.h>

namespace jointflow::svc {

namespace {
constexpr std::uint16_t kKnownFlags = msg::IMU_GYRO_VALID | msg::IMU_ACCEL_VALID | msg::IMU_END_OF_STREAM;
}

SensorTable::SensorTable(std::vector<std::string> ids) : ids_(std::move(ids)) {
  std::uint32_t h = 2166136261u;  // FNV-1a offset basis
  const auto mix = [&h](unsigned char c) {
    h ^= c;
    h *= 16777619u;  // FNV prime
  };
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    index_.emplace(ids_[i], static_cast<int>(i));
    for (const char c : ids_[i]) mix(static_cast<unsigned char>(c));
    mix(0);
  }
  hash_ = h;
}

int SensorTable::index(const std::string& id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

ImuFrameBuilder::ImuFrameBuilder(std::uint32_t sensor_table, unsigned batch_ticks)
    : batch_ticks_(batch_ticks ? batch_ticks : 1) {
  frame_.sensor_table(sensor_table);
  frame_.readings().reserve(msg::IMU_FRAME_MAX_READINGS);
}

void ImuFrameBuilder::add(const FrameReading& r) {
  msg::ImuReading m;
  m.sensor(r.sensor);
  m.flags(r.flags);
  m.seq(r.seq);
  m.timestamp_ns(r.timestamp_ns);
  m.time_s(r.time_s);
  m.gyro(r.gyro);
  m.accel(r.accel);
  frame_.readings().push_back(m);
}

msg::ImuFrame& ImuFrameBuilder::seal(std::int64_t publish_ns) {
  frame_.frame_seq(next_seq_++);
  frame_.publish_ns(publish_ns);
  return frame_;
}

void ImuFrameBuilder::clear() {
  frame_.readings().clear();
  ticks_ = 0;
}

std::string FrameRejects::describe() const {
  return fmt::format("foreign_table={} oversize={} bad_sensor={} bad_flags={}", frames_foreign_table,
                     frames_oversize, readings_bad_sensor, readings_bad_flags);
}

std::size_t ImuFrameDecoder::decode(const msg::ImuFrame& f, std::vector<DecodedReading>& out) {
  if (f.sensor_table() != table_.hash()) {
    ++rej_.frames_foreign_table;
    return 0;
  }
  // The generated deserialiser does not enforce the sequence bound.
  if (f.readings().size() > msg::IMU_FRAME_MAX_READINGS) {
    ++rej_.frames_oversize;
    return 0;
  }
  std::size_t n = 0;
  for (const auto& m : f.readings()) {
    if (m.sensor() >= table_.size()) {
      ++rej_.readings_bad_sensor;
      continue;
    }
    if (m.flags() & ~kKnownFlags) {
      ++rej_.readings_bad_flags;
      continue;
    }
    DecodedReading d;
    d.sensor = m.sensor();
    d.flags = m.flags();
    d.r.seq = m.seq();
    d.r.timestamp_ns = m.timestamp_ns();
    d.r.time_s = m.time_s();
    d.r.gyr = Vec3(m.gyro()[0], m.gyro()[1], m.gyro()[2]);
    d.r.acc = Vec3(m.accel()[0], m.accel()[1], m.accel()[2]);
    d.r.publish_ns = f.publish_ns();
    out.push_back(d);
    ++n;
  }
  return n;
}

void to_sample(const DecodedReading& d, const std::string& sensor_id, std::int64_t publish_ns, msg::ImuSample& m) {
  m.sensor_id(sensor_id);
  m.seq(d.r.seq);
  m.timestamp_ns(d.r.timestamp_ns);
  m.time_s(d.r.time_s);
  m.gyro({d.r.gyr.x(), d.r.gyr.y(), d.r.gyr.z()});
  m.accel({d.r.acc.x(), d.r.acc.y(), d.r.acc.z()});
  m.flags(d.flags);
  m.publish_ns(publish_ns);
}

}  // namespace jointflow::svc
