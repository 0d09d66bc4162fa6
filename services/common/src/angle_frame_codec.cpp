#include "jointflow/svc/angle_frame_codec.hpp"

#include "jointflow/svc/config.hpp"

namespace jointflow::svc {

static_assert(kMaxIdLength == msg::ANGLE_ID_MAX, "the config's id bound is the frame's");

void to_angle_sample(const msg::JointAngle& a, msg::AngleSample& s) {
  s.joint_id() = a.joint_id();  // fixed_string<64>: the config keeps ids within it
  s.index(a.index());
  s.seq(a.seq());
  s.timestamp_ns(a.timestamp_ns());
  s.time_s(a.time_s());
  s.angle(a.angle());
  s.angle_gyro(a.angle_gyro());
  s.angle_acc(a.angle_acc());
  s.angle_sigma(a.angle_sigma());
  s.params_version(a.params_version());
  s.status(a.status());
  s.zero_source(a.zero_source());
  s.source_publish_ns(a.source_publish_ns());
  s.input_publish_ns(a.input_publish_ns());
  s.lost_sensors() = a.lost_sensors();
}

void to_joint_angle(const msg::AngleSample& s, std::int64_t frame_publish_ns, msg::JointAngle& a) {
  a.joint_id(s.joint_id().to_string());
  a.index(s.index());
  a.seq(s.seq());
  a.timestamp_ns(s.timestamp_ns());
  a.time_s(s.time_s());
  a.angle(s.angle());
  a.angle_gyro(s.angle_gyro());
  a.angle_acc(s.angle_acc());
  a.angle_sigma(s.angle_sigma());
  a.params_version(s.params_version());
  a.status(s.status());
  a.zero_source(s.zero_source());
  a.source_publish_ns(s.source_publish_ns());
  a.input_publish_ns(s.input_publish_ns());
  a.publish_ns(frame_publish_ns);
  a.lost_sensors(s.lost_sensors().to_string());
}

void AngleFrameBuilder::add(const msg::JointAngle& a) {
  auto& v = frame_.angles();
  v.emplace_back();
  to_angle_sample(a, v.back());
}

msg::AngleFrame& AngleFrameBuilder::seal(std::int64_t publish_ns) {
  frame_.frame_seq(next_seq_++);
  frame_.publish_ns(publish_ns);
  return frame_;
}

}  // namespace jointflow::svc
