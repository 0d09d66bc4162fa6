#include "dds_proto.hpp"

#include <limits>

namespace jointflow::record {

namespace {

template <typename Repeated>
void put3(const std::array<double, 3>& a, Repeated* r) {
  r->Clear();
  for (double v : a) r->Add(v);
}

template <typename Repeated>
std::array<double, 3> get3(const Repeated& r) {
  std::array<double, 3> a{0.0, 0.0, 0.0};
  for (int i = 0; i < 3 && i < r.size(); ++i) a[std::size_t(i)] = r.Get(i);
  return a;
}

}  // namespace

void to_proto(const msg::ImuSample& d, recording::ImuSample& p) {
  p.set_sensor_id(d.sensor_id());
  p.set_seq(d.seq());
  p.set_timestamp_ns(d.timestamp_ns());
  p.set_time_s(d.time_s());
  put3(d.gyro(), p.mutable_gyro());
  put3(d.accel(), p.mutable_accel());
  p.set_flags(d.flags());
  p.set_publish_ns(d.publish_ns());
}

void from_proto(const recording::ImuSample& p, msg::ImuSample& d) {
  d.sensor_id(p.sensor_id());
  d.seq(p.seq());
  d.timestamp_ns(p.timestamp_ns());
  d.time_s(p.time_s());
  d.gyro(get3(p.gyro()));
  d.accel(get3(p.accel()));
  d.flags(static_cast<uint16_t>(p.flags()));
  d.publish_ns(p.publish_ns());
}

void to_proto(const msg::JointParameters& d, recording::JointParameters& p) {
  p.set_joint_id(d.joint_id());
  p.set_session(d.session());
  p.set_first_seq(d.first_seq());
  p.set_version(d.version());
  p.set_boundary_index(d.boundary_index());
  p.set_boundary_sample(d.boundary_sample());
  p.set_window_index(d.window_index());
  p.set_kind(d.kind());
  p.set_status(d.status());
  p.set_has_params(d.has_params());
  p.set_end_of_stream(d.end_of_stream());
  put3(d.j_t(), p.mutable_j_t());
  put3(d.j_s(), p.mutable_j_s());
  put3(d.o_t(), p.mutable_o_t());
  put3(d.o_s(), p.mutable_o_s());
  p.set_fit_first_sample(d.fit_first_sample());
  p.set_fit_last_sample(d.fit_last_sample());
  p.set_t_begin(d.t_begin());
  p.set_t_end(d.t_end());
  p.set_cost_j(d.cost_j());
  p.set_cost_o(d.cost_o());
  p.set_slip_sample(d.slip_sample());
  p.set_boundary_timestamp_ns(d.boundary_timestamp_ns());
  p.set_note(d.note());
  p.set_axis_info(d.axis_info());
}

void from_proto(const recording::JointParameters& p, msg::JointParameters& d) {
  d.joint_id(p.joint_id());
  d.session(p.session());
  d.first_seq(p.first_seq());
  d.version(p.version());
  d.boundary_index(p.boundary_index());
  d.boundary_sample(p.boundary_sample());
  d.window_index(p.window_index());
  d.kind(static_cast<uint8_t>(p.kind()));
  d.status(static_cast<uint8_t>(p.status()));
  d.has_params(p.has_params());
  d.end_of_stream(p.end_of_stream());
  d.j_t(get3(p.j_t()));
  d.j_s(get3(p.j_s()));
  d.o_t(get3(p.o_t()));
  d.o_s(get3(p.o_s()));
  d.fit_first_sample(p.fit_first_sample());
  d.fit_last_sample(p.fit_last_sample());
  d.t_begin(p.t_begin());
  d.t_end(p.t_end());
  d.cost_j(p.cost_j());
  d.cost_o(p.cost_o());
  d.slip_sample(p.slip_sample());
  d.boundary_timestamp_ns(p.boundary_timestamp_ns());
  d.note(p.note());
  d.axis_info(p.axis_info());
}

void to_proto(const msg::JointAngle& d, recording::JointAngle& p) {
  p.set_joint_id(d.joint_id());
  p.set_index(d.index());
  p.set_seq(d.seq());
  p.set_timestamp_ns(d.timestamp_ns());
  p.set_time_s(d.time_s());
  p.set_angle(d.angle());
  p.set_angle_gyro(d.angle_gyro());
  p.set_angle_acc(d.angle_acc());
  p.set_params_version(d.params_version());
  p.set_status(d.status());
  p.set_source_publish_ns(d.source_publish_ns());
  p.set_publish_ns(d.publish_ns());
  p.set_input_publish_ns(d.input_publish_ns());
  p.set_zero_source(d.zero_source());
  p.set_angle_sigma(d.angle_sigma());
  if (!d.lost_sensors().empty()) p.set_lost_sensors(d.lost_sensors());
}

void from_proto(const recording::JointAngle& p, msg::JointAngle& d) {
  d.joint_id(p.joint_id());
  d.index(p.index());
  d.seq(p.seq());
  d.timestamp_ns(p.timestamp_ns());
  d.time_s(p.time_s());
  d.angle(p.angle());
  d.angle_gyro(p.angle_gyro());
  d.angle_acc(p.angle_acc());
  d.params_version(p.params_version());
  d.status(static_cast<uint8_t>(p.status()));
  d.source_publish_ns(p.source_publish_ns());
  d.publish_ns(p.publish_ns());
  d.input_publish_ns(p.input_publish_ns());
  // A recording from before zero_source existed reads as uncalibrated; an unknown code too.
  d.zero_source(p.zero_source() <= 3 ? static_cast<uint8_t>(p.zero_source()) : 0);
  // A recording from before angle_sigma existed has none: NaN, not a made-up figure.
  d.angle_sigma(p.has_angle_sigma() ? p.angle_sigma() : std::numeric_limits<double>::quiet_NaN());
  d.lost_sensors(p.lost_sensors());
}

void to_proto(const msg::Progress& d, recording::Progress& p) {
  p.set_consumer(d.consumer());
  p.set_joint_id(d.joint_id());
  p.set_processed_seq(d.processed_seq());
  p.set_finished(d.finished());
}

void from_proto(const recording::Progress& p, msg::Progress& d) {
  d.consumer(p.consumer());
  d.joint_id(p.joint_id());
  d.processed_seq(p.processed_seq());
  d.finished(p.finished());
}

void to_proto(const msg::ZeroCommand& d, recording::ZeroCommand& p) {
  p.set_joint_id(d.joint_id());
  p.set_command_id(d.command_id());
  p.set_apply_index(d.apply_index());
  p.set_angle_deg(d.angle_deg());
  p.set_last_s(d.last_s());
  p.set_sender(d.sender());
}

void from_proto(const recording::ZeroCommand& p, msg::ZeroCommand& d) {
  d.joint_id(p.joint_id());
  d.command_id(p.command_id());
  d.apply_index(p.apply_index());
  d.angle_deg(p.angle_deg());
  d.last_s(p.last_s());
  d.sender(p.sender());
}

void to_proto(const msg::CommandResult& d, recording::CommandResult& p) {
  p.set_joint_id(d.joint_id());
  p.set_command_id(d.command_id());
  p.set_applied(d.applied());
  p.set_apply_index(d.apply_index());
  p.set_time_s(d.time_s());
  p.set_t0(d.t0());
  p.set_angle_deg(d.angle_deg());
  p.set_last_s(d.last_s());
  p.set_rejected_total(d.rejected_total());
  p.set_reason(d.reason());
}

void from_proto(const recording::CommandResult& p, msg::CommandResult& d) {
  d.joint_id(p.joint_id());
  d.command_id(p.command_id());
  d.applied(p.applied());
  d.apply_index(p.apply_index());
  d.time_s(p.time_s());
  d.t0(p.t0());
  d.angle_deg(p.angle_deg());
  d.last_s(p.last_s());
  d.rejected_total(p.rejected_total());
  d.reason(p.reason());
}

}  // namespace jointflow::record
