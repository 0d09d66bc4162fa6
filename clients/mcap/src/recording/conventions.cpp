#include "jointflow/recording/conventions.hpp"

#include <unistd.h>

#include "recording.pb.h"

#ifndef JOINTFLOW_VERSION
#define JOINTFLOW_VERSION "0.0.0"
#endif

namespace jointflow::recording {

const std::vector<TopicSpec>& known_topics() {
  static const std::vector<TopicSpec> topics = {
      {kTopicImu, "jointflow::msg::ImuSample", ImuSample::descriptor(), "sensor_id",
       "timestamp_ns=ns (gateway common clock); time_s=s (source time); gyro=rad/s; "
       "accel=m/s^2 (specific force); publish_ns=ns (CLOCK_MONOTONIC, gateway)",
       true},
      {kTopicParams, "jointflow::msg::JointParameters", JointParameters::descriptor(), "joint_id",
       "j_t,j_s=unit vector; o_t,o_s=m; t_begin,t_end=s; cost_j=rad/s; cost_o=m/s^2; "
       "axis_info=(rad/s)^2; boundary_timestamp_ns=ns (gateway clock)",
       true},
      {kTopicBoundary, "jointflow::msg::JointParameters", JointParameters::descriptor(), "joint_id",
       "j_t,j_s=unit vector; o_t,o_s=m; t_begin,t_end=s; cost_j=rad/s; cost_o=m/s^2; "
       "axis_info=(rad/s)^2; boundary_timestamp_ns=ns (gateway clock)",
       true},
      {kTopicAngle, "jointflow::msg::JointAngle", JointAngle::descriptor(), "joint_id",
       "angle,angle_gyro,angle_acc=rad; timestamp_ns=ns (gateway clock); time_s=s; "
       "source_publish_ns,publish_ns=ns (CLOCK_MONOTONIC)",
       true},
      {kTopicProgress, "jointflow::msg::Progress", Progress::descriptor(), "consumer,joint_id",
       "processed_seq=count", false},
      {kTopicCommand, "jointflow::msg::ZeroCommand", ZeroCommand::descriptor(), "joint_id",
       "angle_deg=deg; last_s=s; apply_index=sample index (-1 = next output)", true},
      {kTopicCommandResult, "jointflow::msg::CommandResult", CommandResult::descriptor(), "joint_id",
       "angle_deg=deg; last_s=s; time_s,t0=s (source time); apply_index=sample index", true},
  };
  return topics;
}

const TopicSpec* find_topic(const std::string& topic) {
  for (const auto& t : known_topics())
    if (t.topic == topic) return &t;
  return nullptr;
}

std::string writer_library() { return std::string("jointflow-record ") + JOINTFLOW_VERSION; }

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace jointflow::recording
